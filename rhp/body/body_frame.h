// rhp::body — BodyFrame: what capture sees of a person at one instant — the 3-D
// positions of the joints the paper's capture system tracks, each with a
// confidence, and a timestamp. Acquisition writes these; symbolization reads them.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string_view>

namespace rhp::body {

enum class Joint : std::uint8_t {
  head,
  torso,
  left_hand,
  right_hand,
  left_elbow,
  right_elbow,
  left_knee,
  right_knee,
  left_foot,
  right_foot,
};
inline constexpr int kJointCount = 10;

std::string_view joint_name(Joint j);

struct TrackedJoint {
  glm::vec3 position{0.0f};  // metres, site frame (+Y up)
  float confidence = 0.0f;   // 0 = not seen, 1 = certain
};

struct BodyFrame {
  std::int64_t timestamp_us = 0;  // capture clock, microseconds
  std::array<TrackedJoint, kJointCount> joints{};

  TrackedJoint& operator[](Joint j) { return joints[static_cast<int>(j)]; }
  const TrackedJoint& operator[](Joint j) const { return joints[static_cast<int>(j)]; }
};

}  // namespace rhp::body
