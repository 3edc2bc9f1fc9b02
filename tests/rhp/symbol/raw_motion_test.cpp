#include "rhp/symbol/raw_motion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "rhp/core/random.h"

namespace {

using rhp::body::BodyFrame;
using rhp::body::BodyPart;
using rhp::body::Bone;
using rhp::body::Joint;
using rhp::body::PartMask;
using rhp::body::Pose;
using rhp::body::Skeleton;
using rhp::symbol::RawBoneRotation;
using rhp::symbol::RawPartEncoder;
using rhp::symbol::RawPartFrame;
using rhp::symbol::RawPartStream;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr PartMask kLegs = {BodyPart::left_leg, BodyPart::right_leg};
constexpr PartMask kArmsAndLegs = {BodyPart::left_arm, BodyPart::right_arm, BodyPart::left_leg,
                                   BodyPart::right_leg};

std::vector<std::uint8_t> encode(const RawPartFrame& frame) {
  std::vector<std::uint8_t> out;
  rhp::BinaryWriter w(out);
  rhp::symbol::encode_raw(frame, w);
  return out;
}

// A frame of `parts` with every bone at `q`.
RawPartFrame frame_of(PartMask parts, const glm::quat& q) {
  RawPartFrame f;
  f.parts = parts;
  std::vector<Bone> bones;
  for (int i = 0; i < rhp::body::kBodyPartCount; ++i) {
    const auto p = static_cast<BodyPart>(i);
    if (!parts.contains(p)) continue;
    for (Bone b : rhp::symbol::raw_bones_of(p)) bones.push_back(b);
  }
  std::sort(bones.begin(), bones.end());
  for (Bone b : bones) EXPECT_TRUE(f.bones.push_back({b, q}));
  return f;
}

// Angle between two rotations, degrees (q and -q are the same rotation).
double angle_degrees(const glm::quat& a, const glm::quat& b) {
  const double na = std::sqrt(double{a.w} * a.w + double{a.x} * a.x + double{a.y} * a.y + double{a.z} * a.z);
  const double nb = std::sqrt(double{b.w} * b.w + double{b.x} * b.x + double{b.y} * b.y + double{b.z} * b.z);
  double d = (double{a.w} * b.w + double{a.x} * b.x + double{a.y} * b.y + double{a.z} * b.z) / (na * nb);
  d = std::min(1.0, std::fabs(d));
  return 2.0 * std::acos(d) * 180.0 / kPi;
}

double angle_degrees(const glm::vec3& a, const glm::vec3& b) {
  const double d = std::clamp(double{glm::dot(glm::normalize(a), glm::normalize(b))}, -1.0, 1.0);
  return std::acos(d) * 180.0 / kPi;
}

float uniform(rhp::Pcg32& rng) { return static_cast<float>(rng.next()) / 4294967296.0f; }

// A uniformly random unit quaternion (Shoemake's method).
glm::quat random_rotation(rhp::Pcg32& rng) {
  const double u1 = uniform(rng), u2 = uniform(rng) * 2.0 * kPi, u3 = uniform(rng) * 2.0 * kPi;
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return glm::quat(static_cast<float>(a * std::sin(u2)), static_cast<float>(a * std::cos(u2)),
                   static_cast<float>(b * std::sin(u3)), static_cast<float>(b * std::cos(u3)));
}

// What a capture system sees of a posed skeleton: the bone origins that the
// BodyFrame joints stand for (RawPartEncoder's convention).
BodyFrame observe(const Skeleton& skeleton, const Pose& pose) {
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  rhp::body::local_to_model(skeleton, pose, model);
  BodyFrame f;
  auto set = [&](Joint j, Bone b) {
    f[j].position = model[rhp::body::index(b)].translation;
    f[j].confidence = 1.0f;
  };
  set(Joint::head, Bone::head);
  set(Joint::torso, Bone::chest);
  set(Joint::left_hand, Bone::left_hand);
  set(Joint::right_hand, Bone::right_hand);
  set(Joint::left_elbow, Bone::left_lower_arm);
  set(Joint::right_elbow, Bone::right_lower_arm);
  set(Joint::left_knee, Bone::left_lower_leg);
  set(Joint::right_knee, Bone::right_lower_leg);
  set(Joint::left_foot, Bone::left_foot);
  set(Joint::right_foot, Bone::right_foot);
  return f;
}

glm::quat axis_angle(float degrees, glm::vec3 axis) {
  return glm::angleAxis(static_cast<float>(degrees * kPi / 180.0), glm::normalize(axis));
}

// ---- Codec --------------------------------------------------------------------

TEST(RawMotionCodec, IdentityRoundTripsExactly) {
  for (PartMask parts : {kLegs, kArmsAndLegs, rhp::symbol::kRawEncodableParts}) {
    const RawPartFrame frame = frame_of(parts, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    const auto bytes = encode(frame);
    RawPartFrame back;
    ASSERT_TRUE(rhp::symbol::decode_raw(bytes, back).ok());
    EXPECT_EQ(back.parts, parts);
    ASSERT_EQ(back.bones.size(), frame.bones.size());
    for (std::size_t i = 0; i < frame.bones.size(); ++i) {
      EXPECT_EQ(back.bones[i].bone, frame.bones[i].bone);
      EXPECT_EQ(back.bones[i].rotation.w, 1.0f);
      EXPECT_EQ(back.bones[i].rotation.x, 0.0f);
      EXPECT_EQ(back.bones[i].rotation.y, 0.0f);
      EXPECT_EQ(back.bones[i].rotation.z, 0.0f);
    }
  }
}

TEST(RawMotionCodec, MessageSizesFitTheCommandCap) {
  // 4 legs bones x 32 bits; 8 bones x 29 bits; 12 x 29.
  EXPECT_EQ(rhp::symbol::raw_message_size(kLegs), 18u);
  EXPECT_EQ(rhp::symbol::raw_component_bits(4), 10);
  EXPECT_EQ(rhp::symbol::raw_message_size(kArmsAndLegs), 31u);
  EXPECT_EQ(rhp::symbol::raw_component_bits(8), 9);
  EXPECT_LE(rhp::symbol::raw_message_size(kArmsAndLegs), rhp::symbol::kRawCommandBytes);
  EXPECT_EQ(rhp::symbol::raw_message_size(rhp::symbol::kRawEncodableParts), 46u);
  EXPECT_EQ(rhp::symbol::kMaxRawMessageBytes, 46u);
  EXPECT_EQ(rhp::symbol::raw_message_size(PartMask{}), 2u);
  EXPECT_EQ(encode(frame_of(kLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f))).size(), 18u);
  EXPECT_EQ(encode(frame_of(kArmsAndLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f))).size(), 31u);
}

