#include "rhp/voice/jitter_buffer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "rhp/core/assert.h"

namespace rhp::voice {
namespace {

void fill_silence(std::span<Sample> out) { std::fill(out.begin(), out.end(), Sample{0}); }

}  // namespace

void JitterBuffer::History::add(double v) {
  values[next] = v;
  next = (next + 1) % values.size();
  size = std::min(size + 1, values.size());
}

Expected<JitterBuffer> JitterBuffer::create(const JitterConfig& c) {
  const std::string where = "jitter buffer config: ";
  if (!(c.tick_ms > 0.0) || !std::isfinite(c.tick_ms)) return fail(where + "tick_ms must be positive");
  if (c.capacity < 1 || c.capacity > kMaxJitterCapacity) {
    return fail(where + "capacity " + std::to_string(c.capacity) + " outside 1.." +
                std::to_string(kMaxJitterCapacity));
  }
  if (c.window < 1 || c.window > kMaxJitterWindow) {
    return fail(where + "window " + std::to_string(c.window) + " outside 1.." +
                std::to_string(kMaxJitterWindow));
  }
  if (!(c.max_voice_behind_ms >= 0.0) || !std::isfinite(c.max_voice_behind_ms))
    return fail(where + "max_voice_behind_ms must be >= 0");
  if (!(c.min_voice_delay_ms >= 0.0) || !(c.min_voice_delay_ms <= c.max_voice_behind_ms))
    return fail(where + "min_voice_delay_ms must be within 0..max_voice_behind_ms");
  if (!(c.realign_ms >= kFrameMs / 2.0) || !std::isfinite(c.realign_ms))
    return fail(where + "realign_ms must be at least half a frame (10 ms)");
  if (!std::isfinite(c.margin_ms)) return fail(where + "margin_ms must be finite");
  if (c.conceal_frames < 0 || c.conceal_frames > kMaxConcealFrames) {
    return fail(where + "conceal_frames " + std::to_string(c.conceal_frames) + " outside 0.." +
                std::to_string(kMaxConcealFrames));
  }
  auto decoder = VoiceDecoder::create();
  if (!decoder) return decoder.error();
  return JitterBuffer(c, std::move(decoder).value());
}

JitterBuffer::JitterBuffer(const JitterConfig& c, VoiceDecoder decoder)
    : config_(c), decoder_(std::move(decoder)), slots_(c.capacity) {
  for (auto& s : slots_) s.opus.reserve(kMaxOpusBytes);
  lateness_.values.assign(c.window, 0.0);
  offsets_.values.assign(c.window, 0.0);
  scratch_.reserve(c.window);
  voice_delay_ms_ = std::clamp(config_.margin_ms, config_.min_voice_delay_ms, config_.max_voice_behind_ms);
}

JitterBuffer::Slot* JitterBuffer::find(std::uint16_t sequence) {
  for (auto& s : slots_) {
    if (s.used && s.sequence == sequence) return &s;
  }
  return nullptr;
}

JitterBuffer::Slot* JitterBuffer::earliest() {
  Slot* best = nullptr;
  for (auto& s : slots_) {
    if (s.used && (best == nullptr || s.spoken_at < best->spoken_at)) best = &s;
  }
  return best;
}

void JitterBuffer::release(Slot& s) {
  RHP_ASSERT(s.used && held_ > 0, "JitterBuffer: releasing a free slot");
  s.used = false;
  --held_;
}

void JitterBuffer::advance_past(std::uint16_t sequence, double spoken_at) {
  have_last_ = true;
  last_sequence_ = sequence;
  last_spoken_at_ = spoken_at;
}

void JitterBuffer::push(const VoicePacket& p, double presented_tick) {
  ++counts_.received;
  if (p.opus.empty() || p.opus.size() > kMaxOpusBytes) {
    ++counts_.refused;  // decode_voice_packet refuses these; a hand-made packet may not have been through it
    return;
  }
  const double spoken = p.spoken_at();
  const double frame_ticks = kFrameMs / config_.tick_ms;
  // A frame spoken further ahead than the buffer spans could never be held
  // until its turn: a bad tick (a broken or hostile sender). Kept, such frames
  // would sit in slots the real ones need (the oldest are evicted first).
  if (spoken - presented_tick > static_cast<double>(slots_.size()) * frame_ticks) {
    ++counts_.refused;
    return;
  }
  if (Slot* held = find(p.sequence); held != nullptr) {
    ++counts_.duplicate;
    return;
  }
  lateness_.add((presented_tick - spoken) * config_.tick_ms);
  if (have_last_ && sequence_delta(p.sequence, last_sequence_) <= 0) {
    // The sender numbers only the frames it sends, so the slots we concealed
    // at the end of a talkspurt may be the numbers of the next one: a frame
    // marked as a talkspurt start, spoken after the play position, is not late.
    const bool new_talkspurt =
        (p.flags & kTalkspurtStart) != 0 && spoken > last_spoken_at_ + 0.5 * frame_ticks;
    if (!new_talkspurt) {
      ++counts_.late;
      return;
    }
    last_sequence_ = static_cast<std::uint16_t>(p.sequence - 1);
    last_spoken_at_ = spoken - frame_ticks;
  }
  if (held_ == slots_.size()) {
    Slot* oldest = earliest();
    ++counts_.dropped_full;
    if (spoken < oldest->spoken_at) return;  // the newcomer is the oldest
    release(*oldest);
  }
  for (auto& s : slots_) {
    if (s.used) continue;
    s.used = true;
    s.flags = p.flags;
    s.sequence = p.sequence;
    s.spoken_at = spoken;
    s.opus.assign(p.opus.begin(), p.opus.end());  // within the reserved kMaxOpusBytes
    ++held_;
    return;
  }
  RHP_ASSERT(false, "JitterBuffer: no free slot after making room");
}

bool JitterBuffer::try_start(double presented_tick) {
  // Classic adaptive playout: the delay is chosen between talkspurts only, so
  // a talkspurt is never stretched or squeezed while it plays.
  voice_delay_ms_ = std::clamp(lateness_p95_ms() + config_.margin_ms, config_.min_voice_delay_ms,
                               config_.max_voice_behind_ms);
  const double delay_ticks = voice_delay_ms_ / config_.tick_ms;
  const double half = 0.5 * kFrameMs / config_.tick_ms;
  // Start with the latest frame that is due, so the first frame is within
  // half a frame of its aligned time; due frames before it are too late.
  Slot* start = nullptr;
  for (auto& s : slots_) {
    if (s.used && presented_tick >= s.spoken_at + delay_ticks - half &&
        (start == nullptr || s.spoken_at > start->spoken_at)) {
      start = &s;
    }
  }
  if (start == nullptr) return false;
  for (auto& s : slots_) {
    if (s.used && &s != start && s.spoken_at < start->spoken_at) {
      release(s);
      ++counts_.skipped;
    }
  }
  // Later than the buffer spans (a frame held up for seconds): too late to
  // be played with its motion, or to be saved by delaying the motion.
  const double span = static_cast<double>(slots_.size()) * kFrameMs / config_.tick_ms;
  if (presented_tick - (start->spoken_at + delay_ticks) > span) {
    advance_past(start->sequence, start->spoken_at);
    release(*start);
    ++counts_.late;
    return false;
  }
  advance_past(static_cast<std::uint16_t>(start->sequence - 1),
               start->spoken_at - kFrameMs / config_.tick_ms);
  playing_ = true;
  missing_run_ = 0;
  return true;
}

FrameKind JitterBuffer::play_next(double presented_tick, std::span<Sample> out) {
  const double frame_ticks = kFrameMs / config_.tick_ms;
  const double delay_ticks = voice_delay_ms_ / config_.tick_ms;
  auto seq = static_cast<std::uint16_t>(last_sequence_ + 1);
  Slot* s = find(seq);
  double spoken = s != nullptr ? s->spoken_at : last_spoken_at_ + frame_ticks;
  double err = presented_tick - (spoken + delay_ticks);  // > 0: voice behind its aligned time
  // err is the offset minus the voice delay: keep the offset inside the window.
  const double behind_ms = std::max(
      kFrameMs / 2.0,
      std::min(config_.realign_ms, config_.window_behind_ms - config_.window_guard_ms - voice_delay_ms_));
  const double ahead_ms = std::max(
      kFrameMs / 2.0,
      std::min(config_.realign_ms, config_.window_ahead_ms - config_.window_guard_ms + voice_delay_ms_));
  if (err > behind_ms / config_.tick_ms) {
    // Voice fell behind (the motion delay shrank, or frames came in late):
    // drop frames until the one to play is within half a frame.
    for (std::size_t i = 0; i <= slots_.size() + 2 && err > 0.5 * frame_ticks; ++i) {
      if (s != nullptr) {
        release(*s);
        ++counts_.skipped;
      }
      advance_past(seq, spoken);
      seq = static_cast<std::uint16_t>(seq + 1);
      s = find(seq);
      spoken = s != nullptr ? s->spoken_at : last_spoken_at_ + frame_ticks;
      err = presented_tick - (spoken + delay_ticks);
    }
  } else if (err < -ahead_ms / config_.tick_ms) {
    // Voice ahead (the motion delay grew): hold it back by a frame of silence.
    fill_silence(out);
    return FrameKind::silence;
  }
  if (s != nullptr) {
    const Status st = decoder_.decode(s->opus, out);  // on failure out holds concealment
    release(*s);
    advance_past(seq, spoken);
    missing_run_ = 0;
    if (!st.ok()) {
      ++counts_.refused;
      ++counts_.concealed;
      return FrameKind::concealed;
    }
    ++counts_.played;
    offsets_.add((presented_tick - spoken) * config_.tick_ms);
    return FrameKind::voice;
  }
  if (missing_run_ >= config_.conceal_frames) {
    playing_ = false;  // the talkspurt is over; the next starts by the start rule
    fill_silence(out);
    return FrameKind::silence;
  }
  ++missing_run_;
  const Slot* next = find(static_cast<std::uint16_t>(seq + 1));
  const bool fec = decoder_.conceal(
      out, next != nullptr ? std::span<const std::uint8_t>(next->opus) : std::span<const std::uint8_t>());
  ++counts_.concealed;
  if (fec) ++counts_.fec_recovered;
  advance_past(seq, spoken);
  return FrameKind::concealed;
}

FrameKind JitterBuffer::pull(double presented_tick, std::span<Sample> out) {
  RHP_ASSERT(out.size() == kFrameSamples, "JitterBuffer::pull: out must hold kFrameSamples samples");
  if (playing_) {
    const Slot* s = find(static_cast<std::uint16_t>(last_sequence_ + 1));
    if (s != nullptr && (s->flags & kTalkspurtStart) != 0) playing_ = false;  // re-choose the delay
  }
  if (!playing_ && !try_start(presented_tick)) {
    fill_silence(out);
    return FrameKind::silence;
  }
  return play_next(presented_tick, out);
}

double JitterBuffer::percentile(const History& h, double q) const {
  if (h.size == 0) return 0.0;
  scratch_.assign(h.values.begin(), h.values.begin() + static_cast<std::ptrdiff_t>(h.size));
  // Nearest rank: the smallest value with at least q of the samples at or below it.
  auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(h.size)));
  rank = std::clamp<std::size_t>(rank, 1, h.size) - 1;
  std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(rank), scratch_.end());
  return scratch_[rank];
}

double JitterBuffer::lateness_p95_ms() const { return percentile(lateness_, 0.95); }

JitterStats JitterBuffer::stats() const {
  JitterStats st = counts_;
  st.voice_delay_ms = voice_delay_ms_;
  st.lateness_p95_ms = lateness_p95_ms();
  st.offset_samples = offsets_.size;
  if (offsets_.size > 0) {
    st.offset_median_ms = percentile(offsets_, 0.5);
    st.offset_p95_ms = percentile(offsets_, 0.95);
    const auto end = offsets_.values.begin() + static_cast<std::ptrdiff_t>(offsets_.size);
    st.offset_min_ms = *std::min_element(offsets_.values.begin(), end);
    st.offset_max_ms = *std::max_element(offsets_.values.begin(), end);
  }
  return st;
}

void JitterBuffer::played_offsets(std::vector<double>& out) const {
  const std::size_t n = offsets_.size;
  const std::size_t cap = offsets_.values.size();
  const std::size_t first = n < cap ? 0 : offsets_.next;
  for (std::size_t i = 0; i < n; ++i) out.push_back(offsets_.values[(first + i) % cap]);
}

}  // namespace rhp::voice
