// Runs without an X server (CTest sets DISPLAY=:999 and no xvfb-run): context
// creation must fail with a clear message, never crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "game/render/context.h"

namespace game::render {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(ContextWithoutDisplay, FailsWithTheReasonWhenTheDisplayDoesNotExist) {
  ::setenv("DISPLAY", ":999", 1);
  ::unsetenv("WAYLAND_DISPLAY");
  rhp::Expected<Context> ctx = Context::create({.width = 64, .height = 64});
  ASSERT_FALSE(ctx.ok());
  EXPECT_THAT(ctx.error().message, StartsWith("render: cannot create an OpenGL 3.3 context: "));
  EXPECT_THAT(ctx.error().message, HasSubstr(":999"));
  std::printf("%s\n", ctx.error().message.c_str());
}

TEST(ContextWithoutDisplay, FailsWithTheReasonWhenDisplayIsUnset) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  rhp::Expected<Context> ctx = Context::create({});
  ASSERT_FALSE(ctx.ok());
  EXPECT_THAT(ctx.error().message, StartsWith("render: cannot create an OpenGL 3.3 context: "));
  EXPECT_THAT(ctx.error().message, HasSubstr("DISPLAY"));
  std::printf("%s\n", ctx.error().message.c_str());
}

TEST(ContextWithoutDisplay, CanBeRetriedAfterAFailure) {
  ::setenv("DISPLAY", ":999", 1);
  for (int i = 0; i < 3; ++i) {
    rhp::Expected<Context> ctx = Context::create({.width = 64, .height = 64});
    ASSERT_FALSE(ctx.ok());
    EXPECT_THAT(ctx.error().message, StartsWith("render: cannot create an OpenGL 3.3 context: "));
  }
}

}  // namespace
}  // namespace game::render
