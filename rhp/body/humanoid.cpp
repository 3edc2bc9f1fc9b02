#include "rhp/body/humanoid.h"

#include <vector>

namespace rhp::body {
namespace {

struct BoneInfo {
  std::string_view name;
  std::optional<Bone> parent;
  bool required;
  BodyPart part;
};

using B = Bone;
using P = BodyPart;

constexpr std::array<BoneInfo, kBoneCount> kBones = {{
    {"hips", kNoParent, true, P::torso},
    {"spine", B::hips, true, P::torso},
    {"chest", B::spine, false, P::torso},
    {"upperChest", B::chest, false, P::torso},
    {"neck", B::upper_chest, false, P::head},
    {"head", B::neck, true, P::head},
    {"leftEye", B::head, false, P::head},
    {"rightEye", B::head, false, P::head},
    {"jaw", B::head, false, P::head},
    {"leftUpperLeg", B::hips, true, P::left_leg},
    {"leftLowerLeg", B::left_upper_leg, true, P::left_leg},
    {"leftFoot", B::left_lower_leg, true, P::left_leg},
    {"leftToes", B::left_foot, false, P::left_leg},
    {"rightUpperLeg", B::hips, true, P::right_leg},
    {"rightLowerLeg", B::right_upper_leg, true, P::right_leg},
    {"rightFoot", B::right_lower_leg, true, P::right_leg},
    {"rightToes", B::right_foot, false, P::right_leg},
    {"leftShoulder", B::upper_chest, false, P::left_arm},
    {"leftUpperArm", B::left_shoulder, true, P::left_arm},
    {"leftLowerArm", B::left_upper_arm, true, P::left_arm},
    {"leftHand", B::left_lower_arm, true, P::left_hand},
    {"leftThumbMetacarpal", B::left_hand, false, P::left_hand},
    {"leftThumbProximal", B::left_thumb_metacarpal, false, P::left_hand},
    {"leftThumbDistal", B::left_thumb_proximal, false, P::left_hand},
    {"leftIndexProximal", B::left_hand, false, P::left_hand},
    {"leftIndexIntermediate", B::left_index_proximal, false, P::left_hand},
    {"leftIndexDistal", B::left_index_intermediate, false, P::left_hand},
    {"leftMiddleProximal", B::left_hand, false, P::left_hand},
    {"leftMiddleIntermediate", B::left_middle_proximal, false, P::left_hand},
    {"leftMiddleDistal", B::left_middle_intermediate, false, P::left_hand},
    {"leftRingProximal", B::left_hand, false, P::left_hand},
    {"leftRingIntermediate", B::left_ring_proximal, false, P::left_hand},
    {"leftRingDistal", B::left_ring_intermediate, false, P::left_hand},
    {"leftLittleProximal", B::left_hand, false, P::left_hand},
    {"leftLittleIntermediate", B::left_little_proximal, false, P::left_hand},
    {"leftLittleDistal", B::left_little_intermediate, false, P::left_hand},
    {"rightShoulder", B::upper_chest, false, P::right_arm},
    {"rightUpperArm", B::right_shoulder, true, P::right_arm},
    {"rightLowerArm", B::right_upper_arm, true, P::right_arm},
    {"rightHand", B::right_lower_arm, true, P::right_hand},
    {"rightThumbMetacarpal", B::right_hand, false, P::right_hand},
    {"rightThumbProximal", B::right_thumb_metacarpal, false, P::right_hand},
    {"rightThumbDistal", B::right_thumb_proximal, false, P::right_hand},
    {"rightIndexProximal", B::right_hand, false, P::right_hand},
    {"rightIndexIntermediate", B::right_index_proximal, false, P::right_hand},
    {"rightIndexDistal", B::right_index_intermediate, false, P::right_hand},
    {"rightMiddleProximal", B::right_hand, false, P::right_hand},
    {"rightMiddleIntermediate", B::right_middle_proximal, false, P::right_hand},
    {"rightMiddleDistal", B::right_middle_intermediate, false, P::right_hand},
    {"rightRingProximal", B::right_hand, false, P::right_hand},
    {"rightRingIntermediate", B::right_ring_proximal, false, P::right_hand},
    {"rightRingDistal", B::right_ring_intermediate, false, P::right_hand},
    {"rightLittleProximal", B::right_hand, false, P::right_hand},
    {"rightLittleIntermediate", B::right_little_proximal, false, P::right_hand},
    {"rightLittleDistal", B::right_little_intermediate, false, P::right_hand},
}};

constexpr bool parents_precede_children() {
  for (int i = 0; i < kBoneCount; ++i) {
    if (kBones[i].parent && index(*kBones[i].parent) >= i) return false;
  }
  return true;
}
static_assert(parents_precede_children(), "bone order must put parents first");

constexpr int count_required() {
  int n = 0;
  for (const auto& b : kBones) n += b.required ? 1 : 0;
  return n;
}
static_assert(count_required() == kRequiredBoneCount, "VRM 1.0 has 15 required bones");

constexpr std::array<std::string_view, kBodyPartCount> kPartNames = {
    "head", "torso", "left_arm", "right_arm", "left_hand", "right_hand", "left_leg", "right_leg"};

struct PartTable {
  std::array<std::vector<Bone>, kBodyPartCount> bones;
  PartTable() {
    for (int i = 0; i < kBoneCount; ++i)
      bones[static_cast<int>(kBones[i].part)].push_back(static_cast<Bone>(i));
  }
};
const PartTable& part_table() {
  static const PartTable table;
  return table;
}

}  // namespace

std::string_view vrm_name(Bone b) { return kBones[index(b)].name; }

std::optional<Bone> bone_from_vrm_name(std::string_view name) {
  for (int i = 0; i < kBoneCount; ++i) {
    if (kBones[i].name == name) return static_cast<Bone>(i);
  }
  return std::nullopt;
}

bool is_required(Bone b) { return kBones[index(b)].required; }
std::optional<Bone> parent(Bone b) { return kBones[index(b)].parent; }

std::string_view part_name(BodyPart p) { return kPartNames[static_cast<int>(p)]; }

std::optional<BodyPart> part_from_name(std::string_view name) {
  for (int i = 0; i < kBodyPartCount; ++i) {
    if (kPartNames[i] == name) return static_cast<BodyPart>(i);
  }
  return std::nullopt;
}

std::string to_string(PartMask parts) {
  std::string out;
  for (int i = 0; i < kBodyPartCount; ++i) {
    const auto p = static_cast<BodyPart>(i);
    if (!parts.contains(p)) continue;
    if (!out.empty()) out += ", ";
    out += part_name(p);
  }
  return out;
}

BodyPart part_of(Bone b) { return kBones[index(b)].part; }

std::span<const Bone> bones_of(BodyPart p) { return part_table().bones[static_cast<int>(p)]; }

BoneMask bones_of(PartMask parts) {
  BoneMask mask = 0;
  for (int i = 0; i < kBoneCount; ++i) {
    if (parts.contains(kBones[i].part)) mask |= BoneMask{1} << i;
  }
  return mask;
}

}  // namespace rhp::body
