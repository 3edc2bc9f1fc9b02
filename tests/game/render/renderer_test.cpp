#include "game/render/renderer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>

#include "game/render/context.h"
#include "render_test_support.h"

namespace game::render {
namespace {

using test::count_diff;
using test::make_avatar;
using test::project_box;
using test::Rect;
using test::TestAvatar;
using ::testing::HasSubstr;

constexpr int kW = 640, kH = 360;

class RendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    rhp::Expected<Context> c = Context::create({.width = kW, .height = kH});
    ASSERT_TRUE(c.ok()) << c.error().message;
    ctx_.emplace(std::move(c.value()));
    rhp::Expected<Renderer> r = Renderer::create();
    ASSERT_TRUE(r.ok()) << r.error().message;
    renderer_.emplace(std::move(r.value()));
  }
  void TearDown() override {
    renderer_.reset();
    ctx_.reset();
  }

  Image render(const FrameDesc& frame) {
    const rhp::Status s = renderer_->draw(*ctx_, frame);
    EXPECT_TRUE(s.ok()) << s.error().message;
    return ctx_->read_pixels();
  }
  // Writes the image when RHP_RENDER_TEST_PNG names a folder (for looking at failures).
  static void keep(const Image& image, const char* name) {
    if (const char* dir = std::getenv("RHP_RENDER_TEST_PNG")) {
      ASSERT_TRUE(write_png(image, std::string(dir) + "/" + name + ".png").ok());
    }
  }

  static Camera front_camera() {
    Camera cam;
    cam.eye = {0.0f, 1.1f, 4.5f};
    cam.target = {0.0f, 1.1f, 0.0f};
    return cam;
  }

  std::optional<Context> ctx_;
  std::optional<Renderer> renderer_;
};

// An avatar alone on the background: draw_scenery off, so every changed pixel is the avatar's.
FrameDesc bare(const Camera& cam, std::span<const AvatarDraw> avatars) {
  return FrameDesc{.scene = SceneKind::stage,
                   .camera = cam,
                   .avatars = avatars,
                   .draw_scenery = false,
                   .draw_name_tags = false};
}

TEST_F(RendererTest, DrawsAnAvatarInsideItsProjectedBoundingBox) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  const glm::mat4 placement = glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, 0.0f, 0.0f));
  const AvatarDraw draws[] = {avatar.draw(placement)};
  const Image empty = render(bare(cam, {}));
  const Image with = render(bare(cam, draws));
  keep(with, "bbox");
  const Rect box = project_box(cam, kW, kH, placement, avatar.gpu.rest_min(), avatar.gpu.rest_max());
  // The outline (1.2 cm) and multisampled edges may spill a couple of pixels.
  const test::DiffCount d = count_diff(empty, with, box.grown(3));
  const int area = (box.x1 - box.x0) * (box.y1 - box.y0);
  EXPECT_GT(d.inside, area / 4) << "box " << box.x0 << "," << box.y0 << " " << box.x1 << "," << box.y1;
  EXPECT_EQ(d.outside, 0);
  // The torso's middle is covered, the empty corner above the arm is not.
  EXPECT_TRUE(test::differs(empty, with, (box.x0 + box.x1) / 2 + 10, (box.y0 + box.y1) / 2 + 20));
  EXPECT_FALSE(test::differs(empty, with, box.x0 + 3, box.y0 + 3));
}

TEST_F(RendererTest, RigidHeadRidesOnItsJoint) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  const AvatarDraw draws[] = {avatar.draw(glm::mat4(1.0f))};
  const Image rest = render(bare(cam, draws));
  // Move the head joint 0.5 m sideways: the head box goes with it.
  avatar.models[test::kHead] =
      glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, 0.0f, 0.0f)) * avatar.models[test::kHead];
  rhp::figure::skinning_palette(avatar.figure, avatar.models, avatar.palette);
  const Image moved = render(bare(cam, draws));
  keep(moved, "head_moved");
  const auto at = [&](glm::vec3 p) {
    const auto px = to_pixels(cam, kW, kH, p);
    return glm::ivec2(static_cast<int>(px->x), static_cast<int>(px->y));
  };
  const glm::ivec2 old_head = at({0.0f, 1.8f, 0.15f}), new_head = at({0.5f, 1.8f, 0.15f});
  EXPECT_TRUE(test::differs(rest, moved, old_head.x, old_head.y));
  EXPECT_TRUE(test::differs(rest, moved, new_head.x, new_head.y));
  const glm::ivec2 torso = at({0.0f, 0.6f, 0.15f});
  EXPECT_FALSE(test::differs(rest, moved, torso.x, torso.y));
}

