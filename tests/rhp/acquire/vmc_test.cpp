// Tests of the VMC decoder: datagrams are built with liblo's own encoder, so
// the decoder is checked against the same OSC a VMC sender's library writes.
#include "rhp/acquire/vmc.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <lo/lo.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "rhp/body/pose.h"

namespace rhp::acquire {
namespace {

using body::Bone;
using body::Joint;
using ::testing::HasSubstr;

using Bytes = std::vector<std::uint8_t>;

constexpr lo_timetag kImmediate{0u, 1u};  // LO_TT_IMMEDIATE is a C compound literal

// The Unity HumanBodyBones name of a bone: the inverse of bone_from_unity_name.
std::string unity_name(Bone b) {
  switch (b) {
    case Bone::left_thumb_metacarpal:
      return "LeftThumbProximal";
    case Bone::left_thumb_proximal:
      return "LeftThumbIntermediate";
    case Bone::left_thumb_distal:
      return "LeftThumbDistal";
    case Bone::right_thumb_metacarpal:
      return "RightThumbProximal";
    case Bone::right_thumb_proximal:
      return "RightThumbIntermediate";
    case Bone::right_thumb_distal:
      return "RightThumbDistal";
    default: {
      std::string name(body::vrm_name(b));
      name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
      return name;
    }
  }
}

// A /VMC/Ext/Bone/Pos (or Root/Pos) message in Unity coordinates.
lo_message transform_message(const std::string& name, glm::vec3 p, glm::quat q) {
  lo_message m = lo_message_new();
  lo_message_add_string(m, name.c_str());
  for (float f : {p.x, p.y, p.z, q.x, q.y, q.z, q.w}) lo_message_add_float(m, f);
  return m;
}

Bytes serialise(lo_message m, const char* path) {
  std::size_t size = 0;
  void* data = lo_message_serialise(m, path, nullptr, &size);
  Bytes out(static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
  std::free(data);
  lo_message_free(m);
  return out;
}

Bytes serialise(lo_bundle b) {
  std::size_t size = 0;
  void* data = lo_bundle_serialise(b, nullptr, &size);
  Bytes out(static_cast<std::uint8_t*>(data), static_cast<std::uint8_t*>(data) + size);
  std::free(data);
  lo_bundle_free_recursive(b);
  return out;
}

glm::vec3 site_to_unity(glm::vec3 p) { return {-p.x, p.y, p.z}; }

const glm::quat kIdentity(1.0f, 0.0f, 0.0f, 0.0f);

// A bundle as a VMC sender writes one frame: root, bones (their local rest
// offsets from `offsets`, Unity frame), OK, T. Bones with skip[b] are left out.
lo_bundle frame_bundle(const std::array<glm::vec3, body::kBoneCount>& offsets,
                       const std::array<glm::quat, body::kBoneCount>& unity_rotations,
                       const std::array<bool, body::kBoneCount>& skip) {
  lo_bundle b = lo_bundle_new(kImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Root/Pos", transform_message("root", glm::vec3(0.0f), kIdentity));
  for (int i = 0; i < body::kBoneCount; ++i) {
    if (skip[i]) continue;
    const auto bone = static_cast<Bone>(i);
    lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos",
                          transform_message(unity_name(bone), site_to_unity(offsets[i]), unity_rotations[i]));
  }
  lo_message ok = lo_message_new();
  lo_message_add_int32(ok, 1);
  lo_bundle_add_message(b, "/VMC/Ext/OK", ok);
  lo_message t = lo_message_new();
  lo_message_add_float(t, 12.5f);
  lo_bundle_add_message(b, "/VMC/Ext/T", t);
  return b;
}

std::array<glm::quat, body::kBoneCount> identity_rotations() { return body::Pose::identity_rotations(); }

Bytes t_pose_datagram() {
  return serialise(frame_bundle(body::Skeleton::default_humanoid().rest_offset, identity_rotations(), {}));
}

std::array<body::ModelTransform, body::kBoneCount> t_pose_model() {
  std::array<body::ModelTransform, body::kBoneCount> model{};
  body::local_to_model(body::Skeleton::default_humanoid(), body::Pose::identity(), model);
  return model;
}

void expect_near(glm::vec3 actual, glm::vec3 expected, const char* what) {
  EXPECT_NEAR(actual.x, expected.x, 1e-5f) << what;
  EXPECT_NEAR(actual.y, expected.y, 1e-5f) << what;
  EXPECT_NEAR(actual.z, expected.z, 1e-5f) << what;
}

void expect_t_pose_joints(const body::BodyFrame& f, Bone torso) {
  const auto model = t_pose_model();
  const auto at = [&](Bone b) { return model[body::index(b)].translation; };
  expect_near(f[Joint::head].position, at(Bone::head), "head");
  expect_near(f[Joint::torso].position, at(torso), "torso");
  expect_near(f[Joint::left_hand].position, at(Bone::left_hand), "left hand");
  expect_near(f[Joint::right_hand].position, at(Bone::right_hand), "right hand");
  expect_near(f[Joint::left_elbow].position, at(Bone::left_lower_arm), "left elbow");
  expect_near(f[Joint::right_elbow].position, at(Bone::right_lower_arm), "right elbow");
  expect_near(f[Joint::left_knee].position, at(Bone::left_lower_leg), "left knee");
  expect_near(f[Joint::right_knee].position, at(Bone::right_lower_leg), "right knee");
  expect_near(f[Joint::left_foot].position, at(Bone::left_foot), "left foot");
  expect_near(f[Joint::right_foot].position, at(Bone::right_foot), "right foot");
  for (const auto& j : f.joints) EXPECT_EQ(j.confidence, 1.0f);
}

std::string decode_error(const Bytes& bytes, VmcDecoder& decoder) {
  std::vector<body::BodyFrame> frames;
  const Status st = decoder.on_datagram(bytes, 0, frames);
  EXPECT_FALSE(st.ok());
  EXPECT_TRUE(frames.empty());
  return st.ok() ? std::string() : st.error().message;
}

TEST(VmcBoneNames, UnityNamesMapToVrmBones) {
  EXPECT_EQ(bone_from_unity_name("Hips"), Bone::hips);
  EXPECT_EQ(bone_from_unity_name("UpperChest"), Bone::upper_chest);
  EXPECT_EQ(bone_from_unity_name("LeftUpperArm"), Bone::left_upper_arm);
  EXPECT_EQ(bone_from_unity_name("RightToes"), Bone::right_toes);
  EXPECT_EQ(bone_from_unity_name("Jaw"), Bone::jaw);
  EXPECT_EQ(bone_from_unity_name("LeftThumbProximal"), Bone::left_thumb_metacarpal);
  EXPECT_EQ(bone_from_unity_name("LeftThumbIntermediate"), Bone::left_thumb_proximal);
  EXPECT_EQ(bone_from_unity_name("RightThumbDistal"), Bone::right_thumb_distal);
  EXPECT_EQ(bone_from_unity_name("LeftIndexProximal"), Bone::left_index_proximal);
  EXPECT_EQ(bone_from_unity_name("LeftThumbMetacarpal"), std::nullopt);  // VRM's name, not Unity's
  EXPECT_EQ(bone_from_unity_name("leftUpperArm"), std::nullopt);
  EXPECT_EQ(bone_from_unity_name("LastBone"), std::nullopt);
  EXPECT_EQ(bone_from_unity_name(""), std::nullopt);
  EXPECT_EQ(bone_from_unity_name(std::string(100, 'A')), std::nullopt);
}

TEST(VmcCoordinates, MirrorsX) {
  EXPECT_EQ(unity_to_site(glm::vec3(1.0f, 2.0f, 3.0f)), glm::vec3(-1.0f, 2.0f, 3.0f));
  const glm::quat q = unity_to_site(glm::quat(0.5f, 0.1f, 0.2f, 0.3f));  // (w, x, y, z)
  EXPECT_EQ(q.w, 0.5f);
  EXPECT_EQ(q.x, 0.1f);
  EXPECT_EQ(q.y, -0.2f);
  EXPECT_EQ(q.z, -0.3f);
}

TEST(VmcDecoder, TPoseGivesTheSkeletonsModelPositions) {
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(t_pose_datagram(), 1234, frames).ok());
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].timestamp_us, 1234);
  expect_t_pose_joints(frames[0], Bone::chest);
  expect_near(frames[0].facing, glm::vec3(0.0f, 0.0f, 1.0f), "facing");
  EXPECT_EQ(frames[0].facing_confidence, 1.0f);
  EXPECT_EQ(decoder.counters().datagrams, 1u);
  EXPECT_EQ(decoder.counters().frames, 1u);
  EXPECT_EQ(decoder.counters().malformed, 0u);
  EXPECT_EQ(decoder.counters().unknown_addresses, 0u);
  EXPECT_EQ(decoder.counters().unknown_bones, 0u);
}

