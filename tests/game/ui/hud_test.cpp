// Runs under xvfb-run (Mesa llvmpipe): the HUD drawn over a cleared offscreen
// frame, and GlfwInput on that frame's window.
#include "game/ui/hud.h"

#include <epoxy/gl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "game/render/context.h"
#include "game/render/image.h"
#include "game/ui/input.h"

namespace game::ui {
namespace {

using render::Image;
using ::testing::HasSubstr;

constexpr int kW = 640, kH = 360;

HudModel sample_model() {
  HudModel m;
  m.title = "Pointing game";
  m.turn = "Ana's turn";
  m.prompt = "Point at the one who said the word";
  m.participants = {{"Ana", "classic", "pointing(P1)", 3, true, false},
                    {"Ben", "robots", "hands_up", 1, false, true},
                    {"Cy", "classic", "", 0, false, false}};
  m.lesson_step = "Step 2 of 5";
  m.script_line = "say(hello)";
  m.input_source = "keyboard";
  m.feedback = {"Ben raised his hands", "Well done!"};
  return m;
}

class HudTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rhp::Expected<render::Context> c = render::Context::create({.width = kW, .height = kH});
    ASSERT_TRUE(c.ok()) << c.error().message;
    ctx_.emplace(std::move(c.value()));
  }
  // A frame cleared to dark blue, as if the renderer had drawn one.
  void clear_frame() const {
    ctx_->bind_target();
    glClearColor(0.1f, 0.2f, 0.4f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  }
  Image frame_with(Hud& hud, const HudModel* model) const {
    clear_frame();
    if (model != nullptr) {
      const rhp::Status s = hud.draw(*model, kW, kH);
      EXPECT_TRUE(s.ok()) << s.error().message;
    }
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    return ctx_->read_pixels();
  }
  std::optional<render::Context> ctx_;
};

bool differs(const Image& a, const Image& b, int x, int y) {
  const render::Rgba p = a.at(x, y), q = b.at(x, y);
  return std::abs(p.r - q.r) > 8 || std::abs(p.g - q.g) > 8 || std::abs(p.b - q.b) > 8;
}

struct Diff {
  int inside = 0, outside = 0;
};
Diff diff_in(const Image& a, const Image& b, const HudRect& r) {
  Diff d;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      if (differs(a, b, x, y)) (x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1 ? d.inside : d.outside)++;
  return d;
}

TEST_F(HudTest, DrawsThePanelOverTheFrameAndNothingElse) {
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_TRUE(hud.ok()) << hud.error().message;
  HudModel model = sample_model();
  model.feedback.clear();
  const Image bare = frame_with(*hud, nullptr);
  const Image drawn = frame_with(*hud, &model);
  const HudRect panel = hud->layout().status;
  ASSERT_FALSE(panel.empty());
  EXPECT_EQ(panel.x0, 10);
  EXPECT_EQ(panel.y0, 10);
  EXPECT_GT(panel.y1 - panel.y0, 100) << "title, four lines, a table of three and the input";
  const Diff d = diff_in(bare, drawn, panel);
  const int area = (panel.x1 - panel.x0) * (panel.y1 - panel.y0);
  EXPECT_GT(d.inside, area / 2) << "the panel's background covers it";
  EXPECT_EQ(d.outside, 0);
  EXPECT_TRUE(hud->layout().feedback.empty());
  EXPECT_TRUE(hud->layout().result.empty());
  // The corner far from every panel keeps the cleared colour.
  EXPECT_EQ(drawn.at(kW - 2, kH - 2), bare.at(kW - 2, kH - 2));
}

TEST_F(HudTest, TheFirstDrawIsComplete) {
  // A screenshot draws one frame: it must look like any later one.
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_TRUE(hud.ok()) << hud.error().message;
  const HudModel model = sample_model();
  const Image first = frame_with(*hud, &model);
  const Image second = frame_with(*hud, &model);
  EXPECT_EQ(first.rgba, second.rgba);
}

TEST_F(HudTest, TwoModelsDrawDifferentText) {
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_TRUE(hud.ok()) << hud.error().message;
  HudModel a = sample_model();
  HudModel b = a;
  b.participants[1].score = 7;
  b.prompt = "Say the word";
  const Image ia = frame_with(*hud, &a);
  const HudRect panel_a = hud->layout().status;
  const Image ib = frame_with(*hud, &b);
  const HudRect panel_b = hud->layout().status;
  const Diff d = diff_in(ia, ib, panel_a);
  EXPECT_GT(d.inside, 20) << "glyphs of the prompt and the score";
  EXPECT_EQ(d.outside, 0);
  EXPECT_EQ(panel_a.x1, panel_b.x1);
  // Same model again: same pixels.
  EXPECT_EQ(frame_with(*hud, &a).rgba, ia.rgba);
}

TEST_F(HudTest, FeedbackAndResultGetTheirOwnPanels) {
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_TRUE(hud.ok()) << hud.error().message;
  HudModel model = sample_model();
  model.result = "Ana wins, 3 points";
  for (int i = 0; i < 10; ++i) model.feedback.push_back("line " + std::to_string(i));
  const Image bare = frame_with(*hud, nullptr);
  const Image drawn = frame_with(*hud, &model);
  const HudLayout l = hud->layout();
  // RHP_UI_SCREENSHOT=path.png keeps the frame, to look at the HUD.
  if (const char* path = std::getenv("RHP_UI_SCREENSHOT")) {
    const rhp::Status written = render::write_png(drawn, path);
    EXPECT_TRUE(written.ok()) << written.error().message;
  }
  ASSERT_FALSE(l.feedback.empty());
  ASSERT_FALSE(l.result.empty());
  EXPECT_EQ(l.feedback.y1, kH - 10);
  EXPECT_LT(l.result.x0, kW / 2);
  EXPECT_GT(l.result.x1, kW / 2);
  EXPECT_GT(diff_in(bare, drawn, l.feedback).inside, 0);
  EXPECT_GT(diff_in(bare, drawn, l.result).inside, 0);
  // Only the newest kHudFeedbackLines lines: the panel is no taller than that.
  EXPECT_LT(l.feedback.y1 - l.feedback.y0, 20 * (kHudFeedbackLines + 1));
}

TEST_F(HudTest, AnEmptyTargetIsAnError) {
  rhp::Expected<Hud> hud = Hud::create();
  ASSERT_TRUE(hud.ok()) << hud.error().message;
  const rhp::Status s = hud->draw(sample_model(), 0, kH);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "ui: HUD target size 0x360 is empty");
}

