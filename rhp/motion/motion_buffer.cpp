#include "rhp/motion/motion_buffer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rhp::motion {
namespace {

constexpr double kForever = std::numeric_limits<double>::infinity();

// Keys of a playing motion: segment 0 comes from the track (it starts at the
// posture the motion started from), the last segment and the end too (they
// may be aimed); the segments between are the clip's.
template <typename Track>
glm::quat sample_track(std::span<const Key> keys, const Track& tr, float u) {
  const std::size_t n = keys.size();
  if (!(u > 0.0f)) return tr.first.start;
  if (u >= keys[n - 1].frame) return tr.end;
  std::size_t k = 0;
  while (keys[k + 1].frame <= u) ++k;
  const Segment& seg = k == 0 ? tr.first : (k + 2 == n ? tr.last : keys[k].segment);
  return rotate_along(seg, (u - keys[k].frame) * keys[k].inv_span);
}

bool same_rotation(const glm::quat& a, const glm::quat& b) { return a == b || a == -b; }

float evaluate_timing(const Bezier& f, double s) { return evaluate(f, static_cast<float>(s)); }

}  // namespace

MotionBuffer::MotionBuffer(const body::Pose& initial) : posture_(initial) { part_free_.fill(-kForever); }

std::size_t MotionBuffer::entry_count() const {
  return channels_.empty() ? 0 : static_cast<std::size_t>(channels_[channels_.size() - 1].entry) + 1;
}

body::PartMask MotionBuffer::entry_parts(std::size_t entry) const {
  body::PartMask parts;
  for (const MotionChannel& c : channels_) {
    if (c.entry == entry) parts = parts | c.parts;
  }
  return parts;
}

body::BoneMask MotionBuffer::driven_bones() const {
  body::BoneMask bones = 0;
  for (const MotionChannel& c : channels_) {
    if (c.playing) bones |= c.bones;
  }
  return bones;
}

void MotionBuffer::start(MotionChannel& c, double start_tick, const body::Pose& from) {
  c.entry = 0;
  c.playing = true;
  c.start_tick = start_tick;
  c.bones = 0;
  const MotionClip& clip = *c.motion.clip;
  const body::BoneMask allowed = body::bones_of(c.parts);
  c.hold_bones = c.loops() ? c.motion.hold->bones() & allowed : 0;
  for (const BoneChannel& ch : clip.channels()) {
    const body::BoneMask bit = body::bone_bit(ch.bone);
    if ((allowed & bit) == 0) continue;
    const auto keys = clip.keys(ch);
    const std::size_t n = keys.size();
    const AimedBone* aimed = nullptr;
    for (const AimedBone& a : c.motion.aimed) {
      if (a.bone == ch.bone) aimed = &a;
    }
    const glm::quat& q0 = from[ch.bone];
    // Already where a motionless channel would keep it: nothing to drive.
    if (ch.constant && aimed == nullptr && same_rotation(q0, keys[0].segment.start)) continue;
    // The first key is the posture at hand, so a motion never jumps: a
    // homeward after an aimed outward, an outward after an interrupted one.
    BoneTrack& tr = own_[body::index(ch.bone)];
    tr.end = aimed != nullptr ? aimed->rotation : keys[n - 1].segment.start;
    tr.first = make_segment(q0, n == 2 ? tr.end : keys[1].segment.start);
    if (n == 2) {
      tr.last = tr.first;
    } else {
      tr.last = aimed != nullptr ? make_segment(keys[n - 2].segment.start, tr.end) : keys[n - 2].segment;
    }
    c.bones |= bit;
  }
}

