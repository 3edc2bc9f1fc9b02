#include "rhp/figure/retarget.h"

#include <gtest/gtest.h>

#include <array>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rhp/core/random.h"
#include "rhp/figure/figure_builder.h"
#include "rhp/figure/palette.h"

namespace rhp::figure {
namespace {

using body::Bone;
using body::kBoneCount;

glm::quat euler(float x_deg, float y_deg, float z_deg) {
  return glm::quat(glm::radians(glm::vec3(x_deg, y_deg, z_deg)));
}

// How a test rig differs from the normalised skeleton.
struct RigStyle {
  bool random_rest_rotations = false;  // every joint's frame turned (Mixamo, VRM 0.x without normalisation)
  float arm_droop_deg = 0.0f;          // A-pose: upper arms this far below horizontal
  std::optional<Bone> drop;            // a bone the rig does not have
  bool facing_minus_z = false;         // VRM 0.x
  float scale = 1.0f;
};

// A figure whose joints are the humanoid bones, placed where the normalised
// skeleton has them (after the style's changes), as node-only glTF data.
Figure make_rig(const RigStyle& style) {
  const body::Skeleton& skeleton = body::Skeleton::default_humanoid();
  std::array<body::ModelTransform, kBoneCount> t_pose{};
  body::local_to_model(skeleton, body::Pose::identity(), t_pose);

  // World positions of the rig's joints: the T-pose, with arms drooped.
  std::array<glm::vec3, kBoneCount> world{};
  for (int b = 0; b < kBoneCount; ++b) world[b] = t_pose[b].translation * style.scale;
  for (Bone shoulder_arm : {Bone::left_upper_arm, Bone::right_upper_arm}) {
    const float side = shoulder_arm == Bone::left_upper_arm ? -1.0f : 1.0f;
    const glm::quat droop = glm::angleAxis(glm::radians(style.arm_droop_deg * side), glm::vec3(0, 0, 1));
    const glm::vec3 pivot = world[body::index(shoulder_arm)];
    for (int b = 0; b < kBoneCount; ++b) {
      // Every descendant of the upper arm turns about the shoulder joint.
      for (std::optional<Bone> a = static_cast<Bone>(b); a; a = body::parent(*a)) {
        if (*a == shoulder_arm && b != body::index(shoulder_arm)) {
          world[b] = pivot + droop * (world[b] - pivot);
          break;
        }
      }
    }
  }
  // Rest world rotations of the rig's joint frames (positions do not depend on them).
  Pcg32 rng(7, 1);
  std::array<glm::quat, kBoneCount> frame{};
  for (int b = 0; b < kBoneCount; ++b) {
    frame[b] = glm::quat(1, 0, 0, 0);
    if (style.random_rest_rotations) {
      auto deg = [&] { return static_cast<float>(rng.below(360)) - 180.0f; };
      frame[b] = euler(deg(), deg(), deg());
    }
  }
  const glm::quat facing =
      style.facing_minus_z ? glm::angleAxis(glm::pi<float>(), glm::vec3(0, 1, 0)) : glm::quat(1, 0, 0, 0);

  RawFigure raw;
  raw.source = "rig.glb";
  std::array<std::int32_t, kBoneCount> node_of{};
  node_of.fill(kNone);
  for (int b = 0; b < kBoneCount; ++b) {
    if (style.drop && b == body::index(*style.drop)) continue;
    node_of[b] = static_cast<std::int32_t>(raw.nodes.size());
    RawNode node;
    node.name = std::string(body::vrm_name(static_cast<Bone>(b)));
    std::optional<Bone> p = body::parent(static_cast<Bone>(b));
    while (p && node_of[body::index(*p)] == kNone) p = body::parent(*p);
    const glm::quat world_rotation = facing * frame[b];
    const glm::vec3 world_position = facing * world[b];
    if (p) {
      const int pb = body::index(*p);
      const glm::quat parent_rotation = facing * frame[pb];
      node.rotation = glm::inverse(parent_rotation) * world_rotation;
      node.translation = glm::inverse(parent_rotation) * (world_position - facing * world[pb]);
      raw.nodes[static_cast<std::size_t>(node_of[pb])].children.push_back(node_of[b]);
    } else {
      node.rotation = world_rotation;
      node.translation = world_position;
    }
    raw.nodes.push_back(node);
  }
  auto figure = build_figure(raw);
  EXPECT_TRUE(figure.ok()) << (figure.ok() ? "" : figure.error().message);
  return std::move(figure).value();
}

// A pose with every bone turned a little, the hips moved and an arm pointing.
body::Pose busy_pose() {
  body::Pose pose;
  Pcg32 rng(3, 5);
  for (auto& q : pose.rotation) {
    auto deg = [&] { return static_cast<float>(rng.below(41)) - 20.0f; };
    q = euler(deg(), deg(), deg());
  }
  pose[Bone::right_upper_arm] = euler(0, 70, 10);
  pose.root_translation = glm::vec3(0.2f, -0.05f, 0.4f);
  return pose;
}

struct Result {
  std::vector<glm::mat4> joints;
  HumanoidMap map;
};

Result retarget(const Figure& figure, const body::Pose& pose, bool facing_minus_z = false) {
  Result r;
  r.map = map_from_joint_names(figure);
  r.map.vrm0_facing_minus_z = facing_minus_z;
  auto retargeter = Retargeter::create(figure, r.map);
  EXPECT_TRUE(retargeter.ok()) << (retargeter.ok() ? "" : retargeter.error().message);
  r.joints.resize(figure.joints().size());
  retargeter.value().apply(pose, r.joints);
  return r;
}

std::array<body::ModelTransform, kBoneCount> normalised(const body::Pose& pose) {
  std::array<body::ModelTransform, kBoneCount> out{};
  body::local_to_model(body::Skeleton::default_humanoid(), pose, out);
  return out;
}

void expect_near(glm::vec3 a, glm::vec3 b, float tolerance, const std::string& what) {
  EXPECT_NEAR(glm::distance(a, b), 0.0f, tolerance) << what << ": (" << a.x << ", " << a.y << ", " << a.z
                                                    << ") vs (" << b.x << ", " << b.y << ", " << b.z << ")";
}

// Every mapped joint sits where the normalised skeleton puts its bone, and
// turns from the figure's T-pose (its rest, unless it rests in an A-pose) by
// the bone's normalised rotation, so skinned vertices move the same.
void expect_matches_normalised(const Figure& figure, const body::Pose& pose, float scale = 1.0f) {
  const Result r = retarget(figure, pose);
  const auto want = normalised(pose);
  const auto rest = normalised(body::Pose::identity());
  const std::vector<glm::mat4> rest_joints = retarget(figure, body::Pose::identity()).joints;
  int compared = 0;
  for (int b = 0; b < kBoneCount; ++b) {
    const std::int32_t j = r.map.joint[b];
    if (j == kNone) continue;
    const std::string name(body::vrm_name(static_cast<Bone>(b)));
    expect_near(glm::vec3(r.joints[j][3]), want[b].translation * scale, 1e-4f * scale, name + " position");
    // The rotation part of posed · rest⁻¹ is the bone's normalised rotation.
    const glm::quat delta = glm::quat_cast(glm::mat3(r.joints[j] * glm::inverse(rest_joints[j])));
    const glm::quat want_delta = want[b].rotation * glm::inverse(rest[b].rotation);
    EXPECT_GT(std::abs(glm::dot(delta, want_delta)), 0.99999f) << name << " rotation";
    ++compared;
  }
  EXPECT_GE(compared, 50);
}

TEST(Retarget, NormalisedRigPlaysThePoseAsIs) { expect_matches_normalised(make_rig({}), busy_pose()); }

TEST(Retarget, IdentityPoseLeavesATPoseRigAtRest) {
  RigStyle style;
  style.random_rest_rotations = true;
  const Figure figure = make_rig(style);
  const Result r = retarget(figure, body::Pose::identity());
  std::vector<glm::mat4> rest(figure.joints().size());
  rest_joint_models(figure, rest);
  for (std::size_t j = 0; j < rest.size(); ++j) {
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(r.joints[j][c][k], rest[j][c][k], 1e-5f) << figure.joints()[j].name;
  }
}

TEST(Retarget, AnyRestRotationOfTheJointsGivesTheSameMotion) {
  RigStyle style;
  style.random_rest_rotations = true;
  const Figure figure = make_rig(style);
  // Rest rotations really are far from identity.
  EXPECT_LT(std::abs(figure.joints()[5].rotation.w), 0.99f);
  expect_matches_normalised(figure, busy_pose());
  expect_matches_normalised(figure, body::Pose::identity());
}

TEST(Retarget, LargerFigureMovesItsHipsFurther) {
  RigStyle style;
  style.scale = 2.0f;
  expect_matches_normalised(make_rig(style), busy_pose(), 2.0f);
}

TEST(Retarget, APoseRigIsBroughtToTheTPoseAtIdentity) {
  RigStyle style;
  style.arm_droop_deg = 45.0f;
  style.random_rest_rotations = true;
  const Figure figure = make_rig(style);
  const std::int32_t hand = figure.find_joint("leftHand");
  std::vector<glm::mat4> rest(figure.joints().size());
  rest_joint_models(figure, rest);
  // At rest the hand hangs well below the shoulder...
  EXPECT_LT(rest[hand][3].y, rest[figure.find_joint("leftUpperArm")][3].y - 0.3f);
  // ...retargeted, it is where the T-pose and the busy pose put it.
  expect_matches_normalised(figure, body::Pose::identity());
  expect_matches_normalised(figure, busy_pose());
}

TEST(Retarget, WithoutAlignmentAnAPoseRigKeepsItsRestAtIdentity) {
  RigStyle style;
  style.arm_droop_deg = 45.0f;
  const Figure figure = make_rig(style);
  const HumanoidMap map = map_from_joint_names(figure);
  RetargetOptions options;
  options.align_limbs_to_t_pose = false;
  auto retargeter = Retargeter::create(figure, map, options);
  ASSERT_TRUE(retargeter.ok());
  std::vector<glm::mat4> posed(figure.joints().size()), rest(figure.joints().size());
  retargeter.value().apply(body::Pose::identity(), posed);
  rest_joint_models(figure, rest);
  for (std::size_t j = 0; j < posed.size(); ++j)
    expect_near(glm::vec3(posed[j][3]), glm::vec3(rest[j][3]), 1e-5f, figure.joints()[j].name);
}

TEST(Retarget, MissingChestFoldsIntoTheBoneAboveIt) {
  RigStyle style;
  style.drop = Bone::chest;
  const Figure figure = make_rig(style);
  ASSERT_EQ(figure.find_joint("chest"), kNone);
  body::Pose pose;
  pose[Bone::chest] = euler(25, 0, 15);  // only the missing bone moves
  pose[Bone::upper_chest] = euler(0, 10, 0);
  // The figure has no chest pivot: the upper chest turns by chest · upperChest
  // about its own joint, which sits where the spine carries it.
  body::Pose folded = pose;
  folded[Bone::chest] = glm::quat(1, 0, 0, 0);
  folded[Bone::upper_chest] = pose[Bone::chest] * pose[Bone::upper_chest];
  expect_matches_normalised(figure, folded);
  // The head really moved: the chest's turn was not lost.
  const Result r = retarget(figure, pose);
  const auto rest = normalised(body::Pose::identity());
  EXPECT_GT(glm::distance(glm::vec3(r.joints[figure.find_joint("head")][3]),
                          rest[body::index(Bone::head)].translation),
            0.05f);
}

TEST(Retarget, MissingLowerArmStillAlignsTheUpperArmTowardTheHand) {
  RigStyle style;
  style.drop = Bone::left_lower_arm;
  style.arm_droop_deg = 30.0f;
  const Figure figure = make_rig(style);
  const Result r = retarget(figure, body::Pose::identity());
  const auto want = normalised(body::Pose::identity());
  expect_near(glm::vec3(r.joints[figure.find_joint("leftHand")][3]),
              want[body::index(Bone::left_hand)].translation, 1e-4f, "leftHand");
}

TEST(Retarget, Vrm0FigureFacingMinusZIsTurnedToFacePlusZ) {
  RigStyle style;
  style.facing_minus_z = true;
  const Figure figure = make_rig(style);
  std::vector<glm::mat4> rest(figure.joints().size());
  rest_joint_models(figure, rest);
  // As stored, its left hand is at -X (it faces -Z).
  EXPECT_LT(rest[figure.find_joint("leftHand")][3].x, -0.5f);
  const body::Pose pose = busy_pose();
  const Result r = retarget(figure, pose, /*facing_minus_z=*/true);
  const auto want = normalised(pose);
  for (Bone b : {Bone::left_hand, Bone::right_index_distal, Bone::head, Bone::left_foot})
    expect_near(glm::vec3(r.joints[r.map[b]][3]), want[body::index(b)].translation, 1e-4f,
                std::string(body::vrm_name(b)));
}

TEST(Retarget, JointsNoBoneDrivesRideAlongWithTheirParent) {
  // Add an accessory joint (a hat) under the head: it keeps its offset from the head.
  const Figure base = make_rig({});
  RawFigure raw;
  raw.source = "hat.glb";
  for (const Joint& j : base.joints()) {
    RawNode n;
    n.name = j.name;
    n.translation = j.translation;
    n.rotation = j.rotation;
    raw.nodes.push_back(n);
  }
  for (std::size_t j = 0; j < base.joints().size(); ++j) {
    if (base.joints()[j].parent != kNoParent)
      raw.nodes[static_cast<std::size_t>(base.joints()[j].parent)].children.push_back(
          static_cast<std::int32_t>(j));
  }
  RawNode hat;
  hat.name = "hat";
  hat.translation = glm::vec3(0, 0.2f, 0);
  raw.nodes[static_cast<std::size_t>(base.find_joint("head"))].children.push_back(
      static_cast<std::int32_t>(raw.nodes.size()));
  raw.nodes.push_back(hat);
  auto figure = build_figure(raw);
  ASSERT_TRUE(figure.ok()) << figure.error().message;
  body::Pose pose;
  pose[Bone::neck] = euler(0, 0, 90);  // head tipped onto its left side
  const Result r = retarget(figure.value(), pose);
  const glm::vec3 head(r.joints[figure.value().find_joint("head")][3]);
  const glm::vec3 hat_at(r.joints[figure.value().find_joint("hat")][3]);
  EXPECT_EQ(r.map.joint[body::index(Bone::head)], figure.value().find_joint("head"));
  expect_near(hat_at - head, glm::vec3(-0.2f, 0, 0), 1e-4f, "hat offset after a 90° roll");
}

TEST(Retarget, RefusesAFigureWithoutHips) {
  const Figure figure = make_rig({});
  HumanoidMap map = map_from_joint_names(figure);
  map.joint[body::index(Bone::hips)] = kNone;
  auto r = Retargeter::create(figure, map);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("hips"), std::string::npos) << r.error().message;
  map.joint[body::index(Bone::hips)] = 9999;
  r = Retargeter::create(figure, map);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("outside the skeleton"), std::string::npos) << r.error().message;
}

TEST(Palette, RestPaletteOfABoundMeshIsIdentity) {
  const Figure figure = make_rig({});
  std::vector<glm::mat4> rest(figure.joints().size()), palette(figure.joints().size());
  rest_joint_models(figure, rest);
  // Node-only figures have identity inverse binds: the palette is the joint model itself.
  skinning_palette(figure, rest, palette);
  for (std::size_t j = 0; j < rest.size(); ++j) EXPECT_EQ(palette[j], rest[j]);
}

}  // namespace
}  // namespace rhp::figure
