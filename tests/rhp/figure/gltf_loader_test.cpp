#include "rhp/figure/gltf_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <string>
#include <vector>

#include "test_support.h"

namespace rhp::figure {
namespace {

using test::GltfDoc;
using test::skinned_figure;
using ::testing::HasSubstr;
using ::testing::StartsWith;

Expected<Figure> load_glb(const GltfDoc& d, const char* name = "avatar.glb") {
  const std::vector<std::uint8_t> bytes = d.glb();
  return load_figure_from_memory(bytes, name, "");
}

// Asserts a refusal that names the file and gives `reason`.
void expect_refused(const Expected<Figure>& f, const std::string& reason,
                    const std::string& name = "avatar.glb") {
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().message, StartsWith(name + ": "));
  EXPECT_THAT(f.error().message, HasSubstr(reason));
}

void set_bin_float(GltfDoc& d, int accessor, std::size_t component, float value) {
  const std::size_t view = d.json["accessors"][accessor]["bufferView"];
  const std::size_t offset = d.json["bufferViews"][view]["byteOffset"];
  std::memcpy(d.bin.data() + offset + component * 4, &value, 4);
}

TEST(GltfLoader, LoadsSkinnedThreeJointFigure) {
  auto f = load_glb(skinned_figure());
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->name(), "avatar.glb");
  ASSERT_EQ(f->joints().size(), 3u);
  const char* names[] = {"hips", "spine", "head"};
  const std::int32_t parents[] = {kNoParent, 0, 1};
  const float heights[] = {1.0f, 1.5f, 1.75f};
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(f->joints()[j].name, names[j]);
    EXPECT_EQ(f->joints()[j].parent, parents[j]);
    EXPECT_EQ(f->joints()[j].node, static_cast<std::int32_t>(j));
    EXPECT_EQ(f->joints()[j].inverse_bind,
              glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -heights[j], 0.0f)));
  }
  EXPECT_EQ(f->joints()[1].translation, glm::vec3(0.0f, 0.5f, 0.0f));
  EXPECT_EQ(f->find_joint("head"), 2);
  EXPECT_EQ(f->find_joint("tail"), kNone);
  ASSERT_EQ(f->skinned_meshes().size(), 1u);
  EXPECT_TRUE(f->rigid_meshes().empty());
  const SkinnedMesh& m = f->skinned_meshes()[0];
  EXPECT_EQ(m.name, "skin_mesh");
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.positions[2], glm::vec3(0.0f, 1.75f, 0.0f));
  EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(m.joints[2], (std::array<std::uint16_t, 4>{2, 1, 0, 0}));
  EXPECT_EQ(m.weights[3], glm::vec4(0.25f, 0.75f, 0.0f, 0.0f));
  EXPECT_EQ(m.material, 0);
  ASSERT_EQ(f->materials().size(), 1u);
  EXPECT_EQ(f->materials()[0].base_color_factor, glm::vec4(0.8f, 0.6f, 0.5f, 1.0f));
  EXPECT_EQ(f->materials()[0].base_color_texture, kNone);
}

TEST(GltfLoader, VrmIsReadAsGlb) {
  auto f = load_glb(skinned_figure(), "avatar.vrm");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->joints().size(), 3u);
}

TEST(GltfLoader, ReordersSkinJointsParentFirstAndRemapsVertices) {
  GltfDoc d = skinned_figure();
  d.json["skins"][0]["joints"] = {2, 1, 0};  // head first: vertex joint 0 now means head
  d.json["skins"][0].erase("inverseBindMatrices");
  auto f = load_glb(d);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->joints()[0].name, "hips");
  EXPECT_EQ(f->joints()[2].name, "head");
  // Vertex 0 was on skin slot 0 (head): figure joint 2.
  EXPECT_EQ(f->skinned_meshes()[0].joints[0][0], 2);
  EXPECT_EQ(f->skinned_meshes()[0].joints[2][0], 0);
}

