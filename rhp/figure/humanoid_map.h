// rhp::figure — which joint of a figure plays each VRM humanoid bone: from the
// file's VRM extension, from a pack manifest's bone map, or guessed from common
// rig namings (Mixamo, Rigify, VRoid, CMU BVH), so a user's own avatar can play.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "rhp/body/humanoid.h"
#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"

namespace rhp::figure {

struct HumanoidMap {
  std::array<std::int32_t, body::kBoneCount> joint = unmapped();  // joint index, kNone if unmapped
  std::vector<body::Bone> missing_required;                       // in bone order
  std::string source;                                             // "VRMC_vrm", "VRM 0.x", "manifest", "auto"
  bool vrm0_facing_minus_z = false;

  std::int32_t operator[](body::Bone b) const { return joint[static_cast<std::size_t>(body::index(b))]; }
  bool complete() const { return missing_required.empty(); }
  static std::array<std::int32_t, body::kBoneCount> unmapped() {
    std::array<std::int32_t, body::kBoneCount> a{};
    a.fill(kNone);
    return a;
  }
};

// Guesses from joint names: case-insensitive, separators and a namespace
// ("mixamorig:") ignored. Joints are visited parent-first and the first joint
// to claim a bone keeps it, so no bone or joint is mapped twice.
HumanoidMap map_from_joint_names(const Figure& figure);

// From the figure's VRM extension; an error when a VRM bone's node is not a
// joint of the skeleton. The figure must have a VRM version.
Expected<HumanoidMap> map_from_vrm(const Figure& figure);

// From a manifest's (VRM bone name, joint name) pairs; errors name the unknown
// bone or joint and refuse a bone or joint given twice.
Expected<HumanoidMap> map_from_names(const Figure& figure,
                                     std::span<const std::pair<std::string, std::string>> humanoid_to_joint);

// The VRM extension when the file has one, else the name guess.
Expected<HumanoidMap> map_humanoid(const Figure& figure);

// "leftHand, rightFoot" (for `rhp pack check` and messages); "" when none.
std::string missing_names(const HumanoidMap& map);

}  // namespace rhp::figure
