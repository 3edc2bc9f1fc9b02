// Tests of the lockstep's wire codec (net/wire.h): every message survives a
// round trip, at both ends of its capacities, and every kind of bad packet is
// refused with a message that names the field and the byte.
#include "net/wire.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "rhp/core/binary.h"

namespace rhp::net {
namespace {

using ::testing::HasSubstr;

std::vector<std::uint8_t> encoded(const Message& m) {
  std::vector<std::uint8_t> out;
  encode(m, out);
  return out;
}

// Encodes, decodes, and hands back the decoded alternative (failing the test if it is another one).
template <typename T>
T round_trip(const T& m) {
  const auto bytes = encoded(Message{m});
  auto back = decode(bytes);
  EXPECT_TRUE(back.ok()) << back.error().message;
  if (!back.ok()) return T{};
  EXPECT_TRUE(std::holds_alternative<T>(*back)) << "decoded a " << message_name(*back);
  if (!std::holds_alternative<T>(*back)) return T{};
  // The codec has one encoding per message: decoding then encoding gives the same bytes.
  EXPECT_EQ(encoded(*back), bytes);
  return std::get<T>(*back);
}

std::string decode_error(const std::vector<std::uint8_t>& bytes) {
  auto m = decode(bytes);
  if (m.ok()) return std::string("decoded a ") + message_name(*m);
  return m.error().message;
}

CommandBytes command(std::size_t size, std::uint8_t first) {
  std::vector<std::uint8_t> b(size);
  for (std::size_t i = 0; i < size; ++i) b[i] = static_cast<std::uint8_t>(first + i);
  return CommandBytes::of(b);
}

Fingerprint full_fingerprint() {
  return {std::string(kMaxTextBytes, 'b'), 0xffffffffffffffffULL, 0x0123456789abcdefULL, 1};
}

// One valid message of each type, with something in every field: the truncation tests cut these.
std::vector<Message> one_of_each() {
  return {
      Hello{"build-7", {-1, 3}, "ana"},
      Welcome{{0, 5}, GameSetup{"pointing", 2, 99, 9000, {"robot"}}, Fingerprint{"build-7", 1, 2, 3}},
      Ready{Fingerprint{"build-7", 4, 5, 6}},
      Refuse{"the room is full"},
      Input{7, 120, {{0, command(3, 10)}, {1, command(0, 0)}}},
      TurnBundle{31, 33, 2, {{31, 0, command(2, 1)}, {33, 1, command(1, 9)}}},
      ChecksumReport{60, 0xdeadbeefcafef00dULL, true},
      Snapshot{Snapshot::Reason::resync, 58, 90, {1, 2, 3, 4}},
      End{9000},
      Ping{-5, 40, 3},
      Pong{123456789, -2000},
      Voice{3, {1, 2, 3, 4, 5}},
  };
}

TEST(WireCodec, HelloRoundTrips) {
  const Hello empty = round_trip(Hello{});
  EXPECT_EQ(empty.build, "");
  EXPECT_TRUE(empty.seats.empty());
  EXPECT_EQ(empty.name, "");

  Hello full{std::string(kMaxTextBytes, 'v'), {}, std::string(kMaxTextBytes, 'n')};
  for (std::size_t i = 0; i < kMaxSeats; ++i)
    full.seats.push_back(static_cast<std::int8_t>(static_cast<int>(i) - 1));
  const Hello back = round_trip(full);
  EXPECT_EQ(back.build, full.build);
  EXPECT_EQ(back.seats, full.seats);
  EXPECT_EQ(back.name, full.name);
}

TEST(WireCodec, WelcomeRoundTrips) {
  const Welcome empty = round_trip(Welcome{});
  EXPECT_TRUE(empty.seats.empty());
  EXPECT_EQ(empty.setup, GameSetup{});
  EXPECT_EQ(empty.host, Fingerprint{});

  Welcome full;
  for (std::size_t i = 0; i < kMaxSeats; ++i)
    full.seats.push_back(static_cast<std::uint8_t>(kMaxSeats - 1 - i));
  full.setup = {std::string(kMaxTextBytes, 's'), static_cast<std::uint8_t>(kMaxSeats), 0x8000000000000001ULL,
                INT32_MAX, std::vector<std::string>(kMaxSeats, std::string(kMaxTextBytes, 'p'))};
  full.host = full_fingerprint();
  const Welcome back = round_trip(full);
  EXPECT_EQ(back.seats, full.seats);
  EXPECT_EQ(back.setup, full.setup);
  EXPECT_EQ(back.host, full.host);
}

TEST(WireCodec, ReadyRoundTrips) {
  EXPECT_EQ(round_trip(Ready{}).site, Fingerprint{});
  EXPECT_EQ(round_trip(Ready{full_fingerprint()}).site, full_fingerprint());
}

TEST(WireCodec, RefuseRoundTrips) {
  EXPECT_EQ(round_trip(Refuse{}).reason, "");
  EXPECT_EQ(round_trip(Refuse{std::string(kMaxTextBytes, 'r')}).reason, std::string(kMaxTextBytes, 'r'));
}

TEST(WireCodec, InputRoundTrips) {
  const Input empty = round_trip(Input{});
  EXPECT_EQ(empty.sequence, 0u);
  EXPECT_EQ(empty.made_tick, 0);
  EXPECT_TRUE(empty.commands.empty());

  Input full{0xffffffffu, INT32_MIN, {}};
  for (std::size_t i = 0; i < kMaxInputCommands; ++i)
    full.commands.push_back({static_cast<std::uint8_t>(kMaxSeats - 1 - i),
                             command(kMaxCommandBytes, static_cast<std::uint8_t>(i))});
  const Input back = round_trip(full);
  EXPECT_EQ(back.sequence, 0xffffffffu);
  EXPECT_EQ(back.made_tick, INT32_MIN);
  ASSERT_EQ(back.commands.size(), kMaxInputCommands);
  for (std::size_t i = 0; i < kMaxInputCommands; ++i) {
    EXPECT_EQ(back.commands[i].seat, full.commands[i].seat) << i;
    EXPECT_EQ(back.commands[i].bytes, full.commands[i].bytes) << i;
  }
}

TEST(WireCodec, TurnBundleRoundTrips) {
  const TurnBundle empty = round_trip(TurnBundle{1, 1, 0, {}});
  EXPECT_EQ(empty.first_tick, 1);
  EXPECT_EQ(empty.last_tick, 1);
  EXPECT_EQ(empty.input_delay, 0);
  EXPECT_TRUE(empty.commands.empty());

  // The widest span, commands on its first and last ticks, several on one tick, 0 and 32 bytes.
  TurnBundle wide{1000, 1000 + kMaxBundleTicks - 1, 255, {}};
  wide.commands = {{1000, 0, command(0, 0)},
                   {1000, 63, command(kMaxCommandBytes, 200)},
                   {1300, 5, command(1, 7)},
                   {1000 + kMaxBundleTicks - 1, 2, command(4, 40)}};
  const TurnBundle back = round_trip(wide);
  EXPECT_EQ(back.first_tick, 1000);
  EXPECT_EQ(back.last_tick, 1599);
  EXPECT_EQ(back.input_delay, 255);
  EXPECT_EQ(back.commands, wide.commands);
}

TEST(WireCodec, TurnBundleWithEveryEntryRoundTrips) {
  TurnBundle full{1, kMaxBundleTicks, 3, {}};
  for (std::size_t i = 0; i < kMaxBundleEntries; ++i) {
    const auto tick = static_cast<std::int32_t>(1 + i * (kMaxBundleTicks - 1) / (kMaxBundleEntries - 1));
    full.commands.push_back({tick, static_cast<std::uint8_t>(i % kMaxSeats),
                             command(kMaxCommandBytes, static_cast<std::uint8_t>(i))});
  }
  ASSERT_EQ(full.commands.back().tick, kMaxBundleTicks);
  const TurnBundle back = round_trip(full);
  EXPECT_EQ(back.first_tick, 1);
  EXPECT_EQ(back.last_tick, kMaxBundleTicks);
  EXPECT_EQ(back.commands, full.commands);
}

TEST(WireCodec, ChecksumReportRoundTrips) {
  const ChecksumReport zero = round_trip(ChecksumReport{});
  EXPECT_EQ(zero.tick, 0);
  EXPECT_EQ(zero.checksum, 0u);
  EXPECT_FALSE(zero.final);
  const ChecksumReport last = round_trip(ChecksumReport{INT32_MAX, 0xffffffffffffffffULL, true});
  EXPECT_EQ(last.tick, INT32_MAX);
  EXPECT_EQ(last.checksum, 0xffffffffffffffffULL);
  EXPECT_TRUE(last.final);
}

TEST(WireCodec, SnapshotRoundTrips) {
  const Snapshot empty = round_trip(Snapshot{});
  EXPECT_EQ(empty.reason, Snapshot::Reason::join);
  EXPECT_EQ(empty.desync_tick, -1);
  EXPECT_EQ(empty.tick, 0);
  EXPECT_TRUE(empty.state.empty());

  Snapshot full{Snapshot::Reason::resync, 1234, 1300, std::vector<std::uint8_t>(kMaxStateBytes)};
  for (std::size_t i = 0; i < full.state.size(); ++i) full.state[i] = static_cast<std::uint8_t>(i * 7);
  const Snapshot back = round_trip(full);
  EXPECT_EQ(back.reason, Snapshot::Reason::resync);
  EXPECT_EQ(back.desync_tick, 1234);
  EXPECT_EQ(back.tick, 1300);
  EXPECT_EQ(back.state, full.state);
}

TEST(WireCodec, EndPingPongRoundTrip) {
  EXPECT_EQ(round_trip(End{}).last_tick, 0);
  EXPECT_EQ(round_trip(End{INT32_MAX}).last_tick, INT32_MAX);

  const Ping ping = round_trip(Ping{INT64_MIN, 65535, 65535});
  EXPECT_EQ(ping.site_time_us, INT64_MIN);
  EXPECT_EQ(ping.rtt_ms, 65535);
  EXPECT_EQ(ping.jitter_ms, 65535);
  const Ping zero = round_trip(Ping{});
  EXPECT_EQ(zero.site_time_us, 0);
  EXPECT_EQ(zero.rtt_ms, 0);
  EXPECT_EQ(zero.jitter_ms, 0);

  const Pong pong = round_trip(Pong{INT64_MAX, -1});
  EXPECT_EQ(pong.site_time_us, INT64_MAX);
  EXPECT_EQ(pong.host_time_us, -1);
}

// A site sends voice with encode_voice: the wire must not tell it from a Voice message.
TEST(WireCodec, EncodeVoiceWritesTheBytesOfAVoiceMessage) {
  const std::vector<std::uint8_t> frame = {1, 2, 3, 250};
  std::vector<std::uint8_t> as_message;
  encode(Voice{7, frame}, as_message);
  std::vector<std::uint8_t> from_span;
  encode_voice(7, frame, from_span);
  EXPECT_EQ(from_span, as_message);
  EXPECT_EQ(from_span, (std::vector<std::uint8_t>{kWireVersion, 12, 7, 4, 1, 2, 3, 250}));
}

TEST(WireCodec, VoiceRoundTripsAndRefusesEmptyOrOversizedFrames) {
  Voice full{static_cast<std::uint8_t>(kMaxSeats - 1), std::vector<std::uint8_t>(kMaxVoiceBytes, 0xa5)};
  const Voice back = round_trip(full);
  EXPECT_EQ(back.seat, kMaxSeats - 1);
  EXPECT_EQ(back.frame, full.frame);

  // version, type (voice = 12), seat, length 0: no frame.
  const std::vector<std::uint8_t> empty = {kWireVersion, 12, 0, 0};
  auto e = decode(empty);
  ASSERT_FALSE(e.ok());
  EXPECT_THAT(e.error().message, HasSubstr("empty voice frame"));
  // A length over kMaxVoiceBytes is refused before anything is read.
  std::vector<std::uint8_t> big = {kWireVersion, 12, 0};
  BinaryWriter w(big);
  w.varuint(kMaxVoiceBytes + 1);
  big.resize(big.size() + kMaxVoiceBytes + 1, 0);
  auto b = decode(big);
  ASSERT_FALSE(b.ok());
  EXPECT_THAT(b.error().message, HasSubstr("voice bytes"));
  std::vector<std::uint8_t> seat = {kWireVersion, 12, static_cast<std::uint8_t>(kMaxSeats), 1, 7};
  auto s = decode(seat);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("seat 64"));
}

TEST(WireCodec, MessageNamesFollowTheVariant) {
  const char* expected[] = {"hello",           "welcome",  "ready", "refuse", "input", "turn bundle",
                            "checksum report", "snapshot", "end",   "ping",   "pong",  "voice"};
  const auto all = one_of_each();
  ASSERT_EQ(all.size(), std::variant_size_v<Message>);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].index(), i);
    EXPECT_STREQ(message_name(all[i]), expected[i]);
  }
}

