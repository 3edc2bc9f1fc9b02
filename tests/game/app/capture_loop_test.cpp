// The camera rig's closed loop, on Mesa under Xvfb: the human avatar acts out
// the default script (point at P1, hands up, head turn to P4, point at P4,
// raise the right hand, point at P2), three virtual calibrated cameras draw
// it, and the rig plus the recognisers must give back the joints and the
// script's symbols — and nothing while the person stands idle.
#include "game/app/capture_loop.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "game/render/context.h"
#include "game/render/image.h"
#include "rhp/acquire/camera_rig.h"
#include "rhp/symbol/symbolizer.h"

namespace rhp::app {
namespace {

using body::Joint;

struct Rendered {
  std::vector<std::vector<std::vector<std::uint8_t>>> images;  // [frame][camera]
  std::vector<body::BodyFrame> truth;
  std::vector<acquire::CameraModel> cameras;
  std::vector<symbol::ViewTarget> view;
  std::vector<std::vector<std::uint8_t>> calibration_pose;  // [camera]
  std::vector<ScriptedGesture> script;
};

class CaptureLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    setenv("RHP_ASSETS", (std::string(RHP_SOURCE_DIR) + "/assets").c_str(), 0);
    game::render::ContextOptions co;
    co.width = 640;
    co.height = 480;
    auto context = game::render::Context::create(co);
    ASSERT_TRUE(context.ok()) << context.error().message;
    auto models = load_site_models();
    ASSERT_TRUE(models.ok()) << models.error().message;
    auto library = load_pack_library(models.value());
    ASSERT_TRUE(library.ok()) << library.error().message;
    CaptureLoopSpec spec;
    spec.script = default_capture_script();
    // 20 frames a second keeps the loop short; the recognisers go by timestamps.
    spec.fps = 20.0;
    {
      auto loop = CaptureLoop::create(spec, models.value(), library.value(), context.value());
      ASSERT_TRUE(loop.ok()) << loop.error().message;
      rendered_ = new Rendered();
      rendered_->cameras = loop.value()->cameras();
      rendered_->view = loop.value()->view_targets();
      rendered_->script = spec.script;
      const int n = loop.value()->frame_count();
      rendered_->images.resize(static_cast<std::size_t>(n));
      rendered_->truth.resize(static_cast<std::size_t>(n));
      for (int k = 0; k < n; ++k) {
        const Status st = loop.value()->render(k, rendered_->images[static_cast<std::size_t>(k)],
                                               rendered_->truth[static_cast<std::size_t>(k)]);
        ASSERT_TRUE(st.ok()) << st.error().message;
      }
      ASSERT_TRUE(loop.value()->render_pose(body::Pose::identity(), rendered_->calibration_pose).ok());
    }
  }
  static void TearDownTestSuite() {
    delete rendered_;
    rendered_ = nullptr;
  }

  static std::vector<acquire::ImageView> views(const std::vector<std::vector<std::uint8_t>>& images,
                                               int cameras) {
    std::vector<acquire::ImageView> v;
    for (int c = 0; c < cameras; ++c)
      v.push_back(acquire::ImageView{640, 480, 3, 640 * 3, images[static_cast<std::size_t>(c)]});
    return v;
  }

  // The rig over every frame with the first `cameras` cameras.
  static std::vector<body::BodyFrame> track(int cameras) {
    std::vector<acquire::CameraModel> cams(rendered_->cameras.begin(), rendered_->cameras.begin() + cameras);
    auto rig = acquire::CameraRig::create(cams);
    EXPECT_TRUE(rig.ok()) << rig.error().message;
    std::vector<body::BodyFrame> out(rendered_->truth.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
      const Status st =
          rig.value().process(views(rendered_->images[k], cameras), rendered_->truth[k].timestamp_us, out[k]);
      EXPECT_TRUE(st.ok()) << st.error().message;
    }
    return out;
  }

  static Rendered* rendered_;
};
Rendered* CaptureLoopTest::rendered_ = nullptr;

double percentile(std::vector<double> xs, double q) {
  std::sort(xs.begin(), xs.end());
  return xs.empty() ? 0.0 : xs[static_cast<std::size_t>(q * static_cast<double>(xs.size() - 1))];
}