TEST_F(RendererTest, PosingTheArmChangesPixelsOnlyWhereTheArmWasAndIs) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  const AvatarDraw draws[] = {avatar.draw(glm::mat4(1.0f))};
  const Image rest = render(bare(cam, draws));
  avatar.pose_arm(-90.0f);  // along -X → up
  const Image raised = render(bare(cam, draws));
  keep(rest, "arm_rest");
  keep(raised, "arm_up");
  const glm::mat4 id(1.0f);
  const Rect before = project_box(cam, kW, kH, id, {-1.0f, 1.27f, -0.08f}, {-0.3f, 1.43f, 0.08f});
  const Rect after = project_box(cam, kW, kH, id, {-0.38f, 1.35f, -0.08f}, {-0.22f, 2.05f, 0.08f});
  const Rect both{std::min(before.x0, after.x0), std::min(before.y0, after.y0), std::max(before.x1, after.x1),
                  std::max(before.y1, after.y1)};
  const test::DiffCount d = count_diff(rest, raised, both.grown(3));
  EXPECT_GT(d.inside, 500);
  EXPECT_EQ(d.outside, 0);
  // The hand was out to the side and is now overhead.
  const auto tip_before = to_pixels(cam, kW, kH, {-0.9f, 1.35f, 0.08f});
  const auto tip_after = to_pixels(cam, kW, kH, {-0.3f, 1.95f, 0.08f});
  EXPECT_TRUE(test::differs(rest, raised, static_cast<int>(tip_before->x), static_cast<int>(tip_before->y)));
  EXPECT_TRUE(test::differs(rest, raised, static_cast<int>(tip_after->x), static_cast<int>(tip_after->y)));
  // Nothing else in the box moved: the legs are where they were.
  const auto legs = to_pixels(cam, kW, kH, {0.0f, 0.4f, 0.15f});
  EXPECT_FALSE(test::differs(rest, raised, static_cast<int>(legs->x), static_cast<int>(legs->y)));
}

TEST_F(RendererTest, DifferentFiguresGiveDifferentImages) {
  TestAvatar red = make_avatar({.body_color = {0.85f, 0.2f, 0.15f}, .torso_half_width = 0.2f});
  TestAvatar blue = make_avatar({.body_color = {0.15f, 0.3f, 0.9f}, .torso_half_width = 0.4f});
  const Camera cam = front_camera();
  const AvatarDraw red_draw[] = {red.draw(glm::mat4(1.0f))};
  const AvatarDraw blue_draw[] = {blue.draw(glm::mat4(1.0f))};
  const Image a = render(bare(cam, red_draw));
  const Image b = render(bare(cam, blue_draw));
  keep(a, "figure_red");
  keep(b, "figure_blue");
  const test::DiffCount d = count_diff(a, b, Rect{0, 0, kW, kH});
  EXPECT_GT(d.inside, 2000);
  const auto belly = to_pixels(cam, kW, kH, {0.0f, 0.7f, 0.15f});
  const Rgba pa = a.at(static_cast<int>(belly->x), static_cast<int>(belly->y));
  const Rgba pb = b.at(static_cast<int>(belly->x), static_cast<int>(belly->y));
  EXPECT_GT(pa.r, pa.b + 60);
  EXPECT_GT(pb.b, pb.r + 60);
  // The wide torso covers a point the thin one does not.
  const auto side = to_pixels(cam, kW, kH, {0.32f, 0.5f, 0.15f});
  EXPECT_TRUE(test::differs(a, b, static_cast<int>(side->x), static_cast<int>(side->y)));
}

TEST_F(RendererTest, TintColoursTheAvatarLightly) {
  TestAvatar avatar = make_avatar({.body_color = {0.7f, 0.7f, 0.7f}});
  const Camera cam = front_camera();
  const AvatarDraw white[] = {avatar.draw(glm::mat4(1.0f), {1, 1, 1})};
  const AvatarDraw green[] = {avatar.draw(glm::mat4(1.0f), {0, 1, 0})};
  const Image a = render(bare(cam, white));
  const Image b = render(bare(cam, green));
  const auto belly = to_pixels(cam, kW, kH, {0.0f, 0.7f, 0.15f});
  const Rgba pa = a.at(static_cast<int>(belly->x), static_cast<int>(belly->y));
  const Rgba pb = b.at(static_cast<int>(belly->x), static_cast<int>(belly->y));
  EXPECT_LT(pb.r + 10, pa.r);
  EXPECT_GT(pb.g + 10, pb.r + 10);
}