// Why bundles are cheap enough to send every few ticks: version, type, i32
// first tick, varint span, delay and varint count.
TEST(WireCodec, EmptyBundleOfThreeTicksIsAtMostTenBytes) {
  const auto bytes = encoded(TurnBundle{31, 33, 2, {}});
  std::string hex;
  for (auto b : bytes) {
    char buf[4];
    std::snprintf(buf, sizeof buf, "%02x ", b);
    hex += buf;
  }
  std::printf("empty turn bundle of ticks 31..33: %zu bytes: %s\n", bytes.size(), hex.c_str());
  EXPECT_LE(bytes.size(), 10u);
  EXPECT_EQ(bytes, (std::vector<std::uint8_t>{1, 6, 31, 0, 0, 0, 2, 2, 0}));
}

TEST(WireCodec, RefusesAnotherWireVersion) {
  auto bytes = encoded(Hello{"b", {0}, "n"});
  bytes[0] = 2;
  EXPECT_EQ(decode_error(bytes), "net message: wire version 2, this build speaks 1");
  bytes[0] = 0;
  EXPECT_EQ(decode_error(bytes), "net message: wire version 0, this build speaks 1");
  // The version is checked before the type, so an unknown type of another version names the version.
  EXPECT_EQ(decode_error({9, 200}), "net message: wire version 9, this build speaks 1");
}

