// Test helpers for game::render: a small box humanoid assembled as a GLB in the
// test (tests/rhp/figure/test_support.h's GltfDoc) and loaded through the real
// loader, its poses, and pixel statistics over images.
//
// The figure (metres, +Y up, facing +Z): joints hips (0,0,0) → spine (0,0.9,0)
// → head (0,1.6,0) and arm (-0.3,1.35,0). A torso box skinned to hips/spine, an
// arm box along -X skinned to the arm, and a rigid head box riding on the head
// joint (a RigidMesh: its node has a mesh but no skin).
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include "game/render/gpu_figure.h"
#include "game/render/image.h"
#include "game/render/renderer.h"
#include "rhp/figure/gltf_loader.h"
#include "rhp/figure/palette.h"
#include "tests/rhp/figure/test_support.h"

namespace game::render::test {

struct BoxShape {
  glm::vec3 body_color{0.85f, 0.25f, 0.2f};
  glm::vec3 head_color{0.95f, 0.8f, 0.65f};
  float torso_half_width = 0.25f;
  float arm_length = 0.7f;
};

// Vertices of boxes with flat normals, each vertex bound to one joint.
struct BoxBuilder {
  std::vector<float> positions, normals, weights;
  std::vector<std::uint8_t> joints;
  std::vector<std::uint16_t> indices;
  glm::vec3 lo{1e9f}, hi{-1e9f};

