// rhp::motion — aiming a key posture at a symbol's target (parameterised
// actions): pointing at a participant turns the arm so shoulder→fingertip lines
// up with where they stand (bending the elbow first when the target is within
// reach); a head turn faces the target, split over neck and head. Analytic,
// one pass, no allocation; runs when a motion is generated, not per frame.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "rhp/body/pose.h"

namespace rhp::motion {

// The shortest rotation taking direction `from` to direction `to` (any
// non-zero lengths). Opposite directions turn half a turn about an axis
// perpendicular to `from`.
glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to);

// The new local rotation of a bone (model rotation `bone_model`, parent's model
// rotation `parent_model`) that swings the model-space direction `current`
// (bone origin → tip, as the posture stands) onto `wanted`. The swing is about
// the bone's origin, so everything below it follows.
glm::quat aim_local(const glm::quat& parent_model, const glm::quat& bone_model, const glm::vec3& current,
                    const glm::vec3& wanted);

// Two-bone reach, the first half: the new local rotation of the middle bone
// (its model transform `mid`, its parent the root bone with model rotation
// `root_rotation` at `root_position`) that bends the chain so the tip at
// `tip_position` ends `distance` from the root — clamped to what the chain can
// reach. A straight chain has no bend plane of its own; it folds so the tip
// swings toward model-space direction `bend_toward`. aim_local on the root
// then points the tip.
glm::quat bend_to_reach(const glm::vec3& root_position, const glm::quat& root_rotation,
                        const body::ModelTransform& mid, const glm::vec3& tip_position, float distance,
                        const glm::vec3& bend_toward);

struct LookRotations {
  glm::quat neck{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat head{1.0f, 0.0f, 0.0f, 0.0f};
};
// Local rotations of neck and head that turn the face (the head's +Z, as in
// the VRM normalised rest pose) toward model-space direction `direction`.
// `parent_model` is the model rotation of the neck's parent; the neck takes
// `neck_share` (0..1) of the yaw and pitch, the head the rest, and together
// they make the whole turn. With no neck, pass the head's parent and share 0.
LookRotations look_toward(const glm::quat& parent_model, const glm::vec3& direction, float neck_share);

// A model-space direction from a head-turn symbol's yaw and pitch in degrees:
// yaw turns from +Z (the figure's front) toward +X (its left), pitch up is positive.
glm::vec3 direction_from_yaw_pitch(float yaw_degrees, float pitch_degrees);

}  // namespace rhp::motion
