#include "rhp/motion/motion_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "test_support.h"

namespace rhp::motion {
namespace {

using test::degrees_between;
using test::kSmallMotionText;
using test::replaced;
using test::rot_z;
using test::small_behavior;
using ::testing::HasSubstr;

Expected<MotionModel> from_text(const std::string& text) {
  return motion_model_from_text(text, "small.json", small_behavior());
}

std::string error_of(const std::string& text) {
  auto m = from_text(text);
  EXPECT_FALSE(m.ok());
  return m ? std::string() : m.error().message;
}

// The small model with the pointing outward replaced by `outward` (a JSON object).
std::string with_pointing_outward(const std::string& outward) {
  const std::string text = kSmallMotionText;
  const auto begin = text.find("\"outward\"", text.find("\"pointing\""));
  const auto end = text.find("\"homeward\"", begin);
  // The aim's elbow is the authored outward's; the replacement may not drive it.
  return replaced(text.substr(0, begin) + "\"outward\": " + outward + ",\n      " + text.substr(end),
                  "\"elbow\": \"rightLowerArm\", ", "");
}

const MotionClip& pointing_outward(const MotionModel& m) {
  return m.action(test::id_of(small_behavior(), "pointing")).outward;
}

TEST(MotionModel, SmallModelBuilds) {
  auto m = from_text(kSmallMotionText);
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->source(), "small.json");
  EXPECT_EQ(m->action_count(), small_behavior().actions().size());
  EXPECT_EQ(m->behavior_checksum(), small_behavior().checksum());
  EXPECT_EQ(m->find("walking"), small_behavior().find("walking"));
  EXPECT_FALSE(m->find("dancing").has_value());
  EXPECT_TRUE(m->action(*m->find("walking")).hold.has_value());
  EXPECT_FALSE(m->action(*m->find("pointing")).hold.has_value());
  EXPECT_EQ(m->action(*m->find("pointing")).aim.kind, Aim::Kind::point);
  EXPECT_EQ(m->action(*m->find("head_turn")).aim.kind, Aim::Kind::look);
  EXPECT_LT(degrees_between(m->neutral()[body::Bone::left_upper_arm], rot_z(-75.0f)), 1e-3f);
  EXPECT_EQ(m->neutral()[body::Bone::head], glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(MotionModel, ZeroKeysIsAnError) {
  EXPECT_EQ(error_of(with_pointing_outward(R"({"frames": 10, "keys": []})")),
            "small.json: /actions/pointing/outward/keys: a motion needs at least one key");
}

TEST(MotionModel, OneKeyIsConstant) {
  auto m = from_text(with_pointing_outward(
      R"({"frames": 10, "keys": [{"frame": 0, "bones": {"rightUpperArm": {"axis": [0, 0, 1], "deg": 30}}}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MotionClip& clip = pointing_outward(*m);
  const glm::quat key = clip.sample(body::Bone::right_upper_arm, 0.0f);
  EXPECT_LT(degrees_between(key, rot_z(30.0f)), 1e-4f);
  for (float u : {-1.0f, 0.0f, 3.5f, 9.0f, 20.0f})
    EXPECT_EQ(clip.sample(body::Bone::right_upper_arm, u), key) << u;
  EXPECT_TRUE(clip.channel(body::Bone::right_upper_arm)->constant);
}

TEST(MotionModel, TwoKeysInterpolateAlongTheWay) {
  auto m = from_text(with_pointing_outward(
      R"({"frames": 11, "keys": [{"frame": 0, "bones": {"rightUpperArm": [0, 0, 0, 1]}},
                                 {"frame": 10, "bones": {"rightUpperArm": {"axis": [0, 0, 1], "deg": 60}}}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MotionClip& clip = pointing_outward(*m);
  const struct {
    float u;
    float degrees;
  } table[] = {{-2.0f, 0.0f}, {0.0f, 0.0f},   {2.5f, 15.0f}, {5.0f, 30.0f},
               {7.0f, 42.0f}, {10.0f, 60.0f}, {14.0f, 60.0f}};
  for (const auto& row : table) {
    EXPECT_LT(degrees_between(clip.sample(body::Bone::right_upper_arm, row.u), rot_z(row.degrees)), 1e-3f)
        << row.u;
  }
  EXPECT_EQ(clip.sample(body::Bone::right_upper_arm, 0.0f), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(MotionModel, KeysAreReproducedExactlyAtTheirFrames) {
  auto m = from_text(with_pointing_outward(R"({"frames": 12, "keys": [
      {"frame": 0, "bones": {"rightUpperArm": {"euler_deg": [0, 0, 75]}}},
      {"frame": 3, "bones": {"rightUpperArm": {"euler_deg": [10, 40, 30]}}},
      {"frame": 7, "bones": {"rightUpperArm": {"euler_deg": [-20, 80, 5]}}},
      {"frame": 11, "bones": {"rightUpperArm": {"euler_deg": [0, 90, -10]}}}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MotionClip& clip = pointing_outward(*m);
  const BoneChannel* ch = clip.channel(body::Bone::right_upper_arm);
  ASSERT_NE(ch, nullptr);
  const auto keys = clip.keys(*ch);
  ASSERT_EQ(keys.size(), 4u);
  const glm::vec3 authored[] = {{0, 0, 75}, {10, 40, 30}, {-20, 80, 5}, {0, 90, -10}};
  const float frames[] = {0.0f, 3.0f, 7.0f, 11.0f};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(keys[k].frame, frames[k]);
    // Bit-exact at its own frame, and the authored rotation (up to sign and rounding).
    EXPECT_EQ(clip.sample(body::Bone::right_upper_arm, frames[k]), keys[k].segment.start) << k;
    EXPECT_LT(degrees_between(keys[k].segment.start, from_euler_degrees(authored[k])), 1e-3f) << k;
    // Consecutive keys on one hemisphere: the short way needs no flip at run time.
    if (k > 0) {
      EXPECT_GE(glm::dot(keys[k].segment.start, keys[k - 1].segment.start), 0.0f);
    }
  }
}

TEST(MotionModel, ConsecutiveKeysAreFlippedForTheShortWay) {
  // The second key is authored on the other hemisphere (-q is the same rotation).
  const glm::quat q = rot_z(40.0f);
  const std::string second = "[" + std::to_string(-q.x) + ", " + std::to_string(-q.y) + ", " +
                             std::to_string(-q.z) + ", " + std::to_string(-q.w) + "]";
  auto m = from_text(
      with_pointing_outward(R"({"frames": 5, "keys": [{"frame": 0, "bones": {"rightUpperArm": [0, 0, 0, 1]}},
      {"frame": 4, "bones": {"rightUpperArm": )" +
                            second + "}}]}"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const MotionClip& clip = pointing_outward(*m);
  const auto keys = clip.keys(*clip.channel(body::Bone::right_upper_arm));
  EXPECT_GT(keys[1].segment.start.w, 0.0f);
  EXPECT_LT(degrees_between(clip.sample(body::Bone::right_upper_arm, 2.0f), rot_z(20.0f)), 1e-3f);
}

TEST(MotionModel, QuaternionsAreNormalised) {
  auto m = from_text(with_pointing_outward(
      R"({"frames": 5, "keys": [{"frame": 0, "bones": {"rightUpperArm": [0, 0, 3, 4]}}]})"));
  ASSERT_TRUE(m.ok()) << m.error().message;
  const glm::quat q = pointing_outward(*m).sample(body::Bone::right_upper_arm, 0.0f);
  EXPECT_FLOAT_EQ(q.z, 0.6f);
  EXPECT_FLOAT_EQ(q.w, 0.8f);
  // Huge but finite components keep their direction.
  auto huge = from_text(with_pointing_outward(
      R"({"frames": 5, "keys": [{"frame": 0, "bones": {"rightUpperArm": [0, 1e300, 0, 1e300]}}]})"));
  ASSERT_TRUE(huge.ok()) << huge.error().message;
  const glm::quat h = pointing_outward(*huge).sample(body::Bone::right_upper_arm, 0.0f);
  EXPECT_FLOAT_EQ(h.y, std::sqrt(0.5f));
  EXPECT_FLOAT_EQ(h.w, std::sqrt(0.5f));
}

TEST(MotionModel, BonesLeftOutOfAKeyAreFilledAtBothEnds) {
  // The outward names rightUpperArm at frames 4 and 9 only: its channel gets
  // a key at 0 (the neutral posture, replaced at run time by the posture at hand).
  const MotionClip& clip = pointing_outward(test::small_motion());
  const auto arm = clip.keys(*clip.channel(body::Bone::right_upper_arm));
  ASSERT_EQ(arm.size(), 3u);
  EXPECT_EQ(arm[0].frame, 0.0f);
  EXPECT_EQ(arm[1].frame, 4.0f);
  EXPECT_EQ(arm[2].frame, 9.0f);
  EXPECT_EQ(arm[0].segment.start, test::small_motion().neutral()[body::Bone::right_upper_arm]);
  // rightLowerArm is named only in the last key.
  const auto lower = clip.keys(*clip.channel(body::Bone::right_lower_arm));
  ASSERT_EQ(lower.size(), 2u);
  EXPECT_EQ(lower[0].frame, 0.0f);
  EXPECT_EQ(lower[1].frame, 9.0f);
  // A bone named nowhere is not driven.
  EXPECT_EQ(clip.channel(body::Bone::right_hand), nullptr);
}

TEST(MotionModel, HomewardDrivesEveryBoneOfItsPartsBackToNeutral) {
  const MotionModel& m = test::small_motion();
  const ActionMotion& pointing = m.action(*m.find("pointing"));
  const body::PartMask parts{body::BodyPart::right_arm, body::BodyPart::right_hand};
  EXPECT_EQ(pointing.homeward.bones(), body::bones_of(parts));
  for (const BoneChannel& ch : pointing.homeward.channels()) {
    const auto keys = pointing.homeward.keys(ch);
    EXPECT_EQ(keys[keys.size() - 1].segment.start, m.neutral()[ch.bone]) << body::vrm_name(ch.bone);
    EXPECT_EQ(keys[keys.size() - 1].frame, 9.0f);
  }
}

TEST(MotionModel, MentalTimingIsIndexedLikeTheBehaviorModel) {
  const MotionModel& m = test::small_motion();
  ASSERT_EQ(m.mental_timing().size(), 2u);
  EXPECT_EQ(m.mental_timing()[0], (BezierOffset{-0.3f, 0.3f, -0.2f, 0.0f}));  // arousal
  EXPECT_EQ(m.mental_timing()[1], (BezierOffset{0.3f, -0.1f, 0.25f, 0.0f}));  // fatigue
  const MotionClip& wave = m.action(*m.find("wave")).outward;
  const std::array<Fixed, 2> excited = {Fixed::from_int(1), Fixed()};
  EXPECT_EQ(m.timing(wave, {}), Bezier::ease_in_out());
  EXPECT_EQ(m.timing(wave, excited), shifted(Bezier::ease_in_out(), m.mental_timing(), excited));
  EXPECT_NE(m.timing(wave, excited), Bezier::ease_in_out());
}

TEST(MotionModel, DefaultHumanoidLoadsForTheDefaultBehaviorModel) {
  const auto& behavior = test::default_behavior();
  auto m = load_motion_model(test::source_dir() + "/assets/motion/humanoid.json", behavior);
  ASSERT_TRUE(m.ok()) << m.error().message;
  ASSERT_EQ(m->action_count(), behavior.actions().size());
  for (const char* name :
       {"pointing", "hands_up", "raise_left_hand", "raise_right_hand", "head_turn", "walking", "folding_arms",
        "left_hand_to_waist", "right_hand_to_waist", "look_around"}) {
    const auto id = behavior.find(name);
    ASSERT_TRUE(id.has_value()) << name;
    const ActionMotion& a = m->action(*id);
    EXPECT_EQ(a.name, name);
    EXPECT_NE(a.outward.bones(), 0u) << name;
    EXPECT_EQ(a.homeward.bones(), body::bones_of(behavior.action(*id).parts)) << name;
  }
  EXPECT_TRUE(m->action(*behavior.find("walking")).hold.has_value());
  EXPECT_TRUE(m->action(*behavior.find("look_around")).hold.has_value());
  EXPECT_EQ(m->action(*behavior.find("pointing")).aim.kind, Aim::Kind::point);
  EXPECT_EQ(m->action(*behavior.find("head_turn")).aim.kind, Aim::Kind::look);
  // Standing, arms down: the upper arms turn about Z by -70..-80° (left) and +70..+80° (right).
  const glm::vec3 z(0.0f, 0.0f, 1.0f);
  const glm::quat left = m->neutral()[body::Bone::left_upper_arm];
  const glm::quat right = m->neutral()[body::Bone::right_upper_arm];
  const float left_deg = -degrees_between(glm::quat(1, 0, 0, 0), left);
  const float right_deg = degrees_between(glm::quat(1, 0, 0, 0), right);
  EXPECT_NEAR(glm::dot(glm::normalize(glm::vec3(left.x, left.y, left.z)), -z), 1.0f, 1e-3f);
  EXPECT_NEAR(glm::dot(glm::normalize(glm::vec3(right.x, right.y, right.z)), z), 1.0f, 1e-3f);
  EXPECT_GE(left_deg, -80.0f);
  EXPECT_LE(left_deg, -70.0f);
  EXPECT_GE(right_deg, 70.0f);
  EXPECT_LE(right_deg, 80.0f);
}

// --- bad model files: each message names the file, the place and the problem ---

TEST(MotionModelErrors, UnknownBone) {
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"rightMiddleProximal\"", "\"rightMidleProximal\"")),
            "small.json: /actions/pointing/outward/keys/2/bones/rightMidleProximal: unknown bone "
            "\"rightMidleProximal\" (VRM humanoid names, e.g. \"rightUpperArm\")");
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"leftUpperArm\": {\"euler_deg\": [0, 0, -75]}",
                              "\"leftUpperArmm\": {\"euler_deg\": [0, 0, -75]}")),
            "small.json: /neutral/leftUpperArmm: unknown bone \"leftUpperArmm\" (VRM humanoid names, e.g. "
            "\"rightUpperArm\")");
}

TEST(MotionModelErrors, DecreasingFrameNumbers) {
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText, "{\"frame\": 4, \"bones\": {\"rightUpperArm\"",
                        "{\"frame\": 9, \"bones\": {\"rightUpperArm\"")),
      "small.json: /actions/pointing/outward/keys/2/frame: frame 9 is not after the previous key's 9 (frames "
      "must increase strictly)");
  EXPECT_EQ(
      error_of(with_pointing_outward(
          R"({"frames": 10, "keys": [{"frame": 0}, {"frame": 6}, {"frame": 3}, {"frame": 9}]})")),
      "small.json: /actions/pointing/outward/keys/2/frame: frame 3 is not after the previous key's 6 (frames "
      "must increase strictly)");
}

TEST(MotionModelErrors, FramesMustSpanTheMotion) {
  EXPECT_EQ(error_of(with_pointing_outward(R"({"frames": 10, "keys": [{"frame": 1}, {"frame": 9}]})")),
            "small.json: /actions/pointing/outward/keys/0/frame: the first key is at frame 1; it must be at "
            "frame 0");
  EXPECT_EQ(error_of(with_pointing_outward(R"({"frames": 10, "keys": [{"frame": 0}, {"frame": 8}]})")),
            "small.json: /actions/pointing/outward/keys/1/frame: the last key is at frame 8; a 10-frame "
            "motion must "
            "end with a key at frame 9");
  EXPECT_EQ(
      error_of(with_pointing_outward(R"({"frames": 10, "keys": [{"frame": 0}, {"frame": 12}]})")),
      "small.json: /actions/pointing/outward/keys/1/frame: frame 12 is past the last frame 9 of a 10-frame "
      "motion");
  EXPECT_EQ(error_of(with_pointing_outward(R"({"frames": 1, "keys": [{"frame": 0}]})")),
            "small.json: /actions/pointing/outward/frames: frames 1 is outside 2..1800");
  EXPECT_EQ(error_of(with_pointing_outward(R"({"frames": 10.5, "keys": [{"frame": 0}]})")),
            "small.json: /actions/pointing/outward/frames: must be an integer");
}

TEST(MotionModelErrors, InfiniteOrZeroQuaternion) {
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText, "\"rightLowerArm\": {\"euler_deg\": [0, 10, 0]}",
                        "\"rightLowerArm\": [0, 0, 0, 0]")),
      "small.json: /actions/pointing/outward/keys/2/bones/rightLowerArm: quaternion is zero (or too short to "
      "normalise)");
  // JSON has no infinity: a number too large for a double is refused by the parser.
  EXPECT_THAT(error_of(replaced(kSmallMotionText, "\"rightLowerArm\": {\"euler_deg\": [0, 10, 0]}",
                                "\"rightLowerArm\": [0, 1e999, 0, 1]")),
              HasSubstr("small.json: number overflow parsing '1e999' (at byte "));
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"rightLowerArm\": {\"euler_deg\": [0, 10, 0]}",
                              "\"rightLowerArm\": {\"axis\": [0, 0, 0], \"deg\": 10}")),
            "small.json: /actions/pointing/outward/keys/2/bones/rightLowerArm/axis: axis must be finite and "
            "non-zero");
}