TEST(WireCodec, RefuseOfAnotherVersionStillDecodes) {
  for (const std::uint8_t version : std::initializer_list<std::uint8_t>{0, 2, 255}) {
    auto bytes = encoded(Refuse{"update to build 8"});
    bytes[0] = version;
    auto m = decode(bytes);
    ASSERT_TRUE(m.ok()) << m.error().message;
    ASSERT_TRUE(std::holds_alternative<Refuse>(*m));
    EXPECT_EQ(std::get<Refuse>(*m).reason, "update to build 8");
  }
}

TEST(WireCodec, RefusesAnUnknownType) {
  EXPECT_EQ(decode_error({1, 0}), "net message: unknown type 0");
  EXPECT_EQ(decode_error({1, 13}), "net message: unknown type 13");
  EXPECT_EQ(decode_error({1, 255, 0, 0}), "net message: unknown type 255");
}

TEST(WireCodec, RefusesCountsOverCapacity) {
  // Text: 513 is varint 0x81 0x04.
  EXPECT_EQ(decode_error({1, 1, 0x81, 0x04}),
            "net message: reason count 513 is over the limit of 512 at byte 4");
  // Hello: empty build, then 65 seats.
  EXPECT_EQ(decode_error({1, 2, 0, 65}), "net message: seats count 65 is over the limit of 64 at byte 4");
  // Welcome: 65 seats.
  EXPECT_EQ(decode_error({1, 3, 65}), "net message: seats count 65 is over the limit of 64 at byte 3");
  // Welcome: no seats, empty scenario, 65 players.
  EXPECT_EQ(decode_error({1, 3, 0, 0, 65}), "net message: players over 64 at byte 5");
  // Input: sequence, made tick, then 33 commands.
  EXPECT_EQ(decode_error({1, 5, 1, 0, 0, 0, 9, 0, 0, 0, 33}),
            "net message: input commands count 33 is over the limit of 32 at byte 11");
  // Input: one command of seat 0 with 33 bytes.
  EXPECT_EQ(decode_error({1, 5, 1, 0, 0, 0, 9, 0, 0, 0, 1, 0, 33}),
            "net message: command bytes count 33 is over the limit of 32 at byte 13");
  // Bundle: first tick 1, a span of 600 ticks (varint 0xd8 0x04).
  EXPECT_EQ(decode_error({1, 6, 1, 0, 0, 0, 0xd8, 0x04}),
            "net message: bundle tick span count 600 is over the limit of 599 at byte 8");
  // Bundle: first tick 1, span 0, delay 0, 2049 commands (varint 0x81 0x10).
  EXPECT_EQ(decode_error({1, 6, 1, 0, 0, 0, 0, 0, 0x81, 0x10}),
            "net message: bundle commands count 2049 is over the limit of 2048 at byte 10");
  // Snapshot: join, desync -1, tick 0, 524289 state bytes (varint 0x81 0x80 0x20).
  EXPECT_EQ(decode_error({1, 8, 0, 0xff, 0xff, 0xff, 0xff, 0, 0, 0, 0, 0x81, 0x80, 0x20}),
            "net message: state bytes count 524289 is over the limit of 524288 at byte 14");
}