TEST_F(RendererTest, ClassroomBoardShowsTheScreenTextOnTheBoard) {
  TestAvatar teacher = make_avatar();
  const std::vector<glm::mat4> seats = classroom_placements(1);
  const AvatarDraw draws[] = {teacher.draw(seats[0], {1, 1, 1}, "Teacher")};
  FrameDesc frame{
      .scene = SceneKind::classroom, .camera = overview(SceneKind::classroom, 1), .avatars = draws};
  const Image plain = render(frame);
  frame.screen_text = "Lesson 3: pointing\nWho is speaking?\nRaise your hand";
  const Image text = render(frame);
  keep(text, "classroom_text");
  const float bw = 0.5f * kBoardWidth;
  const Rect board = project_box(frame.camera, kW, kH, glm::mat4(1.0f), {-bw, kBoardBottom, kClassroomFrontZ},
                                 {bw, kBoardBottom + kBoardHeight, kClassroomFrontZ + 0.1f});
  const test::DiffCount d = count_diff(plain, text, board.grown(1));
  EXPECT_GT(d.inside, 300);
  EXPECT_EQ(d.outside, 0);
  // Text pixels are light on the dark green board.
  int light = 0;
  for (int y = board.y0; y < board.y1; ++y)
    for (int x = board.x0; x < board.x1; ++x)
      if (test::differs(plain, text, x, y) && text.at(x, y).r > 150 && text.at(x, y).g > 150) ++light;
  EXPECT_GT(light, 50);
}

TEST_F(RendererTest, NameTagAppearsAboveTheAvatarsHead) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  const AvatarDraw tagged[] = {avatar.draw(glm::mat4(1.0f), {0.2f, 0.4f, 1.0f}, "Mr. Blue")};
  FrameDesc frame = bare(cam, tagged);
  const Image without = render(frame);
  frame.draw_name_tags = true;
  const Image with = render(frame);
  keep(with, "name_tag");
  const auto head_top = to_pixels(cam, kW, kH, {0.0f, avatar.gpu.rest_max().y, 0.0f});
  const auto anchor = to_pixels(cam, kW, kH, Renderer::name_tag_anchor(tagged[0]));
  ASSERT_LT(anchor->y, head_top->y);
  // All of the tag is above the head, centred on it, within 150 px sideways.
  const Rect above{static_cast<int>(anchor->x) - 150, 0, static_cast<int>(anchor->x) + 150,
                   static_cast<int>(head_top->y)};
  const test::DiffCount d = count_diff(without, with, above);
  EXPECT_GT(d.inside, 200);
  EXPECT_EQ(d.outside, 0);
}

TEST_F(RendererTest, SpeechBubbleAppearsAboveTheNameTag) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  AvatarDraw speaking[] = {avatar.draw(glm::mat4(1.0f), {0.2f, 0.4f, 1.0f}, "Mr. Blue")};
  FrameDesc frame = bare(cam, speaking);
  frame.draw_name_tags = true;
  const Image tag_only = render(frame);
  speaking[0].bubble = "This is Mr. Green";
  const Image with = render(frame);
  keep(with, "speech_bubble");
  const auto anchor = to_pixels(cam, kW, kH, Renderer::name_tag_anchor(speaking[0]));
  ASSERT_TRUE(anchor);
  // Everything that changed is above the anchor, and above the tag that hangs
  // from it (11 px of text and 2 × 2.75 px of padding at 360 rows and 4.5 m).
  const Rect above{static_cast<int>(anchor->x) - 200, 0, static_cast<int>(anchor->x) + 200,
                   static_cast<int>(anchor->y)};
  const test::DiffCount d = count_diff(tag_only, with, above);
  EXPECT_GT(d.inside, 400);
  EXPECT_EQ(d.outside, 0);
  int lowest = -1;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (test::differs(tag_only, with, x, y)) lowest = y;
  EXPECT_LT(static_cast<float>(lowest), anchor->y - 15.0f);
  // The bubble's fill is light and its text dark: both are there.
  int light = 0, dark = 0;
  for (int y = above.y0; y < above.y1; ++y)
    for (int x = std::max(0, above.x0); x < std::min(kW, above.x1); ++x) {
      const Rgba p = with.at(x, y);
      if (p.r > 230 && p.g > 230 && p.b > 220) ++light;
      if (p.r < 45 && p.g < 45 && p.b < 45) ++dark;  // text, not the background (its blue is 56)
    }
  EXPECT_GT(light, 300);
  EXPECT_GT(dark, 30);
}