TEST(MotionModelErrors, NanQuaternionInRawData) {
  // JSON cannot spell NaN; a raw model made in code can.
  auto raw = parse_motion_model(kSmallMotionText, "small.json");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  raw->actions[0].outward.keys[1].bones[0].xyzw[2] = std::numeric_limits<double>::quiet_NaN();
  auto m = build(*raw, small_behavior());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(raw->actions[0].name, "folding_arms");  // actions come sorted by name
  EXPECT_THAT(m.error().message,
              HasSubstr("small.json: /actions/folding_arms/outward/keys/1/bones/leftLowerArm: "
                        "quaternion ["));
  EXPECT_THAT(m.error().message, HasSubstr("nan, "));
  EXPECT_THAT(m.error().message, HasSubstr("] is not finite"));
}

TEST(MotionModelErrors, ActionOfTheBehaviorModelWithoutAMotion) {
  auto raw = test::small_raw_behavior();
  raw.actions.push_back(test::raw_action("greet", {"left_arm"}, "hands_up"));
  auto behavior = behavior::build(raw);
  ASSERT_TRUE(behavior.ok()) << behavior.error().message;
  auto m = motion_model_from_text(kSmallMotionText, "small.json", *behavior);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, "small.json: action \"greet\" is in the behavior model but has no motion");
}

