#include "game/present/avatar_presenter.h"

#include "rhp/figure/palette.h"

namespace game::present {

rhp::Expected<AvatarPresenter> AvatarPresenter::create(const AvatarPack& pack) {
  if (!pack.figure || !pack.motion) return rhp::fail("avatar pack " + pack.folder + " is not loaded");
  auto retargeter = rhp::figure::Retargeter::create(*pack.figure, pack.map, pack.retarget);
  if (!retargeter.ok()) return retargeter.error();
  return AvatarPresenter(pack, std::move(retargeter).value());
}

AvatarPresenter::AvatarPresenter(const AvatarPack& pack, rhp::figure::Retargeter retargeter)
    : pack_(&pack),
      motion_(*pack.motion, rhp::body::Skeleton::default_humanoid()),
      retargeter_(std::move(retargeter)),
      joint_models_(pack.figure->joints().size()),
      palette_(pack.figure->joints().size()) {
  update(0.0);
}

void AvatarPresenter::update(double tick) {
  motion_.evaluate(tick, pose_);
  set_pose(pose_);
}

void AvatarPresenter::set_pose(const rhp::body::Pose& pose) {
  if (&pose != &pose_) pose_ = pose;
  retargeter_.apply(pose_, joint_models_);
  rhp::figure::skinning_palette(*pack_->figure, joint_models_, palette_);
}

}  // namespace game::present