TEST(WireCodec, RefusesSeatsOutOfRange) {
  EXPECT_EQ(decode_error({1, 3, 1, 64}), "net message: seat 64 is not below 64 at byte 4");
  EXPECT_EQ(decode_error({1, 5, 1, 0, 0, 0, 9, 0, 0, 0, 1, 255, 0}),
            "net message: seat 255 is not below 64 at byte 12");
  EXPECT_EQ(decode_error({1, 6, 1, 0, 0, 0, 0, 0, 1, 0, 64, 0}),
            "net message: seat 64 is not below 64 at byte 11");
  // Hello asks for seats: -1 is "any", 63 the last; -2 and 64 are refused.
  EXPECT_EQ(decode_error({1, 2, 0, 1, 0xfe, 0}), "net message: asked for seat -2 at byte 5");
  EXPECT_EQ(decode_error({1, 2, 0, 1, 64, 0}), "net message: asked for seat 64 at byte 5");
  EXPECT_EQ(round_trip(Hello{"", {-1, 63}, ""}).seats, (std::vector<std::int8_t>{-1, 63}));
}

TEST(WireCodec, RefusesABundleCommandPastItsLastTick) {
  // Ticks 10..12; a command 3 ticks after the first.
  EXPECT_EQ(decode_error({1, 6, 10, 0, 0, 0, 2, 0, 1, 3, 0, 0}),
            "net message: bundle command after the bundle's last tick at byte 10");
  // Steps add up: +2 is tick 12 (fine), then +1 is tick 13.
  EXPECT_EQ(decode_error({1, 6, 10, 0, 0, 0, 2, 0, 2, 2, 0, 0, 1, 0, 0}),
            "net message: bundle command after the bundle's last tick at byte 13");
}

