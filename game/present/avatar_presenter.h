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
  // How open a speaking avatar's mouth is (0 closed .. 1 full voice; outside
  // is clamped, NaN is closed), from the voice's loudness. Takes effect on the
  // next update() / set_pose(): the jaw bone, when the pack maps one, turns
  // open about the figure's left axis (the hinge) by openness × the pack's
  // "mouth": {"jaw_open_degrees"}. A pack without a jaw ignores it.
  void set_mouth_open(float openness);
  float mouth_open() const { return mouth_open_; }
  // The jaw's local rotation the mouth adds (identity when closed).
  glm::quat jaw_open_rotation() const;

  const AvatarPack& pack() const { return *pack_; }
  // The body pose without the mouth (what the motion or set_pose gave).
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
  rhp::body::Pose spoken_;  // pose_ with the jaw opened; scratch, so pose_ never takes the mouth twice
  float mouth_open_ = 0.0f;
  std::vector<glm::mat4> joint_models_;
  std::vector<glm::mat4> palette_;
};

}  // namespace game::present
