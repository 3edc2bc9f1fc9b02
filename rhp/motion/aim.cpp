#include "rhp/motion/aim.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace rhp::motion {

glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) {
  const glm::vec3 a = glm::normalize(from);
  const glm::vec3 b = glm::normalize(to);
  const float d = glm::dot(a, b);
  if (d < -0.999999f) {
    // Any axis perpendicular to `a` makes the half turn; take the one least parallel to it.
    glm::vec3 axis = glm::cross(glm::vec3(1.0f, 0.0f, 0.0f), a);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), a);
    axis = glm::normalize(axis);
    return {0.0f, axis.x, axis.y, axis.z};
  }
  // The half-way trick: (1 + a·b, a×b) normalised is the rotation by the angle between them.
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

glm::quat aim_local(const glm::quat& parent_model, const glm::quat& bone_model, const glm::vec3& current,
                    const glm::vec3& wanted) {
  const glm::quat swing = rotation_between(current, wanted);
  return glm::normalize(glm::conjugate(parent_model) * swing * bone_model);
}

glm::quat bend_to_reach(const glm::vec3& root_position, const glm::quat& root_rotation,
                        const body::ModelTransform& mid, const glm::vec3& tip_position, float distance,
                        const glm::vec3& bend_toward) {
  const glm::vec3 to_root = root_position - mid.translation;
  const glm::vec3 to_tip = tip_position - mid.translation;
  const float a = glm::length(to_root);
  const float b = glm::length(to_tip);
  if (a < 1e-6f || b < 1e-6f) return glm::conjugate(root_rotation) * mid.rotation;
  // Law of cosines: the interior angle at the middle joint for a root-tip distance.
  const float lo = std::fabs(a - b) + 1e-4f;
  const float hi = a + b - 1e-4f;
  const float d = std::clamp(distance, lo, std::max(lo, hi));
  const float cos_now = std::clamp(glm::dot(to_root, to_tip) / (a * b), -1.0f, 1.0f);
  const float cos_want = std::clamp((a * a + b * b - d * d) / (2.0f * a * b), -1.0f, 1.0f);
  const float delta = std::acos(cos_want) - std::acos(cos_now);
  // Turning about root×tip by a positive angle opens the joint (moves the tip
  // away from the root); a negative one swings the tip toward the root side.
  // A straight chain takes `bend_toward` as that side.
  glm::vec3 axis = glm::cross(to_root, to_tip);
  if (glm::dot(axis, axis) < 1e-10f * a * a * b * b) axis = glm::cross(bend_toward, to_tip);
  if (glm::dot(axis, axis) < 1e-12f) axis = glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), to_tip);
  if (glm::dot(axis, axis) < 1e-12f) axis = glm::vec3(1.0f, 0.0f, 0.0f);
  axis = glm::normalize(axis);
  const glm::quat bend = glm::angleAxis(delta, axis);
  return glm::normalize(glm::conjugate(root_rotation) * bend * mid.rotation);
}

LookRotations look_toward(const glm::quat& parent_model, const glm::vec3& direction, float neck_share) {
  LookRotations r;
  if (glm::dot(direction, direction) < 1e-12f) return r;
  const glm::vec3 d = glm::normalize(glm::conjugate(parent_model) * direction);
  // Yaw about +Y turns +Z toward +X; a positive turn about +X tips +Z down,
  // so looking up is a negative pitch about X.
  const float yaw = std::atan2(d.x, d.z);
  const float pitch = -std::atan2(d.y, std::sqrt(d.x * d.x + d.z * d.z));
  const glm::vec3 y_axis(0.0f, 1.0f, 0.0f);
  const glm::vec3 x_axis(1.0f, 0.0f, 0.0f);
  const glm::quat whole = glm::angleAxis(yaw, y_axis) * glm::angleAxis(pitch, x_axis);
  const float share = std::clamp(neck_share, 0.0f, 1.0f);
  r.neck = glm::angleAxis(share * yaw, y_axis) * glm::angleAxis(share * pitch, x_axis);
  // neck · head = whole, so the face ends exactly on the target.
  r.head = glm::normalize(glm::conjugate(r.neck) * whole);
  return r;
}

glm::vec3 direction_from_yaw_pitch(float yaw_degrees, float pitch_degrees) {
  constexpr float kRad = 3.14159265358979f / 180.0f;
  const float yaw = yaw_degrees * kRad;
  const float pitch = pitch_degrees * kRad;
  return {std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch)};
}

}  // namespace rhp::motion
