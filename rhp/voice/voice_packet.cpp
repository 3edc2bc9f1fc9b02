#include "rhp/voice/voice_packet.h"

#include <cstdio>
#include <string>

#include "rhp/core/assert.h"

namespace rhp::voice {
namespace {

std::uint32_t read_le(std::span<const std::uint8_t> b, std::size_t at, int n) {
  std::uint32_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint32_t>(b[at + static_cast<std::size_t>(i)]) << (8 * i);
  return v;
}

Error refuse(std::string_view source, const std::string& what, std::size_t offset) {
  return fail(std::string(source) + ": " + what + " at byte " + std::to_string(offset));
}

}  // namespace

int sequence_delta(std::uint16_t a, std::uint16_t b) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(a - b));
}

void encode_voice_packet(const VoicePacket& p, std::vector<std::uint8_t>& out) {
  RHP_ASSERT(!p.opus.empty(), "encode_voice_packet: empty Opus payload");
  RHP_ASSERT(p.opus.size() <= kMaxOpusBytes, "encode_voice_packet: Opus payload over kMaxOpusBytes");
  RHP_ASSERT(p.tick >= 0, "encode_voice_packet: negative tick");
  RHP_ASSERT((p.flags & ~kKnownVoiceFlags) == 0, "encode_voice_packet: unknown flag bits");
  out.clear();
  out.push_back(kVoicePacketVersion);
  out.push_back(p.flags);
  out.push_back(static_cast<std::uint8_t>(p.sequence));
  out.push_back(static_cast<std::uint8_t>(p.sequence >> 8));
  const auto tick = static_cast<std::uint32_t>(p.tick);
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(tick >> (8 * i)));
  out.push_back(p.tick_fraction);
  out.insert(out.end(), p.opus.begin(), p.opus.end());
}

Status decode_voice_packet(std::span<const std::uint8_t> bytes, VoicePacket& out, std::string_view source) {
  if (bytes.size() < kVoicePacketHeaderBytes) {
    return refuse(source,
                  "short header (" + std::to_string(bytes.size()) + " of " +
                      std::to_string(kVoicePacketHeaderBytes) + " bytes)",
                  bytes.size());
  }
  const std::uint8_t version = bytes[0];
  if (version != kVoicePacketVersion) {
    return refuse(source,
                  "unknown version " + std::to_string(version) + " (this build reads version " +
                      std::to_string(kVoicePacketVersion) + ")",
                  0);
  }
  const std::uint8_t flags = bytes[1];
  if ((flags & ~kKnownVoiceFlags) != 0) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned>(flags & ~kKnownVoiceFlags));
    return refuse(source, std::string("unknown flag bits ") + hex + " in flags", 1);
  }
  const auto tick = static_cast<std::int32_t>(read_le(bytes, 4, 4));
  if (tick < 0) return refuse(source, "negative tick " + std::to_string(tick), 4);
  const std::size_t payload = bytes.size() - kVoicePacketHeaderBytes;
  if (payload == 0) return refuse(source, "empty Opus payload", kVoicePacketHeaderBytes);
  if (payload > kMaxOpusBytes) {
    return refuse(source,
                  "Opus payload of " + std::to_string(payload) + " bytes (at most " +
                      std::to_string(kMaxOpusBytes) + ")",
                  kVoicePacketHeaderBytes);
  }
  out.flags = flags;
  out.sequence = static_cast<std::uint16_t>(read_le(bytes, 2, 2));
  out.tick = tick;
  out.tick_fraction = bytes[8];
  out.opus.assign(bytes.begin() + kVoicePacketHeaderBytes, bytes.end());
  return {};
}

}  // namespace rhp::voice