TEST(VmcDecoder, RootTransformMovesTheBody) {
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(t_pose_datagram(), 0, frames).ok());
  // Root 1 m to the sender's right (Unity +X) and turned 180° about Y.
  const glm::quat turn(0.0f, 0.0f, 1.0f, 0.0f);  // (w, x, y, z)
  ASSERT_TRUE(decoder
                  .on_datagram(serialise(transform_message("root", glm::vec3(1.0f, 0.0f, 0.0f), turn),
                                         "/VMC/Ext/Root/Pos"),
                               10, frames)
                  .ok());
  EXPECT_EQ(frames.size(), 1u);  // no bone in that datagram, no frame
  lo_message head = transform_message(
      "Head", site_to_unity(body::Skeleton::default_humanoid().rest_offset[body::index(Bone::head)]),
      kIdentity);
  ASSERT_TRUE(decoder.on_datagram(serialise(head, "/VMC/Ext/Bone/Pos"), 20, frames).ok());
  ASSERT_EQ(frames.size(), 2u);
  const glm::vec3 rest_head = t_pose_model()[body::index(Bone::head)].translation;
  // Site frame: Unity +X is −X; the half turn about Y negates x and z.
  expect_near(frames[1][Joint::head].position, glm::vec3(-1.0f - rest_head.x, rest_head.y, -rest_head.z),
              "head");
  expect_near(frames[1].facing, glm::vec3(0.0f, 0.0f, -1.0f), "facing");
}