void MotionBuffer::evaluate(const MotionChannel& c, double tick, body::Pose& out) const {
  const Motion& m = c.motion;
  const double span = m.duration_ticks > 1 ? static_cast<double>(m.duration_ticks - 1) : 0.0;
  const double elapsed = tick - c.start_tick;
  if (c.loops() && elapsed > span) {
    // The hold loops at its authored speed, one frame a tick, period M-1.
    const MotionClip& hold = *m.hold;
    const double period = static_cast<double>(hold.frames() - 1);
    const double phase = std::fmod(elapsed - span, period) / period;
    const float u = evaluate_timing(m.hold_timing, phase) * static_cast<float>(period);
    for (const BoneChannel& ch : hold.channels()) {
      if ((c.hold_bones & body::bone_bit(ch.bone)) == 0) continue;
      out[ch.bone] = sample_keys(hold.keys(ch), u);
    }
    return;
  }
  const double s = span > 0.0 ? std::clamp(elapsed / span, 0.0, 1.0) : 1.0;
  const MotionClip& clip = *m.clip;
  // f once per motion per frame; resampling maps tick i of D onto authored frame f·(M-1).
  const float u = evaluate_timing(m.timing, s) * static_cast<float>(clip.frames() - 1);
  // Fusion weight over the outward's own frames: the paper's f(i) = i/(M-1)
  // with the linear curve. Evaluated only while fusing.
  const float w = c.fused != 0 ? evaluate_timing(m.fusion_timing, s) : 1.0f;
  for (const BoneChannel& ch : clip.channels()) {
    const body::BoneMask bit = body::bone_bit(ch.bone);
    if ((c.bones & bit) == 0) continue;
    const int b = body::index(ch.bone);
    const BoneTrack& tr = (c.lent & bit) != 0 ? lent_[b] : own_[b];
    glm::quat q = sample_track(clip.keys(ch), tr, u);
    // The homeward wrote Q_h(i) into `out` just before (it plays earlier in line).
    if ((c.fused & bit) != 0) q = blend(out.rotation[b], q, w);
    out.rotation[b] = q;
  }
}

void MotionBuffer::take_bones(std::size_t owner, body::BoneMask bones) {
  if (bones == 0) return;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    MotionChannel& x = channels_[i];
    if (i == owner || !x.playing) continue;
    x.bones &= ~bones;
    x.lent &= ~bones;
    // A homeward that lent everything it had and holds no part has no work left.
    if (x.bones == 0 && x.parts.empty()) done_[i] = true;
  }
}

void MotionBuffer::end_fusion(std::size_t i) {
  MotionChannel& c = channels_[i];
  c.fused = 0;
  // The outward has arrived: the homeward stops writing the bones they shared.
  // Bones only the homeward drives go on back to neutral.
  take_bones(i, c.bones | c.hold_bones);
}

std::size_t MotionBuffer::insert(const MotionChannel& c) {
  const bool pushed = channels_.push_back(c);
  RHP_ASSERT(pushed, "MotionBuffer::insert: capacity is checked before");
  // Keep line order (entry, then serial); the new channel has the largest serial.
  std::size_t i = channels_.size() - 1;
  while (i > 0 && channels_[i - 1].entry > channels_[i].entry) {
    std::swap(channels_[i - 1], channels_[i]);
    std::swap(done_[i - 1], done_[i]);
    --i;
  }
  return i;
}

void MotionBuffer::remove_done() {
  std::size_t out = 0;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (done_[i]) continue;
    if (out != i) channels_[out] = channels_[i];
    ++out;
  }
  while (channels_.size() > out) channels_.erase(channels_.size() - 1);
  done_.fill(false);
}

void MotionBuffer::promote() {
  bool moved = false;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    MotionChannel& q = channels_[i];
    if (q.playing) continue;
    // Its place is right after the last motion ahead of it that it collides with.
    int last = -1;
    for (std::size_t k = 0; k < i; ++k) {
      if (channels_[k].parts.intersects(q.parts)) last = std::max(last, static_cast<int>(channels_[k].entry));
    }
    const auto entry = static_cast<std::uint8_t>(last + 1);
    if (entry == q.entry) continue;
    q.entry = entry;
    moved = true;
    if (entry != 0) continue;
    // It starts when the last of its parts came free, not at this frame.
    double start_tick = q.motion.tick;
    for (int p = 0; p < body::kBodyPartCount; ++p) {
      if (q.parts.contains(static_cast<body::BodyPart>(p))) start_tick = std::max(start_tick, part_free_[p]);
    }
    start(q, start_tick, posture_);
    take_bones(i, q.bones);
  }
  if (!moved) return;
  // Small and nearly sorted: insertion sort, no allocation.
  for (std::size_t i = 1; i < channels_.size(); ++i) {
    for (std::size_t k = i; k > 0; --k) {
      const MotionChannel& a = channels_[k - 1];
      const MotionChannel& b = channels_[k];
      if (a.entry < b.entry || (a.entry == b.entry && a.serial < b.serial)) break;
      std::swap(channels_[k - 1], channels_[k]);
      std::swap(done_[k - 1], done_[k]);
    }
  }
}

