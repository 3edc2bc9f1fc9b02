// rhp::voice — one remote speaker's adaptive playout buffer, on the clock of
// the avatars' presented tick (not a wall clock): voice is played so that a
// frame spoken on tick t is heard while the avatars show tick t, trailing them
// by an adaptive delay of at most max_voice_behind_ms (ATSC IS-191 allows 45).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"
#include "rhp/voice/opus_codec.h"
#include "rhp/voice/voice_packet.h"

namespace rhp::voice {

inline constexpr std::size_t kMaxJitterCapacity = 1024;  // frames (20 s)
inline constexpr std::size_t kMaxJitterWindow = 4096;    // frames of history
inline constexpr int kMaxConcealFrames = 50;             // 1 s

enum class FrameKind : std::uint8_t { silence, voice, concealed };

struct JitterConfig {
  double tick_ms = 1000.0 / 30.0;
  std::size_t capacity = 64;          // frames held (bounded); older ones dropped and counted
  double max_voice_behind_ms = 30.0;  // voice may trail its motion by at most this (the adaptive delay's cap)
  double margin_ms = 5.0;             // added to the lateness p95 when choosing the voice delay
  // The voice delay never goes under this: aiming inside the IS-191 window
  // (-15..+45 ms) rather than at its ahead edge leaves room for the
  // presentation clock's own jitter on both sides.
  double min_voice_delay_ms = 0.0;
  // Within a talkspurt, voice this far off its aligned time is re-aligned
  // (frames skipped when behind, a frame of silence when ahead) ...
  double realign_ms = 2.0 * kFrameMs;
  // ... and sooner when it would otherwise leave the window voice may be
  // ahead of / behind its motion (ATSC IS-191: 15 / 45 ms), less a guard.
  double window_ahead_ms = 15.0;
  double window_behind_ms = 45.0;
  double window_guard_ms = 5.0;
  std::size_t window = 200;  // frames of lateness / offset history for the percentiles
  int conceal_frames = 3;    // missing frames concealed before a talkspurt is treated as over
};

// `concealed` counts every concealed frame: losses, refused payloads and the
// conceal_frames of fade-out after each talkspurt (a receiver cannot tell the
// end of speech from a loss). `fec_recovered` counts those concealed from the
// next packet's in-band FEC; at 16 kbps libopus 1.3.1 puts none in, and then
// that decode is PLC (see EncoderSettings).
struct JitterStats {
  std::uint64_t received = 0, played = 0, concealed = 0, fec_recovered = 0, late = 0, duplicate = 0,
                dropped_full = 0, refused = 0;
  // Buffered frames thrown away to re-align voice that fell behind its motion
  // (at a talkspurt start or by more than 2 frames within one).
  std::uint64_t skipped = 0;
  double voice_delay_ms = 0;   // current adaptive delay of voice behind its motion
  double lateness_p95_ms = 0;  // arrivals: (presented tick at arrival - spoken_at) in ms, p95 of the window
                               // (positive: the frame arrived after its motion was shown)
  double offset_median_ms = 0, offset_p95_ms = 0;  // residual voice/motion offset of played voice frames
                                                   // (positive: voice behind motion), over the window
  double offset_min_ms = 0, offset_max_ms = 0;
  std::size_t offset_samples = 0;
};

// Move-only; owns a VoiceDecoder. Nothing allocates after create(): slots,
// payloads and histories are reserved there.
class JitterBuffer {
 public:
  // Refuses a config outside its bounds (capacity 1..kMaxJitterCapacity,
  // window 1..kMaxJitterWindow, tick_ms > 0, ...), naming the field.
  static Expected<JitterBuffer> create(const JitterConfig& c = {});

  // A packet arrived while the avatars are shown at `presented_tick`.
  // Duplicates, packets whose slot has already been played (late) and, when
  // full, the oldest held frame are counted and dropped; a packet spoken
  // further ahead of `presented_tick` than the buffer spans (capacity frames)
  // is refused. The payload is not decoded here; a bad one is refused when
  // its turn comes. A frame that would start a talkspurt more than the
  // buffer's span behind its aligned time is dropped as late.
  void push(const VoicePacket& p, double presented_tick);

  // The next 20 ms of this speaker, written to `out` (kFrameSamples; RHP_ASSERT).
  // `presented_tick` is the tick the avatars are shown at when these samples
  // reach the listener (the caller adds its output latency).
  FrameKind pull(double presented_tick, std::span<Sample> out);

  JitterStats stats() const;
  double lateness_p95_ms() const;
  double voice_delay_ms() const { return voice_delay_ms_; }
  // Appends every played voice frame's offset (ms, oldest first) still in the
  // window, for tests and figures.
  void played_offsets(std::vector<double>& out) const;

 private:
  struct Slot {
    bool used = false;
    std::uint8_t flags = 0;
    std::uint16_t sequence = 0;
    double spoken_at = 0;
    std::vector<std::uint8_t> opus;
  };
  // A fixed-size ring of the last `window` values.
  struct History {
    std::vector<double> values;
    std::size_t next = 0;
    std::size_t size = 0;
    void add(double v);
  };

  JitterBuffer(const JitterConfig& c, VoiceDecoder decoder);
  Slot* find(std::uint16_t sequence);
  Slot* earliest();
  void release(Slot& s);
  // Ends a frame's turn: it has been played, concealed or skipped.
  void advance_past(std::uint16_t sequence, double spoken_at);
  bool try_start(double presented_tick);
  FrameKind play_next(double presented_tick, std::span<Sample> out);
  double percentile(const History& h, double q) const;

  JitterConfig config_;
  VoiceDecoder decoder_;
  std::vector<Slot> slots_;
  std::size_t held_ = 0;
  History lateness_;
  History offsets_;
  mutable std::vector<double> scratch_;  // percentile workspace, reserved to `window`

  bool playing_ = false;
  bool have_last_ = false;
  std::uint16_t last_sequence_ = 0;  // the last frame whose turn is over
  double last_spoken_at_ = 0;
  int missing_run_ = 0;
  double voice_delay_ms_ = 0;
  JitterStats counts_;
};

}  // namespace rhp::voice