TEST(VmcDecoder, HeadTurnedToItsRightFacesMinusX) {
  auto rotations = identity_rotations();
  // Unity: +90° about +Y (left-handed) turns +Z toward +X, the avatar's right.
  rotations[body::index(Bone::head)] = glm::quat(std::sqrt(0.5f), 0.0f, std::sqrt(0.5f), 0.0f);
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(
      decoder
          .on_datagram(serialise(frame_bundle(body::Skeleton::default_humanoid().rest_offset, rotations, {})),
                       0, frames)
          .ok());
  ASSERT_EQ(frames.size(), 1u);
  // In the site frame the person's right is −X.
  expect_near(frames[0].facing, glm::vec3(-1.0f, 0.0f, 0.0f), "facing");
  EXPECT_EQ(frames[0].facing_confidence, 1.0f);
  expect_t_pose_joints(frames[0], Bone::chest);  // a head turn moves no tracked joint
}

TEST(VmcDecoder, MissingOptionalBonesStillGiveRightPositions) {
  // An avatar without upperChest, chest, toes, eyes, jaw or fingers: its
  // transforms are relative to the nearest bone it has.
  const auto& rest = body::Skeleton::default_humanoid().rest_offset;
  auto offsets = rest;
  std::array<bool, body::kBoneCount> skip{};
  for (int i = 0; i < body::kBoneCount; ++i) {
    const auto b = static_cast<Bone>(i);
    skip[i] = b == Bone::upper_chest || b == Bone::chest || b == Bone::left_toes || b == Bone::right_toes ||
              b == Bone::left_eye || b == Bone::right_eye || b == Bone::jaw ||
              (i > body::index(Bone::left_hand) && i < body::index(Bone::right_shoulder)) ||
              i > body::index(Bone::right_hand);
  }
  const glm::vec3 spine_to_upper_chest =
      rest[body::index(Bone::chest)] + rest[body::index(Bone::upper_chest)];
  for (Bone b : {Bone::neck, Bone::left_shoulder, Bone::right_shoulder})
    offsets[body::index(b)] += spine_to_upper_chest;

  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(
      decoder.on_datagram(serialise(frame_bundle(offsets, identity_rotations(), skip)), 0, frames).ok());
  ASSERT_EQ(frames.size(), 1u);
  expect_t_pose_joints(frames[0], Bone::spine);  // torso falls back to spine
}