TEST_F(CaptureLoopTest, TrackedJointsFollowTheFigure) {
  for (int cameras : {3, 2}) {
    const auto frames = track(cameras);
    std::vector<double> err;
    int missing = 0;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      for (Joint j : {Joint::head, Joint::torso, Joint::left_hand, Joint::right_hand, Joint::left_foot,
                      Joint::right_foot}) {
        if (frames[k][j].confidence <= 0.0f) {
          ++missing;
          continue;
        }
        err.push_back(glm::length(frames[k][j].position - rendered_->truth[k][j].position));
      }
    }
    // Per joint: mean error and mean offset (bias), for the log.
    for (int j = 0; j < body::kJointCount; ++j) {
      glm::dvec3 bias(0.0);
      double e = 0.0;
      int m = 0;
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const auto& got = frames[k].joints[static_cast<std::size_t>(j)];
        if (got.confidence <= 0.0f) continue;
        const glm::dvec3 d =
            glm::dvec3(got.position - rendered_->truth[k].joints[static_cast<std::size_t>(j)].position);
        bias += d;
        e += glm::length(d);
        ++m;
      }
      if (m > 0)
        std::cout << "  " << body::joint_name(static_cast<Joint>(j)) << ": mean " << e / m * 1e3
                  << " mm, bias (" << bias.x / m * 1e3 << ", " << bias.y / m * 1e3 << ", " << bias.z / m * 1e3
                  << ") mm\n";
    }
    {
      std::vector<double> facing_err;
      int facing_frames = 0;
      for (std::size_t k = 0; k < frames.size(); ++k) {
        if (frames[k].facing_confidence <= 0.0f) continue;
        ++facing_frames;
        // Yaw only: the rig does not estimate the head's pitch.
        const auto yaw = [](glm::vec3 f) { return glm::degrees(std::atan2(f.x, f.z)); };
        facing_err.push_back(std::abs(yaw(frames[k].facing) - yaw(rendered_->truth[k].facing)));
        if (k % 10 == 0 && std::getenv("RHP_CAPTURE_DEBUG_YAW"))
          std::cout << "    t " << static_cast<double>(k) / 20.0 << " yaw truth "
                    << yaw(rendered_->truth[k].facing) << " rig " << yaw(frames[k].facing) << "\n";
      }
      std::cout << "  facing: " << facing_frames << " of " << frames.size() << " frames, yaw error median "
                << percentile(facing_err, 0.5) << " deg, p95 " << percentile(facing_err, 0.95) << " deg\n";
    }
    if (std::getenv("RHP_CAPTURE_DEBUG_HAND")) {
      for (std::size_t k = 0; k < frames.size(); ++k) {
        const double e = glm::length(frames[k][Joint::right_hand].position -
                                     rendered_->truth[k][Joint::right_hand].position);
        if (e > 0.1)
          std::cout << "    right hand t " << static_cast<double>(k) / 20.0 << " error " << e << " conf "
                    << frames[k][Joint::right_hand].confidence << " got "
                    << frames[k][Joint::right_hand].position.x << ","
                    << frames[k][Joint::right_hand].position.y << ","
                    << frames[k][Joint::right_hand].position.z << " truth "
                    << rendered_->truth[k][Joint::right_hand].position.x << ","
                    << rendered_->truth[k][Joint::right_hand].position.y << ","
                    << rendered_->truth[k][Joint::right_hand].position.z << "\n";
      }
    }
    double sum = 0.0;
    for (double e : err) sum += e;
    const double mean = sum / static_cast<double>(err.size());
    std::cout << cameras << " cameras: joint error mean " << mean * 1e3 << " mm, p95 "
              << percentile(err, 0.95) * 1e3 << " mm, " << missing << " joint-frames missing of "
              << frames.size() * 6 << "\n";
    EXPECT_LT(mean, 0.06) << cameras << " cameras";
    EXPECT_LT(percentile(err, 0.95), 0.12) << cameras << " cameras";
    EXPECT_LT(missing, static_cast<int>(frames.size() * 6 / 20)) << cameras << " cameras";
  }
}