TEST(RawMotionCodec, HandsCarryNoBones) {
  EXPECT_TRUE(rhp::symbol::raw_bones_of(BodyPart::left_hand).empty());
  EXPECT_TRUE(rhp::symbol::raw_bones_of(BodyPart::right_hand).empty());
  EXPECT_EQ(rhp::symbol::raw_bone_count(PartMask::all()), 12u);
}

// Worst-case quantisation error over many random rotations, for both precisions.
void check_random_round_trip(PartMask parts, double bound, const char* label) {
  rhp::Pcg32 rng(12345, 7);
  double worst = 0.0;
  double total = 0.0;
  int count = 0;
  constexpr int kRotations = 10000;
  const std::size_t n = rhp::symbol::raw_bone_count(parts);
  RawPartFrame frame = frame_of(parts, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  RawPartFrame back;
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint8_t> again;
  for (int i = 0; i < kRotations; i += static_cast<int>(n)) {
    for (auto& b : frame.bones) {
      b.rotation = random_rotation(rng);
      // Every other rotation negated: q and -q must decode to the same rotation.
      if ((rng.next() & 1u) != 0) b.rotation = -b.rotation;
    }
    bytes.clear();
    rhp::BinaryWriter w(bytes);
    rhp::symbol::encode_raw(frame, w);
    const rhp::Status st = rhp::symbol::decode_raw(bytes, back);
    ASSERT_TRUE(st.ok()) << st.error().message;
    for (std::size_t k = 0; k < n; ++k) {
      const double e = angle_degrees(frame.bones[k].rotation, back.bones[k].rotation);
      worst = std::max(worst, e);
      total += e;
      ++count;
    }
    // Canonical: the decoded frame re-encodes to the same bytes.
    again.clear();
    rhp::BinaryWriter w2(again);
    rhp::symbol::encode_raw(back, w2);
    ASSERT_EQ(again, bytes);
  }
  std::cout << "raw motion " << label << ": worst-case quantisation error " << worst << " degrees, mean "
            << total / count << ", over " << count << " random rotations (bound " << bound << ")\n";
  EXPECT_LT(worst, bound);
  EXPECT_GT(worst, bound / 4.0);  // the bound is not vacuous
}

TEST(RawMotionCodec, RandomRotationsRoundTripWithinTheTenBitBound) {
  check_random_round_trip(kLegs, rhp::symbol::kRawFineErrorBoundDegrees, "10-bit (legs)");
}

TEST(RawMotionCodec, RandomRotationsRoundTripWithinTheNineBitBound) {
  check_random_round_trip(kArmsAndLegs, rhp::symbol::kRawCoarseErrorBoundDegrees, "9-bit (arms + legs)");
}

// Near a tie between the two largest components the encoder must still emit
// what the decoder accepts (and re-encodes to the same bytes).
TEST(RawMotionCodec, NearTiesStayCanonical) {
  rhp::Pcg32 rng(99, 3);
  RawPartFrame frame = frame_of(kLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  RawPartFrame back;
  for (int i = 0; i < 1000; ++i) {
    for (auto& b : frame.bones) {
      const float big = 0.6f + 0.107f * uniform(rng);
      const float eps = (uniform(rng) - 0.5f) * 1e-3f;
      const float rest = std::sqrt(std::max(0.0f, 1.0f - big * big - (big + eps) * (big + eps)));
      const float r1 = rest * uniform(rng);
      const float r2 = std::sqrt(std::max(0.0f, rest * rest - r1 * r1));
      std::array<float, 4> c = {big, big + eps, r1, r2};
      // Rotate the slots so every pair of indices is tried.
      std::rotate(c.begin(), c.begin() + (i % 4), c.end());
      if (i % 3 == 0) std::swap(c[1], c[3]);
      b.rotation = glm::quat(c[0], c[1], c[2], c[3]);
    }
    const auto bytes = encode(frame);
    const rhp::Status st = rhp::symbol::decode_raw(bytes, back);
    ASSERT_TRUE(st.ok()) << st.error().message;
    ASSERT_EQ(encode(back), bytes);
    for (std::size_t k = 0; k < frame.bones.size(); ++k) {
      EXPECT_LT(angle_degrees(frame.bones[k].rotation, back.bones[k].rotation),
                rhp::symbol::kRawFineErrorBoundDegrees);
    }
  }
}

struct Refusal {
  const char* name;
  std::vector<std::uint8_t> bytes;
  const char* message;
};

TEST(RawMotionCodec, DecodeRefusesBadMessages) {
  const auto identity_legs = encode(frame_of(kLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)));
  ASSERT_EQ(identity_legs.size(), 18u);
  auto with = [&](std::size_t i, std::uint8_t v) {
    auto b = identity_legs;
    b[i] = v;
    return b;
  };
  auto truncated = identity_legs;
  truncated.resize(10);
  auto trailing = identity_legs;
  trailing.push_back(0);
  // Bone 0 is left_upper_leg: bits 0-1 its index, 2-11 its first component;
  // -512 there is 0x200 at bits 2..11, i.e. bit 11 overall = byte 3, bit 3.
  auto minus_512 = identity_legs;
  minus_512[2] = 0x00;
  minus_512[3] = 0x08;
  // Components 511, 511, 0 with index 0: squares sum to exactly 1, so the dropped
  // w decodes as 0 and is not the largest: non-canonical.
  // v0 = 511 at bits 2..11, v1 = 511 at bits 12..21.
  auto tie = identity_legs;
  {
    std::uint32_t word = (511u << 2) | (511u << 12);
    for (int k = 0; k < 4; ++k) tie[2 + k] = static_cast<std::uint8_t>(word >> (8 * k));
  }
  // Components 511, 511, 1: squares sum over 1.
  auto over_one = identity_legs;
  {
    std::uint32_t word = (511u << 2) | (511u << 12) | (1u << 22);
    for (int k = 0; k < 4; ++k) over_one[2 + k] = static_cast<std::uint8_t>(word >> (8 * k));
  }
  // Index 1 (x dropped) with w = 511 and y = 100: x decodes as
  // sqrt(1 - 0.5 - 0.019) = 0.69 < w = 0.707, so an encoder would drop w instead.
  auto smaller_dropped = identity_legs;
  {
    std::uint32_t word = 1u | (511u << 2) | (100u << 12);
    for (int k = 0; k < 4; ++k) smaller_dropped[2 + k] = static_cast<std::uint8_t>(word >> (8 * k));
  }
  // At 10 bits every bone is 4 whole bytes, so padding appears only at 9 bits:
  // 10 bones x 29 bits = 290 bits, 6 padding bits in the last byte.
  auto padded = encode(frame_of(kArmsAndLegs | PartMask{BodyPart::torso}, glm::quat(1, 0, 0, 0)));
  ASSERT_EQ(padded.size(), 2u + 37u);
  padded.back() = static_cast<std::uint8_t>(padded.back() | 0x80);

  const std::vector<Refusal> cases = {
      {"empty", {}, "raw motion message: truncated: needs the 2 header bytes, has 0 at byte 0"},
      {"header only half", {1}, "truncated: needs the 2 header bytes, has 1 at byte 1"},
      {"wrong version", with(0, 2), "raw motion message: version 2 is not the supported 1 at byte 0"},
      {"hand bit", with(1, static_cast<std::uint8_t>(identity_legs[1] | 0x10)),
       "part mask has left_hand, parts that carry no raw rotations at byte 1"},
      {"both hands",
       {1, 0x30},
       "part mask has left_hand, right_hand, parts that carry no raw rotations at byte 1"},
      {"truncated", truncated, "truncated: left_leg, right_leg need 18 bytes, has 10 at byte 10"},
      {"trailing", trailing, "1 trailing bytes at byte 18"},
      {"minus 512", minus_512, "leftUpperLeg: component -512 is outside -511..511 at byte 2"},
      {"sum over one", over_one, "leftUpperLeg: components square to more than 1 at byte 2"},
      {"dropped zero", tie, "leftUpperLeg: non-canonical rotation (the dropped component 0"},
      {"dropped not largest", smaller_dropped,
       "leftUpperLeg: non-canonical rotation (the dropped component 1"},
      {"padding", padded, "padding bits are not zero at byte 38"},
  };
  for (const Refusal& c : cases) {
    RawPartFrame out = frame_of(kLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    const rhp::Status st = rhp::symbol::decode_raw(c.bytes, out);
    ASSERT_FALSE(st.ok()) << c.name;
    EXPECT_THAT(st.error().message, HasSubstr(c.message)) << c.name;
    EXPECT_TRUE(out.bones.empty()) << c.name;
    EXPECT_TRUE(out.parts.empty()) << c.name;
  }
}

TEST(RawMotionCodec, SecondBoneErrorNamesItsOffset) {
  auto bytes = encode(frame_of(kLegs, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)));
  // Bone 1 (left_lower_leg) starts at byte 6: -512 in its first component.
  bytes[6] = 0x00;
  bytes[7] = 0x08;
  RawPartFrame out;
  const rhp::Status st = rhp::symbol::decode_raw(bytes, out);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message,
            "raw motion message: leftLowerLeg: component -512 is outside -511..511 at byte 6");
}

