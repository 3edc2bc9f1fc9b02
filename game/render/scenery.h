// game::render (private) — the static set of each scene as coloured boxes and
// discs in world space: floor, walls, teacher's spot, desks, board. Built on the
// CPU when the scene or its avatar count changes, drawn with one call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "game/render/scene_layout.h"

namespace game::render::detail {

struct SceneryVertex {
  glm::vec3 position;
  glm::vec3 normal;
  glm::vec3 color;
};

struct SceneryMesh {
  std::vector<SceneryVertex> vertices;
  std::vector<std::uint32_t> indices;

  void add_box(glm::vec3 lo, glm::vec3 hi, glm::vec3 color);
  void add_disc(glm::vec3 centre, float radius, glm::vec3 color, int segments = 48);
};

// The set for `kind` laid out for `avatar_count` avatars (desks for the students
// of classroom_placements(avatar_count)).
SceneryMesh build_scenery(SceneKind kind, std::size_t avatar_count);

// Where the classroom board's text goes: the board face (x from -w/2 to w/2,
// y from kBoardBottom to kBoardBottom + kBoardHeight) at this z.
inline constexpr float kBoardFaceZ = kClassroomFrontZ + 0.08f;

}  // namespace game::render::detail