TEST(GltfLoader, MorphTargetsAndTextureIndex) {
  GltfDoc d = skinned_figure();
  d.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}, {{"POSITION", 0}}};
  d.json["meshes"][0]["extras"] = {{"targetNames", {"smile", "blink"}}};
  d.json["images"] = {{{"uri", "data:image/png;base64,AAAA"}}};
  d.json["textures"] = {{{"source", 0}}};
  d.json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  auto f = load_glb(d);
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->skinned_meshes()[0].morph_targets.count, 2u);
  EXPECT_EQ(f->skinned_meshes()[0].morph_targets.names, (std::vector<std::string>{"smile", "blink"}));
  EXPECT_EQ(f->materials()[0].base_color_texture, 0);
}

TEST(GltfLoader, RigidMeshRidesOnItsNode) {
  GltfDoc d = skinned_figure();
  d.json["nodes"][3].erase("skin");
  d.json["nodes"][2]["children"] = {3};
  d.json["scenes"][0]["nodes"] = {0};
  d.json.erase("skins");
  auto f = load_glb(d);
  ASSERT_TRUE(f.ok()) << f.error().message;
  // Without a skin every node is a joint.
  ASSERT_EQ(f->joints().size(), 4u);
  ASSERT_EQ(f->rigid_meshes().size(), 1u);
  EXPECT_EQ(f->rigid_meshes()[0].joint, 3);
  EXPECT_EQ(f->joints()[3].parent, 2);
}

TEST(GltfLoader, GltfWithDataUriLoads) {
  const std::vector<std::uint8_t> text = test::bytes_of(skinned_figure().gltf());
  auto f = load_figure_from_memory(text, "avatar.gltf", "");
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->joints().size(), 3u);
  EXPECT_EQ(f->skinned_meshes()[0].positions.size(), 4u);
}

TEST(GltfLoader, RefusesExternalUris) {
  const GltfDoc d = skinned_figure();
  const std::string dir = ::testing::TempDir();
  struct Case {
    const char* uri;
    const char* reason;
  };
  const Case cases[] = {
      {"../secret.bin", "contains \"..\"; files must be inside the pack folder"},
      {"sub/%2e%2e/%2e%2e/x.bin", "contains \"..\""},
      {"/etc/passwd", "is an absolute path outside the pack folder"},
      {"http://example.com/a.bin", "has a scheme or drive"},
      {"file:///etc/passwd", "has a scheme or drive"},
  };
  for (const Case& c : cases) {
    const std::vector<std::uint8_t> text = test::bytes_of(d.gltf(c.uri));
    expect_refused(load_figure_from_memory(text, "pack.gltf", dir),
                   std::string("buffer 0 URI \"") + c.uri + "\" " + c.reason, "pack.gltf");
  }
  const std::vector<std::uint8_t> text = test::bytes_of(d.gltf("body.bin"));
  expect_refused(load_figure_from_memory(text, "pack.gltf", ""), "there is no pack folder", "pack.gltf");
}

TEST(GltfLoader, RefusesImageUriOutsidePack) {
  GltfDoc d = skinned_figure();
  d.json["images"] = {{{"uri", "../../skin.png"}}};
  const std::vector<std::uint8_t> bytes = d.glb();
  expect_refused(load_figure_from_memory(bytes, "avatar.glb", ::testing::TempDir()),
                 "image 0 URI \"../../skin.png\" contains \"..\"");
}