TEST(MotionModelErrors, MotionForAnActionTheBehaviorModelLacks) {
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"wave\": {", "\"waive\": {")),
            "small.json: /actions/waive: action \"waive\" is not in the behavior model \"small-behavior\"");
}

TEST(MotionModelErrors, BoneOutsideTheActionsParts) {
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText, "\"rightMiddleProximal\"", "\"leftMiddleProximal\"")),
      "small.json: /actions/pointing/outward/keys/2/bones/leftMiddleProximal: bone \"leftMiddleProximal\" "
      "(left_hand) is not in the parts of action \"pointing\" (right_arm, right_hand)");
}

TEST(MotionModelErrors, BadBezier) {
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText,
                        "\"frames\": 8, \"timing\": \"ease-in-out\", \"keys\": [\n        {\"frame\": 0},",
                        "\"frames\": 8, \"timing\": [1.5, 0, 0.5, 1], \"keys\": [\n        {\"frame\": 0},")),
      "small.json: /actions/wave/outward/timing: Bezier control x1 = 1.5 is outside 0..1 (f must be monotone "
      "from 0 to 1)");
  EXPECT_EQ(error_of(replaced(
                kSmallMotionText,
                "\"frames\": 8, \"timing\": \"ease-in-out\", \"keys\": [\n        {\"frame\": 0},",
                "\"frames\": 8, \"timing\": [0.2, -0.1, 0.5, 1], \"keys\": [\n        {\"frame\": 0},")),
            "small.json: /actions/wave/outward/timing: Bezier control y1 = -0.1 is outside 0..1 (f must be "
            "monotone "
            "from 0 to 1)");
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText,
                        "\"frames\": 8, \"timing\": \"ease-in-out\", \"keys\": [\n        {\"frame\": 0},",
                        "\"frames\": 8, \"timing\": \"bouncy\", \"keys\": [\n        {\"frame\": 0},")),
      "small.json: /actions/wave/outward/timing: unknown timing \"bouncy\" (linear, ease, ease-in, ease-out, "
      "ease-in-out, or [x1, y1, x2, y2])");
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText,
                        "\"frames\": 8, \"timing\": \"ease-in-out\", \"keys\": [\n        {\"frame\": 0},",
                        "\"frames\": 8, \"timing\": [0.2, 0.5, 1], \"keys\": [\n        {\"frame\": 0},")),
      "small.json: /actions/wave/outward/timing: must be an array of 4 numbers");
}

