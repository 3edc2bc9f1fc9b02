#include "rhp/figure/figure_builder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

namespace rhp::figure {
namespace {

using ::testing::HasSubstr;

RawFigure chain(std::size_t n) {
  RawFigure raw;
  raw.source = "chain.glb";
  for (std::size_t i = 0; i < n; ++i) {
    RawNode node;
    node.name = "j" + std::to_string(i);
    if (i + 1 < n) node.children = {static_cast<std::int32_t>(i + 1)};
    raw.nodes.push_back(node);
  }
  return raw;
}

RawPrimitive triangle() {
  RawPrimitive p;
  p.positions = {glm::vec3(0.0f), glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)};
  return p;
}

void expect_refused(const RawFigure& raw, const std::string& reason) {
  auto f = build_figure(raw);
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message, raw.source + ": " + reason);
}

TEST(FigureBuilder, WithoutSkinEveryNodeIsAJointParentFirst) {
  RawFigure raw = chain(3);
  // Node 0 lists its child after it, but make node 2 the root of the others.
  raw.nodes[0].children = {};
  raw.nodes[1].children = {0};
  raw.nodes[2].children = {1};
  auto f = build_figure(raw);
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->joints().size(), 3u);
  EXPECT_EQ(f->joints()[0].name, "j2");
  EXPECT_EQ(f->joints()[1].name, "j1");
  EXPECT_EQ(f->joints()[2].name, "j0");
  EXPECT_EQ(f->joints()[0].parent, kNoParent);
  EXPECT_EQ(f->joints()[1].parent, 0);
  EXPECT_EQ(f->joints()[2].parent, 1);
}

TEST(FigureBuilder, SkinJointParentSkipsNonJointNodes) {
  RawFigure raw = chain(3);  // j0 → j1 → j2, skin has only j0 and j2
  raw.skins.push_back(RawSkin{{0, 2}, {}});
  auto f = build_figure(raw);
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->joints().size(), 2u);
  EXPECT_EQ(f->joints()[1].name, "j2");
  EXPECT_EQ(f->joints()[1].parent, 0);
}

TEST(FigureBuilder, UnindexedPrimitiveGetsSequentialIndices) {
  RawFigure raw = chain(1);
  raw.meshes.push_back(RawMesh{"tri", {triangle()}, {}});
  raw.nodes[0].mesh = 0;
  auto f = build_figure(raw);
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f->rigid_meshes().size(), 1u);
  EXPECT_EQ(f->rigid_meshes()[0].indices, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(f->rigid_meshes()[0].joint, 0);
}

TEST(FigureBuilder, RenormalisesWeights) {
  RawFigure raw = chain(2);
  raw.skins.push_back(RawSkin{{0, 1}, {}});
  RawPrimitive p = triangle();
  p.joints.assign(3, {0, 1, 0, 0});
  p.weights.assign(3, glm::vec4(0.5f, 1.5f, 0.0f, 0.0f));
  raw.meshes.push_back(RawMesh{"m", {p}, {}});
  raw.nodes[1].mesh = 0;
  raw.nodes[1].skin = 0;
  auto f = build_figure(raw);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->skinned_meshes()[0].weights[0], glm::vec4(0.25f, 0.75f, 0.0f, 0.0f));
}

TEST(FigureBuilder, RefusesBadReferences) {
  RawFigure child = chain(2);
  child.nodes[1].children = {5};
  expect_refused(child, "node 1 has child 5 of 2");
  RawFigure mesh = chain(1);
  mesh.nodes[0].mesh = 3;
  expect_refused(mesh, "node 0 refers to mesh 3 of 0");
  RawFigure skin = chain(2);
  skin.skins.push_back(RawSkin{{0, 0}, {}});
  expect_refused(skin, "skin 0 lists node 0 twice");
  RawFigure material = chain(1);
  material.materials.push_back(RawMaterial{"m", glm::vec4(1.0f), 2});
  expect_refused(material, "material 0 uses texture 2 of 0");
  RawFigure empty;
  empty.source = "empty.glb";
  expect_refused(empty, "the file has no nodes, so no skeleton");
}

TEST(FigureBuilder, RefusesSecondSkinJointOutsideTheFirst) {
  RawFigure raw = chain(3);
  raw.skins.push_back(RawSkin{{0, 1}, {}});
  raw.skins.push_back(RawSkin{{2}, {}});
  RawPrimitive p = triangle();
  p.joints.assign(3, {0, 0, 0, 0});
  p.weights.assign(3, glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
  raw.meshes.push_back(RawMesh{"m", {p}, {}});
  raw.nodes[2].mesh = 0;
  raw.nodes[2].skin = 1;
  expect_refused(raw, "skin 1 joint 0 (node 2) is not a joint of the first skin");
}

TEST(FigureBuilder, RefusesAbsurdCounts) {
  expect_refused(chain(kMaxNodes + 1), "4097 nodes, more than the 4096 a figure may have");
  expect_refused(chain(kMaxJoints + 1),
                 "1025 nodes and no skin: more joints than the 1024 a figure may have");
  RawFigure raw = chain(1);
  raw.meshes.resize(kMaxMeshes + 1);
  expect_refused(raw, "1025 meshes, more than the 1024 a figure may have");
}

TEST(FigureBuilder, RefusesNonFiniteTransforms) {
  RawFigure raw = chain(2);
  raw.nodes[1].translation.y = std::numeric_limits<float>::infinity();
  expect_refused(raw, "node 1 has a non-finite rest transform");
}

TEST(FigureBuilder, RefusesPartialTriangles) {
  RawFigure raw = chain(1);
  RawPrimitive p = triangle();
  p.indices = {0, 1};
  raw.meshes.push_back(RawMesh{"m", {p}, {}});
  raw.nodes[0].mesh = 0;
  expect_refused(raw, "mesh 0 primitive 0 has 2 indices, not whole triangles");
}

}  // namespace
}  // namespace rhp::figure