TEST_F(RendererTest, SpeechBubbleWithoutATagSitsOnTheAnchorAndTheFlagTurnsItOff) {
  TestAvatar avatar = make_avatar();
  const Camera cam = front_camera();
  AvatarDraw speaking[] = {avatar.draw(glm::mat4(1.0f))};
  FrameDesc frame = bare(cam, speaking);
  const Image silent = render(frame);
  speaking[0].bubble = "A";
  frame.draw_bubbles = false;
  const Image off = render(frame);
  EXPECT_EQ(count_diff(silent, off, Rect{0, 0, kW, kH}).inside, 0);
  frame.draw_bubbles = true;
  const Image on = render(frame);
  const auto anchor = to_pixels(cam, kW, kH, Renderer::name_tag_anchor(speaking[0]));
  ASSERT_TRUE(anchor);
  const test::DiffCount d =
      count_diff(silent, on,
                 Rect{static_cast<int>(anchor->x) - 100, 0, static_cast<int>(anchor->x) + 100,
                      static_cast<int>(anchor->y) + 1});
  EXPECT_GT(d.inside, 100);
  EXPECT_EQ(d.outside, 0);
}

struct WrapCase {
  const char* text;
  const char* wrapped;
  std::size_t lines;
};

TEST(WrapBubbleText, WrapsAtWordsCutsLongWordsAndEndsOverflowWithDots) {
  const WrapCase cases[] = {
      {"", "", 0},
      {"   \t\n ", "", 0},
      {"A", "A", 1},
      {"  This   is\tMr.  Green ", "This is Mr. Green", 1},
      {"aaaaaaaaaaaaaaaaaaaaaaaaaaaa", "aaaaaaaaaaaaaaaaaaaaaaaaaaaa", 1},  // exactly 28
      {"This is Mr. Green and that is Mrs. Peacock", "This is Mr. Green and that\nis Mrs. Peacock", 2},
      {"abcdefghijklmnopqrstuvwxyz0123456789", "abcdefghijklmnopqrstuvwxyz01\n23456789", 2},
      {"one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen",
       "one two three four five six\nseven eight nine ten eleven\ntwelve thirteen fourteen...", 3},
      {"caf\xc3\xa9 \x01ok", "caf?? ?ok", 1},
  };
  std::string out;
  for (const WrapCase& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(wrap_bubble_text(c.text, out), c.lines);
    EXPECT_EQ(out, c.wrapped);
  }
}

TEST(WrapBubbleText, KeepsEveryLineWithinTheLimit) {
  std::string text;
  for (int i = 0; i < 40; ++i) text += std::string(static_cast<std::size_t>(i % 9 + 1), 'w') + " ";
  std::string out;
  EXPECT_EQ(wrap_bubble_text(text, out), kMaxBubbleLines);
  std::size_t start = 0, lines = 0;
  while (start <= out.size()) {
    const std::size_t nl = std::min(out.find('\n', start), out.size());
    EXPECT_LE(nl - start, kBubbleLineChars);
    ++lines;
    start = nl + 1;
  }
  EXPECT_EQ(lines, kMaxBubbleLines);
  EXPECT_EQ(out.substr(out.size() - 3), "...");
}

TEST_F(RendererTest, FortyAvatarsInTheClassroomAllLandOnScreenInTheOverview) {
  TestAvatar avatar = make_avatar();
  const std::vector<glm::mat4> seats = classroom_placements(40);
  const Camera cam = overview(SceneKind::classroom, 40);
  std::vector<AvatarDraw> all;
  for (const glm::mat4& p : seats) all.push_back(avatar.draw(p, {0.9f, 0.6f, 0.2f}));
  FrameDesc frame{.scene = SceneKind::classroom, .camera = cam, .avatars = all, .draw_name_tags = false};
  keep(render(frame), "classroom_40");
  // Each avatar drawn alone changes pixels inside its own box. The desks are laid
  // out from the avatar count, so the others stay in the list, moved far below the floor.
  std::vector<AvatarDraw> one = all;
  const glm::mat4 hidden = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -50.0f, 0.0f));
  for (AvatarDraw& a : one) a.placement = hidden;
  frame.avatars = one;
  const Image empty = render(frame);
  for (std::size_t i = 0; i < seats.size(); ++i) {
    const Rect box = project_box(cam, kW, kH, seats[i], avatar.gpu.rest_min(), avatar.gpu.rest_max());
    EXPECT_GE(box.x0, 0) << i;
    EXPECT_GE(box.y0, 0) << i;
    EXPECT_LE(box.x1, kW) << i;
    EXPECT_LE(box.y1, kH) << i;
    one[i].placement = seats[i];
    const Image alone = render(frame);
    one[i].placement = hidden;
    const test::DiffCount d = count_diff(empty, alone, box.grown(3));
    EXPECT_GT(d.inside, 40) << "avatar " << i << " is not visible";
    EXPECT_EQ(d.outside, 0) << "avatar " << i;
  }
}

