#include "rhp/voice/voice_packet.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace rhp::voice {
namespace {

using ::testing::HasSubstr;

VoicePacket sample_packet() {
  VoicePacket p;
  p.flags = kTalkspurtStart;
  p.sequence = 0xBEEF;
  p.tick = 0x01020304;
  p.tick_fraction = 128;
  p.opus = {0x48, 0x01, 0x02, 0x03};
  return p;
}

TEST(VoicePacket, EncodesTheDocumentedLittleEndianLayout) {
  std::vector<std::uint8_t> bytes;
  encode_voice_packet(sample_packet(), bytes);
  const std::vector<std::uint8_t> expected = {1, 1, 0xEF, 0xBE, 0x04, 0x03, 0x02, 0x01, 128, 0x48, 1, 2, 3};
  EXPECT_EQ(bytes, expected);
}

TEST(VoicePacket, RoundTripsEveryField) {
  std::vector<std::uint8_t> bytes;
  const VoicePacket p = sample_packet();
  encode_voice_packet(p, bytes);
  VoicePacket back;
  ASSERT_TRUE(decode_voice_packet(bytes, back).ok());
  EXPECT_EQ(back.flags, p.flags);
  EXPECT_EQ(back.sequence, p.sequence);
  EXPECT_EQ(back.tick, p.tick);
  EXPECT_EQ(back.tick_fraction, p.tick_fraction);
  EXPECT_EQ(back.opus, p.opus);
}

TEST(VoicePacket, SpokenAtAddsTheFraction) {
  struct Case {
    std::int32_t tick;
    std::uint8_t fraction;
    double spoken;
  };
  const Case cases[] = {{0, 0, 0.0}, {10, 128, 10.5}, {10, 64, 10.25}, {7, 255, 7.99609375}};
  for (const auto& c : cases) {
    VoicePacket p;
    p.tick = c.tick;
    p.tick_fraction = c.fraction;
    EXPECT_DOUBLE_EQ(p.spoken_at(), c.spoken) << c.tick << "+" << int{c.fraction};
  }
}

TEST(VoicePacket, EncodeReusesTheOutputCapacity) {
  std::vector<std::uint8_t> bytes;
  bytes.reserve(kMaxVoicePacketBytes);
  const auto* data = bytes.data();
  VoicePacket p = sample_packet();
  p.opus.assign(kMaxOpusBytes, 0x11);
  encode_voice_packet(p, bytes);
  encode_voice_packet(sample_packet(), bytes);
  EXPECT_EQ(bytes.data(), data);
  EXPECT_EQ(bytes.size(), kVoicePacketHeaderBytes + 4);
}

TEST(VoicePacket, DecodeRefusesBadHeadersNamingFieldAndOffset) {
  std::vector<std::uint8_t> good;
  encode_voice_packet(sample_packet(), good);
  struct Case {
    const char* name;
    std::vector<std::uint8_t> bytes;
    std::string message;
  };
  auto with = [&](std::size_t at, std::uint8_t v) {
    auto b = good;
    b[at] = v;
    return b;
  };
  std::vector<std::uint8_t> oversized(good.begin(), good.begin() + kVoicePacketHeaderBytes);
  oversized.resize(kVoicePacketHeaderBytes + kMaxOpusBytes + 1, 0x22);
  const Case cases[] = {
      {"empty", {}, "seat 3: short header (0 of 9 bytes) at byte 0"},
      {"short", {1, 0, 0, 0, 0}, "seat 3: short header (5 of 9 bytes) at byte 5"},
      {"version", with(0, 2), "seat 3: unknown version 2 (this build reads version 1) at byte 0"},
      {"flags", with(1, 0x81), "seat 3: unknown flag bits 0x80 in flags at byte 1"},
      {"tick", with(7, 0x80), "seat 3: negative tick -2147351804 at byte 4"},
      {"no payload", std::vector<std::uint8_t>(good.begin(), good.begin() + kVoicePacketHeaderBytes),
       "seat 3: empty Opus payload at byte 9"},
      {"oversized", oversized, "seat 3: Opus payload of 401 bytes (at most 400) at byte 9"},
  };
  for (const auto& c : cases) {
    VoicePacket out = sample_packet();
    out.sequence = 7;
    const Status st = decode_voice_packet(c.bytes, out, "seat 3");
    ASSERT_FALSE(st.ok()) << c.name;
    EXPECT_THAT(st.error().message, HasSubstr(c.message)) << c.name;
    EXPECT_EQ(out.sequence, 7) << c.name << ": a refused packet must leave out untouched";
    EXPECT_EQ(out.opus, sample_packet().opus) << c.name;
  }
}

TEST(VoicePacket, DecodeAcceptsTheLargestPayload) {
  VoicePacket p = sample_packet();
  p.opus.assign(kMaxOpusBytes, 0x33);
  std::vector<std::uint8_t> bytes;
  encode_voice_packet(p, bytes);
  EXPECT_EQ(bytes.size(), kMaxVoicePacketBytes);
  VoicePacket back;
  ASSERT_TRUE(decode_voice_packet(bytes, back).ok());
  EXPECT_EQ(back.opus.size(), kMaxOpusBytes);
}

TEST(VoicePacket, EncodeAssertsOnAnEmptyPayload) {
  VoicePacket p = sample_packet();
  p.opus.clear();
  std::vector<std::uint8_t> bytes;
  EXPECT_DEATH(encode_voice_packet(p, bytes), "empty Opus payload");
  p.opus.assign(kMaxOpusBytes + 1, 0);
  EXPECT_DEATH(encode_voice_packet(p, bytes), "over kMaxOpusBytes");
}

TEST(SequenceDelta, IsSignedAndWrapAware) {
  struct Case {
    std::uint16_t a, b;
    int delta;
  };
  const Case cases[] = {{5, 3, 2},         {3, 5, -2},         {0, 65535, 1},
                        {65535, 0, -1},    {10, 65530, 16},    {100, 100, 0},
                        {32767, 0, 32767}, {32768, 0, -32768}, {65000, 64990, 10}};
  for (const auto& c : cases) EXPECT_EQ(sequence_delta(c.a, c.b), c.delta) << c.a << " - " << c.b;
}

}  // namespace
}  // namespace rhp::voice