TEST_F(HudTest, TwoHudsAndAMoveLiveTogether) {
  rhp::Expected<Hud> a = Hud::create();
  rhp::Expected<Hud> b = Hud::create({.font_scale = 2.0f});
  ASSERT_TRUE(a.ok() && b.ok());
  const HudModel model = sample_model();
  (void)frame_with(*a, &model);
  const int width_a = a->layout().status.x1;
  (void)frame_with(*b, &model);
  EXPECT_GT(b->layout().status.x1, width_a) << "twice the font, a wider panel";
  Hud moved = std::move(a.value());
  (void)frame_with(moved, &model);
  EXPECT_EQ(moved.layout().status.x1, width_a);
}

TEST_F(HudTest, BadOptionsAreRefused) {
  rhp::Expected<Hud> hud = Hud::create({.font_scale = 0.0f});
  ASSERT_FALSE(hud.ok());
  EXPECT_EQ(hud.error().message, "ui: cannot create the HUD: font_scale must be above 0");
}

TEST_F(HudTest, GlfwInputTakesTheCurrentWindow) {
  rhp::Expected<InputMapper> mapper = InputMapper::create();
  ASSERT_TRUE(mapper.ok());
  rhp::Expected<GlfwInput> input = GlfwInput::create(mapper.value());
  ASSERT_TRUE(input.ok()) << input.error().message;
  EXPECT_EQ(input->source(), "none");
  std::vector<rhp::symbol::Symbol> out;
  std::vector<DeviceEvent> devices;
  input->poll(out, &devices);
  EXPECT_TRUE(out.empty());  // no keys pressed, no gamepad under xvfb
  EXPECT_EQ(input->dropped_keys(), 0);

  rhp::Expected<GlfwInput> again = GlfwInput::create(mapper.value());
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().message, "ui: this GLFW window already has a GlfwInput; make one per window");
  // After the first one goes, the window can take another.
  { GlfwInput gone = std::move(input.value()); }
  EXPECT_TRUE(GlfwInput::create(mapper.value()).ok());
}

}  // namespace
}  // namespace game::ui
