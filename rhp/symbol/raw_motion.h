// rhp::symbol — raw body parts (paper 3.2): in a dance lesson or rehabilitation
// a part's captured motion travels as it is instead of as symbols. Positions of
// a BodyFrame → local bone rotations (RawPartEncoder) → "smallest three"
// quantised message (encode_raw / decode_raw), sent every raw_rate_divisor ticks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <span>
#include <vector>

#include "rhp/body/body_frame.h"
#include "rhp/body/humanoid.h"
#include "rhp/body/pose.h"
#include "rhp/core/binary.h"
#include "rhp/core/expected.h"
#include "rhp/core/fixed_vector.h"
#include "rhp/symbol/transfer_rules.h"

namespace rhp::symbol {

// ---- Which bones travel -------------------------------------------------------

// The bones whose rotations positions can determine, per part:
//   head: neck, head           torso: spine, chest
//   left/right_arm: upper_arm, lower_arm
//   left/right_leg: upper_leg, lower_leg
// Hands carry nothing: a BodyFrame has one point per hand (the wrist), so neither
// the hand's own rotation nor any finger is visible. Feet and toes are left out
// for the same reason (one point per foot), as are hips, upper_chest and the
// shoulders (they stay at identity: see RawPartEncoder).
inline constexpr body::PartMask kRawEncodableParts = {body::BodyPart::head,     body::BodyPart::torso,
                                                      body::BodyPart::left_arm, body::BodyPart::right_arm,
                                                      body::BodyPart::left_leg, body::BodyPart::right_leg};
inline constexpr std::size_t kMaxRawBonesPerPart = 2;
inline constexpr std::size_t kMaxRawBones = 12;  // 6 encodable parts x 2 bones
static_assert(kMaxRawBones == 6 * kMaxRawBonesPerPart, "every encodable part carries at most two bones");
// The bones `p` carries, in bone order; empty for the hands.
std::span<const body::Bone> raw_bones_of(body::BodyPart p);
// The bones `parts` carries (parts outside kRawEncodableParts add nothing), in bone order.
std::size_t raw_bone_count(body::PartMask parts);

// ---- The message ----------------------------------------------------------------

struct RawBoneRotation {
  body::Bone bone = body::Bone::hips;
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // local, VRM normalised frame (identity = T-pose)
  friend bool operator==(const RawBoneRotation&, const RawBoneRotation&) = default;
};

// One tick's raw parts. `bones` holds exactly the bones of raw_bones_of(parts) in
// bone order (encode_raw asserts it; decode_raw and RawPartEncoder produce it).
struct RawPartFrame {
  body::PartMask parts;
  FixedVector<RawBoneRotation, kMaxRawBones> bones;
};

// Wire format (little-endian bit order: bit 0 of byte 0 first):
//   u8  version (kRawMotionVersion)
//   u8  part mask (bit i = BodyPart i), only kRawEncodableParts bits
//   per bone, in bone order: 2-bit index of the dropped component (0 w, 1 x,
//   2 y, 3 z) then the other three in order as B-bit two's complement integers
//   v ≈ c * (2^(B-1) - 1) * sqrt(2), |v| <= 2^(B-1) - 1; the quaternion is
//   negated first so the dropped (largest) component is positive and is
//   rebuilt as sqrt(1 - sum of the others' squares).
//   padding bits up to the next byte, all zero.
// A code is canonical when rounding its decoded rotation gives it back, i.e.
// the rebuilt component is the largest (ties: the lowest index). The encoder
// writes, of the codes within one step of the rounded one, the canonical one
// nearest the rotation; the decoder refuses any other.
// B is 10 when the message fits kRawCommandBytes at 10 bits (up to 7 bones:
// two legs = 18 bytes), else 9 (8 bones: arms + legs = 31 bytes; 12 bones, all
// six parts, = 46 bytes, which is over the net's command cap: send fewer parts).
inline constexpr std::uint8_t kRawMotionVersion = 1;
inline constexpr std::size_t kRawCommandBytes = 32;  // the net layer's command size cap
inline constexpr std::size_t kRawHeaderBytes = 2;
inline constexpr int kRawFineBits = 10;
inline constexpr int kRawCoarseBits = 9;
// Worst-case angle between a unit rotation and its decoded form, degrees. The
// dropped component can be as small as 1/2, and rebuilding it from the other
// three doubles their error in the worst direction: with h = 1/((2^(B-1)-1)√2)
// the first-order bound is 2 · 2 · (√3/2)·h rad = 0.27° at 10 bits, 0.55° at 9.
// Choosing the best of the neighbouring codes (encode_raw does) brings the
// measured worst case to about 0.20° and 0.42° (means 0.083° and 0.17°);
// raw_motion_test prints the figures over 10^4 random rotations and checks
// them against these bounds.
inline constexpr double kRawFineErrorBoundDegrees = 0.25;
inline constexpr double kRawCoarseErrorBoundDegrees = 0.5;

// Bits per component for a message carrying `bone_count` bones (10 or 9).
int raw_component_bits(std::size_t bone_count);
// The encoded size of a frame of `parts` (kRawEncodableParts bits only).
std::size_t raw_message_size(body::PartMask parts);
inline constexpr std::size_t kMaxRawMessageBytes =
    kRawHeaderBytes + (kMaxRawBones * (2 + 3 * kRawCoarseBits) + 7) / 8;

// Appends the message. `frame` must be well formed (asserted: parts within
// kRawEncodableParts, bones as described above, rotations finite and non-zero;
// they are normalised here). Allocates only if `w`'s vector must grow.
void encode_raw(const RawPartFrame& frame, BinaryWriter& w);
// Decodes one whole message into `out` (cleared first; left empty on failure).
// Refuses a wrong version, part bits that carry no rotations, truncation,
// trailing bytes, non-zero padding and non-canonical rotations (a component of
// -2^(B-1), squares summing over 1, or a dropped component that is not the one
// a valid encoder drops), each message naming the byte offset:
// "raw motion message: truncated: needs 18 bytes, has 10 at byte 10".
// Every encode_raw output decodes, and re-encoding a decoded frame gives the same bytes.
Status decode_raw(std::span<const std::uint8_t> data, RawPartFrame& out);

// Writes the frame's rotations into `pose` (other bones untouched).
void apply_raw(const RawPartFrame& frame, body::Pose& pose);

// ---- From positions to rotations ------------------------------------------------

// Turns BodyFrame positions into local rotations of the encodable bones.
// Joints are bone origins of the skeleton: head = head, torso = chest, elbow =
// lower_arm, hand = hand (the wrist), knee = lower_leg, foot = foot (the ankle).
// A BodyFrame has no shoulders or hips, so they are estimated from the torso
// and the skeleton's rest offsets, with the hips and the shoulders at their rest
// rotation (positions cannot show the pelvis turning): the trunk lean (torso →
// head, against the rest chest → head direction) is split evenly between spine
// and chest; the hip joint is then torso minus the rotated spine/chest offsets
// plus the upper leg's rest offset, and the shoulder joint is torso plus the
// rotated upper_chest/shoulder/upper_arm offsets. The head turn comes from
// `facing` when its confidence is above 0 (swing from +Z, split evenly between
// neck and head); without it the head follows the trunk (neck and head at
// identity): with only the torso and head points a neck bend cannot be told
// from a lean. Every rotation is the minimal-twist swing from the rest bone
// direction to the observed one in the parent's frame, so twist about a bone is
// never guessed. A joint not seen (confidence 0, non-finite, or closer than 1 mm
// to the joint it is measured from) leaves the bones it drives at their last
// rotation (identity before the first sighting).
// A skeleton whose person differs in size from the one captured tilts the
// estimated thighs and upper arms a little; use the person's own skeleton if known.
class RawPartEncoder {
 public:
  // The skeleton is copied; its bones used above must not have zero length
  // (asserted: skeletons come from builders that refuse degenerate bones, and
  // default_humanoid() is fine).
  explicit RawPartEncoder(const body::Skeleton& skeleton);