TEST(VmcDecoder, NestedBundlesAreWalked) {
  const auto& rest = body::Skeleton::default_humanoid().rest_offset;
  lo_bundle inner = lo_bundle_new(kImmediate);
  lo_bundle_add_message(inner, "/VMC/Ext/Bone/Pos",
                        transform_message("Head", site_to_unity(rest[body::index(Bone::head)]), kIdentity));
  lo_bundle middle = lo_bundle_new(kImmediate);
  lo_bundle_add_message(middle, "/VMC/Ext/Bone/Pos",
                        transform_message("Hips", site_to_unity(rest[body::index(Bone::hips)]), kIdentity));
  lo_bundle_add_bundle(middle, inner);
  lo_bundle outer = lo_bundle_new(kImmediate);
  lo_bundle_add_bundle(outer, middle);

  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(serialise(outer), 0, frames).ok());
  ASSERT_EQ(frames.size(), 1u);
  // Head's nearest received ancestor is hips.
  expect_near(frames[0][Joint::head].position, rest[body::index(Bone::hips)] + rest[body::index(Bone::head)],
              "head");
  expect_near(frames[0][Joint::torso].position, rest[body::index(Bone::hips)], "torso");
  EXPECT_EQ(frames[0][Joint::left_hand].confidence, 0.0f);
}

TEST(VmcDecoder, StaleBonesLoseConfidence) {
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(t_pose_datagram(), 0, frames).ok());
  lo_message hips = transform_message("Hips", glm::vec3(0.0f, 1.0f, 0.0f), kIdentity);
  ASSERT_TRUE(decoder.on_datagram(serialise(hips, "/VMC/Ext/Bone/Pos"), kStaleBoneUs + 1, frames).ok());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1][Joint::head].confidence, 0.0f);
  EXPECT_EQ(frames[1].facing_confidence, 0.0f);
  EXPECT_EQ(frames[1][Joint::left_foot].confidence, 0.0f);
  EXPECT_EQ(frames[1][Joint::torso].confidence, 0.0f);  // torso is chest, not refreshed
  // The stale bones still hang from the new hips: the whole body moved.
  EXPECT_NEAR(frames[1][Joint::head].position.y,
              t_pose_model()[body::index(Bone::head)].translation.y -
                  body::Skeleton::default_humanoid().rest_offset[body::index(Bone::hips)].y + 1.0f,
              1e-5f);
}

TEST(VmcDecoder, UnknownBonesAndAddressesAreCountedAndIgnored) {
  lo_bundle b = lo_bundle_new(kImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", transform_message("LastBone", glm::vec3(0.0f), kIdentity));
  lo_message blend = lo_message_new();
  lo_message_add_string(blend, "Joy");
  lo_message_add_float(blend, 0.5f);
  lo_bundle_add_message(b, "/VMC/Ext/Blend/Val", blend);
  lo_bundle_add_message(b, "/VMC/Ext/Blend/Apply", lo_message_new());

  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(serialise(b), 0, frames).ok());
  EXPECT_TRUE(frames.empty());  // no known bone, no frame
  EXPECT_EQ(decoder.counters().unknown_bones, 1u);
  EXPECT_EQ(decoder.counters().unknown_addresses, 2u);
  EXPECT_EQ(decoder.counters().frames, 0u);
  EXPECT_EQ(decoder.counters().malformed, 0u);
}

