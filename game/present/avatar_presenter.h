// game::present — one avatar at one site: planner events → its pack's motion
// model (motion buffer, fusion) → normalised pose → retargeted onto the pack's
// figure → skinning palette for the renderer. Presentation only: floats are
// fine, nothing goes back into the sim. No allocation per frame.
#pragma once

#include <glm/mat4x4.hpp>
#include <span>
#include <vector>

#include "game/present/avatar_pack.h"
#include "rhp/behavior/action_event.h"
#include "rhp/body/pose.h"
#include "rhp/core/fixed.h"
#include "rhp/figure/retarget.h"
#include "rhp/motion/avatar_motion.h"

namespace game::present {

class AvatarPresenter {
 public:
  // `pack` must outlive the presenter.
  static rhp::Expected<AvatarPresenter> create(const AvatarPack& pack);

  void apply(const rhp::behavior::ActionEvent& event, const rhp::motion::TargetLayout& layout,
             std::span<const rhp::Fixed> mental) {
    motion_.apply(event, layout, mental);
  }
  // Poses the figure for `tick` (fractional between sim ticks).
  void update(double tick);
  // Poses the figure directly (tools, tests, `rhp render --pose`).
  void set_pose(const rhp::body::Pose& pose);

  const AvatarPack& pack() const { return *pack_; }
  const rhp::body::Pose& pose() const { return pose_; }
  std::span<const glm::mat4> joint_models() const { return joint_models_; }
  std::span<const glm::mat4> palette() const { return palette_; }
  const rhp::motion::AvatarMotion& motion() const { return motion_; }

 private:
  AvatarPresenter(const AvatarPack& pack, rhp::figure::Retargeter retargeter);

  const AvatarPack* pack_;
  rhp::motion::AvatarMotion motion_;
  rhp::figure::Retargeter retargeter_;
  rhp::body::Pose pose_;
  std::vector<glm::mat4> joint_models_;
  std::vector<glm::mat4> palette_;
};

}  // namespace game::present
