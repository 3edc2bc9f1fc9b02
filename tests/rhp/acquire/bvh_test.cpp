// Tests for BVH replay (rhp/acquire/bvh.h): forward kinematics against
// hand-computed poses, channel order, unit inference, name mapping, facing,
// replay on a fake clock, and bad input named by line and frame.
#define GLM_ENABLE_EXPERIMENTAL
#include "rhp/acquire/bvh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace {

using rhp::acquire::BvhClip;
using rhp::acquire::BvhOptions;
using rhp::acquire::BvhSource;
using rhp::body::Joint;
using ::testing::HasSubstr;

std::string data_path(const std::string& name) {
  const char* dir = std::getenv("RHP_SOURCE_DIR");
  return std::string(dir != nullptr ? dir : RHP_SOURCE_DIR) + "/tests/data/bvh/" + name;
}

BvhClip load(const std::string& name, const BvhOptions& options = {}) {
  auto clip = rhp::acquire::load_bvh(data_path(name), options);
  EXPECT_TRUE(clip.ok()) << (clip.ok() ? "" : clip.error().message);
  return std::move(clip).value();
}

rhp::Expected<BvhClip> from_text(const std::string& text, const BvhOptions& options = {}) {
  auto raw = rhp::acquire::parse_bvh(text, "walk.bvh");
  if (!raw) return raw.error();
  return BvhClip::build(*raw, options);
}

// The message of a text that must be refused (by the parser or the builder).
std::string refusal(const std::string& text, const BvhOptions& options = {}) {
  auto clip = from_text(text, options);
  if (clip.ok()) return "(it was accepted)";
  return clip.error().message;
}

void expect_near(const glm::vec3& got, const glm::vec3& want, float tolerance, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, tolerance) << what;
  EXPECT_NEAR(got.y, want.y, tolerance) << what;
  EXPECT_NEAR(got.z, want.z, tolerance) << what;
}

std::vector<glm::vec3> positions(const BvhClip& clip, int frame) {
  std::vector<glm::vec3> out(static_cast<std::size_t>(clip.joint_count()));
  clip.joint_positions(frame, out);
  return out;
}

std::string mapped_name(const BvhClip& clip, Joint j) {
  const auto m = clip.mapped(j);
  return m ? clip.joint_names()[static_cast<std::size_t>(*m)] : "(none)";
}

// A small valid file: root with position channels, one joint, an end site.
// Height 1.8 (metres). Line numbers matter to the bad-input table.
const std::string kBase =
    "HIERARCHY\n"                                   // 1
    "ROOT Hips\n"                                   // 2
    "{\n"                                           // 3
    "  OFFSET 0 0 0\n"                              // 4
    "  CHANNELS 3 Xposition Yposition Zposition\n"  // 5
    "  JOINT LeftArm\n"                             // 6
    "  {\n"                                         // 7
    "    OFFSET 0 1.7 0\n"                          // 8
    "    End Site\n"                                // 9
    "    {\n"                                       // 10
    "      OFFSET 0 0.1 0\n"                        // 11
    "    }\n"                                       // 12
    "  }\n"                                         // 13
    "}\n"                                           // 14
    "MOTION\n"                                      // 15
    "Frames: 2\n"                                   // 16
    "Frame Time: 0.1\n"                             // 17
    "0 0 0\n"                                       // 18
    "1 2 3\n";                                      // 19