TEST(VmcDecoder, RefusesGarbage) {
  VmcDecoder decoder("vmc: test");
  const std::string text = "hello world!";
  const std::string msg = decode_error(Bytes(text.begin(), text.end()), decoder);
  EXPECT_THAT(msg, HasSubstr("vmc: test: datagram 1, byte 0: "));
  EXPECT_THAT(msg, HasSubstr("neither an OSC message"));
  EXPECT_THAT(decode_error(Bytes{}, decoder), HasSubstr("datagram 2, byte 0: empty packet"));
  EXPECT_EQ(decoder.counters().malformed, 2u);
  EXPECT_EQ(decoder.counters().datagrams, 2u);
}

TEST(VmcDecoder, RefusesTruncatedMessagesAndBundles) {
  VmcDecoder decoder;
  Bytes message = serialise(transform_message("Head", glm::vec3(0.0f), kIdentity), "/VMC/Ext/Bone/Pos");
  message.resize(message.size() - 4);
  EXPECT_THAT(decode_error(message, decoder), HasSubstr("byte 0: liblo refuses the message"));

  Bytes bundle = t_pose_datagram();
  bundle.resize(bundle.size() - 8);
  EXPECT_THAT(decode_error(bundle, decoder), HasSubstr("bytes left in the bundle"));

  Bytes header(bundle.begin(), bundle.begin() + 12);
  EXPECT_THAT(decode_error(header, decoder),
              HasSubstr("byte 0: bundle header truncated (12 bytes, need 16)"));

  Bytes size_cut(bundle.begin(), bundle.begin() + 18);
  EXPECT_THAT(decode_error(size_cut, decoder),
              HasSubstr("byte 16: bundle element size truncated (2 bytes left)"));
}

TEST(VmcDecoder, RefusesWrongTypeTagsForKnownAddresses) {
  VmcDecoder decoder;
  lo_message ints = lo_message_new();
  lo_message_add_string(ints, "Head");
  for (int i = 0; i < 7; ++i) lo_message_add_int32(ints, 0);
  EXPECT_THAT(decode_error(serialise(ints, "/VMC/Ext/Bone/Pos"), decoder),
              HasSubstr("byte 0: /VMC/Ext/Bone/Pos wants type tags 'sfffffff', got 'siiiiiii'"));

  lo_message short_root = lo_message_new();
  lo_message_add_string(short_root, "root");
  lo_message_add_float(short_root, 1.0f);
  EXPECT_THAT(decode_error(serialise(short_root, "/VMC/Ext/Root/Pos"), decoder),
              HasSubstr("/VMC/Ext/Root/Pos wants type tags 'sfffffff' (+ more f), got 'sf'"));

  lo_message time = lo_message_new();
  lo_message_add_int32(time, 3);
  // Inside a bundle: the offset is the message's, after the 16-byte header and its size.
  lo_bundle b = lo_bundle_new(kImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/T", time);
  EXPECT_THAT(decode_error(serialise(b), decoder),
              HasSubstr("byte 20: /VMC/Ext/T wants type tag 'f', got 'i'"));
  EXPECT_EQ(decoder.counters().malformed, 3u);
}

TEST(VmcDecoder, RootMayCarryExtraFloats) {
  lo_message root = transform_message("root", glm::vec3(0.0f, 0.0f, 2.0f), kIdentity);
  for (int i = 0; i < 6; ++i) lo_message_add_float(root, 1.0f);  // VMC 2.1: scale and offset
  lo_bundle b = lo_bundle_new(kImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Root/Pos", root);
  lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos",
                        transform_message("Hips", glm::vec3(0.0f, 1.0f, 0.0f), kIdentity));
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(serialise(b), 0, frames).ok());
  ASSERT_EQ(frames.size(), 1u);
  expect_near(frames[0][Joint::torso].position, glm::vec3(0.0f, 1.0f, 2.0f), "torso");
}

