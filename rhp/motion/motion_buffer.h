// rhp::motion — the motion buffer (paper 4.2.2) with motion fusion (4.2.3): a
// bounded queue of generated motions whose head gives the posture each frame.
// Motions on disjoint body parts are unified into one entry and play together;
// a colliding motion waits after the last one it collides with; a homeward
// replaces its own running outward at once; an outward over a homeward is fused
// with it. It works per body part: a finished motion leaves the head, and queued
// motions that no longer collide move up, so a looping walk never blocks an arm.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "rhp/behavior/action_event.h"
#include "rhp/body/humanoid.h"
#include "rhp/body/pose.h"
#include "rhp/core/fixed_vector.h"
#include "rhp/motion/bezier.h"
#include "rhp/motion/motion_model.h"
#include "rhp/motion/quaternion_interp.h"

namespace rhp::motion {

// Unified motions waiting in line (entries), and source motions in all of
// them together. The planner keeps at most one action per body part, so a
// well-fed buffer holds one entry of a few channels; the rest is slack for
// callers that queue colliding motions themselves.
inline constexpr std::size_t kMaxBufferedMotions = 8;
inline constexpr std::size_t kMaxChannels = 16;
// Bones whose final key an aimed outward replaces (shoulder + elbow, neck + head).
inline constexpr std::size_t kMaxAimedBones = 2;

struct AimedBone {
  body::Bone bone = body::Bone::hips;
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};  // replaces the clip's last key for this bone
};

// One generated motion: what the motion generator made of one action event.
struct Motion {
  behavior::ActionId action = 0;
  behavior::Phase phase = behavior::Phase::outward;
  body::PartMask parts;
  std::int32_t tick = 0;             // the tick it was planned on: the earliest it starts
  std::uint16_t duration_ticks = 0;  // D: frame i samples authored frame i·(M-1)/(D-1)
  const MotionClip* clip = nullptr;  // in a MotionModel that outlives the buffer
  const MotionClip* hold = nullptr;  // looped after the clip until replaced (outward only)
  Bezier timing;                     // f of the clip, mental parameters applied
  Bezier hold_timing;                // f of one loop of the hold
  Bezier fusion_timing;              // weight of a fusion over the clip (outward only)
  FixedVector<AimedBone, kMaxAimedBones> aimed;
};

// A motion stored in the buffer.
struct MotionChannel {
  Motion motion;
  std::uint32_t serial = 0;  // push order
  std::uint8_t entry = 0;    // 0 = the head, playing; 1.. = waiting
  bool playing = false;
  double start_tick = 0.0;        // when it started (playing only)
  body::PartMask parts;           // parts it holds; a homeward loses parts to the outward fused over it
  body::BoneMask bones = 0;       // bones it writes (playing only)
  body::BoneMask fused = 0;       // outward: bones blended from the homeward's posture toward its own
  body::BoneMask lent = 0;        // homeward: bones it drives only as the other side of a fusion
  body::BoneMask hold_bones = 0;  // bones its hold loop writes (playing only)

  // The tick its clip ends (start + D - 1); a looping hold goes on after it.
  double clip_end() const { return start_tick + (motion.duration_ticks > 1 ? motion.duration_ticks - 1 : 0); }
  bool loops() const { return motion.hold != nullptr; }
};

enum class PushResult : std::uint8_t {
  unified,   // collides with nothing: joined the head and plays now
  queued,    // waits after the last motion it collides with
  replaced,  // a homeward that took over its own running outward
  fused,     // an outward fused with the homeward(s) it collides with
  dropped,   // the buffer was full; nothing changed
};

class MotionBuffer {
 public:
  // `initial` is the posture before any motion (the neutral posture).
  explicit MotionBuffer(const body::Pose& initial);

  // Stores a motion. Its clips must outlive the buffer. No allocation.
  PushResult push(const Motion& m);
  // Moves time to `tick` (fractional; a smaller tick than the last counts as
  // the last): finished motions leave, waiting ones move up, and posture()
  // becomes the posture at `tick`. No allocation.
  void advance(double tick);

  // The posture at the last advance. Bones no motion drives keep their last
  // posture (that is the hold).
  const body::Pose& posture() const { return posture_; }
  // In line order: by entry, then push order.
  std::span<const MotionChannel> channels() const { return channels_.span(); }
  std::size_t entry_count() const;
  body::PartMask entry_parts(std::size_t entry) const;
  // Bones the playing motions write.
  body::BoneMask driven_bones() const;
  // Motions refused because the buffer was full, since construction.
  std::uint32_t dropped() const { return dropped_; }
  double tick() const { return tick_; }

 private:
  // Per bone, the segments of the playing motion that differ from its clip:
  // the first starts at the posture the motion started from, the last ends
  // at an aimed rotation.
  struct BoneTrack {
    Segment first;
    Segment last;
    glm::quat end{1.0f, 0.0f, 0.0f, 0.0f};
  };

  void start(MotionChannel& c, double start_tick, const body::Pose& from);
  void evaluate(const MotionChannel& c, double tick, body::Pose& out) const;
  void end_fusion(std::size_t i);
  // Other playing channels stop writing `bones` (a new owner took them).
  void take_bones(std::size_t owner, body::BoneMask bones);
  // Inserts in line order and returns the index; capacity is checked before.
  std::size_t insert(const MotionChannel& c);
  void remove_done();
  void promote();

  FixedVector<MotionChannel, kMaxChannels> channels_;
  std::array<bool, kMaxChannels> done_{};
  std::array<BoneTrack, body::kBoneCount> own_{};
  std::array<BoneTrack, body::kBoneCount> lent_{};
  std::array<double, body::kBodyPartCount> part_free_{};
  body::Pose posture_;
  double tick_ = 0.0;
  std::uint32_t serial_ = 0;
  std::uint32_t dropped_ = 0;
};

// "[walking pointing] [hands_up]" — entries in line order, each with its
// motions ("~" marks a homeward, "+" a fused outward), for logs and transcripts.
std::string describe(const MotionBuffer& buffer, const MotionModel& model);

}  // namespace rhp::motion