// ---- From positions to rotations ------------------------------------------------

TEST(RawPartEncoder, TPoseGivesIdentityRotations) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  RawPartEncoder encoder(skeleton);
  BodyFrame f = observe(skeleton, Pose::identity());
  f.facing_confidence = 1.0f;  // facing +Z: no head turn
  RawPartFrame out;
  encoder.encode(f, PartMask::all(), out);
  EXPECT_EQ(out.parts, rhp::symbol::kRawEncodableParts);
  ASSERT_EQ(out.bones.size(), 12u);
  for (const RawBoneRotation& r : out.bones) {
    EXPECT_NEAR(r.rotation.w, 1.0f, 1e-4f) << rhp::body::vrm_name(r.bone);
    EXPECT_NEAR(r.rotation.x, 0.0f, 1e-4f) << rhp::body::vrm_name(r.bone);
    EXPECT_NEAR(r.rotation.y, 0.0f, 1e-4f) << rhp::body::vrm_name(r.bone);
    EXPECT_NEAR(r.rotation.z, 0.0f, 1e-4f) << rhp::body::vrm_name(r.bone);
  }
}

TEST(RawPartEncoder, KneeBentNinetyDegreesRotatesTheLowerLegAboutX) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  RawPartEncoder encoder(skeleton);
  BodyFrame f = observe(skeleton, Pose::identity());
  // The foot swings back (-Z) under a thigh that stays vertical.
  f[Joint::left_foot].position = f[Joint::left_knee].position + glm::vec3(0.0f, 0.0f, -0.41f);
  RawPartFrame out;
  encoder.encode(f, {BodyPart::left_leg}, out);
  ASSERT_EQ(out.bones.size(), 2u);
  EXPECT_EQ(out.bones[0].bone, Bone::left_upper_leg);
  EXPECT_LT(angle_degrees(out.bones[0].rotation, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)), 1e-2);
  EXPECT_EQ(out.bones[1].bone, Bone::left_lower_leg);
  // Knee flexion: +90 degrees about the person's left (+X) takes -Y to -Z.
  EXPECT_LT(angle_degrees(out.bones[1].rotation, axis_angle(90.0f, {1.0f, 0.0f, 0.0f})), 1e-2);
}

