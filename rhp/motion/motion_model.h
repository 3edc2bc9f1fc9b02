// rhp::motion — the motion model (paper 4.2.1): per avatar, the neutral posture
// and, for every action of the behavior model, an outward, a homeward and
// optionally a looping hold motion as quaternion keyframes with a Bezier timing.
// JSON text → RawMotionModel → build() → immutable MotionModel (format: assets/motion/README.md).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/behavior/behavior_model.h"
#include "rhp/body/humanoid.h"
#include "rhp/body/pose.h"
#include "rhp/core/expected.h"
#include "rhp/motion/bezier.h"
#include "rhp/motion/quaternion_interp.h"

namespace rhp::motion {

// One authored frame is one sim tick when a motion is not resampled; a motion
// is as long as the longest thing the planner may ask for.
inline constexpr std::uint16_t kMaxMotionFrames = behavior::kMaxDurationTicks;
inline constexpr std::size_t kMaxKeysPerMotion = 64;

// ---------------------------------------------------------------------------
// Raw: what the JSON says, types checked, meaning not yet.

struct RawRotation {
  std::string where;  // JSON pointer, for messages
  std::string bone;   // VRM name ("rightUpperArm")
  std::array<double, 4> xyzw{0.0, 0.0, 0.0, 1.0};
};

// Outside RawMotionModel: a nested struct with member initializers is not yet
// constructible inside the class that holds it in a std::optional (clang).
struct RawMotionAim {
  std::string where;
  std::string kind;              // "point" or "look"
  std::string bone, elbow, tip;  // point: the aimed bone, optional two-bone elbow, the tip bone
  std::string neck, head;        // look: optional neck, the head
  double neck_share = 0.4;
};

struct RawMotionModel {
  std::string source;  // file name, for messages
  std::int64_t version = 0;
  std::vector<RawRotation> neutral;
  struct RawMentalTiming {
    std::string where;
    std::string parameter;           // a mental parameter of the behavior model
    std::array<double, 4> offset{};  // dx1, dy1, dx2, dy2 per unit of the parameter
  };
  std::vector<RawMentalTiming> mental_timing;
  std::string fusion_timing_where;
  std::array<double, 4> fusion_timing{0.0, 0.0, 1.0, 1.0};  // the paper's f(i) = i/(M-1)
  struct RawKey {
    std::string where;
    std::int64_t frame = 0;
    std::vector<RawRotation> bones;
  };
  struct RawMotion {
    std::string where;
    bool present = false;
    std::int64_t frames = 0;  // M
    std::string timing_where;
    std::array<double, 4> timing{0.0, 0.0, 1.0, 1.0};  // x1, y1, x2, y2
    std::vector<RawKey> keys;
  };
  using RawAim = RawMotionAim;
  struct RawAction {
    std::string where;
    std::string name;
    RawMotion outward, homeward, hold;
    std::optional<RawAim> aim;
  };
  std::vector<RawAction> actions;
};

// ---------------------------------------------------------------------------
// Runtime.

// One key of one bone's channel, with the segment toward the next key.
struct Key {
  float frame = 0.0f;     // authored frame, 0 .. M-1
  float inv_span = 0.0f;  // 1 / (next key's frame - frame); 0 on the last key
  Segment segment;        // segment.start is this key's rotation
};

// The keys of one bone in one motion. Every channel has a key at frame 0 and
// one at M-1 (the builder adds them where the author left a bone out).
struct BoneChannel {
  body::Bone bone = body::Bone::hips;
  std::uint16_t first_key = 0;
  std::uint16_t key_count = 0;  // >= 2
  bool constant = false;        // every key the same rotation
};

// Keys read at authored frame u (fractional; clamped to the first and last
// key). A key's own frame gives its rotation exactly. No allocation.
glm::quat sample_keys(std::span<const Key> keys, float u);

class MotionClip {
 public:
  std::uint16_t frames() const { return frames_; }  // M
  const Bezier& timing() const { return timing_; }  // f, before mental parameters
  body::BoneMask bones() const { return bones_; }
  std::span<const BoneChannel> channels() const { return channels_; }  // in bone order
  std::span<const Key> keys(const BoneChannel& c) const {
    return std::span<const Key>(keys_).subspan(c.first_key, c.key_count);
  }
  // The channel of `b`, or nullptr when this motion does not drive it.
  const BoneChannel* channel(body::Bone b) const;
  // The bone's posture at authored frame u; `b` must be driven.
  glm::quat sample(body::Bone b, float u) const;

