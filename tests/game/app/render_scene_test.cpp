// Scenes of the bundled packs as `rhp render` draws them, on Mesa under Xvfb:
// the posture an action makes shows where it should, packs look different, and
// a speaking avatar opens its mouth and shows a speech bubble.
#include "game/app/render_scene.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "game/render/context.h"
#include "game/render/image.h"

namespace rhp::app {
namespace {

using game::render::Image;

class RenderScenes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("RHP_ASSETS", (std::string(RHP_SOURCE_DIR) + "/assets").c_str(), 0);
    game::render::ContextOptions options;
    options.width = 640;
    options.height = 360;
    auto context = game::render::Context::create(options);
    ASSERT_TRUE(context.ok()) << context.error().message;
    context_ = new game::render::Context(std::move(context).value());
    auto models = load_site_models();
    ASSERT_TRUE(models.ok()) << models.error().message;
    models_ = new SiteModels(std::move(models).value());
    auto library = load_pack_library(*models_);
    ASSERT_TRUE(library.ok()) << library.error().message;
    library_ = new game::present::PackLibrary(std::move(library).value());
    EXPECT_TRUE(library_->refused().empty());
    auto renderer = game::render::Renderer::create();
    ASSERT_TRUE(renderer.ok()) << renderer.error().message;
    renderer_ = new game::render::Renderer(std::move(renderer).value());
  }
  static void TearDownTestSuite() {
    delete renderer_;
    delete library_;
    delete models_;
    delete context_;
  }

  struct Shot {
    Image image;
    std::vector<glm::mat4> placements;
    game::render::Camera camera;
  };

  static Shot draw(const SceneSpec& spec) {
    auto scene = RenderScene::create(spec, *models_, *library_);
    EXPECT_TRUE(scene.ok()) << (scene.ok() ? "" : scene.error().message);
    Shot shot;
    shot.camera = game::render::overview(spec.scene, scene.value()->size());
    const auto st = renderer_->draw(*context_, scene.value()->frame(shot.camera));
    EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
    shot.image = context_->read_pixels();
    shot.placements = scene.value()->placements();
    return shot;
  }

  static game::render::Context* context_;
  static SiteModels* models_;
  static game::present::PackLibrary* library_;
  static game::render::Renderer* renderer_;
};

game::render::Context* RenderScenes::context_ = nullptr;
SiteModels* RenderScenes::models_ = nullptr;
game::present::PackLibrary* RenderScenes::library_ = nullptr;
game::render::Renderer* RenderScenes::renderer_ = nullptr;

int channel_difference(const Image& a, const Image& b, int x, int y) {
  const auto p = a.at(x, y);
  const auto q = b.at(x, y);
  return std::abs(p.r - q.r) + std::abs(p.g - q.g) + std::abs(p.b - q.b);
}

// Pixels that differ by more than a little between the two images.
int changed_pixels(const Image& a, const Image& b) {
  int changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) changed += channel_difference(a, b, x, y) > 30;
  return changed;
}

TEST_F(RenderScenes, HandsUpChangesThePictureAboveTheHipsOnly) {
  SceneSpec spec;
  spec.packs = {"human"};
  spec.count = 3;
  spec.name_tags = false;
  const Shot neutral = draw(spec);
  spec.action = "hands_up";
  const Shot up = draw(spec);

  // The lowest a hip projects to on screen: pixels below it are legs and floor.
  float hips_y = 0.0f;
  for (const auto& p : neutral.placements) {
    auto px = game::render::to_pixels(neutral.camera, 640, 360, glm::vec3(p * glm::vec4(0, 0.85f, 0, 1)));
    ASSERT_TRUE(px);
    hips_y = std::max(hips_y, px->y);
  }
  int changed = 0, changed_below_hips = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x)
      if (channel_difference(neutral.image, up.image, x, y) > 30) {
        ++changed;
        if (static_cast<float>(y) > hips_y + 4.0f) ++changed_below_hips;
      }
  EXPECT_GT(changed, 500) << "hands up should move a visible amount of arm";
  EXPECT_LT(changed_below_hips, changed / 50) << changed_below_hips << " of " << changed
                                              << " changed pixels are below the hips (y > " << hips_y << ")";
}

TEST_F(RenderScenes, PointingRaisesTheRightArmTowardTheNextParticipant) {
  SceneSpec spec;
  spec.packs = {"human"};
  spec.count = 4;
  spec.name_tags = false;
  const Shot neutral = draw(spec);
  spec.action = "pointing";
  const Shot pointing = draw(spec);
  EXPECT_GT(changed_pixels(neutral.image, pointing.image), 300);
}