std::string with(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "test text lacks " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(BvhClip, ForwardKinematicsGivesTheHandComputedPositions) {
  const BvhClip clip = load("chain.bvh");
  ASSERT_EQ(clip.joint_count(), 4);
  EXPECT_EQ(clip.joint_names()[3], "Tip/End Site");
  EXPECT_EQ(clip.frame_count(), 2);
  EXPECT_DOUBLE_EQ(clip.frame_time_s(), 0.1);

  const auto rest = positions(clip, 0);
  expect_near(rest[0], {0, 0, 0}, 1e-5f, "root at rest");
  expect_near(rest[1], {0, 1, 0}, 1e-5f, "mid at rest");
  expect_near(rest[2], {0, 1.5f, 0}, 1e-5f, "tip at rest");
  expect_near(rest[3], {0.2f, 1.5f, 0}, 1e-5f, "end at rest");

  // Frame 1: root at (1, 0, 2) turned Z 90; Mid X 90; Tip Y 90.
  // Rz90 (x,y,z) → (−y,x,z); Rx90 → (x,−z,y); Ry90 → (z,y,−x).
  const auto posed = positions(clip, 1);
  expect_near(posed[0], {1, 0, 2}, 1e-5f, "root");
  expect_near(posed[1], {0, 0, 2}, 1e-5f, "mid = root + Rz(0,1,0)");
  expect_near(posed[2], {0, 0, 2.5f}, 1e-5f, "tip = mid + Rz Rx (0,0.5,0)");
  expect_near(posed[3], {-0.2f, 0, 2.5f}, 1e-5f, "end = tip + Rz Rx Ry (0.2,0,0)");
}

// The same motion written with three rotation orders must pose the same way.
TEST(BvhClip, ChannelOrdersComposeInTheOrderListed) {
  const glm::quat root_q = glm::normalize(glm::angleAxis(0.7f, glm::normalize(glm::vec3(0.3f, 1.0f, -0.4f))));
  const glm::quat child_q =
      glm::normalize(glm::angleAxis(-1.1f, glm::normalize(glm::vec3(1.0f, -0.2f, 0.5f))));
  const glm::vec3 root_pos(0.1f, 0.9f, -0.3f);
  const glm::vec3 child_offset(0.0f, 1.0f, 0.0f);
  const glm::vec3 end_offset(0.3f, 0.0f, 0.2f);
  const glm::vec3 want_child = root_pos + root_q * child_offset;
  const glm::vec3 want_end = want_child + root_q * child_q * end_offset;

  struct Order {
    const char* axes;
    void (*extract)(const glm::mat4&, float&, float&, float&);
    glm::mat4 (*compose)(float, float, float);
  };
  const Order orders[] = {
      {"ZXY", [](const glm::mat4& m, float& a, float& b, float& c) { glm::extractEulerAngleZXY(m, a, b, c); },
       [](float a, float b, float c) { return glm::eulerAngleZXY(a, b, c); }},
      {"XYZ", [](const glm::mat4& m, float& a, float& b, float& c) { glm::extractEulerAngleXYZ(m, a, b, c); },
       [](float a, float b, float c) { return glm::eulerAngleXYZ(a, b, c); }},
      {"YXZ", [](const glm::mat4& m, float& a, float& b, float& c) { glm::extractEulerAngleYXZ(m, a, b, c); },
       [](float a, float b, float c) { return glm::eulerAngleYXZ(a, b, c); }},
  };
  for (const Order& o : orders) {
    const std::string axes = o.axes;
    std::string channels;
    for (char a : axes) channels += std::string(" ") + a + "rotation";
    auto angles = [&](const glm::quat& q) {
      float a = 0, b = 0, c = 0;
      o.extract(glm::mat4_cast(q), a, b, c);
      // The extracted angles must rebuild the rotation, or the test itself is wrong.
      const glm::mat4 back = o.compose(a, b, c);
      const glm::mat4 want = glm::mat4_cast(q);
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[i][k], want[i][k], 1e-5f) << axes;
      std::ostringstream s;
      s.precision(9);
      s << glm::degrees(a) << ' ' << glm::degrees(b) << ' ' << glm::degrees(c);
      return s.str();
    };
    std::ostringstream text;
    text.precision(9);
    text << "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition" << channels
         << "\n JOINT Child\n {\n  OFFSET " << child_offset.x << ' ' << child_offset.y << ' '
         << child_offset.z << "\n  CHANNELS 3" << channels << "\n  End Site\n  {\n   OFFSET " << end_offset.x
         << ' ' << end_offset.y << ' ' << end_offset.z
         << "\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n"
         << root_pos.x << ' ' << root_pos.y << ' ' << root_pos.z << ' ' << angles(root_q) << ' '
         << angles(child_q) << '\n';
    auto clip = from_text(text.str(), {.unit_scale = 1.0f});
    ASSERT_TRUE(clip.ok()) << axes << ": " << clip.error().message;
    const auto p = positions(*clip, 0);
    expect_near(p[0], root_pos, 1e-4f, axes + " root");
    expect_near(p[1], want_child, 1e-4f, axes + " child");
    expect_near(p[2], want_end, 1e-4f, axes + " end site");
  }
}