TEST(RawPartEncoder, LegsOfAPosedSkeletonRoundTripTheirDirections) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  Pose pose;
  pose.root_translation = {0.3f, -0.05f, 1.2f};
  pose[Bone::left_upper_leg] = axis_angle(-40.0f, {1.0f, 0.2f, 0.1f}) * axis_angle(25.0f, {0.0f, 1.0f, 0.0f});
  pose[Bone::left_lower_leg] = axis_angle(70.0f, {1.0f, 0.0f, 0.0f});
  pose[Bone::right_upper_leg] = axis_angle(20.0f, {0.3f, 0.0f, -1.0f});
  pose[Bone::right_lower_leg] = axis_angle(35.0f, {1.0f, -0.1f, 0.0f});
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> original;
  rhp::body::local_to_model(skeleton, pose, original);

  RawPartEncoder encoder(skeleton);
  RawPartFrame sent;
  encoder.encode(observe(skeleton, pose), kLegs, sent);
  const auto bytes = encode(sent);
  ASSERT_EQ(bytes.size(), 18u);
  RawPartFrame received;
  ASSERT_TRUE(rhp::symbol::decode_raw(bytes, received).ok());
  Pose rebuilt;
  rebuilt.root_translation = pose.root_translation;
  rhp::symbol::apply_raw(received, rebuilt);
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  rhp::body::local_to_model(skeleton, rebuilt, model);

  // Each bone's direction: the rest offset of its child, rotated into model space.
  for (auto [bone, child] : {std::pair{Bone::left_upper_leg, Bone::left_lower_leg},
                             std::pair{Bone::left_lower_leg, Bone::left_foot},
                             std::pair{Bone::right_upper_leg, Bone::right_lower_leg},
                             std::pair{Bone::right_lower_leg, Bone::right_foot}}) {
    const glm::vec3 rest = skeleton.rest_offset[rhp::body::index(child)];
    const glm::vec3 want = original[rhp::body::index(bone)].rotation * rest;
    const glm::vec3 got = model[rhp::body::index(bone)].rotation * rest;
    EXPECT_LT(angle_degrees(want, got), 0.5) << rhp::body::vrm_name(bone);
  }
}