TEST(GltfLoader, LoadsGltfWithExternalBufferInsideItsFolder) {
  namespace fs = std::filesystem;
  const GltfDoc d = skinned_figure();
  const fs::path dir = fs::path(::testing::TempDir()) / "rhp_figure_pack";
  fs::create_directories(dir / "data");
  {
    std::ofstream bin(dir / "data" / "body.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(d.bin.data()), static_cast<std::streamsize>(d.bin.size()));
    std::ofstream gltf(dir / "avatar.gltf");
    gltf << d.gltf("data/body.bin");
  }
  auto f = load_figure((dir / "avatar.gltf").string());
  ASSERT_TRUE(f.ok()) << f.error().message;
  EXPECT_EQ(f->skinned_meshes()[0].positions.size(), 4u);
  fs::remove_all(dir);
}

// The URI looks harmless; the file callbacks resolve it and find it leaves the pack.
TEST(GltfLoader, RefusesSymlinkOutOfThePackFolder) {
  namespace fs = std::filesystem;
  const GltfDoc d = skinned_figure();
  const fs::path root = fs::path(::testing::TempDir()) / "rhp_figure_symlink";
  fs::remove_all(root);
  fs::create_directories(root / "pack");
  {
    std::ofstream bin(root / "outside.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(d.bin.data()), static_cast<std::streamsize>(d.bin.size()));
    std::ofstream gltf(root / "pack" / "avatar.gltf");
    gltf << d.gltf("body.bin");
  }
  fs::create_symlink(root / "outside.bin", root / "pack" / "body.bin");
  const std::string path = (root / "pack" / "avatar.gltf").string();
  auto f = load_figure(path);
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().message, StartsWith(path + ": not a valid glTF: "));
  EXPECT_THAT(f.error().message, HasSubstr("body.bin"));
  fs::remove_all(root);
}

TEST(GltfLoader, RefusesFileOverSizeCap) {
  const std::vector<std::uint8_t> big(kMaxFigureFileBytes + 1, 0);
  expect_refused(load_figure_from_memory(big, "huge.glb", ""),
                 "67108865 bytes, more than the 67108864 a figure file may have", "huge.glb");
}

TEST(GltfLoader, RefusesMissingFile) {
  auto f = load_figure("/nonexistent/avatar.glb");
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().message, StartsWith("/nonexistent/avatar.glb: cannot read the figure"));
}

TEST(GltfLoader, RefusesBrokenGlbContainers) {
  std::vector<std::uint8_t> good = skinned_figure().glb();
  struct Case {
    std::vector<std::uint8_t> bytes;
    const char* reason;
  };
  std::vector<Case> cases;
  cases.push_back({std::vector<std::uint8_t>(good.begin(), good.begin() + 10), "shorter than its header"});
  cases.push_back({std::vector<std::uint8_t>(good.begin(), good.end() - 4), "GLB header says"});
  auto bad_magic = good;
  bad_magic[0] = 'x';
  cases.push_back({bad_magic, "does not start with \"glTF\""});
  auto bad_version = good;
  bad_version[4] = 1;
  cases.push_back({bad_version, "GLB version 1, only glTF 2 is supported"});
  auto bad_json = good;
  bad_json[12] = 0xff;
  bad_json[13] = 0xff;
  cases.push_back({bad_json, "GLB JSON chunk of"});
  for (const Case& c : cases) expect_refused(load_figure_from_memory(c.bytes, "avatar.glb", ""), c.reason);
}

TEST(GltfLoader, RefusesMalformedJson) {
  const std::vector<std::uint8_t> text = test::bytes_of("{\"asset\": ");
  expect_refused(load_figure_from_memory(text, "bad.gltf", ""), "not a valid glTF", "bad.gltf");
}

TEST(GltfLoader, RefusesAccessorPastItsBufferView) {
  GltfDoc d = skinned_figure();
  d.json["accessors"][test::kPosition]["count"] = 5;
  expect_refused(load_glb(d),
                 "accessor 0 (POSITION of mesh 0 primitive 0) reads 5 elements from offset 0 with stride 12, "
                 "past the end of buffer view 0 (48 bytes)");
  GltfDoc e = skinned_figure();
  e.json["accessors"][test::kNormal]["byteOffset"] = 4;
  expect_refused(load_glb(e), "accessor 1 (NORMAL of mesh 0 primitive 0) reads 4 elements from offset 4");
  GltfDoc s = skinned_figure();
  s.json["bufferViews"][0]["byteStride"] = 16;
  expect_refused(load_glb(s), "past the end of buffer view 0");
}