TEST(BvhClip, PositionChannelsMoveAnyJoint) {
  // A child's position channels add to its offset before its rotation applies.
  const std::string text =
      with(with(kBase, "    OFFSET 0 1.7 0\n",
                "    OFFSET 0 1.7 0\n    CHANNELS 4 Xposition Zposition Yrotation Yposition\n"),
           "0 0 0\n1 2 3\n", "0 0 0 0 0 0 0\n1 2 3 0.5 -1 90 0.25\n");
  auto clip = from_text(text);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  const auto p = positions(*clip, 1);
  expect_near(p[0], {1, 2, 3}, 1e-5f, "root");
  expect_near(p[1], {1.5f, 3.95f, 2}, 1e-5f, "root + (0.5, 1.7 + 0.25, -1)");
  expect_near(p[2], {1.5f, 4.05f, 2}, 1e-5f, "end site: Ry90 leaves (0, 0.1, 0) alone");
}

TEST(BvhClipDeathTest, MisuseHitsTheAssert) {
  const BvhClip clip = load("chain.bvh");
  std::vector<glm::vec3> too_small(2);
  EXPECT_DEATH(clip.joint_positions(0, too_small), "out must hold joint_count\\(\\) positions");
  EXPECT_DEATH((void)clip.body_frame(2), "BvhClip: frame out of range");
}

TEST(BvhUnits, EachHeightBandGivesItsUnit) {
  struct Case {
    float height;
    float scale;
  };
  const Case cases[] = {
      {1.0f, 1.0f},       {1.7f, 1.0f},       {2.5f, 1.0f},     {10.0f, 0.056444f},
      {28.0f, 0.056444f}, {35.0f, 0.056444f}, {40.0f, 0.0254f}, {66.0f, 0.0254f},
      {100.0f, 0.01f},    {170.0f, 0.01f},    {250.0f, 0.01f},
  };
  for (const Case& c : cases) {
    auto scale = rhp::acquire::infer_bvh_unit_scale(c.height, "walk.bvh");
    ASSERT_TRUE(scale.ok()) << c.height << ": " << scale.error().message;
    EXPECT_FLOAT_EQ(*scale, c.scale) << c.height;
  }
}

TEST(BvhUnits, HeightsOutsideEveryBandAreRefused) {
  for (float h : {0.0f, 0.5f, 3.0f, 5.0f, 37.0f, 300.0f}) {
    auto scale = rhp::acquire::infer_bvh_unit_scale(h, "walk.bvh");
    ASSERT_FALSE(scale.ok()) << h;
    EXPECT_THAT(scale.error().message, HasSubstr("walk.bvh: cannot tell the units")) << h;
    EXPECT_THAT(scale.error().message, HasSubstr("--unit-scale")) << h;
  }
  // Through build(): a 5-unit skeleton is refused unless told its scale.
  const std::string small = with(kBase, "OFFSET 0 1.7 0", "OFFSET 0 4.9 0");
  EXPECT_THAT(refusal(small), HasSubstr("rest pose height of 5 file units"));
  auto told = from_text(small, {.unit_scale = 0.2f});
  ASSERT_TRUE(told.ok()) << told.error().message;
  expect_near(positions(*told, 0)[2], {0, 1.0f, 0}, 1e-5f, "5 units × 0.2");
}

