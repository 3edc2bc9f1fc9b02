// game::render (private) — the GLSL 3.30 core sources, kept as C++ raw strings
// in shaders.cpp so the library needs no files at run time.
#pragma once

#include <string_view>

namespace game::render::detail {

// Skinned figures: attributes 0 position, 1 normal, 2 joints (uvec4), 3 weights;
// matrices from the samplerBuffer u_matrices (4 RGBA32F texels per mat4).
extern const std::string_view kFigureVertex;
extern const std::string_view kFigureFragment;
// Static scenery: attributes 0 position, 1 normal, 2 colour.
extern const std::string_view kSceneryVertex;
extern const std::string_view kSceneryFragment;
// Text and flat quads: attributes 0 position (vec2, text units), 1 uv, 2 colour.
extern const std::string_view kTextVertex;
extern const std::string_view kTextFragment;

}  // namespace game::render::detail