 private:
  friend class MotionModelBuilder;
  std::uint16_t frames_ = 0;
  Bezier timing_;
  body::BoneMask bones_ = 0;
  std::vector<BoneChannel> channels_;
  std::vector<Key> keys_;
};

// Which bones a parameterised outward turns toward its symbol's target.
struct Aim {
  enum class Kind : std::uint8_t { none, point, look };
  Kind kind = Kind::none;
  // point: `bone` turns so bone→tip lines up with the target; `elbow`, if
  // any, bends first so the tip reaches a target within the chain's reach.
  body::Bone bone = body::Bone::hips;
  std::optional<body::Bone> elbow;
  body::Bone tip = body::Bone::hips;
  // look: `head` (and `neck`, taking neck_share of the turn) face the target.
  std::optional<body::Bone> neck;
  body::Bone head = body::Bone::head;
  float neck_share = 0.4f;
};

struct ActionMotion {
  std::string name;
  MotionClip outward;
  MotionClip homeward;             // drives every bone of the action's parts, ending at neutral by default
  std::optional<MotionClip> hold;  // loops from the end of the outward until the homeward
  Aim aim;
};

class MotionModel {
 public:
  // An empty model with no actions (a slot to move a loaded model into).
  MotionModel() = default;

  std::string_view source() const { return source_; }
  // The neutral posture (paper Fig. 3); root translation 0. Bones it does not
  // name are at identity (the VRM T-pose).
  const body::Pose& neutral() const { return neutral_; }
  std::size_t action_count() const { return actions_.size(); }
  // Indexed like the behavior model's actions.
  const ActionMotion& action(behavior::ActionId id) const;
  std::optional<behavior::ActionId> find(std::string_view name) const;
  // Control-point offsets per mental parameter (indexed like the behavior model's).
  std::span<const BezierOffset> mental_timing() const { return mental_timing_; }
  // A clip's f under the given mental parameter values (missing ones count 0).
  Bezier timing(const MotionClip& clip, std::span<const Fixed> mental) const {
    return shifted(clip.timing(), mental_timing_, mental);
  }
  // The weight f of motion fusion (paper 4.2.3) over the outward's frames:
  // linear as in the paper unless the model says otherwise.
  const Bezier& fusion_timing() const { return fusion_timing_; }
  // Checksum of the behavior model it was built against.
  std::uint64_t behavior_checksum() const { return behavior_checksum_; }

 private:
  friend class MotionModelBuilder;
  std::string source_;
  body::Pose neutral_ = body::Pose::identity();
  std::vector<ActionMotion> actions_;
  std::vector<BezierOffset> mental_timing_;
  Bezier fusion_timing_;
  std::uint64_t behavior_checksum_ = 0;
};

// Parses JSON text; `source` names the file in every message
// ("assets/motion/humanoid.json: /actions/pointing/outward/keys/1/frame: must be an integer").
Expected<RawMotionModel> parse_motion_model(std::string_view json_text, std::string_view source);
// Validates against the behavior model (the result keeps no reference to it)
// and builds: quaternions finite, non-zero and
// normalised, consecutive keys sign-flipped for the short way, segments
// precomputed; frames strictly increasing from 0 to M-1; bones known and in
// the action's parts; every behavior action has a motion and vice versa.
Expected<MotionModel> build(const RawMotionModel& raw, const behavior::BehaviorModel& behavior);
// Both, from text.
Expected<MotionModel> motion_model_from_text(std::string_view json_text, std::string_view source,
                                             const behavior::BehaviorModel& behavior);
// Reads a file and does both.
Expected<MotionModel> load_motion_model(const std::string& path, const behavior::BehaviorModel& behavior);

}  // namespace rhp::motion
