// rhp::motion — one avatar's motion generator (paper 4.2): turns the action
// planner's events into motions with the avatar's motion model (timing shaped
// by the mental parameters, pointing and head turns aimed at their targets),
// keeps them in a motion buffer, and gives the posture at any tick. Per site,
// presentation only: floats are fine here, nothing of it goes back into the sim.
#pragma once

#include <glm/vec3.hpp>
#include <span>

#include "rhp/behavior/action_event.h"
#include "rhp/body/pose.h"
#include "rhp/core/fixed.h"
#include "rhp/motion/motion_buffer.h"
#include "rhp/motion/motion_model.h"

namespace rhp::motion {

// Where the participants stand, in the avatar's model space, indexed by
// symbol::ParticipantId. Owned by the caller; read during apply() only.
struct TargetLayout {
  std::span<const glm::vec3> participant_positions;
};

class AvatarMotion {
 public:
  // `model` and `skeleton` must outlive the AvatarMotion. Starts in the
  // model's neutral posture.
  AvatarMotion(const MotionModel& model, const body::Skeleton& skeleton);

  // The motion generator alone: the motion for one planner event, aimed from
  // the current posture, not stored. An event whose action the model lacks is
  // a programmer error (the model was built against the planner's behavior model).
  Motion generate(const behavior::ActionEvent& e, const TargetLayout& layout,
                  std::span<const Fixed> mental) const;
  // Generates the motion for one planner event and stores it in the motion
  // buffer. A target the layout does not have (participant out of range)
  // leaves the authored posture. No heap allocation.
  void apply(const behavior::ActionEvent& e, const TargetLayout& layout, std::span<const Fixed> mental);
  // Posture at `tick` (fractional allowed, non-decreasing between calls).
  // Writes `out`. No heap allocation.
  void evaluate(double tick, body::Pose& out);

  const MotionBuffer& buffer() const { return buffer_; }
  const MotionModel& model() const { return *model_; }
  // What the last apply() did with its motion.
  PushResult last_push() const { return last_push_; }

 private:
  void aim(const ActionMotion& am, const behavior::ActionEvent& e, const TargetLayout& layout,
           Motion& m) const;

  const MotionModel* model_;
  const body::Skeleton* skeleton_;
  MotionBuffer buffer_;
  PushResult last_push_ = PushResult::unified;
};

}  // namespace rhp::motion
