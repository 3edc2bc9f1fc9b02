// Runs without an X server (CTest sets DISPLAY=:999 and no xvfb-run): with no
// GL context to draw with, the HUD and the GLFW input fail with a message,
// never crash.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "game/render/context.h"
#include "game/ui/hud.h"
#include "game/ui/input.h"

namespace game::ui {
namespace {

TEST(HudWithoutDisplay, FailsWhenNoContextCouldBeMade) {
  ::setenv("DISPLAY", ":999", 1);
  ::unsetenv("WAYLAND_DISPLAY");
  rhp::Expected<render::Context> ctx = render::Context::create({.width = 64, .height = 64});
  ASSERT_FALSE(ctx.ok());
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_FALSE(hud.ok());
  EXPECT_EQ(hud.error().message,
            "ui: cannot create the HUD: no current OpenGL context (create a game::render::Context first, on "
            "this thread)");
}

TEST(HudWithoutDisplay, FailsBeforeGlfwWasEverStarted) {
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_FALSE(hud.ok());
  EXPECT_THAT(hud.error().message,
              ::testing::StartsWith("ui: cannot create the HUD: no current OpenGL context"));
}

TEST(GlfwInputWithoutDisplay, FailsWithoutAWindow) {
  rhp::Expected<InputMapper> mapper = InputMapper::create();
  ASSERT_TRUE(mapper.ok());
  rhp::Expected<GlfwInput> input = GlfwInput::create(mapper.value());
  ASSERT_FALSE(input.ok());
  EXPECT_THAT(input.error().message, ::testing::StartsWith("ui: no GLFW window for input: "));
}

}  // namespace
}  // namespace game::ui