  // `joint_of(y)` picks the joint for a vertex at height y.
  template <typename JointOf>
  void box(glm::vec3 a, glm::vec3 b, JointOf joint_of) {
    const glm::vec3 n[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3& normal : n) {
      const glm::vec3 u =
          std::abs(normal.y) > 0.5f ? glm::vec3(0, 0, normal.y) : glm::vec3(normal.z, 0, -normal.x);
      const glm::vec3 v = glm::cross(normal, u);
      const glm::vec3 half = 0.5f * (b - a);
      const glm::vec3 centre = 0.5f * (a + b) + half * normal;
      const auto base = static_cast<std::uint16_t>(positions.size() / 3);
      const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        const glm::vec3 p = centre + su[k] * u * half + sv[k] * v * half;
        positions.insert(positions.end(), {p.x, p.y, p.z});
        normals.insert(normals.end(), {normal.x, normal.y, normal.z});
        joints.insert(joints.end(), {static_cast<std::uint8_t>(joint_of(p.y)), 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
      for (int i : {0, 1, 2, 0, 2, 3}) indices.push_back(static_cast<std::uint16_t>(base + i));
    }
  }
};

inline constexpr int kHips = 0, kSpine = 1, kHead = 2, kArm = 3;

inline std::vector<std::uint8_t> box_humanoid_glb(const BoxShape& shape) {
  using rhp::figure::test::kFloat;
  using rhp::figure::test::kUnsignedByte;
  using rhp::figure::test::kUnsignedShort;
  rhp::figure::test::GltfDoc d;
  d.json["nodes"] = {
      {{"name", "hips"}, {"translation", {0.0, 0.0, 0.0}}, {"children", {1}}},
      {{"name", "spine"}, {"translation", {0.0, 0.9, 0.0}}, {"children", {2, 3}}},
      {{"name", "head"}, {"translation", {0.0, 0.7, 0.0}}, {"mesh", 1}},
      {{"name", "arm"}, {"translation", {-0.3, 0.45, 0.0}}},
      {{"name", "body"}, {"mesh", 0}, {"skin", 0}},
  };
  d.json["scenes"] = {{{"nodes", {0, 4}}}};
  d.json["scene"] = 0;

  BoxBuilder body;
  const float w = shape.torso_half_width;
  body.box({-w, 0.0f, -0.15f}, {w, 1.5f, 0.15f}, [](float y) { return y < 0.9f ? kHips : kSpine; });
  body.box({-0.3f - shape.arm_length, 1.27f, -0.08f}, {-0.3f, 1.43f, 0.08f}, [](float) { return kArm; });
  BoxBuilder head;  // in the head joint's frame
  head.box({-0.15f, 0.0f, -0.15f}, {0.15f, 0.3f, 0.15f}, [](float) { return 0; });

  auto add_mesh = [&d](const BoxBuilder& b, bool skinned, int material) {
    const std::size_t n = b.positions.size() / 3;
    const int pos = d.add_accessor(b.positions, kFloat, n, "VEC3");
    d.json["accessors"][pos]["min"] = {b.lo.x, b.lo.y, b.lo.z};
    d.json["accessors"][pos]["max"] = {b.hi.x, b.hi.y, b.hi.z};
    nlohmann::json attributes = {{"POSITION", pos}, {"NORMAL", d.add_accessor(b.normals, kFloat, n, "VEC3")}};
    if (skinned) {
      attributes["JOINTS_0"] = d.add_accessor(b.joints, kUnsignedByte, n, "VEC4");
      attributes["WEIGHTS_0"] = d.add_accessor(b.weights, kFloat, n, "VEC4");
    }
    const int idx = d.add_accessor(b.indices, kUnsignedShort, b.indices.size(), "SCALAR");
    d.json["meshes"].push_back(
        {{"primitives", {{{"attributes", attributes}, {"indices", idx}, {"material", material}}}}});
  };
  add_mesh(body, true, 0);
  add_mesh(head, false, 1);

  std::vector<float> ibm;
  for (const glm::vec3 t :
       {glm::vec3(0, 0, 0), glm::vec3(0, 0.9f, 0), glm::vec3(0, 1.6f, 0), glm::vec3(-0.3f, 1.35f, 0)}) {
    const glm::mat4 m = glm::translate(glm::mat4(1.0f), -t);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(m[c][r]);
  }
  const int inv = d.add_accessor(ibm, kFloat, 4, "MAT4");
  d.json["skins"] = {{{"joints", {0, 1, 2, 3}}, {"inverseBindMatrices", inv}}};
  const glm::vec3 bc = shape.body_color, hc = shape.head_color;
  d.json["materials"] = {
      {{"name", "body"}, {"pbrMetallicRoughness", {{"baseColorFactor", {bc.r, bc.g, bc.b, 1.0}}}}},
      {{"name", "head"}, {"pbrMetallicRoughness", {{"baseColorFactor", {hc.r, hc.g, hc.b, 1.0}}}}}};
  return d.glb();
}

// A loaded, uploaded figure with its pose buffers.
struct TestAvatar {
  rhp::figure::Figure figure;
  GpuFigure gpu;
  std::vector<glm::mat4> models, palette;

  void rest() {
    rhp::figure::rest_joint_models(figure, models);
    rhp::figure::skinning_palette(figure, models, palette);
  }
  // Turns the arm (pointing along -X at rest) about its joint's Z axis; -90° points it up.
  void pose_arm(float degrees) {
    rest();
    models[kArm] = models[kArm] * glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::vec3(0, 0, 1));
    rhp::figure::skinning_palette(figure, models, palette);
  }
  AvatarDraw draw(const glm::mat4& placement, glm::vec3 tint = glm::vec3(1.0f), std::string tag = "") const {
    return AvatarDraw{&gpu, palette, models, placement, tint, std::move(tag)};
  }
};

inline TestAvatar make_avatar(const BoxShape& shape = {}, const std::string& name = "box.glb") {
  const std::vector<std::uint8_t> bytes = box_humanoid_glb(shape);
  rhp::Expected<rhp::figure::Figure> f = rhp::figure::load_figure_from_memory(bytes, name, "");
  EXPECT_TRUE(f.ok()) << (f.ok() ? "" : f.error().message);
  rhp::Expected<GpuFigure> g = GpuFigure::create(*f);
  EXPECT_TRUE(g.ok()) << (g.ok() ? "" : g.error().message);
  TestAvatar a{std::move(f.value()), std::move(g.value()), {}, {}};
  a.models.resize(a.figure.joints().size());
  a.palette.resize(a.figure.joints().size());
  a.rest();
  return a;
}

// Pixels where two images of one size differ by more than `threshold` in any channel.
struct Rect {
  int x0, y0, x1, y1;  // inclusive-exclusive, pixels
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  Rect grown(int m) const { return {x0 - m, y0 - m, x1 + m, y1 + m}; }
};

inline bool differs(const Image& a, const Image& b, int x, int y, int threshold = 24) {
  const Rgba p = a.at(x, y), q = b.at(x, y);
  return std::abs(p.r - q.r) > threshold || std::abs(p.g - q.g) > threshold ||
         std::abs(p.b - q.b) > threshold;
}

struct DiffCount {
  int inside = 0, outside = 0;
};

inline DiffCount count_diff(const Image& a, const Image& b, const Rect& region) {
  DiffCount c;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (differs(a, b, x, y)) (region.contains(x, y) ? c.inside : c.outside)++;
  return c;
}

// Screen rectangle of a world-space box's eight corners.
inline Rect project_box(const Camera& cam, int w, int h, const glm::mat4& placement, glm::vec3 lo,
                        glm::vec3 hi) {
  Rect r{1 << 30, 1 << 30, -(1 << 30), -(1 << 30)};
  for (int i = 0; i < 8; ++i) {
    const glm::vec3 c((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
    const auto p = to_pixels(cam, w, h, glm::vec3(placement * glm::vec4(c, 1.0f)));
    if (!p) continue;
    r.x0 = std::min(r.x0, static_cast<int>(std::floor(p->x)));
    r.y0 = std::min(r.y0, static_cast<int>(std::floor(p->y)));
    r.x1 = std::max(r.x1, static_cast<int>(std::ceil(p->x)) + 1);
    r.y1 = std::max(r.y1, static_cast<int>(std::ceil(p->y)) + 1);
  }
  return r;
}

}  // namespace game::render::test
