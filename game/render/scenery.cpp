#include "game/render/scenery.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/constants.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

namespace game::render::detail {

void SceneryMesh::add_box(glm::vec3 lo, glm::vec3 hi, glm::vec3 color) {
  // Six faces, four vertices each, wound counter-clockwise seen from outside.
  const glm::vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const glm::vec3& normal : n) {
    // Two axes spanning the face, chosen so (u x v) = normal.
    const glm::vec3 u =
        std::abs(normal.y) > 0.5f ? glm::vec3(0, 0, normal.y) : glm::vec3(normal.z, 0, -normal.x);
    const glm::vec3 v = glm::cross(normal, u);
    const glm::vec3 centre = 0.5f * (lo + hi) + 0.5f * (hi - lo) * normal;
    const glm::vec3 half = 0.5f * (hi - lo);
    const auto base = static_cast<std::uint32_t>(vertices.size());
    const float su[4] = {-1, 1, 1, -1};
    const float sv[4] = {-1, -1, 1, 1};
    for (int k = 0; k < 4; ++k) {
      vertices.push_back({centre + su[k] * u * half + sv[k] * v * half, normal, color});
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
  }
}

void SceneryMesh::add_disc(glm::vec3 centre, float radius, glm::vec3 color, int segments) {
  const auto base = static_cast<std::uint32_t>(vertices.size());
  vertices.push_back({centre, {0, 1, 0}, color});
  for (int s = 0; s < segments; ++s) {
    const float a = glm::two_pi<float>() * static_cast<float>(s) / static_cast<float>(segments);
    vertices.push_back({centre + radius * glm::vec3(std::sin(a), 0, std::cos(a)), {0, 1, 0}, color});
  }
  for (int s = 0; s < segments; ++s) {
    indices.push_back(base);
    indices.push_back(base + 1 + static_cast<std::uint32_t>(s));
    indices.push_back(base + 1 + static_cast<std::uint32_t>((s + 1) % segments));
  }
}

SceneryMesh build_scenery(SceneKind kind, std::size_t avatar_count) {
  SceneryMesh m;
  if (kind == SceneKind::stage) {
    const float r = stage_radius(avatar_count);
    const float half = 2.5f * r + 6.0f;
    m.add_box({-half, -0.1f, -half}, {half, 0.0f, half}, {0.32f, 0.34f, 0.38f});
    m.add_disc({0.0f, 0.005f, 0.0f}, r + 0.9f, {0.62f, 0.52f, 0.40f});
    m.add_disc({0.0f, 0.01f, 0.0f}, 0.6f, {0.80f, 0.72f, 0.50f}, 32);
    return m;
  }
  const std::vector<glm::mat4> seats = classroom_placements(std::max<std::size_t>(avatar_count, 1));
  float back = kClassroomFirstRowZ + 1.0f;
  for (std::size_t i = 1; i < seats.size(); ++i) back = std::max(back, seats[i][3].z + 1.2f);
  const float side = 0.5f * kClassroomSeatSpacing * static_cast<float>(kClassroomSeatsPerRow) + 1.5f;
  const float wall_h = 3.6f;
  const glm::vec3 wall(0.78f, 0.74f, 0.66f);
  m.add_box({-side, -0.1f, kClassroomFrontZ - 0.2f}, {side, 0.0f, back},
            {0.55f, 0.42f, 0.30f});  // wood floor
  m.add_box({-side - 0.2f, 0.0f, kClassroomFrontZ - 0.2f}, {-side, wall_h, back}, wall);
  m.add_box({side, 0.0f, kClassroomFrontZ - 0.2f}, {side + 0.2f, wall_h, back}, wall);
  m.add_box({-side - 0.2f, 0.0f, kClassroomFrontZ - 0.2f}, {side + 0.2f, wall_h, kClassroomFrontZ}, wall);
  // The board: a frame, then the dark green face the text is drawn on.
  const float bw = 0.5f * kBoardWidth;
  m.add_box({-bw - 0.1f, kBoardBottom - 0.1f, kClassroomFrontZ},
            {bw + 0.1f, kBoardBottom + kBoardHeight + 0.1f, kClassroomFrontZ + 0.05f}, {0.35f, 0.25f, 0.15f});
  m.add_box({-bw, kBoardBottom, kClassroomFrontZ}, {bw, kBoardBottom + kBoardHeight, kBoardFaceZ - 0.005f},
            {0.10f, 0.24f, 0.17f});
  // The teacher's spot: a low platform.
  m.add_box({-1.4f, 0.0f, kClassroomTeacherZ - 0.9f}, {1.4f, 0.04f, kClassroomTeacherZ + 0.9f},
            {0.45f, 0.30f, 0.25f});
  // A desk in front of each student (their +Z is the world's -Z).
  for (std::size_t i = 1; i < seats.size(); ++i) {
    const glm::vec3 p(seats[i][3]);
    const glm::vec3 c = p + glm::vec3(0.0f, 0.0f, -0.5f);
    m.add_box(c + glm::vec3(-0.4f, 0.70f, -0.25f), c + glm::vec3(0.4f, 0.74f, 0.25f), {0.70f, 0.55f, 0.35f});
    m.add_box(c + glm::vec3(-0.38f, 0.0f, -0.25f), c + glm::vec3(0.38f, 0.70f, -0.21f),
              {0.50f, 0.38f, 0.25f});
  }
  return m;
}

}  // namespace game::render::detail