TEST(RawPartEncoder, ArmsFollowAnEvenlySplitLean) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  Pose pose;
  const glm::quat half_lean = axis_angle(10.0f, {1.0f, 0.0f, 0.3f});
  pose[Bone::spine] = half_lean;
  pose[Bone::chest] = half_lean;
  pose[Bone::left_upper_arm] = axis_angle(-60.0f, {0.0f, 0.0f, 1.0f});
  pose[Bone::left_lower_arm] = axis_angle(80.0f, {0.0f, 1.0f, 0.0f});
  pose[Bone::right_upper_arm] = axis_angle(30.0f, {0.0f, 1.0f, 0.0f});
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> original;
  rhp::body::local_to_model(skeleton, pose, original);

  RawPartEncoder encoder(skeleton);
  RawPartFrame out;
  encoder.encode(observe(skeleton, pose), PartMask{BodyPart::torso, BodyPart::left_arm, BodyPart::right_arm},
                 out);
  Pose rebuilt;
  rhp::symbol::apply_raw(out, rebuilt);
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model;
  rhp::body::local_to_model(skeleton, rebuilt, model);
  EXPECT_LT(angle_degrees(rebuilt[Bone::spine], half_lean), 0.05);
  EXPECT_LT(angle_degrees(rebuilt[Bone::chest], half_lean), 0.05);
  for (auto [bone, child] : {std::pair{Bone::left_upper_arm, Bone::left_lower_arm},
                             std::pair{Bone::left_lower_arm, Bone::left_hand},
                             std::pair{Bone::right_upper_arm, Bone::right_lower_arm},
                             std::pair{Bone::right_lower_arm, Bone::right_hand}}) {
    const glm::vec3 rest = skeleton.rest_offset[rhp::body::index(child)];
    EXPECT_LT(angle_degrees(original[rhp::body::index(bone)].rotation * rest,
                            model[rhp::body::index(bone)].rotation * rest),
              0.05)
        << rhp::body::vrm_name(bone);
  }
}

