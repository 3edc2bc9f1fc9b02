#include "game/render/gpu_figure.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>

#include "game/render/context.h"
#include "render_test_support.h"

namespace game::render {
namespace {

using ::testing::HasSubstr;

class GpuFigureTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rhp::Expected<Context> c = Context::create({.width = 32, .height = 32});
    ASSERT_TRUE(c.ok()) << c.error().message;
    ctx_.emplace(std::move(c.value()));
  }
  std::optional<Context> ctx_;
};

TEST_F(GpuFigureTest, UploadsSkinnedAndRigidMeshesWithTheirColours) {
  test::TestAvatar a =
      test::make_avatar({.body_color = {0.1f, 0.2f, 0.3f}, .head_color = {0.9f, 0.8f, 0.7f}});
  ASSERT_EQ(a.figure.rigid_meshes().size(), 1u);  // the head
  EXPECT_EQ(a.figure.rigid_meshes()[0].joint, test::kHead);
  EXPECT_EQ(a.gpu.joint_count(), 4u);
  ASSERT_EQ(a.gpu.submeshes().size(), 2u);
  EXPECT_EQ(a.gpu.submeshes()[0].index_count, 72u);  // torso + arm, 12 triangles each
  EXPECT_EQ(a.gpu.submeshes()[0].base_color, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_EQ(a.gpu.submeshes()[1].first_index, 72u);
  EXPECT_EQ(a.gpu.submeshes()[1].base_color, glm::vec4(0.9f, 0.8f, 0.7f, 1.0f));
  EXPECT_NE(a.gpu.vertex_array(), 0u);
}

TEST_F(GpuFigureTest, RestBoundsIncludeTheRigidHeadOnItsJoint) {
  test::TestAvatar a = test::make_avatar({.torso_half_width = 0.25f, .arm_length = 0.7f});
  EXPECT_NEAR(a.gpu.rest_min().x, -1.0f, 1e-5f);  // arm tip
  EXPECT_NEAR(a.gpu.rest_max().x, 0.25f, 1e-5f);
  EXPECT_NEAR(a.gpu.rest_min().y, 0.0f, 1e-5f);
  EXPECT_NEAR(a.gpu.rest_max().y, 1.9f, 1e-5f);  // head joint at 1.6 plus the 0.3 m box
}

TEST_F(GpuFigureTest, MovesAndReleases) {
  test::TestAvatar a = test::make_avatar();
  const unsigned vao = a.gpu.vertex_array();
  GpuFigure moved = std::move(a.gpu);
  EXPECT_EQ(moved.vertex_array(), vao);
  EXPECT_EQ(a.gpu.vertex_array(), 0u);  // NOLINT(bugprone-use-after-move): moved-from is empty by contract
}

TEST_F(GpuFigureTest, RefusesAFigureWithNothingToDraw) {
  rhp::figure::test::GltfDoc d;
  d.json["nodes"] = {{{"name", "root"}}};
  d.json["scenes"] = {{{"nodes", {0}}}};
  d.add_view(std::vector<float>{0.0f});  // a GLB needs a non-empty BIN chunk
  const std::vector<std::uint8_t> bytes = d.glb();
  rhp::Expected<rhp::figure::Figure> f = rhp::figure::load_figure_from_memory(bytes, "empty.glb", "");
  ASSERT_TRUE(f.ok()) << f.error().message;
  rhp::Expected<GpuFigure> g = GpuFigure::create(*f);
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.error().message, HasSubstr("has no triangles to draw"));
  EXPECT_THAT(g.error().message, ::testing::StartsWith("render: figure '"));
}

}  // namespace
}  // namespace game::render