TEST(BvhUnits, FilesInEachUnitAreInferred) {
  EXPECT_FLOAT_EQ(load("chain.bvh").unit_scale(), 1.0f);
  EXPECT_FLOAT_EQ(load("cmu_cgspeed.bvh").unit_scale(), 0.056444f);
  EXPECT_FLOAT_EQ(load("biped_inches.bvh").unit_scale(), 0.0254f);
  EXPECT_FLOAT_EQ(load("mixamo_cm.bvh").unit_scale(), 0.01f);
  // The three are one skeleton in three units: the left hand lands in one place.
  for (const char* name : {"cmu_cgspeed.bvh", "biped_inches.bvh", "mixamo_cm.bvh"}) {
    const rhp::body::BodyFrame f = load(name).body_frame(0);
    expect_near(f[Joint::left_hand].position, {0.67f, 1.32f, 0.0f}, 1e-4f, name);
  }
}

TEST(BvhUnits, AnExplicitScaleOverridesInference) {
  const BvhClip clip = load("chain.bvh", {.unit_scale = 0.5f});
  EXPECT_FLOAT_EQ(clip.unit_scale(), 0.5f);
  const auto p = positions(clip, 1);
  expect_near(p[0], {0.5f, 0, 1}, 1e-5f, "root position channels are scaled");
  expect_near(p[3], {-0.1f, 0, 1.25f}, 1e-5f, "end site");
  EXPECT_THAT(refusal(kBase, {.unit_scale = -1.0f}), HasSubstr("walk.bvh: unit scale -1"));
}

TEST(BvhMapping, CmuNames) {
  const BvhClip clip = load("cmu_cgspeed.bvh");
  EXPECT_EQ(mapped_name(clip, Joint::head), "Head");
  EXPECT_EQ(mapped_name(clip, Joint::torso), "Spine1");
  EXPECT_EQ(mapped_name(clip, Joint::left_hand), "LeftHand");
  EXPECT_EQ(mapped_name(clip, Joint::right_hand), "RightHand");
  EXPECT_EQ(mapped_name(clip, Joint::left_elbow), "LeftForeArm");
  EXPECT_EQ(mapped_name(clip, Joint::right_elbow), "RightForeArm");
  EXPECT_EQ(mapped_name(clip, Joint::left_knee), "LeftLeg");
  EXPECT_EQ(mapped_name(clip, Joint::right_knee), "RightLeg");
  EXPECT_EQ(mapped_name(clip, Joint::left_foot), "LeftFoot");
  EXPECT_EQ(mapped_name(clip, Joint::right_foot), "RightFoot");
  EXPECT_TRUE(clip.unmapped().empty());
}

TEST(BvhMapping, MixamoNames) {
  const BvhClip clip = load("mixamo_cm.bvh");
  EXPECT_EQ(mapped_name(clip, Joint::head), "mixamorig:Head");
  EXPECT_EQ(mapped_name(clip, Joint::torso), "mixamorig:Spine1");
  EXPECT_EQ(mapped_name(clip, Joint::left_hand), "mixamorig:LeftHand");
  EXPECT_EQ(mapped_name(clip, Joint::right_elbow), "mixamorig:RightForeArm");
  EXPECT_EQ(mapped_name(clip, Joint::left_knee), "mixamorig:LeftLeg");
  EXPECT_EQ(mapped_name(clip, Joint::right_foot), "mixamorig:RightFoot");
  EXPECT_TRUE(clip.unmapped().empty());
}

