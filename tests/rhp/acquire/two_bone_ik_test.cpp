#include "rhp/acquire/two_bone_ik.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <vector>

namespace rhp::acquire {
namespace {

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

struct ReachCase {
  glm::dvec3 root, end;
  double upper, lower;
  glm::dvec3 hint;
};

TEST(SolveMiddleJoint, PreservesBothLengthsWhenReachable) {
  const std::vector<ReachCase> cases = {
      {{0.2, 1.4, 0.0}, {0.3, 1.0, 0.3}, 0.30, 0.28, left_elbow_hint()},
      {{-0.2, 1.4, 0.0}, {-0.5, 1.2, 0.2}, 0.30, 0.28, right_elbow_hint()},
      {{0.1, 0.9, 0.0}, {0.12, 0.1, 0.05}, 0.45, 0.43, left_knee_hint()},
      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.02}, 0.30, 0.30, {0.0, 1.0, 0.0}},  // nearly folded
      {{0.0, 0.0, 0.0}, {0.0, 0.0, 0.58}, 0.30, 0.28, {0.0, 1.0, 0.0}},  // exactly straight
      {{1.0, 2.0, 3.0}, {1.3, 2.3, 2.8}, 0.5, 0.2, {1.0, 1.0, 1.0}},     // unequal bones
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(i);
    const auto& c = cases[i];
    const glm::dvec3 mid = solve_middle_joint(c.root, c.end, c.upper, c.lower, c.hint);
    EXPECT_NEAR(glm::length(mid - c.root), c.upper, 1e-12);
    EXPECT_NEAR(glm::length(c.end - mid), c.lower, 1e-12);
  }
}

TEST(SolveMiddleJoint, BendsTowardTheHint) {
  const glm::dvec3 root(0.0, 0.0, 0.0), end(0.0, 0.0, 0.4);
  for (const glm::dvec3 hint : {glm::dvec3(0, 1, 0), glm::dvec3(0, -1, 0), glm::dvec3(1, 0, 0),
                                glm::dvec3(-1, 0, 0), glm::dvec3(0.6, 0.8, 0)}) {
    const glm::dvec3 mid = solve_middle_joint(root, end, 0.3, 0.3, hint);
    // Midway along the axis (equal bones), offset exactly along the hint.
    EXPECT_NEAR(mid.z, 0.2, 1e-12);
    const glm::dvec3 off(mid.x, mid.y, 0.0);
    EXPECT_NEAR(glm::length(off), std::sqrt(0.09 - 0.04), 1e-12);
    EXPECT_NEAR(glm::dot(glm::normalize(off), hint), 1.0, 1e-12);
  }
}

TEST(SolveMiddleJoint, UsesOnlyTheHintsPerpendicularPart) {
  // A hint mostly along the limb still picks its small sideways component.
  const glm::dvec3 mid = solve_middle_joint({0, 0, 0}, {0, 0, 0.4}, 0.3, 0.3, {0.0, -0.01, 5.0});
  EXPECT_NEAR(mid.x, 0.0, 1e-12);
  EXPECT_LT(mid.y, -0.2);
}

TEST(SolveMiddleJoint, ElbowAndKneeHintsBendTheRightWay) {
  // Left arm hanging, hand slightly forward: the elbow goes back (−Z) and out (+X).
  const glm::dvec3 elbow = solve_middle_joint({0.2, 1.4, 0.0}, {0.2, 0.9, 0.1}, 0.3, 0.28, left_elbow_hint());
  EXPECT_LT(elbow.z, 0.05 - 1e-3);  // behind the shoulder–hand line
  EXPECT_GT(elbow.x, 0.2);
  // Right leg, foot under the hip: the knee comes forward (+Z).
  const glm::dvec3 knee =
      solve_middle_joint({-0.1, 0.9, 0.0}, {-0.1, 0.1, 0.0}, 0.45, 0.43, right_knee_hint());
  EXPECT_GT(knee.z, 0.1);
  EXPECT_LT(knee.x, -0.1);
}

TEST(SolveMiddleJoint, OutOfReachGivesTheStraightLimbTowardTheEnd) {
  const glm::dvec3 root(0.0, 1.0, 0.0), end(2.0, 1.0, 0.0);
  const glm::dvec3 mid = solve_middle_joint(root, end, 0.3, 0.25, {0, -1, 0});
  EXPECT_NEAR(mid.x, 0.3, 1e-12);
  EXPECT_NEAR(mid.y, 1.0, 1e-12);
  EXPECT_NEAR(mid.z, 0.0, 1e-12);
}

TEST(SolveMiddleJoint, TooCloseClampsToTheFoldedLimb) {
  // |upper − lower| = 0.2 but the end is 0.05 away: the upper bone keeps its
  // length along the axis and the limb folds flat.
  const glm::dvec3 mid = solve_middle_joint({0, 0, 0}, {0.05, 0, 0}, 0.5, 0.3, {0, 1, 0});
  EXPECT_NEAR(glm::length(mid), 0.5, 1e-12);
  EXPECT_NEAR(mid.x, 0.5, 1e-12);
}

TEST(SolveMiddleJoint, HintParallelToTheLimbStillGivesAValidJoint) {
  for (const glm::dvec3 hint : {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -3), glm::dvec3(0, 0, 0)}) {
    const glm::dvec3 mid = solve_middle_joint({0, 0, 0}, {0, 0, 0.4}, 0.3, 0.3, hint);
    ASSERT_TRUE(finite(mid));
    EXPECT_NEAR(glm::length(mid), 0.3, 1e-12);
    EXPECT_NEAR(glm::length(glm::dvec3(0, 0, 0.4) - mid), 0.3, 1e-12);
  }
}

TEST(SolveMiddleJoint, EndOnTheRootGivesAFiniteFoldedLimb) {
  const glm::dvec3 root(0.1, 1.2, 0.3);
  const glm::dvec3 equal = solve_middle_joint(root, root, 0.3, 0.3, {0, -1, 0});
  ASSERT_TRUE(finite(equal));
  EXPECT_NEAR(glm::length(equal - root), 0.3, 1e-12);
  EXPECT_NEAR(equal.y, 1.2 - 0.3, 1e-12);  // folded along the hint
  const glm::dvec3 unequal = solve_middle_joint(root, root, 0.3, 0.2, {0, 0, 0});
  ASSERT_TRUE(finite(unequal));
  EXPECT_NEAR(glm::length(unequal - root), 0.3, 1e-12);
}

TEST(SolveMiddleJointDeathTest, NonPositiveLengthAsserts) {
  EXPECT_DEATH((void)solve_middle_joint({0, 0, 0}, {0, 0, 1}, 0.0, 0.3, {0, 1, 0}), "bone lengths");
}

}  // namespace
}  // namespace rhp::acquire