TEST(WireCodec, RefusesABundleStartingBeforeTickOne) {
  EXPECT_EQ(decode_error({1, 6, 0, 0, 0, 0, 0, 0, 0}), "net message: bundle starts at tick 0 at byte 7");
  EXPECT_EQ(decode_error({1, 6, 0xff, 0xff, 0xff, 0xff, 0, 0, 0}),
            "net message: bundle starts at tick -1 at byte 7");
  // And one so late that its last tick would overflow (this once computed INT32_MAX + span).
  EXPECT_EQ(decode_error({1, 6, 0xff, 0xff, 0xff, 0x7f, 0xd7, 0x04, 0, 0}),
            "net message: bundle tick out of range at byte 8");
}

TEST(WireCodec, RefusesOtherBadFields) {
  EXPECT_EQ(decode_error({1, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2}),
            "net message: a boolean byte must be 0 or 1, is 2 at byte 15");
  EXPECT_EQ(decode_error({1, 8, 2, 0, 0, 0, 0, 0, 0, 0, 0, 0}),
            "net message: unknown snapshot reason 2 at byte 3");
  EXPECT_EQ(decode_error({1, 8, 0, 0, 0, 0, 0, 0xff, 0xff, 0xff, 0xff, 0}),
            "net message: snapshot of tick -1 at byte 11");
  // Varints have one encoding: 0 written as 0x80 0x00 is refused.
  EXPECT_EQ(decode_error({1, 1, 0x80, 0x00}), "net message: over-long varint at byte 4");
}

