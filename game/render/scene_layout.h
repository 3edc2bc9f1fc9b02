// game::render — where participants stand and where the camera looks in the two
// scenes. World frame: metres, +Y up, floor at y = 0; a placement matrix maps a
// figure's own frame (facing +Z, feet at the origin) into the world.
//
// Stage: participants on a circle round the origin, facing its centre.
// Classroom: the board is on the front wall at z = kClassroomFrontZ (negative Z
// is the front); the teacher stands in front of it facing +Z, students sit at
// desks in rows behind, facing -Z (the front).
#pragma once

#include <cstddef>
#include <glm/mat4x4.hpp>
#include <vector>

#include "game/render/camera.h"

namespace game::render {

enum class SceneKind : unsigned char { stage, classroom };

inline constexpr float kHeadHeight = 1.6f;           // eye height of a standing viewer, metres
inline constexpr float kClassroomFrontZ = -5.5f;     // the board's wall
inline constexpr float kClassroomTeacherZ = -4.0f;   // the teacher's spot
inline constexpr float kClassroomFirstRowZ = -1.8f;  // first row of desks
inline constexpr float kClassroomRowSpacing = 1.3f;
inline constexpr float kClassroomSeatSpacing = 1.1f;
inline constexpr std::size_t kClassroomSeatsPerRow = 8;
inline constexpr float kBoardWidth = 5.0f;
inline constexpr float kBoardHeight = 2.2f;
inline constexpr float kBoardBottom = 0.9f;

// n placements on a circle facing its centre; the radius grows with n so each
// participant gets about a metre of arc (never less than 1.5 m).
std::vector<glm::mat4> stage_placements(std::size_t n);
float stage_radius(std::size_t n);

// Index 0 is the teacher at the front facing the students; 1..n-1 sit at desks
// in rows of kClassroomSeatsPerRow, centred, facing the front. 40 fit in 5 rows.
std::vector<glm::mat4> classroom_placements(std::size_t n);

// A camera that sees every placement of the scene with `avatar_count` avatars:
// the stage from its front and above, the classroom from behind the students.
Camera overview(SceneKind kind, std::size_t avatar_count);

// The view of the participant at `placement`: eye at kHeadHeight in its frame,
// looking along its facing (+Z of the placement), slightly down, i.e. toward
// the circle's centre on the stage and toward the front (or, for the teacher,
// the students) in the classroom.
Camera participant_view(const glm::mat4& placement);

}  // namespace game::render
