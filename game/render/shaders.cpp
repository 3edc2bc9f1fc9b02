#include "game/render/shaders.h"

namespace game::render::detail {

// Toon look: a two-step ramp for the key light over a sky/ground hemisphere
// ambient, plus a rim term on figures. The outline is an inverted hull: the
// figure pass runs again with front faces culled and vertices pushed out along
// their normals (u_outline_width > 0), drawn in one flat colour.
const std::string_view kFigureVertex = R"glsl(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in uvec4 a_joints;
layout(location = 3) in vec4 a_weights;

uniform samplerBuffer u_matrices;
uniform int u_block;  // first matrix of this avatar's block
uniform mat4 u_placement;
uniform mat4 u_view_proj;
uniform float u_outline_width;

out vec3 v_normal;
out vec3 v_world;

mat4 fetch(uint j) {
  int t = (u_block + int(j)) * 4;
  return mat4(texelFetch(u_matrices, t), texelFetch(u_matrices, t + 1), texelFetch(u_matrices, t + 2),
              texelFetch(u_matrices, t + 3));
}

void main() {
  // Most vertices have one or two influences; skipping zero weights saves
  // texel fetches, which dominate vertex cost on a software rasteriser.
  mat4 skin = a_weights.x * fetch(a_joints.x);
  if (a_weights.y > 0.0) skin += a_weights.y * fetch(a_joints.y);
  if (a_weights.z > 0.0) skin += a_weights.z * fetch(a_joints.z);
  if (a_weights.w > 0.0) skin += a_weights.w * fetch(a_joints.w);
  mat4 model = u_placement * skin;
  vec3 n = mat3(model) * a_normal;
  float len = length(n);
  n = len > 1e-8 ? n / len : vec3(0.0, 1.0, 0.0);
  vec4 world = model * vec4(a_position, 1.0);
  world.xyz += n * u_outline_width;
  v_normal = n;
  v_world = world.xyz;
  gl_Position = u_view_proj * world;
}
)glsl";

const std::string_view kFigureFragment = R"glsl(#version 330 core
in vec3 v_normal;
in vec3 v_world;

uniform vec4 u_base_color;
uniform vec3 u_tint;
uniform float u_tint_mix;
uniform vec3 u_eye;
uniform vec3 u_light_to;  // unit vector toward the light
uniform float u_outline_width;
uniform vec3 u_outline_color;

out vec4 frag_color;

void main() {
  if (u_outline_width > 0.0) {
    frag_color = vec4(u_outline_color, 1.0);
    return;
  }
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 v = normalize(u_eye - v_world);
  vec3 albedo = mix(u_base_color.rgb, u_tint, u_tint_mix);
  float ndl = dot(n, u_light_to);
  float band = 0.45 * smoothstep(0.0, 0.06, ndl) + 0.3 * smoothstep(0.5, 0.56, ndl);
  vec3 hemi = mix(vec3(0.28, 0.25, 0.24), vec3(0.50, 0.55, 0.65), 0.5 + 0.5 * n.y);
  vec3 color = albedo * (hemi + vec3(1.0, 0.96, 0.9) * band);
  float rim = pow(1.0 - clamp(dot(n, v), 0.0, 1.0), 4.0);
  color += 0.35 * rim * mix(vec3(1.0), u_tint, 0.5);
  frag_color = vec4(color, 1.0);
}
)glsl";

const std::string_view kSceneryVertex = R"glsl(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_color;

uniform mat4 u_view_proj;

out vec3 v_normal;
out vec3 v_color;

void main() {
  v_normal = a_normal;
  v_color = a_color;
  gl_Position = u_view_proj * vec4(a_position, 1.0);
}
)glsl";

const std::string_view kSceneryFragment = R"glsl(#version 330 core
in vec3 v_normal;
in vec3 v_color;

uniform vec3 u_light_to;

out vec4 frag_color;

void main() {
  vec3 n = normalize(v_normal);
  float ndl = dot(n, u_light_to);
  float band = 0.35 * smoothstep(0.0, 0.06, ndl) + 0.2 * smoothstep(0.5, 0.56, ndl);
  vec3 hemi = mix(vec3(0.40, 0.37, 0.35), vec3(0.60, 0.63, 0.70), 0.5 + 0.5 * n.y);
  frag_color = vec4(v_color * (hemi + band), 1.0);
}
)glsl";

const std::string_view kTextVertex = R"glsl(#version 330 core
layout(location = 0) in vec2 a_position;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;

uniform mat4 u_matrix;  // text units → clip space

out vec2 v_uv;
out vec4 v_color;

void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = u_matrix * vec4(a_position, 0.0, 1.0);
}
)glsl";

const std::string_view kTextFragment = R"glsl(#version 330 core
in vec2 v_uv;
in vec4 v_color;

uniform sampler2D u_atlas;  // coverage in the red channel

out vec4 frag_color;

void main() {
  frag_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r);
}
)glsl";

}  // namespace game::render::detail