TEST(WireCodec, RefusesTruncationAtEveryByte) {
  for (const Message& m : one_of_each()) {
    const auto bytes = encoded(m);
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
      const std::string error =
          decode_error({bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)});
      // "truncated: needs K more bytes, has H at byte N", where the data ends at N + H == cut.
      const std::string prefix = "net message: truncated: needs ";
      ASSERT_EQ(error.rfind(prefix, 0), 0u) << message_name(m) << " cut at " << cut << ": " << error;
      const auto at = error.rfind(" at byte ");
      ASSERT_NE(at, std::string::npos) << error;
      const std::size_t offset = std::stoul(error.substr(at + 9));
      ASSERT_LE(offset, cut) << error;
      EXPECT_NE(error.find(" more bytes, has " + std::to_string(cut - offset) + " at byte "),
                std::string::npos)
          << message_name(m) << " cut at " << cut << ": " << error;
    }
  }
}

TEST(WireCodec, RefusesATrailingByte) {
  for (const Message& m : one_of_each()) {
    auto bytes = encoded(m);
    const std::size_t size = bytes.size();
    bytes.push_back(0);
    EXPECT_EQ(decode_error(bytes), "net message: 1 trailing bytes at byte " + std::to_string(size))
        << message_name(m);
  }
}

// The host and sites build messages within bounds; one over them is a bug, caught before it is sent.
TEST(WireCodecDeathTest, EncodingOverCapacityIsAProgrammerError) {
  std::vector<std::uint8_t> out;
  EXPECT_DEATH(encode(Input{1, 1, {{64, CommandBytes{}}}}, out), "wire: seat out of range");
  EXPECT_DEATH(encode(TurnBundle{0, 0, 0, {}}, out), "wire: bundle tick range");
  EXPECT_DEATH(encode(TurnBundle{1, kMaxBundleTicks + 1, 0, {}}, out), "wire: bundle tick range");
  EXPECT_DEATH(encode(TurnBundle{5, 6, 0, {{4, 0, CommandBytes{}}}}, out),
               "wire: bundle commands out of tick order");
  EXPECT_DEATH(encode(Refuse{std::string(kMaxTextBytes + 1, 'x')}, out), "wire: text over kMaxTextBytes");
}

TEST(FingerprintDifference, SaysWhatDiffers) {
  const Fingerprint host{"build-7", 0x1a2b, 0x10, 0xff};
  EXPECT_EQ(fingerprint_difference(host, host), "");
  EXPECT_EQ(fingerprint_difference(host, {"build-8", 0x1a2b, 0x10, 0xff}),
            "engine build: host build-7, here build-8");
  EXPECT_EQ(fingerprint_difference(host, {"build-7", 0x3c4d, 0x10, 0xff}),
            "scenario script: host 0000000000001a2b, here 0000000000003c4d");
  EXPECT_EQ(fingerprint_difference(host, {"build-7", 0x1a2b, 0x11, 0xff}),
            "behavior model: host 0000000000000010, here 0000000000000011");
  EXPECT_EQ(fingerprint_difference(host, {"build-7", 0x1a2b, 0x10, 0xffffffffffffffffULL}),
            "transfer rules: host 00000000000000ff, here ffffffffffffffff");
  EXPECT_EQ(
      fingerprint_difference(host, {"", 0, 0, 0}),
      "engine build: host build-7, here ; scenario script: host 0000000000001a2b, here 0000000000000000; "
      "behavior model: host 0000000000000010, here 0000000000000000; "
      "transfer rules: host 00000000000000ff, here 0000000000000000");
}

}  // namespace
}  // namespace rhp::net
