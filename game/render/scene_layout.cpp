#include "game/render/scene_layout.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace game::render {
namespace {

// Placement at `position` whose +Z points along `yaw` (0: +Z, pi/2: +X).
glm::mat4 placed(glm::vec3 position, float yaw) {
  return glm::rotate(glm::translate(glm::mat4(1.0f), position), yaw, glm::vec3(0.0f, 1.0f, 0.0f));
}

}  // namespace

float stage_radius(std::size_t n) {
  return std::max(1.5f, static_cast<float>(n) * 1.0f / glm::two_pi<float>());
}

std::vector<glm::mat4> stage_placements(std::size_t n) {
  std::vector<glm::mat4> out;
  out.reserve(n);
  const float r = stage_radius(n);
  for (std::size_t i = 0; i < n; ++i) {
    const float a = glm::two_pi<float>() * static_cast<float>(i) / static_cast<float>(n);
    // Position at angle a; facing the centre means yaw a + pi.
    out.push_back(placed(glm::vec3(r * std::sin(a), 0.0f, r * std::cos(a)), a + glm::pi<float>()));
  }
  return out;
}

std::vector<glm::mat4> classroom_placements(std::size_t n) {
  std::vector<glm::mat4> out;
  out.reserve(n);
  if (n == 0) return out;
  out.push_back(placed(glm::vec3(0.0f, 0.0f, kClassroomTeacherZ), 0.0f));
  const std::size_t students = n - 1;
  for (std::size_t s = 0; s < students; ++s) {
    const std::size_t row = s / kClassroomSeatsPerRow;
    const std::size_t seat = s % kClassroomSeatsPerRow;
    const std::size_t in_row = std::min(kClassroomSeatsPerRow, students - row * kClassroomSeatsPerRow);
    const float x =
        (static_cast<float>(seat) - 0.5f * static_cast<float>(in_row - 1)) * kClassroomSeatSpacing;
    const float z = kClassroomFirstRowZ + static_cast<float>(row) * kClassroomRowSpacing;
    out.push_back(placed(glm::vec3(x, 0.0f, z), glm::pi<float>()));
  }
  return out;
}

Camera overview(SceneKind kind, std::size_t avatar_count) {
  Camera c;
  c.fov_y_degrees = 50.0f;
  if (kind == SceneKind::stage) {
    const float r = stage_radius(avatar_count);
    c.target = glm::vec3(0.0f, 0.8f, 0.0f);
    c.eye = glm::vec3(0.0f, 1.2f + 1.3f * r, 2.0f + 2.4f * r);
  } else {
    const std::size_t students = avatar_count > 0 ? avatar_count - 1 : 0;
    const std::size_t rows =
        std::max<std::size_t>(1, (students + kClassroomSeatsPerRow - 1) / kClassroomSeatsPerRow);
    const float back_z = kClassroomFirstRowZ + static_cast<float>(rows - 1) * kClassroomRowSpacing;
    c.target = glm::vec3(0.0f, 1.0f, 0.5f * (kClassroomFrontZ + back_z) - 0.5f);
    c.eye = glm::vec3(0.0f, 5.5f, back_z + 6.5f);
  }
  c.far_plane = 200.0f;
  return c;
}

Camera participant_view(const glm::mat4& placement) {
  Camera c;
  c.eye = glm::vec3(placement * glm::vec4(0.0f, kHeadHeight, 0.15f, 1.0f));
  glm::vec3 forward = glm::vec3(placement * glm::vec4(0.0f, 0.0f, 1.0f, 0.0f));
  forward.y = 0.0f;
  if (glm::length(forward) < 1e-6f) forward = glm::vec3(0.0f, 0.0f, 1.0f);
  forward = glm::normalize(forward);
  c.target = c.eye + forward * 4.0f + glm::vec3(0.0f, -0.6f, 0.0f);
  c.fov_y_degrees = 60.0f;
  c.near_plane = 0.05f;
  return c;
}

}  // namespace game::render