TEST(RawPartEncoder, HeadTurnsOnlyWithAConfidentFacing) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  RawPartEncoder encoder(skeleton);
  BodyFrame f = observe(skeleton, Pose::identity());
  // Looking 60 degrees to the left (+X), with the facing unknown: no turn.
  f.facing = glm::vec3(std::sin(60.0f * static_cast<float>(kPi) / 180.0f), 0.0f,
                       std::cos(60.0f * static_cast<float>(kPi) / 180.0f));
  f.facing_confidence = 0.0f;
  RawPartFrame out;
  encoder.encode(f, {BodyPart::head}, out);
  ASSERT_EQ(out.bones.size(), 2u);
  EXPECT_LT(angle_degrees(out.bones[0].rotation, glm::quat(1.0f, 0.0f, 0.0f, 0.0f)), 1e-3);
  f.facing_confidence = 0.8f;
  encoder.encode(f, {BodyPart::head}, out);
  // Yaw to the left is about +Y; split evenly between neck and head.
  EXPECT_EQ(out.bones[0].bone, Bone::neck);
  EXPECT_LT(angle_degrees(out.bones[0].rotation, axis_angle(30.0f, {0.0f, 1.0f, 0.0f})), 1e-2);
  EXPECT_LT(angle_degrees(out.bones[1].rotation, axis_angle(30.0f, {0.0f, 1.0f, 0.0f})), 1e-2);
}

TEST(RawPartEncoder, UnseenJointKeepsTheLastRotation) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  RawPartEncoder encoder(skeleton);
  BodyFrame f = observe(skeleton, Pose::identity());
  f[Joint::left_foot].position = f[Joint::left_knee].position + glm::vec3(0.0f, 0.0f, -0.41f);
  RawPartFrame out;
  encoder.encode(f, {BodyPart::left_leg}, out);
  const glm::quat bent = out.bones[1].rotation;
  f[Joint::left_foot].confidence = 0.0f;
  f[Joint::left_foot].position = glm::vec3(0.0f);
  encoder.encode(f, {BodyPart::left_leg}, out);
  EXPECT_EQ(out.bones[1].rotation, bent);
  f[Joint::left_foot].confidence = 1.0f;
  f[Joint::left_foot].position = glm::vec3(std::nanf(""), 0.0f, 0.0f);
  encoder.encode(f, {BodyPart::left_leg}, out);
  EXPECT_EQ(out.bones[1].rotation, bent);
  // Finite joints so far apart that their distance overflows: not seen either.
  f[Joint::left_foot].position = glm::vec3(0.0f, -3e38f, 0.0f);
  f[Joint::left_knee].position = glm::vec3(0.0f, 3e38f, 0.0f);
  encoder.encode(f, {BodyPart::left_leg}, out);
  EXPECT_EQ(out.bones[1].rotation, bent);
  encoder.reset();
  EXPECT_EQ(encoder.pose()[Bone::left_lower_leg], glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
}

