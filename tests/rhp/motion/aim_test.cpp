#include "rhp/motion/aim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>

#include "rhp/body/pose.h"
#include "test_support.h"

namespace rhp::motion {
namespace {

using body::Bone;
using test::kDeg;

float degrees_between_vectors(const glm::vec3& a, const glm::vec3& b) {
  const float c = glm::dot(glm::normalize(a), glm::normalize(b));
  return std::acos(std::clamp(c, -1.0f, 1.0f)) / kDeg;
}

using Transforms = std::array<body::ModelTransform, body::kBoneCount>;

Transforms model_of(const body::Pose& pose) {
  Transforms xf;
  body::local_to_model(body::Skeleton::default_humanoid(), pose, xf);
  return xf;
}

glm::vec3 fingertip(const Transforms& xf) {
  const auto& t = xf[body::index(Bone::right_index_distal)];
  return t.translation +
         t.rotation * body::Skeleton::default_humanoid().rest_offset[body::index(Bone::right_index_distal)];
}

body::Pose arm_down() {
  body::Pose p = body::Pose::identity();
  p[Bone::right_upper_arm] = test::rot_z(75.0f);
  p[Bone::right_lower_arm] = from_axis_angle({0, 1, 0}, 20.0f * kDeg);
  return p;
}

TEST(RotationBetween, TurnsOneDirectionOntoTheOther) {
  const glm::vec3 pairs[][2] = {{{1, 0, 0}, {0, 1, 0}},     {{0, 0, 2}, {0, 0, 5}},
                                {{1, 2, 3}, {-3, 0.5f, 1}}, {{1, 0, 0}, {-1, 0, 0}},
                                {{0, 1, 0}, {0, -1, 0}},    {{0.3f, -0.2f, 0.9f}, {-0.3f, 0.2f, -0.9f}}};
  for (const auto& p : pairs) {
    const glm::quat q = rotation_between(p[0], p[1]);
    EXPECT_NEAR(glm::length(q), 1.0f, 1e-5f);
    EXPECT_LT(degrees_between_vectors(q * p[0], p[1]), 0.05f);
  }
}

TEST(AimLocal, SwingsTheChainOntoTheTarget) {
  body::Pose pose = arm_down();
  const Transforms before = model_of(pose);
  const glm::vec3 shoulder = before[body::index(Bone::right_upper_arm)].translation;
  for (const glm::vec3 target :
       {glm::vec3(0.0f, 1.4f, 3.0f), glm::vec3(-2.0f, 2.5f, 1.0f), glm::vec3(1.0f, 0.5f, 2.0f)}) {
    const glm::vec3 current = fingertip(before) - shoulder;
    pose[Bone::right_upper_arm] =
        aim_local(before[body::index(Bone::right_shoulder)].rotation,
                  before[body::index(Bone::right_upper_arm)].rotation, current, target - shoulder);
    const Transforms after = model_of(pose);
    EXPECT_LT(degrees_between_vectors(fingertip(after) - shoulder, target - shoulder), 0.05f);
    // The swing is about the shoulder: the arm keeps its length and bend.
    EXPECT_NEAR(glm::length(fingertip(after) - shoulder), glm::length(current), 1e-4f);
    pose = arm_down();
  }
}

TEST(BendToReach, PutsTheTipOnATargetWithinReach) {
  body::Pose pose = arm_down();
  Transforms xf = model_of(pose);
  const glm::vec3 shoulder = xf[body::index(Bone::right_upper_arm)].translation;
  const glm::vec3 target = shoulder + glm::vec3(-0.1f, 0.05f, 0.35f);
  pose[Bone::right_lower_arm] = bend_to_reach(shoulder, xf[body::index(Bone::right_upper_arm)].rotation,
                                              xf[body::index(Bone::right_lower_arm)], fingertip(xf),
                                              glm::length(target - shoulder), {0, 0, 1});
  xf = model_of(pose);
  EXPECT_NEAR(glm::length(fingertip(xf) - shoulder), glm::length(target - shoulder), 1e-4f);
  pose[Bone::right_upper_arm] =
      aim_local(xf[body::index(Bone::right_shoulder)].rotation,
                xf[body::index(Bone::right_upper_arm)].rotation, fingertip(xf) - shoulder, target - shoulder);
  xf = model_of(pose);
  EXPECT_LT(glm::length(fingertip(xf) - target), 1e-3f);
}

TEST(BendToReach, StraightChainFoldsTowardTheGivenSide) {
  body::Pose pose = body::Pose::identity();  // T-pose: the right arm is straight along -X
  Transforms xf = model_of(pose);
  const glm::vec3 shoulder = xf[body::index(Bone::right_upper_arm)].translation;
  pose[Bone::right_lower_arm] =
      bend_to_reach(shoulder, xf[body::index(Bone::right_upper_arm)].rotation,
                    xf[body::index(Bone::right_lower_arm)], fingertip(xf), 0.4f, {0, 0, 1});
  xf = model_of(pose);
  EXPECT_NEAR(glm::length(fingertip(xf) - shoulder), 0.4f, 1e-4f);
  EXPECT_GT(fingertip(xf).z, 0.1f);  // forward, not backward
}

TEST(LookToward, FacesTheDirectionSplitOverNeckAndHead) {
  const glm::quat parent = from_axis_angle({0, 1, 0}, 20.0f * kDeg);  // the chest turned a little
  for (const glm::vec3 dir : {glm::vec3(1, 0, 1), glm::vec3(-1, 0.5f, 0.2f), glm::vec3(0, -0.3f, 1)}) {
    const LookRotations r = look_toward(parent, dir, 0.4f);
    const glm::vec3 face = parent * r.neck * r.head * glm::vec3(0, 0, 1);
    EXPECT_LT(degrees_between_vectors(face, dir), 0.05f);
    // The neck takes 40% of the turn.
    const float whole = degrees_between_vectors(parent * glm::vec3(0, 0, 1), dir);
    EXPECT_NEAR(angle_between(glm::quat(1, 0, 0, 0), r.neck) / kDeg, 0.4f * whole, 0.05f * whole + 0.5f);
  }
  const LookRotations none = look_toward(glm::quat(1, 0, 0, 0), {0, 0, 0}, 0.4f);
  EXPECT_EQ(none.head, glm::quat(1, 0, 0, 0));
}

TEST(YawPitch, FromTheFrontTowardTheLeftAndUp) {
  const struct {
    float yaw, pitch;
    glm::vec3 expected;
  } table[] = {
      {0, 0, {0, 0, 1}}, {90, 0, {1, 0, 0}}, {-90, 0, {-1, 0, 0}}, {0, 90, {0, 1, 0}}, {180, 0, {0, 0, -1}}};
  for (const auto& row : table) {
    EXPECT_LT(glm::length(direction_from_yaw_pitch(row.yaw, row.pitch) - row.expected), 1e-5f)
        << row.yaw << " " << row.pitch;
  }
}

}  // namespace
}  // namespace rhp::motion
