#include "tools/packgen/mesh_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <glm/geometric.hpp>
#include <map>

namespace rhp::packgen {
namespace {

float sum(const Influence& i) { return i.weight.x + i.weight.y + i.weight.z + i.weight.w; }

TEST(Blend, PutsTheLargerWeightFirstAndSumsToOne) {
  const Influence i = blend(3, 7, 0.75f);
  EXPECT_EQ(i.joint[0], 7);
  EXPECT_EQ(i.joint[1], 3);
  EXPECT_FLOAT_EQ(i.weight.x, 0.75f);
  EXPECT_FLOAT_EQ(i.weight.y, 0.25f);
  EXPECT_EQ(sum(i), 1.0f);
}

TEST(Blend, AtTheEndsIsRigid) {
  EXPECT_EQ(blend(3, 7, 0.0f).joint[0], 3);
  EXPECT_EQ(blend(3, 7, 1.0f).joint[0], 7);
  EXPECT_EQ(blend(3, 7, 1.0f).weight, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
  EXPECT_EQ(blend(3, 7, -2.0f).joint[1], 0);  // unused pairs are (0, 0)
}

TEST(SpanInfluence, IsHalfAndHalfAtEachJointAndWholeInTheMiddle) {
  const BoneSpan s{1, 2, 3, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, 0.3f};
  const Influence at_a = span_influence(s, {0.0f, 0.0f, 0.0f});
  EXPECT_FLOAT_EQ(at_a.weight.x, 0.5f);
  EXPECT_EQ(at_a.joint[0] + at_a.joint[1], 1 + 2);
  const Influence mid = span_influence(s, {0.5f, 0.2f, 0.0f});
  EXPECT_EQ(mid.joint[0], 2);
  EXPECT_EQ(mid.weight.x, 1.0f);
  const Influence at_b = span_influence(s, {1.0f, 0.0f, 0.0f});
  EXPECT_FLOAT_EQ(at_b.weight.x, 0.5f);
  EXPECT_EQ(at_b.joint[0] + at_b.joint[1], 2 + 3);
  const Influence near_b = span_influence(s, {0.9f, 0.0f, 0.0f});
  EXPECT_EQ(near_b.joint[0], 2);
  EXPECT_GT(near_b.weight.x, 0.5f);
  EXPECT_LT(near_b.weight.x, 1.0f);
}

TEST(SpanInfluence, WithoutAParentStaysWholeAtTheStart) {
  const BoneSpan s{-1, 2, -1, {0.0f, 0.0f, 0.0f}, {1.0f, 0.0f, 0.0f}, 0.3f};
  EXPECT_EQ(span_influence(s, {-0.1f, 0.0f, 0.0f}).weight.x, 1.0f);
  EXPECT_EQ(span_influence(s, {1.1f, 0.0f, 0.0f}).joint[0], 2);
}

// Every shape: closed (each edge, by vertex position, used twice, once each way), unit normals
// pointing away from the shape's centre.
void expect_closed_and_outward(const Primitive& p, const glm::vec3& centre) {
  ASSERT_EQ(p.indices.size() % 3, 0u);
  ASSERT_EQ(p.normals.size(), p.positions.size());
  ASSERT_EQ(p.influences.size(), p.positions.size());
  using Key = std::array<float, 3>;
  auto key = [&](std::uint32_t i) { return Key{p.positions[i].x, p.positions[i].y, p.positions[i].z}; };
  std::map<std::pair<Key, Key>, int> edges;
  for (std::size_t t = 0; t < p.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      edges[{key(p.indices[t + static_cast<std::size_t>(k)]),
             key(p.indices[t + static_cast<std::size_t>((k + 1) % 3)])}]++;
    }
    const glm::vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]],
                    c = p.positions[p.indices[t + 2]];
    const glm::vec3 face = glm::cross(b - a, c - a);
    EXPECT_GT(glm::dot(face, (a + b + c) / 3.0f - centre), 0.0f) << "triangle " << t / 3 << " faces inward";
  }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << "edge used twice the same way";
    EXPECT_EQ(edges.count({edge.second, edge.first}), 1u) << "open edge";
  }
  for (std::size_t v = 0; v < p.positions.size(); ++v) {
    EXPECT_NEAR(glm::length(p.normals[v]), 1.0f, 1e-5f);
    EXPECT_GE(glm::dot(p.normals[v], p.positions[v] - centre), 0.0f) << "vertex " << v;
  }
}

const WeightFn kNone = [](const glm::vec3&) { return rigid(0); };

TEST(AddBox, IsClosedAndFacesOutward) {
  Primitive p;
  add_box(p, {1.0f, 2.0f, 3.0f}, {0.5f, 0.25f, 1.0f}, kNone);
  EXPECT_EQ(p.positions.size(), 24u);
  EXPECT_EQ(p.indices.size(), 36u);
  expect_closed_and_outward(p, {1.0f, 2.0f, 3.0f});
}

TEST(AddEllipsoid, IsClosedAndFacesOutward) {
  Primitive p;
  add_ellipsoid(p, {0.0f, 1.0f, 0.0f}, {0.1f, 0.2f, 0.3f}, 12, kNone);
  expect_closed_and_outward(p, {0.0f, 1.0f, 0.0f});
}

TEST(AddCapsule, IsClosedFacesOutwardAndReachesPastItsEnds) {
  Primitive p;
  add_capsule(p,
              Capsule{{0.0f, 0.0f, 0.0f},
                      {1.0f, 0.0f, 0.0f},
                      {0.1f, 0.05f},
                      {0.08f, 0.04f},
                      {0.0f, 0.0f, 1.0f},
                      0.1f,
                      8,
                      3},
              kNone);
  expect_closed_and_outward(p, {0.5f, 0.0f, 0.0f});
  float lo = 1.0f, hi = 0.0f;
  for (const glm::vec3& v : p.positions) {
    lo = std::min(lo, v.x);
    hi = std::max(hi, v.x);
  }
  EXPECT_FLOAT_EQ(lo, -0.1f);
  EXPECT_FLOAT_EQ(hi, 1.1f);
}

TEST(AddLathe, ClosesWithPolesWhereTheProfileIsZero) {
  Primitive p;
  const Lathe l{
      {0.0f, 1.0f}, {0.1f, 0.2f}, -1.0f, 1.0f, [](float z) { return std::max(0.0f, 1.0f - z * z); }, 10, 12};
  add_lathe(p, l, kNone);
  EXPECT_EQ(p.positions.size(), 9u * 12u + 2u);
  expect_closed_and_outward(p, {0.0f, 1.0f, 0.0f});
}

}  // namespace
}  // namespace rhp::packgen