TEST(MotionModelErrors, BadFusionTiming) {
  EXPECT_EQ(
      error_of(
          replaced(kSmallMotionText, "\"version\": 1,", "\"version\": 1, \"fusion_timing\": [0, 0, 2, 1],")),
      "small.json: /fusion_timing: Bezier control x2 = 2 is outside 0..1 (f must be monotone from 0 to 1)");
  auto m = from_text(
      replaced(kSmallMotionText, "\"version\": 1,", "\"version\": 1, \"fusion_timing\": \"ease-in-out\","));
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->fusion_timing(), Bezier::ease_in_out());
  EXPECT_EQ(test::small_motion().fusion_timing(), Bezier::linear());  // the paper's f(i) = i/(M-1)
}

TEST(MotionModelErrors, HoldThatDoesNotLoop) {
  const std::string message = error_of(
      replaced(kSmallMotionText, "{\"frame\": 8, \"bones\": {\"leftUpperLeg\": {\"euler_deg\": [-20, 0, 0]}",
               "{\"frame\": 8, \"bones\": {\"leftUpperLeg\": {\"euler_deg\": [5, 0, 0]}"));
  EXPECT_THAT(message,
              HasSubstr("small.json: /actions/walking/hold: bone \"leftUpperLeg\" ends the hold loop 2"));
  EXPECT_THAT(message, HasSubstr(" degrees from where it starts (at most 2)"));
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText,
                        "{\"frame\": 0, \"bones\": {\"leftUpperLeg\": {\"euler_deg\": [-20, 0, 0]}, "
                        "\"rightUpperLeg\": {\"euler_deg\": [10, 0, 0]}}},\n        {\"frame\": 4",
                        "{\"frame\": 0, \"bones\": {\"leftUpperLeg\": {\"euler_deg\": [-20, 0, 0]}, "
                        "\"rightUpperLeg\": {\"euler_deg\": [10, 0, 0]}, \"leftFoot\": [0, 0, 0, 1]}},\n     "
                        "   {\"frame\": 4")),
      "small.json: /actions/walking/hold: the hold drives bone \"leftFoot\", which the outward does not");
}