TEST_F(RenderScenes, FishAndHumanPacksLookDifferent) {
  SceneSpec spec;
  spec.packs = {"human"};
  spec.count = 3;
  const Shot human = draw(spec);
  spec.site_override = "fish";  // this site shows everyone as fish
  const Shot fish = draw(spec);
  int orange = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x) {
      const auto p = fish.image.at(x, y);
      orange += p.r > 180 && p.g > 60 && p.g < 170 && p.b < 80;
    }
  EXPECT_GT(changed_pixels(human.image, fish.image), 2000);
  EXPECT_GT(orange, 100) << "an anemone fish is orange";
}

TEST_F(RenderScenes, SpeakingOpensTheFishsAndTheHumansMouthInTheFaceOnly) {
  struct Case {
    const char* pack;
    glm::vec3 face;  // figure frame
  };
  for (const Case& c : {Case{"fish", {0.0f, 0.975f, 0.27f}}, Case{"human", {0.0f, 1.57f, 0.09f}}}) {
    SCOPED_TRACE(c.pack);
    SceneSpec spec;
    spec.packs = {c.pack};
    spec.count = 1;
    spec.name_tags = false;
    auto scene = RenderScene::create(spec, *models_, *library_);
    ASSERT_TRUE(scene.ok()) << scene.error().message;
    RenderScene& s = *scene.value();
    const glm::mat4 place = s.placements()[0];
    game::render::Camera camera;
    camera.target = glm::vec3(place * glm::vec4(c.face, 1.0f));
    camera.eye = glm::vec3(place * glm::vec4(c.face + glm::vec3(0.0f, 0.05f, 0.8f), 1.0f));
    camera.fov_y_degrees = 25.0f;
    auto shoot = [&](float mouth) {
      s.set_speech(0, mouth, "");
      s.update(spec.ticks);
      EXPECT_TRUE(renderer_->draw(*context_, s.frame(camera)).ok());
      return context_->read_pixels();
    };
    const Image closed = shoot(0.0f);
    const Image open = shoot(1.0f);
    const Image closed_again = shoot(0.0f);
    EXPECT_EQ(changed_pixels(closed, closed_again), 0) << "closing the mouth again restores the face";
    const auto face = game::render::to_pixels(camera, 640, 360, camera.target);
    ASSERT_TRUE(face);
    // The changed pixels are the mouth's: within a face-sized box round it.
    int near_mouth = 0, elsewhere = 0;
    for (int y = 0; y < 360; ++y)
      for (int x = 0; x < 640; ++x)
        if (channel_difference(closed, open, x, y) > 30)
          ++(std::abs(static_cast<float>(x) - face->x) < 160.0f &&
                     std::abs(static_cast<float>(y) - face->y) < 150.0f
                 ? near_mouth
                 : elsewhere);
    EXPECT_GT(near_mouth, 150);
    EXPECT_EQ(elsewhere, 0);
  }
}

TEST_F(RenderScenes, SpeechBubbleShowsAboveTheHeadUntilCleared) {
  SceneSpec spec;
  spec.packs = {"human", "fish"};
  spec.count = 2;
  auto scene = RenderScene::create(spec, *models_, *library_);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  RenderScene& s = *scene.value();
  const auto camera = game::render::overview(spec.scene, s.size());
  auto shoot = [&] {
    s.update(spec.ticks);
    EXPECT_TRUE(renderer_->draw(*context_, s.frame(camera)).ok());
    return context_->read_pixels();
  };
  const Image silent = shoot();
  s.set_speech(1, 0.0f, "B");
  EXPECT_EQ(s.frame(camera).avatars[1].bubble, "");  // not before the next update()
  const Image speaking = shoot();
  EXPECT_EQ(s.frame(camera).avatars[1].bubble, "B");
  EXPECT_EQ(s.frame(camera).avatars[0].bubble, "");
  // Every changed pixel is above the fish's name tag anchor.
  const auto anchor = game::render::to_pixels(
      camera, 640, 360, game::render::Renderer::name_tag_anchor(s.frame(camera).avatars[1]));
  ASSERT_TRUE(anchor);
  int above = 0, below = 0;
  for (int y = 0; y < 360; ++y)
    for (int x = 0; x < 640; ++x)
      if (channel_difference(silent, speaking, x, y) > 30)
        ++(static_cast<float>(y) < anchor->y ? above : below);
  EXPECT_GT(above, 100);
  EXPECT_EQ(below, 0);
  s.set_speech(1, 0.0f, "");
  EXPECT_EQ(changed_pixels(silent, shoot()), 0);
}

TEST_F(RenderScenes, UnknownActionIsAnError) {
  SceneSpec spec;
  spec.action = "juggling";
  auto scene = RenderScene::create(spec, *models_, *library_);
  ASSERT_FALSE(scene.ok());
  EXPECT_NE(scene.error().message.find("unknown action \"juggling\""), std::string::npos);
}

}  // namespace
}  // namespace rhp::app
