// The presenter's mouth: the jaw bone opens by the voice's openness times the
// pack's "mouth": {"jaw_open_degrees"}, on the bundled fish, human and robot.
#include "game/present/avatar_presenter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../../rhp/figure/test_support.h"
#include "game/present/avatar_pack.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/motion/motion_model.h"

namespace game::present {
namespace {

using ::testing::HasSubstr;

class BundledPacks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string assets = std::string(RHP_SOURCE_DIR) + "/assets";
    auto behavior = rhp::behavior::load_behavior_model(assets + "/behavior/default.json");
    ASSERT_TRUE(behavior.ok()) << behavior.error().message;
    behavior_ = std::make_unique<rhp::behavior::BehaviorModel>(std::move(behavior).value());
    auto motion = rhp::motion::load_motion_model(assets + "/motion/humanoid.json", *behavior_);
    ASSERT_TRUE(motion.ok()) << motion.error().message;
    humanoid_ = std::make_shared<const rhp::motion::MotionModel>(std::move(motion).value());
  }
  static void TearDownTestSuite() {
    humanoid_.reset();
    behavior_.reset();
  }

  static PackReport check(const std::string& name) {
    return check_pack(std::string(RHP_SOURCE_DIR) + "/assets/avatars/" + name,
                      PackContext{behavior_.get(), humanoid_});
  }

  static std::unique_ptr<rhp::behavior::BehaviorModel> behavior_;
  static std::shared_ptr<const rhp::motion::MotionModel> humanoid_;
};

std::unique_ptr<rhp::behavior::BehaviorModel> BundledPacks::behavior_;
std::shared_ptr<const rhp::motion::MotionModel> BundledPacks::humanoid_;

// The jaw's rotation relative to its parent (the head), in model axes.
glm::quat jaw_in_head(const AvatarPresenter& p, std::int32_t jaw, std::int32_t head) {
  const glm::mat4& j = p.joint_models()[static_cast<std::size_t>(jaw)];
  const glm::mat4& h = p.joint_models()[static_cast<std::size_t>(head)];
  return glm::quat_cast(glm::mat3(glm::inverse(h) * j));
}

TEST_F(BundledPacks, FishJawOpensByOpennessTimesItsTwentyFiveDegrees) {
  PackReport report = check("fish");
  ASSERT_TRUE(report.pack);
  EXPECT_EQ(report.pack->manifest.jaw_open_degrees, 25.0f);
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok()) << presenter.error().message;
  AvatarPresenter& p = presenter.value();
  const std::int32_t jaw = report.pack->figure->find_joint("jaw");
  const std::int32_t head = report.pack->figure->find_joint("head");
  ASSERT_GE(jaw, 0);
  ASSERT_GE(head, 0);
  for (const float openness : {0.0f, 0.5f, 1.0f}) {
    SCOPED_TRACE(openness);
    p.set_mouth_open(openness);
    p.update(0.0);
    const float degrees = 25.0f * openness;
    const glm::quat expected = glm::angleAxis(glm::radians(degrees), glm::vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(p.jaw_open_rotation(), expected);
    const glm::quat q = jaw_in_head(p, jaw, head);
    const float sign = q.w < 0.0f ? -1.0f : 1.0f;  // q and -q are one rotation
    EXPECT_NEAR(sign * q.w, std::cos(glm::radians(degrees) / 2.0f), 1e-5f);
    EXPECT_NEAR(sign * q.x, std::sin(glm::radians(degrees) / 2.0f), 1e-5f);
    EXPECT_NEAR(q.y, 0.0f, 1e-5f);
    EXPECT_NEAR(q.z, 0.0f, 1e-5f);
  }
  // Open, the lip ahead of the hinge (+Z in the jaw's frame) has gone down.
  const glm::mat4& open = p.joint_models()[static_cast<std::size_t>(jaw)];
  const glm::vec3 lip = glm::vec3(open * glm::vec4(0.0f, 0.0f, 0.02f, 1.0f));
  EXPECT_LT(lip.y, open[3].y - 0.005f);
}

