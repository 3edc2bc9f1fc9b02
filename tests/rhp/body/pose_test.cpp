#include "rhp/body/pose.h"

#include <gtest/gtest.h>

#include <bit>
#include <glm/gtc/quaternion.hpp>

namespace {

using rhp::body::Bone;

TEST(LocalToModel, TPoseSumsOffsets) {
  const auto& sk = rhp::body::Skeleton::default_humanoid();
  const auto pose = rhp::body::Pose::identity();
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  rhp::body::local_to_model(sk, pose, model);
  // Left hand in T-pose: hips + spine + chest + upperChest + shoulder + upperArm + lowerArm + hand offsets.
  glm::vec3 expected(0.0f);
  for (Bone b : {Bone::hips, Bone::spine, Bone::chest, Bone::upper_chest, Bone::left_shoulder,
                 Bone::left_upper_arm, Bone::left_lower_arm, Bone::left_hand}) {
    expected += sk.rest_offset[rhp::body::index(b)];
  }
  const glm::vec3 got = model[rhp::body::index(Bone::left_hand)].translation;
  EXPECT_NEAR(got.x, expected.x, 1e-6f);
  EXPECT_NEAR(got.y, expected.y, 1e-6f);
  EXPECT_NEAR(got.z, expected.z, 1e-6f);
  EXPECT_GT(got.x, 0.5f);  // the figure's left is +X
}

TEST(LocalToModel, ParentRotationCarriesChildren) {
  const auto& sk = rhp::body::Skeleton::default_humanoid();
  auto pose = rhp::body::Pose::identity();
  // Left upper arm down: rotate -90 degrees about Z, so the arm points along -Y.
  pose[Bone::left_upper_arm] = glm::angleAxis(glm::radians(-90.0f), glm::vec3(0, 0, 1));
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  rhp::body::local_to_model(sk, pose, model);
  const glm::vec3 shoulder = model[rhp::body::index(Bone::left_upper_arm)].translation;
  const glm::vec3 hand = model[rhp::body::index(Bone::left_hand)].translation;
  const float arm = sk.rest_offset[rhp::body::index(Bone::left_lower_arm)].x +
                    sk.rest_offset[rhp::body::index(Bone::left_hand)].x;
  EXPECT_NEAR(hand.x, shoulder.x, 1e-5f);
  EXPECT_NEAR(hand.y, shoulder.y - arm, 1e-5f);
}

TEST(LocalToModel, MatricesMatchTransforms) {
  const auto& sk = rhp::body::Skeleton::default_humanoid();
  auto pose = rhp::body::Pose::identity();
  pose[Bone::spine] = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 0)));
  pose.root_translation = {0.5f, 0.0f, -1.0f};
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  std::array<glm::mat4, rhp::body::kBoneCount> mats;
  rhp::body::local_to_model(sk, pose, model);
  rhp::body::local_to_model(sk, pose, mats);
  for (int i = 0; i < rhp::body::kBoneCount; ++i) {
    const glm::vec4 p = mats[i] * glm::vec4(0.1f, 0.2f, 0.3f, 1.0f);
    const glm::vec3 q = model[i].translation + model[i].rotation * glm::vec3(0.1f, 0.2f, 0.3f);
    EXPECT_NEAR(p.x, q.x, 1e-5f);
    EXPECT_NEAR(p.y, q.y, 1e-5f);
    EXPECT_NEAR(p.z, q.z, 1e-5f);
  }
}

}  // namespace

namespace {

TEST(IncrementalLocalToModel, MatchesFullPassAfterEveryChange) {
  const auto& sk = rhp::body::Skeleton::default_humanoid();
  auto pose = rhp::body::Pose::identity();
  rhp::body::IncrementalLocalToModel inc;
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> full;
  // A sequence of edits: one finger, the right upper arm (a subtree), the
  // hips (everything), nothing, and the root translation.
  const auto edit = [&](int step) {
    switch (step) {
      case 0:
        pose[Bone::right_index_distal] = glm::angleAxis(0.4f, glm::vec3(0, 0, 1));
        break;
      case 1:
        pose[Bone::right_upper_arm] = glm::angleAxis(-1.2f, glm::vec3(0, 0, 1));
        break;
      case 2:
        pose[Bone::hips] = glm::angleAxis(0.2f, glm::vec3(0, 1, 0));
        break;
      case 3:
        break;
      case 4:
        pose.root_translation = {0.0f, 0.0f, 0.5f};
        break;
      default:
        break;
    }
  };
  (void)inc.update(sk, pose);
  // Right upper arm subtree: upper arm, lower arm, hand, 15 finger bones.
  const int expected_recomputed[] = {1, 18, 55, 0, 55};
  for (int step = 0; step < 5; ++step) {
    edit(step);
    const auto got = inc.update(sk, pose);
    rhp::body::local_to_model(sk, pose, full);
    EXPECT_EQ(std::popcount(inc.last_recomputed()), expected_recomputed[step]) << "step " << step;
    for (int i = 0; i < rhp::body::kBoneCount; ++i) {
      ASSERT_EQ(got[i].rotation, full[i].rotation) << "step " << step << " bone " << i;
      ASSERT_EQ(got[i].translation, full[i].translation) << "step " << step << " bone " << i;
    }
  }
}

}  // namespace