TEST_F(CaptureLoopTest, SymbolsFollowTheScriptAndNothingWhileIdle) {
  const auto frames = track(3);
  symbol::Symbolizer sym;
  ASSERT_TRUE(sym.set_view(rendered_->view).ok());
  std::vector<symbol::Recognized> edges;
  for (const auto& f : frames) sym.on_frame(f, edges);
  for (const auto& e : edges)
    std::cout << static_cast<double>(e.timestamp_us) * 1e-6 << " " << symbol::to_string(e.symbol) << "\n";

  auto expected_for = [](const ScriptedGesture& g) {
    if (g.action == "pointing") return symbol::Symbol::pointing_at(*g.target);
    if (g.action == "head_turn") return symbol::Symbol::head_turn_to(*g.target);
    if (g.action == "hands_up") return symbol::Symbol::hands_up();
    return symbol::Symbol::raise_hand(symbol::Side::right);
  };
  // Each gesture's symbol starts while it is performed.
  for (const ScriptedGesture& g : rendered_->script) {
    const symbol::Symbol want = expected_for(g);
    const bool found = std::any_of(edges.begin(), edges.end(), [&](const symbol::Recognized& r) {
      const double t = static_cast<double>(r.timestamp_us) * 1e-6;
      return r.symbol == want && t >= g.start_s && t <= g.end_s;
    });
    EXPECT_TRUE(found) << g.action << " at " << g.start_s << " s: no " << symbol::to_string(want);
  }
  // Every start lies within a gesture (its homeward takes up to a second), and
  // names that gesture's symbol: nothing while idle, no wrong target.
  for (const auto& r : edges) {
    if (r.symbol.edge != symbol::Edge::start) continue;
    const double t = static_cast<double>(r.timestamp_us) * 1e-6;
    const auto g =
        std::find_if(rendered_->script.begin(), rendered_->script.end(),
                     [&](const ScriptedGesture& s) { return t >= s.start_s && t <= s.end_s + 1.0; });
    ASSERT_NE(g, rendered_->script.end()) << symbol::to_string(r.symbol) << " at " << t << " s, while idle";
    EXPECT_EQ(r.symbol, expected_for(*g)) << "at " << t << " s during " << g->action;
  }
}

TEST_F(CaptureLoopTest, TheCalibrationPoseTeachesColoursAndHeight) {
  auto rig = acquire::CameraRig::create(rendered_->cameras, acquire::ColourModel::defaults(),
                                        acquire::BodyDimensions{1.5});
  ASSERT_TRUE(rig.ok());
  const Status st =
      rig.value().learn_from_calibration_pose(views(rendered_->calibration_pose, 3), glm::dvec3(0.0));
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_NEAR(rig.value().body().height_m, 1.7, 0.05);
  // The learned shirt range holds the pack's blue (H ≈ 109) and not the skin.
  const acquire::HsvRange shirt = rig.value().colours()[acquire::BlobClass::shirt];
  EXPECT_TRUE(shirt.contains(109, 186, 170));
  EXPECT_FALSE(shirt.contains(12, 88, 230));
}

TEST_F(CaptureLoopTest, AFrameOfTheWrongSizeIsRefusedByCamera) {
  auto rig = acquire::CameraRig::create(rendered_->cameras);
  ASSERT_TRUE(rig.ok());
  std::vector<std::uint8_t> small(320 * 240 * 3);
  std::vector<acquire::ImageView> v = views(rendered_->images[0], 3);
  v[1] = acquire::ImageView{320, 240, 3, 320 * 3, small};
  body::BodyFrame out;
  const Status st = rig.value().process(v, 0, out);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message,
              ::testing::HasSubstr("camera 1 (virtual1): a 320x240 frame from a 640x480 camera"));
}

}  // namespace
}  // namespace rhp::app