TEST(GltfLoader, RefusesBufferViewPastItsBuffer) {
  GltfDoc d = skinned_figure();
  d.json["bufferViews"][test::kIndices]["byteLength"] = 4000;
  auto f = load_glb(d);
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().message, StartsWith("avatar.glb: "));
  // tinygltf may catch this itself; either way the file is refused with a reason.
  EXPECT_THAT(f.error().message,
              ::testing::AnyOf(HasSubstr("runs past the end of buffer 0"), HasSubstr("not a valid glTF")));
}

TEST(GltfLoader, RefusesWrongComponentTypesAndCounts) {
  struct Case {
    int accessor;
    const char* key;
    nlohmann::json value;
    const char* reason;
  };
  const Case cases[] = {
      {test::kPosition, "type", "VEC4", "accessor 0 (POSITION of mesh 0 primitive 0) is VEC4, expected VEC3"},
      {test::kPosition, "componentType", test::kUnsignedShort,
       "has component type UNSIGNED_SHORT, not allowed here"},
      {test::kJoints, "componentType", test::kFloat,
       "accessor 2 (JOINTS_0 of mesh 0 primitive 0) has component type FLOAT"},
      {test::kJoints, "normalized", true, "is normalized; joint indices must not be"},
      {test::kWeights, "componentType", test::kUnsignedByte, "has integer weights that are not normalized"},
      {test::kIndices, "type", "VEC2", "accessor 4 (indices of mesh 0 primitive 0) is VEC2, expected SCALAR"},
      {test::kInverseBind, "type", "VEC4", "(inverse bind matrices of skin 0) is VEC4, expected MAT4"},
      {test::kNormal, "count", 3, "mesh 0 primitive 0 has 3 normals for 4 positions"},
      {test::kWeights, "count", 3, "is skinned but has 4 JOINTS_0 and 3 WEIGHTS_0 for 4 vertices"},
  };
  for (const Case& c : cases) {
    GltfDoc d = skinned_figure();
    d.json["accessors"][c.accessor][c.key] = c.value;
    expect_refused(load_glb(d), c.reason);
  }
}

TEST(GltfLoader, RefusesSparseAccessors) {
  GltfDoc d = skinned_figure();
  d.json["accessors"][test::kPosition]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", test::kIndices}, {"componentType", test::kUnsignedShort}}},
      {"values", {{"bufferView", test::kPosition}}}};
  expect_refused(load_glb(d),
                 "accessor 0 (POSITION of mesh 0 primitive 0) is sparse; sparse accessors are not supported");
}

TEST(GltfLoader, RefusesJointIndexOutsideSkin) {
  GltfDoc d = skinned_figure();
  const std::size_t offset = d.json["bufferViews"][test::kJoints]["byteOffset"];
  d.bin[offset + 4 * 3 + 1] = 7;  // vertex 3, second influence
  expect_refused(load_glb(d), "mesh 0 primitive 0 vertex 3 uses joint 7, outside its skin of 3 joints");
}

TEST(GltfLoader, RefusesTooFewInverseBindMatrices) {
  GltfDoc d = skinned_figure();
  d.json["accessors"][test::kInverseBind]["count"] = 2;
  expect_refused(load_glb(d), "skin 0 has 2 inverse bind matrices for 3 joints");
}

TEST(GltfLoader, RefusesNegativeAndNanWeights) {
  GltfDoc d = skinned_figure();
  set_bin_float(d, test::kWeights, 4 * 2 + 1, -0.5f);
  expect_refused(
      load_glb(d),
      "mesh 0 primitive 0 vertex 2 has weight -0.500000 (weights must be finite and not negative)");
  GltfDoc n = skinned_figure();
  set_bin_float(n, test::kWeights, 4 * 1, std::numeric_limits<float>::quiet_NaN());
  expect_refused(load_glb(n), "mesh 0 primitive 0 vertex 1 has weight nan");
}

