#include "game/present/avatar_presenter.h"

#include <algorithm>
#include <cmath>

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

void AvatarPresenter::set_mouth_open(float openness) {
  mouth_open_ = std::isnan(openness) ? 0.0f : std::clamp(openness, 0.0f, 1.0f);
}

glm::quat AvatarPresenter::jaw_open_rotation() const {
  const float degrees = mouth_open_ * pack_->manifest.jaw_open_degrees;
  return glm::angleAxis(glm::radians(degrees), glm::vec3(1.0f, 0.0f, 0.0f));
}

void AvatarPresenter::update(double tick) {
  motion_.evaluate(tick, pose_);
  set_pose(pose_);
}

void AvatarPresenter::set_pose(const rhp::body::Pose& pose) {
  if (&pose != &pose_) pose_ = pose;
  // The jaw opens in the normalised frame, where every figure's left is +X (the
  // retargeter turns VRM 0.x's -Z-facing skeletons): a turn about +X takes
  // the chin (+Z) down (-Y). Composed after whatever the motion gives the jaw.
  // Packs without a jaw: the retargeter drives no joint from Bone::jaw.
  spoken_ = pose_;
  spoken_[rhp::body::Bone::jaw] = pose_[rhp::body::Bone::jaw] * jaw_open_rotation();
  retargeter_.apply(spoken_, joint_models_);
  rhp::figure::skinning_palette(*pack_->figure, joint_models_, palette_);
}

}  // namespace game::present