namespace rhp::app {
namespace {
// Debugging aid, off unless RHP_CAPTURE_DEBUG_FRAME is set: writes that frame
// of every camera as a PNG with the blobs (red), the truth (green) and the
// rig's joints (blue) projected on it.
TEST_F(CaptureLoopTest, DebugImages) {
  const char* env = std::getenv("RHP_CAPTURE_DEBUG_FRAME");
  if (!env) GTEST_SKIP() << "RHP_CAPTURE_DEBUG_FRAME not set";
  const int want = std::atoi(env);
  auto rig = acquire::CameraRig::create(rendered_->cameras);
  ASSERT_TRUE(rig.ok());
  body::BodyFrame out;
  for (int k = 0; k <= want; ++k)
    ASSERT_TRUE(rig.value()
                    .process(views(rendered_->images[static_cast<std::size_t>(k)], 3),
                             rendered_->truth[static_cast<std::size_t>(k)].timestamp_us, out)
                    .ok());
  for (int c = 0; c < 3; ++c) {
    game::render::Image img;
    img.width = 640;
    img.height = 480;
    img.rgba.resize(640 * 480 * 4);
    const auto& bgr = rendered_->images[static_cast<std::size_t>(want)][static_cast<std::size_t>(c)];
    for (int i = 0; i < 640 * 480; ++i) {
      img.rgba[static_cast<std::size_t>(i) * 4 + 0] = bgr[static_cast<std::size_t>(i) * 3 + 2];
      img.rgba[static_cast<std::size_t>(i) * 4 + 1] = bgr[static_cast<std::size_t>(i) * 3 + 1];
      img.rgba[static_cast<std::size_t>(i) * 4 + 2] = bgr[static_cast<std::size_t>(i) * 3 + 0];
      img.rgba[static_cast<std::size_t>(i) * 4 + 3] = 255;
    }
    auto dot = [&](glm::dvec2 p, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = static_cast<int>(p.x) + dx, y = static_cast<int>(p.y) + dy;
          if (x < 0 || y < 0 || x >= 640 || y >= 480) continue;
          auto* px = &img.rgba[static_cast<std::size_t>((y * 640 + x) * 4)];
          px[0] = r;
          px[1] = g;
          px[2] = b;
        }
    };
    const acquire::CameraBlobs& blobs = rig.value().last_blobs(c);
    for (int i = 0; i < blobs.classes[0].count; ++i)
      std::cout << "cam " << c << " skin blob " << i << " at "
                << blobs.classes[0].blobs[static_cast<std::size_t>(i)].centroid.x << ","
                << blobs.classes[0].blobs[static_cast<std::size_t>(i)].centroid.y << " features "
                << blobs.face_features[static_cast<std::size_t>(i)].x << ","
                << blobs.face_features[static_cast<std::size_t>(i)].y << " area "
                << blobs.face_feature_area[static_cast<std::size_t>(i)] << "\n";
    {
      const auto& t = rendered_->truth[static_cast<std::size_t>(want)];
      const glm::dvec3 head(t[Joint::head].position);
      const double yaw = std::atan2(t.facing.x, t.facing.z);
      for (double side : {1.0, -1.0}) {
        const glm::dvec3 e(side * 0.03, -0.02, 0.075);
        const glm::dvec3 at = head + glm::dvec3(e.x * std::cos(yaw) + e.z * std::sin(yaw), e.y,
                                                -e.x * std::sin(yaw) + e.z * std::cos(yaw));
        if (auto p = acquire::project(rendered_->cameras[static_cast<std::size_t>(c)], at))
          std::cout << "cam " << c << " eye " << side << " expected at " << p->x << "," << p->y << "\n";
      }
    }
    for (int cls = 0; cls < acquire::kBlobClassCount; ++cls)
      for (int i = 0; i < blobs.classes[static_cast<std::size_t>(cls)].count; ++i)
        dot(glm::dvec2(
                blobs.classes[static_cast<std::size_t>(cls)].blobs[static_cast<std::size_t>(i)].centroid),
            255, 0, 0);
    if (blobs.has_torso_core) dot(glm::dvec2(blobs.torso_core), 255, 0, 255);
    for (int j = 0; j < body::kJointCount; ++j) {
      if (auto p = acquire::project(rendered_->cameras[static_cast<std::size_t>(c)],
                                    glm::dvec3(rendered_->truth[static_cast<std::size_t>(want)]
                                                   .joints[static_cast<std::size_t>(j)]
                                                   .position)))
        dot(*p, 0, 255, 0);
      if (out.joints[static_cast<std::size_t>(j)].confidence > 0.0f)
        if (auto p = acquire::project(rendered_->cameras[static_cast<std::size_t>(c)],
                                      glm::dvec3(out.joints[static_cast<std::size_t>(j)].position)))
          dot(*p, 0, 0, 255);
    }
    ASSERT_TRUE(game::render::write_png(img, "/tmp/capture-debug-cam" + std::to_string(c) + ".png").ok());
  }
}
}  // namespace
}  // namespace rhp::app