TEST(BvhMapping, BipedNames) {
  const BvhClip clip = load("biped_inches.bvh");
  EXPECT_EQ(mapped_name(clip, Joint::head), "Bip01 Head");
  EXPECT_EQ(mapped_name(clip, Joint::torso), "Bip01 Spine1");
  EXPECT_EQ(mapped_name(clip, Joint::left_hand), "Bip01 L Hand");
  EXPECT_EQ(mapped_name(clip, Joint::right_hand), "Bip01 R Hand");
  EXPECT_EQ(mapped_name(clip, Joint::left_elbow), "Bip01 L Forearm");
  EXPECT_EQ(mapped_name(clip, Joint::right_knee), "Bip01 R Calf");
  EXPECT_EQ(mapped_name(clip, Joint::left_foot), "Bip01 L Foot");
  EXPECT_TRUE(clip.unmapped().empty());
}

TEST(BvhMapping, OtherSpellingsAndTheFirstCandidateWins) {
  // l_wrist and r_wrist map; Chest beats Spine for the torso even when Spine comes first.
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
      " JOINT Spine\n {\n  OFFSET 0 1 0\n  JOINT Chest\n  {\n   OFFSET 0 0.5 0\n"
      "   JOINT l_wrist\n   {\n    OFFSET 0.5 0 0\n    End Site\n    {\n     OFFSET 0 0.2 0\n    }\n   }\n"
      "   JOINT R_Hand\n   {\n    OFFSET -0.5 0 0\n   }\n  }\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.5\n0 0 "
      "0\n";
  auto clip = from_text(text);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_EQ(mapped_name(*clip, Joint::torso), "Chest");
  EXPECT_EQ(mapped_name(*clip, Joint::left_hand), "l_wrist");
  EXPECT_EQ(mapped_name(*clip, Joint::right_hand), "R_Hand");
}

TEST(BvhMapping, ExporterPrefixesAreStripped) {
  for (const std::string prefix :
       {"mixamorig:", "mixamorig_", "Bip01 ", "Bip001 ", "Character1_", "Armature|"}) {
    const std::string text = with(with(kBase, "ROOT Hips", "ROOT " + prefix + "hips"), "JOINT LeftArm",
                                  "JOINT " + prefix + "LEFTHAND");
    auto clip = from_text(text);
    ASSERT_TRUE(clip.ok()) << prefix << ": " << clip.error().message;
    EXPECT_EQ(mapped_name(*clip, Joint::torso), prefix + "hips") << prefix;
    EXPECT_EQ(mapped_name(*clip, Joint::left_hand), prefix + "LEFTHAND") << prefix;
  }
}

TEST(BvhMapping, MissingJointsAreReportedAndHaveNoConfidence) {
  const BvhClip clip = load("chain.bvh");
  const std::vector<Joint> all = {Joint::head,       Joint::torso,       Joint::left_hand, Joint::right_hand,
                                  Joint::left_elbow, Joint::right_elbow, Joint::left_knee, Joint::right_knee,
                                  Joint::left_foot,  Joint::right_foot};
  EXPECT_EQ(clip.unmapped(), all);
  EXPECT_FALSE(clip.mapped(Joint::head).has_value());
  const rhp::body::BodyFrame f = clip.body_frame(1);
  for (const auto& j : f.joints) EXPECT_EQ(j.confidence, 0.0f);
  EXPECT_EQ(f.facing_confidence, 0.0f);
}

TEST(BvhClip, BodyFrameHasPositionsConfidenceAndTimestamp) {
  const BvhClip clip = load("mixamo_cm.bvh");
  const rhp::body::BodyFrame f = clip.body_frame(2);
  EXPECT_EQ(f.timestamp_us, 66667);  // 2 × 0.0333333 s
  for (const auto& j : f.joints) EXPECT_EQ(j.confidence, 1.0f);
  // Frame 2 moves the hips 10 cm along +X; the feet stand 95 cm below them.
  expect_near(f[Joint::left_foot].position, {0.19f, 0.07f, 0.0f}, 1e-5f, "left foot");
  expect_near(f[Joint::right_foot].position, {0.01f, 0.07f, 0.0f}, 1e-5f, "right foot");
  expect_near(f[Joint::torso].position, {0.10f, 1.05f, 0.0f}, 1e-5f, "torso (Spine1)");
  expect_near(f[Joint::left_elbow].position, {0.53f, 1.32f, 0.0f}, 1e-5f, "left elbow");
}