TEST_F(BundledPacks, MouthOpennessIsClampedAndNanIsClosed) {
  PackReport report = check("fish");
  ASSERT_TRUE(report.pack);
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok());
  AvatarPresenter& p = presenter.value();
  p.set_mouth_open(3.0f);
  EXPECT_EQ(p.mouth_open(), 1.0f);
  EXPECT_EQ(p.jaw_open_rotation(), glm::angleAxis(glm::radians(25.0f), glm::vec3(1.0f, 0.0f, 0.0f)));
  p.set_mouth_open(-0.5f);
  EXPECT_EQ(p.mouth_open(), 0.0f);
  p.set_mouth_open(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(p.mouth_open(), 0.0f);
  EXPECT_EQ(p.jaw_open_rotation(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST_F(BundledPacks, TheMouthDoesNotLeakIntoThePose) {
  PackReport report = check("fish");
  ASSERT_TRUE(report.pack);
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok());
  AvatarPresenter& p = presenter.value();
  p.set_mouth_open(1.0f);
  p.update(0.0);
  EXPECT_EQ(p.pose()[rhp::body::Bone::jaw], glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  // Posing from pose() again opens the jaw once, not twice.
  const std::int32_t jaw = report.pack->figure->find_joint("jaw");
  const std::int32_t head = report.pack->figure->find_joint("head");
  const glm::quat once = jaw_in_head(p, jaw, head);
  p.set_pose(p.pose());
  const glm::quat again = jaw_in_head(p, jaw, head);
  EXPECT_NEAR(glm::dot(once, again) * glm::dot(once, again), 1.0f, 1e-6f);
}

TEST_F(BundledPacks, HumanHasAJawThatOpensByTheDefaultTwentyDegrees) {
  PackReport report = check("human");
  ASSERT_TRUE(report.pack);
  EXPECT_EQ(report.pack->manifest.jaw_open_degrees, kDefaultJawOpenDegrees);
  const std::int32_t jaw = report.pack->map[rhp::body::Bone::jaw];
  ASSERT_NE(jaw, rhp::figure::kNone);
  const std::int32_t head = report.pack->figure->find_joint("head");
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok());
  AvatarPresenter& p = presenter.value();
  p.set_mouth_open(1.0f);
  p.update(0.0);
  const glm::quat q = jaw_in_head(p, jaw, head);
  EXPECT_NEAR(glm::angle(q), glm::radians(20.0f), 1e-4f);
  const glm::vec3 axis = glm::axis(q);
  EXPECT_NEAR(std::abs(axis.x), 1.0f, 1e-4f);
}

TEST_F(BundledPacks, RobotWithoutAJawKeepsStillAndSaysSo) {
  PackReport report = check("robot");
  ASSERT_TRUE(report.pack);
  bool noted = false;
  for (const auto& note : report.notes) noted = noted || note.find("no jaw bone mapped") != std::string::npos;
  EXPECT_TRUE(noted);
  auto presenter = AvatarPresenter::create(*report.pack);
  ASSERT_TRUE(presenter.ok());
  AvatarPresenter& p = presenter.value();
  p.update(0.0);
  const std::vector<glm::mat4> closed(p.joint_models().begin(), p.joint_models().end());
  p.set_mouth_open(1.0f);
  p.update(0.0);
  for (std::size_t j = 0; j < closed.size(); ++j) EXPECT_EQ(p.joint_models()[j], closed[j]) << j;
}

std::string manifest_with(const std::string& mouth) {
  return R"({"format": "rhp.avatar", "version": 1, "name": "fishy", "figure": "f.glb", "licence": "CC0-1.0",
             "display_colour": "#ff8000", "mouth": )" +
         mouth + "}";
}

std::string all_problems(const std::string& mouth) {
  PackManifest m;
  std::string s;
  for (const auto& p : parse_manifest(manifest_with(mouth), "packs/fishy/avatar.json", m)) s += p + "\n";
  return s;
}

TEST(MouthManifest, ReadsJawOpenDegreesAndDefaultsWithoutIt) {
  PackManifest m;
  EXPECT_TRUE(parse_manifest(manifest_with(R"({"jaw_open_degrees": 12.5})"), "a.json", m).empty());
  EXPECT_EQ(m.jaw_open_degrees, 12.5f);
  EXPECT_TRUE(parse_manifest(manifest_with("{}"), "a.json", m).empty());
  EXPECT_EQ(m.jaw_open_degrees, kDefaultJawOpenDegrees);
}

TEST(MouthManifest, RefusesBadValuesNamingThePackAndField) {
  EXPECT_THAT(all_problems(R"({"jaw_open_degrees": 90})"),
              HasSubstr("packs/fishy/avatar.json: /mouth/jaw_open_degrees: must be a number from 0 to 60 "
                        "(degrees the jaw opens at full voice), not 90"));
  EXPECT_THAT(all_problems(R"({"jaw_open_degrees": -1})"),
              HasSubstr("/mouth/jaw_open_degrees: must be a number"));
  EXPECT_THAT(all_problems(R"({"jaw_open_degrees": "wide"})"),
              HasSubstr("packs/fishy/avatar.json: /mouth/jaw_open_degrees: must be a number"));
  EXPECT_THAT(all_problems(R"({"jaw_degrees": 10})"), HasSubstr("packs/fishy/avatar.json: /mouth"));
  EXPECT_THAT(all_problems(R"({"jaw_degrees": 10})"), HasSubstr("jaw_degrees"));
  EXPECT_THAT(all_problems("25"), HasSubstr("packs/fishy/avatar.json: /mouth: must be an object"));
}

TEST(MouthBlendShape, AVrmAaMorphTargetIsNotedAsNotDriven) {
  namespace fs = std::filesystem;
  rhp::figure::test::GltfDoc d = rhp::figure::test::skinned_figure();
  d.json["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}, {{"POSITION", 0}}};
  d.json["meshes"][0]["extras"] = {{"targetNames", {"blink", "aa"}}};
  const std::vector<std::uint8_t> glb = d.glb();
  const fs::path dir = fs::temp_directory_path() / ("rhp_mouth_morph_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "avatar.json") << R"({"format": "rhp.avatar", "version": 1, "name": "talker",
      "figure": "f.glb", "bones": {"hips": "hips", "head": "head"}, "licence": "CC0-1.0",
      "display_colour": "#ff8000"})";
  std::ofstream(dir / "f.glb", std::ios::binary)
      .write(reinterpret_cast<const char*>(glb.data()), static_cast<std::streamsize>(glb.size()));
  const PackReport report = check_pack(dir.string(), {});
  fs::remove_all(dir);
  std::string notes;
  for (const auto& n : report.notes) notes += n + "\n";
  EXPECT_THAT(notes, HasSubstr("avatar.json: mesh \"skin_mesh\" has \"aa\", a mouth-open blend shape"));
  EXPECT_THAT(notes, HasSubstr("it is not driven (no morph rendering), the jaw bone is"));
  EXPECT_THAT(notes, HasSubstr("avatar.json: no jaw bone mapped: the mouth does not move when speaking"));
}

}  // namespace
}  // namespace game::present
