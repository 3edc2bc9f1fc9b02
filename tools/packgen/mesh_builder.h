// rhp-packgen — a small builder of triangle meshes for the procedural avatar
// figures: boxes, ellipsoids, capsules and lathes (a profile swept along +Z),
// each vertex given its skin influences by a caller's weighting function.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

namespace rhp::packgen {

// Up to four (skin joint, weight) pairs; weights sum to 1, unused pairs are (0, 0).
struct Influence {
  std::array<std::uint8_t, 4> joint{};
  glm::vec4 weight{1.0f, 0.0f, 0.0f, 0.0f};
};

// 100 % one joint.
Influence rigid(int joint);
// `a` with weight 1 - t_b, `b` with weight t_b (t_b in [0, 1]); the larger pair comes first.
Influence blend(int a, int b, float t_b);

// Influences of a vertex at a model-space position.
using WeightFn = std::function<Influence(const glm::vec3&)>;

// One glTF primitive: one material, parallel vertex arrays, a triangle list.
struct Primitive {
  int material = 0;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<Influence> influences;
  std::vector<std::uint32_t> indices;
};

// Axis-aligned box.
void add_box(Primitive& out, const glm::vec3& centre, const glm::vec3& half, const WeightFn& weights);

// Ellipsoid with semi-axes `radii` along X, Y, Z.
void add_ellipsoid(Primitive& out, const glm::vec3& centre, const glm::vec3& radii, int sides,
                   const WeightFn& weights);

// A tapered tube from `a` to `b` closed by half-ellipsoid caps that reach
// `cap` past each end. The cross-section is an ellipse with radius .x along
// `across` (made perpendicular to the axis) and .y along the third direction.
struct Capsule {
  glm::vec3 a{0.0f};
  glm::vec3 b{0.0f, 1.0f, 0.0f};
  glm::vec2 radius_a{0.05f};
  glm::vec2 radius_b{0.05f};
  glm::vec3 across{1.0f, 0.0f, 0.0f};
  float cap = 0.05f;
  int sides = 12;
  int cap_rings = 3;
};
void add_capsule(Primitive& out, const Capsule& capsule, const WeightFn& weights);

// A body swept along +Z from z0 to z1 around the line (centre.x, centre.y):
// at z the cross-section is an ellipse of semi-axes radii * profile(z). A
// profile of 0 at an end closes it with a pole. The profile is also read a
// little past z0 and z1 (for normals), so it must be defined there.
struct Lathe {
  glm::vec2 centre{0.0f};
  glm::vec2 radii{0.05f};
  float z0 = 0.0f;
  float z1 = 1.0f;
  std::function<float(float)> profile;
  int rings = 8;
  int sides = 16;
};
void add_lathe(Primitive& out, const Lathe& lathe, const WeightFn& weights);

}  // namespace rhp::packgen

namespace rhp::packgen {

// Weights along one bone, from its joint at `a` to its child's joint at `b`:
// all `self` in the middle; within `blend` (a fraction of the length) of
// either end it fades toward the parent or the child, to 50/50 at the joint,
// so two neighbouring segments meet with the same weights and bend smoothly.
// A parent or child of -1 does not blend.
struct BoneSpan {
  int parent = -1;
  int self = 0;
  int child = -1;
  glm::vec3 a{0.0f};
  glm::vec3 b{0.0f, 1.0f, 0.0f};
  float blend = 0.3f;
};
Influence span_influence(const BoneSpan& span, const glm::vec3& p);

// A WeightFn for a span.
WeightFn along(const BoneSpan& span);
// A WeightFn putting every vertex 100 % on `joint`.
WeightFn on_joint(int joint);

}  // namespace rhp::packgen