TEST(BvhClip, FacingFollowsTheHeadTurn) {
  const BvhClip clip = load("cmu_cgspeed.bvh");
  const auto rest = clip.body_frame(0);
  EXPECT_EQ(rest.facing_confidence, 1.0f);
  expect_near(rest.facing, {0, 0, 1}, 1e-5f, "at rest the face points +Z");
  // Head Y +90: +Z turns to +X, the person's left; −90 to their right.
  expect_near(clip.body_frame(1).facing, {1, 0, 0}, 1e-5f, "head Y +90");
  expect_near(clip.body_frame(2).facing, {-1, 0, 0}, 1e-5f, "head Y -90");
}

TEST(BvhParse, ToleratesCrlfTabsAndABraceOnTheNameLine) {
  std::string text;
  for (char c :
       with(with(kBase, "  JOINT LeftArm\n  {\n", "\tJOINT LeftArm {\n"), "1 2 3\n", "1\t2   3\n\n")) {
    if (c == '\n')
      text += "\r\n";
    else
      text += c;
  }
  auto clip = from_text(text);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_EQ(clip->joint_names()[1], "LeftArm");
  expect_near(positions(*clip, 1)[1], {1, 3.7f, 3}, 1e-5f, "frame 1");
}

TEST(BvhParse, BadInputNamesTheLineOrFrame) {
  std::string many_joints = "HIERARCHY\nROOT J0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n";
  for (int i = 1; i <= 256; ++i) many_joints += "JOINT J" + std::to_string(i) + "\n{\nOFFSET 0 0.01 0\n";
  struct Case {
    const char* what;
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"missing brace", with(kBase, "  JOINT LeftArm\n  {\n", "  JOINT LeftArm\n"),
       "walk.bvh:7: expected '{' after JOINT LeftArm, got 'OFFSET'"},
      {"bad channel name", with(kBase, "Yposition", "Yrot"),
       "walk.bvh:5: unknown channel 'Yrot' in ROOT Hips"},
      {"too many channels", with(kBase, "CHANNELS 3", "CHANNELS 7"),
       "walk.bvh:5: CHANNELS 7 in ROOT Hips: a joint has 0 to 6 channels"},
      {"zero frame time", with(kBase, "Frame Time: 0.1", "Frame Time: 0"),
       "walk.bvh:17: Frame Time: 0 s is not in (0, 1]"},
      {"negative frame time", with(kBase, "Frame Time: 0.1", "Frame Time: -0.04"),
       "walk.bvh:17: Frame Time: -0.04 s is not in (0, 1]"},
      {"too long frame time", with(kBase, "Frame Time: 0.1", "Frame Time: 2"),
       "walk.bvh:17: Frame Time: 2 s"},
      {"fewer frames than said", with(kBase, "Frames: 2", "Frames: 3"),
       "walk.bvh:19: the file ends after 2 of 3 frames (truncated?)"},
      {"more frames than said", with(kBase, "Frames: 2", "Frames: 1"),
       "walk.bvh:19: more frames than the 1 that 'Frames:' says"},
      {"too few values", with(kBase, "1 2 3\n", "1 2\n"), "walk.bvh:19: frame 1 has 2 values, expected 3"},
      {"too many values", with(kBase, "0 0 0\n1 2 3", "0 0 0 0\n1 2 3"),
       "walk.bvh:18: frame 0 has more than 3 values"},
      {"truncated in the hierarchy", kBase.substr(0, kBase.find("    End Site")),
       "walk.bvh:9: the file ends inside JOINT LeftArm (missing '}')"},
      {"truncated before motion", kBase.substr(0, kBase.find("MOTION")), "the file ends before MOTION"},
      {"NaN value", with(kBase, "1 2 3\n", "1 nan 3\n"),
       "walk.bvh:19: frame 1: value 2 'nan' is not a finite number"},
      {"not a number", with(kBase, "1 2 3\n", "1 2 x3\n"),
       "walk.bvh:19: frame 1: value 3 'x3' is not a number"},
      {"NaN offset", with(kBase, "OFFSET 0 1.7 0", "OFFSET 0 nan 0"),
       "walk.bvh:8: expected 3 finite numbers after OFFSET in JOINT LeftArm, got 'nan'"},
      {"joint cap", many_joints, "walk.bvh:"},
      {"empty file", "", "walk.bvh:1: the file is empty, expected HIERARCHY"},
      {"only whitespace", " \r\n\t\n", "walk.bvh:3: the file is empty, expected HIERARCHY"},
      {"two roots", with(kBase, "MOTION\n", "ROOT Other\n{\nOFFSET 0 0 0\n}\nMOTION\n"),
       "walk.bvh:15: a second ROOT: only one skeleton per file is supported"},
      {"lower-case keyword", with(kBase, "OFFSET 0 1.7 0", "offset 0 1.7 0"),
       "walk.bvh:8: unexpected 'offset' in JOINT LeftArm"},
      {"channels in an end site",
       with(kBase, "      OFFSET 0 0.1 0\n", "      OFFSET 0 0.1 0\n CHANNELS 1 Xrotation\n"),
       "walk.bvh:12: an End Site has no CHANNELS (End Site of LeftArm)"},
      {"no OFFSET", with(kBase, "    OFFSET 0 1.7 0\n", ""), "walk.bvh:12: JOINT LeftArm has no OFFSET"},
      {"frame count too large", with(kBase, "Frames: 2", "Frames: 1000001"),
       "walk.bvh:16: Frames: 1000001 is outside 0..1000000"},
      {"missing Frame Time", with(kBase, "Frame Time: 0.1\n", ""), "walk.bvh:17: expected 'Frame Time:'"},
      {"no frames", with(with(kBase, "Frames: 2", "Frames: 0"), "0 0 0\n1 2 3\n", ""),
       "walk.bvh: the clip has no frames"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(refusal(c.text), HasSubstr(c.message)) << c.what;
  }
  EXPECT_THAT(refusal(many_joints), HasSubstr("more than 256 joints (End Sites included)"));
  EXPECT_THAT(refusal(many_joints), HasSubstr("walk.bvh:" + std::to_string(5 + 3 * 255 + 1) + ":"));
}

