// rhp::body — the humanoid vocabulary every layer speaks: the 55 VRM 1.0
// humanoid bones (15 required), the body parts the behavior model reasons
// about (sets of bones), and the parent of each bone. Bones are ordered so a
// parent always comes before its children (one forward pass does local-to-model).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace rhp::body {

enum class Bone : std::uint8_t {
  hips,
  spine,
  chest,
  upper_chest,
  neck,
  head,
  left_eye,
  right_eye,
  jaw,
  left_upper_leg,
  left_lower_leg,
  left_foot,
  left_toes,
  right_upper_leg,
  right_lower_leg,
  right_foot,
  right_toes,
  left_shoulder,
  left_upper_arm,
  left_lower_arm,
  left_hand,
  left_thumb_metacarpal,
  left_thumb_proximal,
  left_thumb_distal,
  left_index_proximal,
  left_index_intermediate,
  left_index_distal,
  left_middle_proximal,
  left_middle_intermediate,
  left_middle_distal,
  left_ring_proximal,
  left_ring_intermediate,
  left_ring_distal,
  left_little_proximal,
  left_little_intermediate,
  left_little_distal,
  right_shoulder,
  right_upper_arm,
  right_lower_arm,
  right_hand,
  right_thumb_metacarpal,
  right_thumb_proximal,
  right_thumb_distal,
  right_index_proximal,
  right_index_intermediate,
  right_index_distal,
  right_middle_proximal,
  right_middle_intermediate,
  right_middle_distal,
  right_ring_proximal,
  right_ring_intermediate,
  right_ring_distal,
  right_little_proximal,
  right_little_intermediate,
  right_little_distal,
};

inline constexpr int kBoneCount = 55;
inline constexpr int kRequiredBoneCount = 15;
inline constexpr std::optional<Bone> kNoParent = std::nullopt;

constexpr int index(Bone b) { return static_cast<int>(b); }

// The VRM 1.0 name ("leftUpperArm").
std::string_view vrm_name(Bone b);
std::optional<Bone> bone_from_vrm_name(std::string_view name);
bool is_required(Bone b);
// Parent in the VRM humanoid hierarchy; hips has none. parent(b) < b always.
std::optional<Bone> parent(Bone b);

// Body parts: the unit of collision for the action planner and motion buffer.
enum class BodyPart : std::uint8_t {
  head,
  torso,
  left_arm,
  right_arm,
  left_hand,
  right_hand,
  left_leg,
  right_leg,
};
inline constexpr int kBodyPartCount = 8;

// A set of body parts as a bit mask (bit i = BodyPart i).
class PartMask {
 public:
  constexpr PartMask() = default;
  constexpr explicit PartMask(std::uint16_t bits) : bits_(bits) {}
  constexpr PartMask(std::initializer_list<BodyPart> parts) {
    for (BodyPart p : parts) bits_ |= bit(p);
  }
  static constexpr PartMask all() { return PartMask((1u << kBodyPartCount) - 1u); }

  constexpr std::uint16_t bits() const { return bits_; }
  constexpr bool empty() const { return bits_ == 0; }
  constexpr bool contains(BodyPart p) const { return (bits_ & bit(p)) != 0; }
  constexpr bool intersects(PartMask o) const { return (bits_ & o.bits_) != 0; }
  constexpr PartMask operator|(PartMask o) const { return PartMask(bits_ | o.bits_); }
  constexpr PartMask operator&(PartMask o) const { return PartMask(bits_ & o.bits_); }
  constexpr PartMask without(PartMask o) const { return PartMask(bits_ & ~o.bits_); }
  constexpr bool operator==(const PartMask&) const = default;

 private:
  static constexpr std::uint16_t bit(BodyPart p) {
    return static_cast<std::uint16_t>(1u << static_cast<int>(p));
  }
  std::uint16_t bits_ = 0;
};

std::string_view part_name(BodyPart p);
std::optional<BodyPart> part_from_name(std::string_view name);
// The parts' names in part order, for messages: "left_arm, left_hand"; "" when empty.
std::string to_string(PartMask parts);
// The part a bone belongs to (every bone belongs to exactly one).
BodyPart part_of(Bone b);
// The bones of a part, in bone order.
std::span<const Bone> bones_of(BodyPart p);

// A set of bones as a 64-bit mask (bit i = Bone i).
using BoneMask = std::uint64_t;
constexpr BoneMask bone_bit(Bone b) { return BoneMask{1} << index(b); }
BoneMask bones_of(PartMask parts);

}  // namespace rhp::body