  // Estimates all encodable bones from `frame`, then writes `parts`'
  // (kRawEncodableParts bits only; others dropped) into `out`. No allocation.
  void encode(const body::BodyFrame& frame, body::PartMask parts, RawPartFrame& out);
  // Every bone's estimated local rotation after the last encode() (identity for
  // bones positions cannot determine).
  const body::Pose& pose() const { return pose_; }
  // Forgets the last rotations.
  void reset() { pose_ = body::Pose::identity(); }

 private:
  void estimate(const body::BodyFrame& frame);

  body::Skeleton skeleton_;
  body::Pose pose_;
};

// ---- Rate -----------------------------------------------------------------------

// Whether raw parts are due on `tick`: tick % situation.raw_rate_divisor() == 0
// (negative ticks follow the same rule). Says nothing about whether the
// situation has raw parts at all.
bool raw_due(const Situation& situation, std::int64_t tick);

// Per tick, the encoded raw parts of the current situation, only when due.
class RawPartStream {
 public:
  explicit RawPartStream(const body::Skeleton& skeleton) : encoder_(skeleton) {
    bytes_.reserve(kMaxRawMessageBytes);
  }

  // The message for `tick` — the situation's raw parts (kRawEncodableParts only)
  // encoded from `frame` — or an empty span when not due or nothing encodable is
  // raw. The span stays valid until the next call. No allocation.
  std::span<const std::uint8_t> update(const Situation& situation, std::int64_t tick,
                                       const body::BodyFrame& frame);
  const RawPartFrame& last_frame() const { return frame_; }

 private:
  RawPartEncoder encoder_;
  RawPartFrame frame_;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace rhp::symbol