TEST_F(RendererTest, ParticipantViewSeesTheOthersOnTheStage) {
  TestAvatar avatar = make_avatar();
  const std::vector<glm::mat4> seats = stage_placements(5);
  std::vector<AvatarDraw> all;
  for (const glm::mat4& p : seats) all.push_back(avatar.draw(p));
  const Camera cam = participant_view(seats[0]);
  FrameDesc frame{.scene = SceneKind::stage, .camera = cam, .avatars = all, .draw_name_tags = false};
  const Image with = render(frame);
  keep(with, "participant_view");
  // Same scenery (laid out for 5) with every avatar moved below the floor.
  std::vector<AvatarDraw> none = all;
  for (AvatarDraw& a : none) a.placement = glm::translate(glm::mat4(1.0f), glm::vec3(0, -50, 0));
  frame.avatars = none;
  const Image without = render(frame);
  // The two across the circle are in view (the neighbours at 72° may be outside a 60° lens).
  for (std::size_t i : {2u, 3u}) {
    const auto chest = to_pixels(cam, kW, kH, glm::vec3(seats[i] * glm::vec4(0, 1.1f, 0, 1)));
    ASSERT_TRUE(chest.has_value());
    ASSERT_TRUE(chest->x >= 0 && chest->x < kW && chest->y >= 0 && chest->y < kH) << i;
    EXPECT_TRUE(test::differs(without, with, static_cast<int>(chest->x), static_cast<int>(chest->y))) << i;
  }
}

TEST_F(RendererTest, ReportsAnAvatarWithAMismatchedPaletteAndDrawsTheRest) {
  TestAvatar avatar = make_avatar();
  const std::vector<glm::mat4> short_palette(2, glm::mat4(1.0f));
  AvatarDraw draws[] = {avatar.draw(glm::mat4(1.0f)), avatar.draw(glm::mat4(1.0f), {1, 1, 1}, "Broken"),
                        AvatarDraw{}};
  draws[1].palette = short_palette;
  const rhp::Status s = renderer_->draw(*ctx_, bare(front_camera(), draws));
  const Image drawn = ctx_->read_pixels();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message,
              HasSubstr("avatar 1 ('Broken') has 2 palette and 4 joint matrices for a figure of 4 joints"));
  EXPECT_THAT(s.error().message, HasSubstr("avatar 2 ('') has no figure"));
  const AvatarDraw good[] = {draws[0]};
  const Image expected = render(bare(front_camera(), good));
  EXPECT_EQ(count_diff(expected, drawn, Rect{0, 0, 0, 0}).outside, 0);
}

TEST_F(RendererTest, FailsClearlyWithoutTheFont) {
  rhp::Expected<Renderer> r = Renderer::create({.font_path = "/nonexistent/font.ttf"});
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("render: font /nonexistent/font.ttf: cannot be opened as a font"));
}

// The packs tools/packgen generates (assets/avatars/<name>/<name>.glb): each
// loads, uploads and draws inside its own bounding box. Skipped when absent, so
// the core tests never depend on generated files.
TEST_F(RendererTest, DrawsTheGeneratedAvatarPacksWhenPresent) {
  const char* names[] = {"human", "robot", "fish"};
  const std::vector<glm::mat4> seats = stage_placements(3);
  const Camera cam = overview(SceneKind::stage, 3);
  int drawn = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string path =
        std::string(RHP_SOURCE_DIR) + "/assets/avatars/" + names[i] + "/" + names[i] + ".glb";
    if (!std::filesystem::exists(path)) continue;
    rhp::Expected<rhp::figure::Figure> f = rhp::figure::load_figure(path);
    ASSERT_TRUE(f.ok()) << f.error().message;
    rhp::Expected<GpuFigure> g = GpuFigure::create(*f);
    ASSERT_TRUE(g.ok()) << g.error().message;
    std::vector<glm::mat4> models(f->joints().size()), palette(f->joints().size());
    rhp::figure::rest_joint_models(*f, models);
    rhp::figure::skinning_palette(*f, models, palette);
    const AvatarDraw draws[] = {AvatarDraw{&*g, palette, models, seats[i], {1, 1, 1}, names[i]}};
    FrameDesc frame = bare(cam, draws);
    const Image empty = render(bare(cam, {}));
    const Image with = render(frame);
    keep(with, names[i]);
    const Rect box = project_box(cam, kW, kH, seats[i], g->rest_min(), g->rest_max());
    const test::DiffCount d = count_diff(empty, with, box.grown(3));
    EXPECT_GT(d.inside, 100) << names[i];
    EXPECT_EQ(d.outside, 0) << names[i];
    ++drawn;
  }
  if (drawn == 0) GTEST_SKIP() << "no generated avatar packs under assets/avatars";
}

