#include "game/render/context.h"

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cstdio>

namespace game::render {
namespace {

TEST(Context, CreatesAnOffscreenTargetOfTheRequestedSize) {
  rhp::Expected<Context> ctx = Context::create({.width = 320, .height = 200});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  // Printed once per run so a log shows which driver drew (Mesa llvmpipe under Xvfb).
  std::printf("GL_RENDERER: %s\nGL_VERSION: %s\nsamples: %d\n", ctx->gl_renderer().c_str(),
              ctx->gl_version().c_str(), ctx->samples());
  EXPECT_FALSE(ctx->gl_renderer().empty());
  EXPECT_TRUE(ctx->offscreen());
  EXPECT_EQ(ctx->width(), 320);
  EXPECT_EQ(ctx->height(), 200);
  const Image image = ctx->read_pixels();
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 200);
  EXPECT_EQ(image.rgba.size(), 320u * 200u * 4u);
}

// Both draw targets: single-sampled, and multisampled resolved before readback.
class ContextSamples : public ::testing::TestWithParam<int> {};

TEST_P(ContextSamples, ReadsPixelsTopRowFirst) {
  rhp::Expected<Context> ctx = Context::create({.width = 64, .height = 32, .samples = GetParam()});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  EXPECT_EQ(ctx->samples(), GetParam() > 1 ? GetParam() : 0);
  ctx->bind_target();
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // Paint the top 8 rows red; GL counts rows from the bottom.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 24, 64, 8);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const Image image = ctx->read_pixels();
  EXPECT_EQ(image.at(10, 0), (Rgba{255, 0, 0, 255}));
  EXPECT_EQ(image.at(10, 7), (Rgba{255, 0, 0, 255}));
  EXPECT_EQ(image.at(10, 8), (Rgba{0, 0, 255, 255}));
  EXPECT_EQ(image.at(63, 31), (Rgba{0, 0, 255, 255}));
}

INSTANTIATE_TEST_SUITE_P(Samples, ContextSamples, ::testing::Values(0, 4));

TEST(Context, AutoSamplesSkipsMultisamplingOnASoftwareRasteriser) {
  rhp::Expected<Context> ctx = Context::create({.width = 16, .height = 16});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  const bool software = ctx->gl_renderer().find("llvmpipe") != std::string::npos;
  EXPECT_EQ(ctx->samples(), software ? 0 : 4) << ctx->gl_renderer();
}

TEST(Context, IsMoveOnlyAndSurvivesAMove) {
  rhp::Expected<Context> ctx = Context::create({.width = 16, .height = 16});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  Context moved = std::move(ctx.value());
  EXPECT_EQ(moved.width(), 16);
  const Image image = moved.read_pixels();
  EXPECT_EQ(image.width, 16);
}

TEST(Context, RefusesANonsenseSize) {
  rhp::Expected<Context> ctx = Context::create({.width = 0, .height = 720});
  ASSERT_FALSE(ctx.ok());
  EXPECT_EQ(ctx.error().message,
            "render: cannot create an OpenGL 3.3 context: size 0x720 is outside 1..16384");
}

TEST(Context, TwoContextsCanLiveAtOnce) {
  rhp::Expected<Context> a = Context::create({.width = 16, .height = 16});
  ASSERT_TRUE(a.ok()) << a.error().message;
  {
    rhp::Expected<Context> b = Context::create({.width = 32, .height = 8});
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(b->read_pixels().width, 32);
  }
}

}  // namespace
}  // namespace game::render

namespace game::render {
namespace {

// Under Xvfb a visible window is real too: drawing goes to its back buffer,
// read_pixels reads it before present() swaps.
TEST(Context, VisibleWindowDrawsToItsBackBuffer) {
  rhp::Expected<Context> ctx = Context::create({.width = 96, .height = 64, .visible = true});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  EXPECT_FALSE(ctx->offscreen());
  EXPECT_EQ(ctx->width(), 96);
  EXPECT_EQ(ctx->height(), 64);
  ctx->bind_target();
  glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  const Image image = ctx->read_pixels();
  EXPECT_EQ(image.at(50, 30), (Rgba{0, 255, 0, 255}));
  ctx->present();
  EXPECT_FALSE(ctx->should_close());
}

}  // namespace
}  // namespace game::render