TEST(RawPartEncoder, HandsAreDroppedFromTheParts) {
  RawPartEncoder encoder(Skeleton::default_humanoid());
  RawPartFrame out;
  encoder.encode(observe(Skeleton::default_humanoid(), Pose::identity()),
                 {BodyPart::left_hand, BodyPart::right_leg}, out);
  EXPECT_EQ(out.parts, PartMask{BodyPart::right_leg});
  ASSERT_EQ(out.bones.size(), 2u);
  EXPECT_EQ(out.bones[0].bone, Bone::right_upper_leg);
  EXPECT_EQ(out.bones[1].bone, Bone::right_lower_leg);
}

// ---- Rate -------------------------------------------------------------------------

rhp::symbol::TransferRules rules_with_divisor(int divisor, const char* parts = R"("left_leg", "right_leg")") {
  const std::string text =
      R"({"version": 1, "situations": [{"name": "dance", "symbols": {"say": []}, "raw": {"parts": [)" +
      std::string(parts) + "], \"rate_divisor\": " + std::to_string(divisor) + "}}]}";
  auto raw = rhp::symbol::parse_transfer_rules(text, "test.json");
  EXPECT_TRUE(raw.ok()) << raw.error().message;
  auto built = rhp::symbol::build(*raw);
  EXPECT_TRUE(built.ok()) << built.error().message;
  return std::move(built).value();
}

TEST(RawDue, FollowsTheDivisor) {
  struct Case {
    int divisor;
    std::int64_t tick;
    bool due;
  };
  const Case cases[] = {{1, 0, true},           {1, 1, true},           {1, 7, true},    {1, -3, true},
                        {2, 0, true},           {2, 1, false},          {2, 2, true},    {2, 3, false},
                        {2, -2, true},          {2, -1, false},         {60, 0, true},   {60, 1, false},
                        {60, 59, false},        {60, 60, true},         {60, 61, false}, {60, 120, true},
                        {60, 6000000000, true}, {60, 6000000001, false}};
  for (const Case& c : cases) {
    const auto rules = rules_with_divisor(c.divisor);
    ASSERT_EQ(rules.situations().size(), 1u);
    EXPECT_EQ(rhp::symbol::raw_due(rules.situations()[0], c.tick), c.due)
        << "divisor " << c.divisor << " tick " << c.tick;
  }
}

TEST(RawPartStream, SendsTheRawPartsOnlyWhenDue) {
  const Skeleton& skeleton = Skeleton::default_humanoid();
  const auto rules = rules_with_divisor(2);
  const auto& situation = rules.situations()[0];
  RawPartStream stream(skeleton);
  const BodyFrame f = observe(skeleton, Pose::identity());
  int sent = 0;
  for (std::int64_t tick = 0; tick < 6; ++tick) {
    const auto bytes = stream.update(situation, tick, f);
    if (tick % 2 == 0) {
      ASSERT_EQ(bytes.size(), 18u) << tick;
      RawPartFrame back;
      ASSERT_TRUE(rhp::symbol::decode_raw(bytes, back).ok());
      EXPECT_EQ(back.parts, kLegs);
      ++sent;
    } else {
      EXPECT_TRUE(bytes.empty()) << tick;
    }
  }
  EXPECT_EQ(sent, 3);
}

TEST(RawPartStream, SendsNothingForHandsOnly) {
  const auto rules = rules_with_divisor(1, R"("left_hand")");
  RawPartStream stream(Skeleton::default_humanoid());
  EXPECT_TRUE(stream.update(rules.situations()[0], 0, BodyFrame{}).empty());
}

}  // namespace