TEST(VmcDecoder, RefusesNonFiniteNumbersAndNullRotations) {
  VmcDecoder decoder;
  EXPECT_THAT(decode_error(serialise(transform_message("Head", glm::vec3(0.0f, NAN, 0.0f), kIdentity),
                                     "/VMC/Ext/Bone/Pos"),
                           decoder),
              HasSubstr("/VMC/Ext/Bone/Pos argument 2 is not finite"));
  EXPECT_THAT(
      decode_error(serialise(transform_message("Head", glm::vec3(0.0f), glm::quat(0.0f, 0.0f, 0.0f, 0.0f)),
                             "/VMC/Ext/Bone/Pos"),
                   decoder),
      HasSubstr("rotation is no quaternion"));
}

TEST(VmcDecoder, RefusesHugeBundleElementSizes) {
  Bytes bundle = {'#', 'b', 'u', 'n', 'd',  'l',  'e',  0,    0,   0,   0, 0,
                  0,   0,   0,   1,   0x7f, 0xff, 0xff, 0xf0, '/', 'x', 0, 0};
  VmcDecoder decoder;
  EXPECT_THAT(decode_error(bundle, decoder),
              HasSubstr("byte 16: bundle element size 2147483632 exceeds the 4 bytes left in the bundle"));
  bundle[16] = 0xff;  // negative as int32
  EXPECT_THAT(decode_error(bundle, decoder), HasSubstr("is not a positive multiple of 4"));
  bundle[16] = 0;
  bundle[17] = 0;
  bundle[18] = 0;
  bundle[19] = 3;
  EXPECT_THAT(decode_error(bundle, decoder),
              HasSubstr("bundle element size 3 is not a positive multiple of 4"));
}

TEST(VmcDecoder, RefusesBundlesNestedTooDeep) {
  lo_bundle inner = lo_bundle_new(kImmediate);
  lo_bundle_add_message(inner, "/VMC/Ext/Bone/Pos", transform_message("Head", glm::vec3(0.0f), kIdentity));
  for (int i = 1; i <= kMaxVmcBundleDepth; ++i) {  // kMaxVmcBundleDepth + 1 levels in all
    lo_bundle outer = lo_bundle_new(kImmediate);
    lo_bundle_add_bundle(outer, inner);
    inner = outer;
  }
  VmcDecoder decoder;
  EXPECT_THAT(decode_error(serialise(inner), decoder), HasSubstr("bundles nested deeper than 8 levels"));
}

TEST(VmcDecoder, RefusedDatagramChangesNothing) {
  VmcDecoder decoder;
  std::vector<body::BodyFrame> frames;
  ASSERT_TRUE(decoder.on_datagram(t_pose_datagram(), 0, frames).ok());
  // A bundle that moves the head, then has a bad message: refused whole.
  lo_bundle b = lo_bundle_new(kImmediate);
  lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", transform_message("Head", glm::vec3(5.0f), kIdentity));
  lo_message bad = lo_message_new();
  lo_message_add_string(bad, "Hips");
  lo_bundle_add_message(b, "/VMC/Ext/Bone/Pos", bad);
  EXPECT_THAT(decode_error(serialise(b), decoder), HasSubstr("got 's'"));
  lo_bundle hips_only = lo_bundle_new(kImmediate);
  lo_bundle_add_message(
      hips_only, "/VMC/Ext/Bone/Pos",
      transform_message("Hips", site_to_unity(body::Skeleton::default_humanoid().rest_offset[0]), kIdentity));
  ASSERT_TRUE(decoder.on_datagram(serialise(hips_only), 1, frames).ok());
  ASSERT_EQ(frames.size(), 2u);
  expect_t_pose_joints(frames[1], Bone::chest);
}

TEST(VmcDecoder, RefusesOversizedDatagrams) {
  VmcDecoder decoder;
  EXPECT_THAT(decode_error(Bytes(kMaxVmcDatagramBytes + 4, '/'), decoder),
              HasSubstr("65540 bytes exceed the limit of 65536"));
}

}  // namespace
}  // namespace rhp::acquire