TEST(BvhBuild, RefusesRawDataThatBreaksTheShape) {
  auto raw = rhp::acquire::parse_bvh(kBase, "walk.bvh");
  ASSERT_TRUE(raw.ok()) << raw.error().message;
  {
    auto bad = *raw;
    bad.values.pop_back();
    EXPECT_THAT(BvhClip::build(bad).error().message,
                HasSubstr("walk.bvh: 5 values for 2 frames of 3 channels (expected 6)"));
  }
  {
    auto bad = *raw;
    bad.joints[1].parent = 1;
    EXPECT_THAT(BvhClip::build(bad).error().message,
                HasSubstr("walk.bvh:6: joint LeftArm: parent 1 is not an earlier joint"));
  }
  {
    auto bad = *raw;
    bad.joints[1].channels.assign(7, rhp::acquire::BvhChannel::x_rotation);
    EXPECT_THAT(BvhClip::build(bad).error().message,
                HasSubstr("walk.bvh:6: joint LeftArm: 7 channels, at most 6"));
  }
  {
    auto bad = *raw;
    bad.values[4] = std::nanf("");
    EXPECT_THAT(BvhClip::build(bad).error().message,
                HasSubstr("walk.bvh: frame 1 holds a value that is not finite"));
  }
  {
    auto bad = *raw;
    bad.frame_time_s = 0;
    EXPECT_THAT(BvhClip::build(bad).error().message, HasSubstr("walk.bvh: frame time 0 s is not in (0, 1]"));
  }
  {
    auto bad = *raw;
    bad.joints.clear();
    EXPECT_THAT(BvhClip::build(bad).error().message, HasSubstr("walk.bvh: the skeleton has no joints"));
  }
}

