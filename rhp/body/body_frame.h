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

// The site frame (capture space): metres, +Y up, floor at y = 0, and the person
// at rest faces +Z (toward the display) with their left along +X — the same
// frame as a VRM figure's own, so the default skeleton's T-pose is a valid frame.
struct TrackedJoint {
  glm::vec3 position{0.0f};  // metres, site frame
  float confidence = 0.0f;   // 0 = not seen, 1 = certain
};

struct BodyFrame {
  std::int64_t timestamp_us = 0;  // capture clock, microseconds
  std::array<TrackedJoint, kJointCount> joints{};
  // Where the face points (unit vector, site frame) when the source can tell:
  // BVH and VMC from the head bone's rotation, the camera rig from the eyes it
  // sees. Positions alone cannot say where a head is turned, so a recogniser
  // must not guess a head turn when this confidence is 0.
  glm::vec3 facing{0.0f, 0.0f, 1.0f};
  float facing_confidence = 0.0f;

  TrackedJoint& operator[](Joint j) { return joints[static_cast<int>(j)]; }
  const TrackedJoint& operator[](Joint j) const { return joints[static_cast<int>(j)]; }
};

}  // namespace rhp::body