PushResult MotionBuffer::push(const Motion& m) {
  RHP_ASSERT(m.clip != nullptr, "MotionBuffer::push: a motion needs a clip");
  if (channels_.full()) {
    ++dropped_;
    return PushResult::dropped;
  }
  MotionChannel n;
  n.motion = m;
  n.parts = m.parts;
  n.serial = serial_++;

  // A homeward over its own running outward takes over at once, from the
  // posture the outward has at the homeward's tick.
  if (m.phase == behavior::Phase::homeward) {
    std::size_t own = channels_.size();
    bool others = false;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const MotionChannel& c = channels_[i];
      if (!c.playing || !c.parts.intersects(m.parts)) continue;
      if (c.motion.action == m.action && c.motion.phase == behavior::Phase::outward &&
          own == channels_.size()) {
        own = i;
      } else {
        others = true;
      }
    }
    if (own != channels_.size() && !others) {
      body::Pose from = posture_;
      evaluate(channels_[own], std::max(static_cast<double>(m.tick), tick_), from);
      channels_.erase(own);  // done_ is all false outside advance(): nothing to shift
      start(n, m.tick, from);
      // Everything in its parts is the homeward's now, fused leftovers included.
      take_bones(insert(n), body::bones_of(m.parts));
      remove_done();
      return PushResult::replaced;
    }
  }

  int last = -1;
  bool only_playing_homewards = true;
  for (const MotionChannel& c : channels_) {
    if (!c.parts.intersects(m.parts)) continue;
    last = std::max(last, static_cast<int>(c.entry));
    if (!c.playing || c.motion.phase != behavior::Phase::homeward) only_playing_homewards = false;
  }

  if (last < 0) {
    start(n, m.tick, posture_);
    take_bones(insert(n), n.bones);
    remove_done();
    return PushResult::unified;
  }

  if (m.phase == behavior::Phase::outward && only_playing_homewards) {
    // Fusion (paper 4.2.3): the homeward goes on writing Q_h(i) for the bones
    // it shares with the outward, which blends from there to its own Q_o(i).
    const body::BoneMask mine = body::bones_of(m.parts);
    body::BoneMask shared = 0;
    for (MotionChannel& h : channels_) {
      if (!h.parts.intersects(m.parts)) continue;
      const body::BoneMask give = h.bones & mine;
      for (int b = 0; b < body::kBoneCount; ++b) {
        const body::BoneMask bit = body::BoneMask{1} << b;
        if ((give & bit) != 0 && (h.lent & bit) == 0) lent_[b] = own_[b];
      }
      h.lent |= give;
      h.parts = h.parts.without(m.parts);
      shared |= give;
    }
    start(n, m.tick, posture_);
    n.fused = shared & n.bones;
    take_bones(insert(n), n.bones & ~n.fused);
    remove_done();
    return PushResult::fused;
  }

  if (last + 1 >= static_cast<int>(kMaxBufferedMotions)) {
    ++dropped_;
    return PushResult::dropped;
  }
  n.entry = static_cast<std::uint8_t>(last + 1);
  insert(n);
  return PushResult::queued;
}

void MotionBuffer::advance(double tick) {
  if (!(tick >= tick_)) tick = tick_;  // non-decreasing; NaN stays put
  tick_ = tick;
  // Motions that end by `tick` write their last posture at their own end and
  // leave; waiting motions move up and may end too. Each pass removes at least one.
  for (std::size_t pass = 0; pass <= kMaxChannels; ++pass) {
    bool removed = false;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      MotionChannel& c = channels_[i];
      if (!c.playing || done_[i]) continue;
      const double end = c.loops() ? kForever : c.clip_end();
      if (tick < end) continue;
      evaluate(c, end, posture_);
      if (c.fused != 0) end_fusion(i);
      for (int p = 0; p < body::kBodyPartCount; ++p) {
        if (c.parts.contains(static_cast<body::BodyPart>(p))) part_free_[p] = std::max(part_free_[p], end);
      }
      done_[i] = true;
      removed = true;
    }
    if (!removed) break;
    remove_done();
    promote();
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    MotionChannel& c = channels_[i];
    if (!c.playing || done_[i]) continue;
    evaluate(c, tick, posture_);
    if (c.fused != 0 && tick >= c.clip_end()) end_fusion(i);
  }
  remove_done();
}

std::string describe(const MotionBuffer& buffer, const MotionModel& model) {
  std::string out;
  std::size_t entry = kMaxBufferedMotions;
  for (const MotionChannel& c : buffer.channels()) {
    if (c.entry != entry) {
      if (!out.empty()) out += "] ";
      out += "[";
      entry = c.entry;
    } else {
      out += " ";
    }
    if (c.motion.phase == behavior::Phase::homeward) out += "~";
    if (c.fused != 0) out += "+";
    out += c.motion.action < model.action_count() ? model.action(c.motion.action).name : std::string("?");
  }
  if (!out.empty()) out += "]";
  return out;
}

}  // namespace rhp::motion
