// rhp::voice — one speaker's side of the verbal channel: 20 ms frames in,
// voice packets out. Silence is not sent (voice activity), the few frames
// before speech was detected are sent with it (so a word's onset is not
// clipped), push-to-talk gates it, and every packet carries the sim tick the
// frame was spoken on, so each site can play it with the gesture of that tick.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/voice/audio_format.h"
#include "rhp/voice/opus_codec.h"
#include "rhp/voice/voice_activity.h"
#include "rhp/voice/voice_packet.h"

namespace rhp::voice {

enum class TalkMode : std::uint8_t {
  open_mic,      // speech is sent whenever voice activity hears it
  push_to_talk,  // only while the talk key is held (and voice activity hears speech)
  muted,         // nothing is sent
};

struct SenderConfig {
  EncoderSettings encoder;
  VadConfig vad;
};

struct SenderStats {
  std::uint64_t frames_in = 0;        // every frame pushed
  std::uint64_t speaking_frames = 0;  // frames voice activity called speech (and the mode let through)
  std::uint64_t packets_sent = 0;     // pre-roll included
  std::uint64_t bytes_sent = 0;       // encoded packet bytes (header + Opus)
};

// Packets one push() produced: up to the pre-roll plus the frame itself.
inline constexpr std::size_t kMaxPacketsPerPush = 8;
struct SenderOutput {
  std::size_t count = 0;
  std::array<std::vector<std::uint8_t>, kMaxPacketsPerPush> packets;  // capacity reused between pushes
  std::span<const std::uint8_t> packet(std::size_t i) const { return packets[i]; }
};

class VoiceSender {
 public:
  static Expected<VoiceSender> create(const SenderConfig& config = {});

  void set_mode(TalkMode mode) { mode_ = mode; }
  TalkMode mode() const { return mode_; }
  // The push-to-talk key (ignored in the other modes).
  void set_talk_key(bool held) { talk_key_ = held; }

  // One kFrameSamples frame, spoken at sim tick `spoken_at` (fractional).
  // `out` is overwritten with the packets to send now, in order. Error: a
  // frame of another size (nothing is sent).
  Status push(std::span<const Sample> frame, double spoken_at, SenderOutput& out);

  // True while the last frame pushed was sent as speech.
  bool speaking() const { return sending_; }
  const VoiceActivity& activity() const { return vad_; }
  const SenderStats& stats() const { return stats_; }

 private:
  VoiceSender(VoiceEncoder encoder, const SenderConfig& config);
  Status send(std::span<const Sample> frame, double spoken_at, bool first, SenderOutput& out);

  struct Held {
    std::array<Sample, kFrameSamples> samples{};
    double spoken_at = 0.0;
  };

  VoiceEncoder encoder_;
  VoiceActivity vad_;
  TalkMode mode_ = TalkMode::open_mic;
  bool talk_key_ = false;
  bool sending_ = false;
  std::uint16_t sequence_ = 0;
  // The frames just before now, while silent: a ring, oldest at pre_roll_head_.
  std::array<Held, kMaxPacketsPerPush> pre_roll_{};
  std::size_t pre_roll_head_ = 0;
  std::size_t pre_roll_size_ = 0;
  std::size_t pre_roll_frames_ = 0;
  VoicePacket packet_;
  std::vector<std::uint8_t> opus_;
  SenderStats stats_;
};

}  // namespace rhp::voice