TEST(GltfLoader, RefusesIndicesOutOfVertexRange) {
  GltfDoc d = skinned_figure();
  const std::size_t offset = d.json["bufferViews"][test::kIndices]["byteOffset"];
  d.bin[offset + 2 * 5] = 9;  // index 5
  expect_refused(load_glb(d), "mesh 0 primitive 0 index 5 is 9, past its 4 vertices");
}

TEST(GltfLoader, RefusesCyclesAndSharedChildren) {
  GltfDoc cycle = skinned_figure();
  cycle.json["nodes"][2]["children"] = {0};
  expect_refused(load_glb(cycle), "the node graph has a cycle (through node 0)");
  GltfDoc self = skinned_figure();
  self.json["nodes"][1]["children"] = {1};
  expect_refused(load_glb(self), "node 1 is its own child (a cycle)");
  GltfDoc shared = skinned_figure();
  shared.json["nodes"][3]["children"] = {2};
  expect_refused(load_glb(shared), "node 2 has two parents (node 1 and node 3)");
}

TEST(GltfLoader, RefusesAbsurdCounts) {
  GltfDoc d = skinned_figure();
  d.json["accessors"][test::kPosition]["count"] = kMaxVertices + 1;
  expect_refused(load_glb(d), "has 1048577 elements, more than the 1048576 allowed");
  GltfDoc n = skinned_figure();
  for (std::size_t i = 0; i < kMaxNodes; ++i) n.json["nodes"].push_back({{"name", "x"}});
  expect_refused(load_glb(n), "4100 nodes, more than the 4096 allowed");
  GltfDoc m = skinned_figure();
  for (std::size_t i = 0; i < kMaxMaterials; ++i) m.json["materials"].push_back(nlohmann::json::object());
  expect_refused(load_glb(m), "1025 materials, more than the 1024 allowed");
}

TEST(GltfLoader, RefusesDeeplyNestedJson) {
  GltfDoc d = skinned_figure();
  nlohmann::json deep = nlohmann::json::array();
  for (int i = 0; i < 100; ++i) deep = nlohmann::json::array({deep});
  d.json["extras"] = deep;
  expect_refused(load_glb(d), "JSON nested deeper than 64 levels");
}

TEST(GltfLoader, RefusesNonTriangleModes) {
  GltfDoc d = skinned_figure();
  d.json["meshes"][0]["primitives"][0]["mode"] = 1;
  expect_refused(load_glb(d), "mesh 0 primitive 0 has mode 1; only triangles are supported");
}

// Writes the fuzz seeds: run with --gtest_also_run_disabled_tests and
// RHP_FIGURE_SEED_DIR=tests/fuzz/corpus/figure_glb.
TEST(GltfLoader, DISABLED_WriteFuzzSeeds) {
  const char* dir = std::getenv("RHP_FIGURE_SEED_DIR");
  ASSERT_NE(dir, nullptr);
  GltfDoc rigid = skinned_figure();
  rigid.json["nodes"][3].erase("skin");
  rigid.json.erase("skins");
  GltfDoc morph = skinned_figure();
  morph.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}};
  morph.json["meshes"][0]["extras"] = {{"targetNames", {"smile"}}};
  const std::pair<const char*, std::vector<std::uint8_t>> seeds[] = {
      {"skinned.glb", skinned_figure().glb()}, {"rigid.glb", rigid.glb()}, {"morph.glb", morph.glb()}};
  for (const auto& [name, bytes] : seeds) {
    std::ofstream(std::string(dir) + "/" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const std::size_t cut = bytes.size() / 2;
    std::ofstream(std::string(dir) + "/truncated_" + name, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(cut));
  }
}

}  // namespace
}  // namespace rhp::figure