TEST(MotionModelErrors, AimAtABoneTheOutwardDoesNotDrive) {
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"elbow\": \"rightLowerArm\"", "\"elbow\": \"rightHand\"")),
            "small.json: /actions/pointing/aim/point/elbow: bone \"rightHand\" is not driven by the outward "
            "motion");
}

TEST(MotionModelErrors, UnknownMentalParameter) {
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"fatigue\": [", "\"fatigued\": [")),
            "small.json: /mental_timing/fatigued: mental parameter \"fatigued\" is not in the behavior model "
            "\"small-behavior\"");
}

TEST(MotionModelErrors, SyntaxAndShape) {
  EXPECT_THAT(error_of("{\"format\": "),
              HasSubstr("small.json: parse error at line 1, column 12: syntax error while parsing value"));
  EXPECT_EQ(
      error_of(replaced(kSmallMotionText, "\"format\": \"rhp.motion\"", "\"format\": \"rhp.behavior\"")),
      "small.json: /format: unknown format \"rhp.behavior\" (expected \"rhp.motion\")");
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"version\": 1", "\"version\": 2")),
            "small.json: /version: unsupported version 2 (this build reads version 1)");
  EXPECT_EQ(error_of(replaced(kSmallMotionText, "\"aim\": {\"look\"", "\"aims\": {\"look\"")),
            "small.json: /actions/head_turn/aims: unknown key");
  EXPECT_EQ(error_of(replaced(kSmallMotionText,
                              "\"homeward\": {\"frames\": 6, \"timing\": \"ease-in-out\", "
                              "\"keys\": [{\"frame\": 0}, {\"frame\": 5}]},",
                              "")),
            "small.json: /actions/head_turn: missing \"homeward\"");
  EXPECT_EQ(error_of("[1, 2]"), "small.json: /: must be an object");
}

TEST(MotionModelErrors, MissingFile) {
  auto m = load_motion_model("/nonexistent/humanoid.json", small_behavior());
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message,
            "/nonexistent/humanoid.json: cannot open the file (does it exist and is it readable?)");
}

}  // namespace
}  // namespace rhp::motion
