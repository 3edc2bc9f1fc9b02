#include "rhp/body/humanoid.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace {

using rhp::body::BodyPart;
using rhp::body::Bone;

TEST(Humanoid, HasTheVrm10BoneSet) {
  std::set<std::string> names;
  int required = 0;
  for (int i = 0; i < rhp::body::kBoneCount; ++i) {
    const auto b = static_cast<Bone>(i);
    names.insert(std::string(rhp::body::vrm_name(b)));
    required += rhp::body::is_required(b) ? 1 : 0;
  }
  EXPECT_EQ(names.size(), 55u);
  EXPECT_EQ(required, 15);
  for (const char* n : {"hips", "spine", "head", "leftUpperLeg", "leftLowerLeg", "leftFoot", "rightUpperLeg",
                        "rightLowerLeg", "rightFoot", "leftUpperArm", "leftLowerArm", "leftHand",
                        "rightUpperArm", "rightLowerArm", "rightHand"}) {
    auto b = rhp::body::bone_from_vrm_name(n);
    ASSERT_TRUE(b.has_value()) << n;
    EXPECT_TRUE(rhp::body::is_required(*b)) << n;
  }
  EXPECT_FALSE(rhp::body::is_required(Bone::neck));  // optional in VRM 1.0
  EXPECT_FALSE(rhp::body::bone_from_vrm_name("tail").has_value());
}

TEST(Humanoid, ParentsComeFirst) {
  EXPECT_FALSE(rhp::body::parent(Bone::hips).has_value());
  for (int i = 1; i < rhp::body::kBoneCount; ++i) {
    auto p = rhp::body::parent(static_cast<Bone>(i));
    ASSERT_TRUE(p.has_value());
    EXPECT_LT(rhp::body::index(*p), i);
  }
  EXPECT_EQ(rhp::body::parent(Bone::right_index_distal), Bone::right_index_intermediate);
  EXPECT_EQ(rhp::body::parent(Bone::left_upper_arm), Bone::left_shoulder);
}

TEST(Humanoid, EveryBoneInExactlyOnePart) {
  int total = 0;
  for (int p = 0; p < rhp::body::kBodyPartCount; ++p) {
    total += static_cast<int>(rhp::body::bones_of(static_cast<BodyPart>(p)).size());
  }
  EXPECT_EQ(total, 55);
  EXPECT_EQ(rhp::body::part_of(Bone::right_index_proximal), BodyPart::right_hand);
  EXPECT_EQ(rhp::body::part_of(Bone::right_upper_arm), BodyPart::right_arm);
  EXPECT_EQ(rhp::body::bones_of(BodyPart::left_hand).size(), 16u);
}

TEST(PartMask, SetOperations) {
  const rhp::body::PartMask arms{BodyPart::left_arm, BodyPart::right_arm};
  const rhp::body::PartMask right{BodyPart::right_arm, BodyPart::right_hand};
  EXPECT_TRUE(arms.intersects(right));
  EXPECT_EQ((arms & right), rhp::body::PartMask{BodyPart::right_arm});
  EXPECT_EQ(arms.without(right), rhp::body::PartMask{BodyPart::left_arm});
  EXPECT_FALSE(rhp::body::PartMask{BodyPart::left_leg}.intersects(right));
  EXPECT_EQ(rhp::body::part_from_name("right_hand"), BodyPart::right_hand);
  EXPECT_FALSE(rhp::body::part_from_name("tail").has_value());
}

TEST(PartMask, ToStringListsNamesInPartOrder) {
  EXPECT_EQ(rhp::body::to_string(rhp::body::PartMask{}), "");
  EXPECT_EQ(rhp::body::to_string(rhp::body::PartMask{BodyPart::right_leg}), "right_leg");
  // Part order, not the order the set was written in.
  EXPECT_EQ(rhp::body::to_string(rhp::body::PartMask{BodyPart::right_hand, BodyPart::head}),
            "head, right_hand");
  EXPECT_EQ(rhp::body::to_string(rhp::body::PartMask::all()),
            "head, torso, left_arm, right_arm, left_hand, right_hand, left_leg, right_leg");
}

TEST(PartMask, BonesOfPartsMask) {
  const auto mask = rhp::body::bones_of(rhp::body::PartMask{BodyPart::left_leg});
  EXPECT_EQ(mask, rhp::body::bone_bit(Bone::left_upper_leg) | rhp::body::bone_bit(Bone::left_lower_leg) |
                      rhp::body::bone_bit(Bone::left_foot) | rhp::body::bone_bit(Bone::left_toes));
}

}  // namespace