TEST(LoadBvh, AMissingFileNamesThePath) {
  auto clip = rhp::acquire::load_bvh(data_path("no_such_file.bvh"));
  ASSERT_FALSE(clip.ok());
  EXPECT_THAT(clip.error().message, HasSubstr("no_such_file.bvh: cannot read the BVH file"));
}

// Five frames, 0.1 s apart; the root's X position is the frame number.
BvhClip five_frames() {
  std::string text = with(kBase, "Frames: 2", "Frames: 5");
  text = with(text, "0 0 0\n1 2 3\n", "0 0 0\n1 0 0\n2 0 0\n3 0 0\n4 0 0\n");
  auto clip = from_text(text);
  EXPECT_TRUE(clip.ok()) << clip.error().message;
  return std::move(clip).value();
}

TEST(BvhSource, ReleasesFramesAsTheirTimeComesAndFinishes) {
  std::int64_t now = 1000;
  BvhSource source(
      five_frames(), [&] { return now; }, false);
  EXPECT_EQ(source.name(), "bvh: walk.bvh");
  std::vector<rhp::body::BodyFrame> out;

  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].timestamp_us, 1000);

  now = 1000 + 99'999;
  ASSERT_TRUE(source.poll(out).ok());
  EXPECT_EQ(out.size(), 1u) << "frame 1 is not due yet";

  now = 1000 + 100'000;
  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].timestamp_us, 101'000);

  now = 1000 + 350'000;
  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[2].timestamp_us, 201'000);
  EXPECT_EQ(out[3].timestamp_us, 301'000);
  EXPECT_FALSE(source.finished());

  now = 1000 + 10'000'000;
  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), 5u);
  EXPECT_EQ(out[4].timestamp_us, 401'000);
  EXPECT_TRUE(source.finished());

  now += 1'000'000;
  ASSERT_TRUE(source.poll(out).ok()) << "an ended clip is not a failure";
  EXPECT_EQ(out.size(), 5u);
  EXPECT_TRUE(source.finished());
}

TEST(BvhSource, LoopingWrapsToTheFirstFrame) {
  std::int64_t now = 0;
  BvhSource source(
      five_frames(), [&] { return now; }, true);
  std::vector<rhp::body::BodyFrame> out;
  ASSERT_TRUE(source.poll(out).ok());
  now = 650'000;  // frames 0..4, then clip frames 0 and 1 again at 0.5 s and 0.6 s
  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), 7u);
  EXPECT_EQ(out[5].timestamp_us, 500'000);
  EXPECT_EQ(out[6].timestamp_us, 600'000);
  // The root (Hips, mapped to the torso) moves 1 m along X per frame.
  EXPECT_FLOAT_EQ(out[4][Joint::torso].position.x, 4.0f);
  EXPECT_FLOAT_EQ(out[5][Joint::torso].position.x, 0.0f);
  EXPECT_FLOAT_EQ(out[6][Joint::torso].position.x, 1.0f);
  EXPECT_FALSE(source.finished());
}

TEST(BvhSource, AStalledCallerGetsOnlyTheNewestFrames) {
  std::int64_t now = 0;
  BvhSource source(
      five_frames(), [&] { return now; }, true);
  std::vector<rhp::body::BodyFrame> out;
  ASSERT_TRUE(source.poll(out).ok());
  out.clear();
  now = 100'000'000;  // 1000 frames later
  ASSERT_TRUE(source.poll(out).ok());
  ASSERT_EQ(out.size(), static_cast<std::size_t>(BvhSource::kMaxFramesPerPoll));
  EXPECT_EQ(out.back().timestamp_us, 100'000'000);
  EXPECT_EQ(out.front().timestamp_us, 100'000'000 - (BvhSource::kMaxFramesPerPoll - 1) * 100'000);
}

}  // namespace
