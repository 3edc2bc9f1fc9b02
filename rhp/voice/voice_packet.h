// rhp::voice — the voice packet: one 20 ms Opus frame of one speaker, tagged
// with the sim tick it was spoken on, so the receiver can play it aligned with
// the avatars' motion of the same tick.
//
// Wire layout (little-endian, fixed 9-byte header, then the payload):
//   byte 0     version   u8   kVoicePacketVersion
//   byte 1     flags     u8   kTalkspurtStart; every other bit must be 0
//   bytes 2-3  sequence  u16  per speaker, +1 per frame sent, wraps
//   bytes 4-7  tick      i32  sim tick the frame was spoken on, >= 0
//   byte 8     fraction  u8   ... plus fraction/256 of a tick
//   bytes 9-   opus      the Opus packet, 1..kMaxOpusBytes (its length is the rest)
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"

namespace rhp::voice {

inline constexpr std::uint8_t kVoicePacketVersion = 1;
inline constexpr std::size_t kVoicePacketHeaderBytes = 9;
inline constexpr std::size_t kMaxOpusBytes = 400;   // one 20 ms Opus frame at any bitrate we use
inline constexpr std::uint8_t kTalkspurtStart = 1;  // flags bit: first frame after silence
inline constexpr std::uint8_t kKnownVoiceFlags = kTalkspurtStart;
inline constexpr std::size_t kMaxVoicePacketBytes = kVoicePacketHeaderBytes + kMaxOpusBytes;

struct VoicePacket {
  std::uint8_t flags = 0;
  std::uint16_t sequence = 0;      // per speaker, +1 per 20 ms frame sent (wraps at 65536)
  std::int32_t tick = 0;           // the sim tick the frame was spoken on ...
  std::uint8_t tick_fraction = 0;  // ... plus this/256 of a tick
  std::vector<std::uint8_t> opus;  // 1..kMaxOpusBytes bytes

  double spoken_at() const { return static_cast<double>(tick) + tick_fraction / 256.0; }
};

// How far sequence `a` is after `b` (negative: before), wrap-aware: the
// difference is taken modulo 65536 into [-32768, 32767], which is right while
// the two are less than half the sequence space (~11 minutes of speech) apart.
int sequence_delta(std::uint16_t a, std::uint16_t b);

// Writes the packet's bytes into `out` (cleared first; no allocation once `out`
// has capacity, kMaxVoicePacketBytes suffices). An empty or oversized payload,
// or a negative tick, is a programmer error (RHP_ASSERT): we only send what
// our own encoder made.
void encode_voice_packet(const VoicePacket& p, std::vector<std::uint8_t>& out);

// Parses `bytes` (from `source`, e.g. "voice from seat 2", named in errors)
// into `out`, reusing its payload vector's capacity. Refuses a short header, an
// unknown version, unknown flag bits, a negative tick and an empty or
// over-kMaxOpusBytes payload, naming the field and the byte offset. On error
// `out` is left exactly as it was (the header is checked before anything is
// written to it).
Status decode_voice_packet(std::span<const std::uint8_t> bytes, VoicePacket& out,
                           std::string_view source = "voice packet");

}  // namespace rhp::voice