// A measurement, not a test (run with --gtest_also_run_disabled_tests): frames per
// second of the 40-avatar classroom at 1280x720, glFinish'ed.
TEST(RendererSpeed, DISABLED_ClassroomFortyAvatars) {
  // RHP_RENDER_BENCH_SAMPLES / RHP_RENDER_BENCH_OUTLINE (metres) vary the settings.
  const char* samples_env = std::getenv("RHP_RENDER_BENCH_SAMPLES");
  const char* outline_env = std::getenv("RHP_RENDER_BENCH_OUTLINE");
  rhp::Expected<Context> ctx =
      Context::create({.width = 1280,
                       .height = 720,
                       .samples = samples_env != nullptr ? std::atoi(samples_env) : kAutoSamples});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  RendererOptions options;
  if (outline_env != nullptr) options.outline_width = static_cast<float>(std::atof(outline_env));
  rhp::Expected<Renderer> renderer = Renderer::create(options);
  ASSERT_TRUE(renderer.ok()) << renderer.error().message;
  // The generated human when present (a real skinned mesh), else the box humanoid.
  TestAvatar avatar = make_avatar();
  const std::string human = std::string(RHP_SOURCE_DIR) + "/assets/avatars/human/human.glb";
  std::optional<rhp::figure::Figure> figure;
  std::optional<GpuFigure> gpu;
  std::vector<glm::mat4> models = avatar.models, palette = avatar.palette;
  const GpuFigure* drawn = &avatar.gpu;
  if (std::filesystem::exists(human)) {
    rhp::Expected<rhp::figure::Figure> f = rhp::figure::load_figure(human);
    ASSERT_TRUE(f.ok()) << f.error().message;
    figure.emplace(std::move(f.value()));
    rhp::Expected<GpuFigure> g = GpuFigure::create(*figure);
    ASSERT_TRUE(g.ok()) << g.error().message;
    gpu.emplace(std::move(g.value()));
    models.assign(figure->joints().size(), glm::mat4(1.0f));
    palette = models;
    rhp::figure::rest_joint_models(*figure, models);
    rhp::figure::skinning_palette(*figure, models, palette);
    drawn = &*gpu;
  }
  std::size_t triangles = 0;
  for (const GpuSubmesh& m : drawn->submeshes()) triangles += m.index_count / 3;
  const std::vector<glm::mat4> seats = classroom_placements(40);
  std::vector<AvatarDraw> all;
  for (std::size_t i = 0; i < seats.size(); ++i) {
    all.push_back(AvatarDraw{drawn, palette, models, seats[i], {0.9f, 0.6f, 0.2f}, "P" + std::to_string(i)});
  }
  FrameDesc frame{.scene = SceneKind::classroom,
                  .camera = overview(SceneKind::classroom, 40),
                  .avatars = all,
                  .screen_text = "Lesson 1\nPointing at people"};
  ASSERT_TRUE(renderer->draw(*ctx, frame).ok());
  finish();
  const int frames = 60;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    ASSERT_TRUE(renderer->draw(*ctx, frame).ok());
    finish();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (const char* dir = std::getenv("RHP_RENDER_TEST_PNG")) {
    ASSERT_TRUE(write_png(ctx->read_pixels(), std::string(dir) + "/classroom_speed.png").ok());
  }
  std::printf("%s, %d samples, 40 x %zu triangles, %zu joints: %.1f frames/s (%.2f ms/frame)\n",
              ctx->gl_renderer().c_str(), ctx->samples(), triangles, drawn->joint_count(), frames / s,
              1000.0 * s / frames);
}

}  // namespace
}  // namespace game::render
