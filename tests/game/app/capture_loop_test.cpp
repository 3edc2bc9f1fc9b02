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
#include <memory>
#include <optional>

#include "game/render/context.h"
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
  std::vector<ScriptedGesture> script;
};

// What a loop needs to draw: an offscreen context of the cameras' size, the
// site's models and packs, and the loop itself (destroyed first).
struct LoopWorld {
  std::optional<game::render::Context> context;
  std::optional<SiteModels> models;
  std::optional<game::present::PackLibrary> library;
  std::unique_ptr<CaptureLoop> loop;
};

void open_loop(double fps, LoopWorld& w) {
  setenv("RHP_ASSETS", (std::string(RHP_SOURCE_DIR) + "/assets").c_str(), 0);
  game::render::ContextOptions co;
  co.width = 640;
  co.height = 480;
  auto context = game::render::Context::create(co);
  ASSERT_TRUE(context.ok()) << context.error().message;
  w.context.emplace(std::move(context).value());
  auto models = load_site_models();
  ASSERT_TRUE(models.ok()) << models.error().message;
  w.models.emplace(std::move(models).value());
  auto library = load_pack_library(*w.models);
  ASSERT_TRUE(library.ok()) << library.error().message;
  w.library.emplace(std::move(library).value());
  CaptureLoopSpec spec;
  spec.script = default_capture_script();
  spec.fps = fps;
  auto loop = CaptureLoop::create(spec, *w.models, *w.library, *w.context);
  ASSERT_TRUE(loop.ok()) << loop.error().message;
  w.loop = std::move(loop).value();
}

class CaptureLoopTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // 20 frames a second keeps the loop short; the recognisers go by timestamps.
    LoopWorld w;
    open_loop(20.0, w);
    if (!w.loop) return;
    rendered_ = new Rendered();
    rendered_->cameras = w.loop->cameras();
    rendered_->view = w.loop->view_targets();
    rendered_->script = w.loop->spec().script;
    const int n = w.loop->frame_count();
    rendered_->images.resize(static_cast<std::size_t>(n));
    rendered_->truth.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const Status st = w.loop->render(k, rendered_->images[static_cast<std::size_t>(k)],
                                       rendered_->truth[static_cast<std::size_t>(k)]);
      ASSERT_TRUE(st.ok()) << st.error().message;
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

// One test for the joints and the symbols: every case of this fixture renders
// the whole loop again (CTest runs each in its own process).
TEST_F(CaptureLoopTest, JointsFollowTheFigureAndSymbolsTheScript) {
  // Bounds on the tracked points' error (metres) and the solved elbows' and
  // knees' mean. One camera places what it sees on its ray by the body's
  // constraints (head size, standing under the head, feet on the floor, hands
  // within reach), so its bounds are looser.
  struct Bounds {
    int cameras;
    double mean, p95, solved_mean;
  };
  for (const Bounds& b :
       {Bounds{3, 0.04, 0.11, 0.06}, Bounds{2, 0.04, 0.11, 0.06}, Bounds{1, 0.07, 0.25, 0.10}}) {
    const int cameras = b.cameras;
    const auto frames = track(cameras);
    std::vector<double> err;
    double solved_sum = 0.0;
    int solved_count = 0;
    int missing = 0;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      for (Joint j : {Joint::left_elbow, Joint::right_elbow, Joint::left_knee, Joint::right_knee}) {
        if (frames[k][j].confidence <= 0.0f) continue;
        solved_sum += glm::length(frames[k][j].position - rendered_->truth[k][j].position);
        ++solved_count;
      }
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
    EXPECT_LT(mean, b.mean) << cameras << " cameras";
    EXPECT_LT(percentile(err, 0.95), b.p95) << cameras << " cameras";
    ASSERT_GT(solved_count, 0) << cameras << " cameras";
    EXPECT_LT(solved_sum / solved_count, b.solved_mean) << cameras << " cameras: elbows and knees";
    EXPECT_LT(missing, static_cast<int>(frames.size() * 6 / 20)) << cameras << " cameras";
  }

  // The symbols, from the three cameras' frames.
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

// The rig's cameras and the T-pose drawn by them, without the script's frames.
class CalibrationPoseTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    LoopWorld w;
    open_loop(20.0, w);
    if (!w.loop) return;
    cameras_ = new std::vector<acquire::CameraModel>(w.loop->cameras());
    pose_ = new std::vector<std::vector<std::uint8_t>>();
    ASSERT_TRUE(w.loop->render_pose(body::Pose::identity(), *pose_).ok());
  }
  static void TearDownTestSuite() {
    delete cameras_;
    delete pose_;
  }
  static std::vector<acquire::ImageView> views(const std::vector<std::vector<std::uint8_t>>& images) {
    std::vector<acquire::ImageView> v;
    for (const auto& img : images) v.push_back(acquire::ImageView{640, 480, 3, 640 * 3, img});
    return v;
  }
  static std::vector<acquire::CameraModel>* cameras_;
  static std::vector<std::vector<std::uint8_t>>* pose_;
};
std::vector<acquire::CameraModel>* CalibrationPoseTest::cameras_ = nullptr;
std::vector<std::vector<std::uint8_t>>* CalibrationPoseTest::pose_ = nullptr;

TEST_F(CalibrationPoseTest, TeachesColoursAndHeight) {
  auto rig =
      acquire::CameraRig::create(*cameras_, acquire::ColourModel::defaults(), acquire::BodyDimensions{1.5});
  ASSERT_TRUE(rig.ok());
  const Status st = rig.value().learn_from_calibration_pose(views(*pose_), glm::dvec3(0.0));
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_NEAR(rig.value().body().height_m, 1.7, 0.05);
  // The learned shirt range holds the pack's blue (H ≈ 109) and not the skin.
  const acquire::HsvRange shirt = rig.value().colours()[acquire::BlobClass::shirt];
  EXPECT_TRUE(shirt.contains(109, 186, 170));
  EXPECT_FALSE(shirt.contains(12, 88, 230));
}

TEST_F(CalibrationPoseTest, AFrameOfTheWrongSizeIsRefusedByCamera) {
  auto rig = acquire::CameraRig::create(*cameras_);
  ASSERT_TRUE(rig.ok());
  std::vector<std::uint8_t> small(320 * 240 * 3);
  std::vector<acquire::ImageView> v = views(*pose_);
  v[1] = acquire::ImageView{320, 240, 3, 320 * 3, small};
  body::BodyFrame out;
  const Status st = rig.value().process(v, 0, out);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message,
              ::testing::HasSubstr("camera 1 (virtual1): a 320x240 frame from a 640x480 camera"));
}

}  // namespace
}  // namespace rhp::app
