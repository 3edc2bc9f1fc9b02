// rhp::net — the versioned wire codec of the lockstep: every message a site
// and the host exchange, as plain structs, with an encoder and a decoder that
// checks every count and length against a named capacity. Command bytes are
// opaque here (the app puts encoded symbols in them). A message is: wire
// version, type, body; Refuse keeps its layout in every version so a site of
// another version still learns why it was turned away.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "rhp/core/binary.h"
#include "rhp/core/expected.h"

namespace rhp::net {

inline constexpr std::uint8_t kWireVersion = 1;
inline constexpr std::size_t kMaxSeats = 64;
inline constexpr std::size_t kMaxCommandBytes = 32;
// Per seat per tick (the sim's own cap); the host moves extras to later ticks.
inline constexpr std::size_t kMaxCommandsPerSeatPerTick = 4;
inline constexpr std::size_t kMaxInputCommands = 32;                 // in one Input message
inline constexpr std::int32_t kMaxBundleTicks = 600;                 // ticks one bundle may cover (20 s)
inline constexpr std::size_t kMaxBundleEntries = 2048;               // commands in one bundle
inline constexpr std::size_t kMaxTextBytes = 512;                    // names, build ids, refusal reasons
inline constexpr std::size_t kMaxStateBytes = std::size_t{1} << 19;  // a snapshot's sim state
inline constexpr std::size_t kMaxVoiceBytes = 512;                   // one voice frame (its codec's packet)

// One command's bytes, inline so queues of them do not allocate per command.
struct CommandBytes {
  std::uint8_t size = 0;
  std::array<std::uint8_t, kMaxCommandBytes> data{};
  std::span<const std::uint8_t> span() const { return {data.data(), size}; }
  static CommandBytes of(std::span<const std::uint8_t> bytes);  // asserts size <= kMaxCommandBytes
  friend bool operator==(const CommandBytes& a, const CommandBytes& b) {
    return a.size == b.size && std::equal(a.data.begin(), a.data.begin() + a.size, b.data.begin());
  }
};

// A command as the host scheduled it: it executes on `tick` for `seat`.
struct TurnCommand {
  std::int32_t tick = 0;
  std::uint8_t seat = 0;
  CommandBytes bytes;
  friend bool operator==(const TurnCommand&, const TurnCommand&) = default;
};

// What a site must run identically: the host's scenario and room, and the
// hashes of everything that decides the sim (the version gate).
struct GameSetup {
  std::string scenario;  // "pointing", "lesson:introductions", ...
  std::uint8_t players = 0;
  std::uint64_t seed = 0;
  std::int32_t end_tick = 0;       // the host stops the game here at the latest
  std::vector<std::string> packs;  // avatar packs the participants declare, cycled
  friend bool operator==(const GameSetup&, const GameSetup&) = default;
};
struct Fingerprint {
  std::string build;           // engine build id
  std::uint64_t scenario = 0;  // hash of the scenario script text
  std::uint64_t behavior = 0;  // hash of the behavior model file
  std::uint64_t rules = 0;     // hash of the transfer rules file
  friend bool operator==(const Fingerprint&, const Fingerprint&) = default;
};
// "" when they match, else what differs ("scenario script: host 1a2b…, here 3c4d…").
std::string fingerprint_difference(const Fingerprint& host, const Fingerprint& here);

// Site → host: join, asking for seats (-1: any free one).
struct Hello {
  std::string build;
  std::vector<std::int8_t> seats;
  std::string name;
};
// Host → site: the seats it plays and the game to load.
struct Welcome {
  std::vector<std::uint8_t> seats;
  GameSetup setup;
  Fingerprint host;
};
// Site → host: loaded the game; here is what it hashes to.
struct Ready {
  Fingerprint site;
};
// Host → site: turned away (then disconnected).
struct Refuse {
  std::string reason;
};
// Site → host: commands made after the site ran `made_tick`.
struct Input {
  std::uint32_t sequence = 0;  // per site, +1 per Input
  std::int32_t made_tick = 0;
  struct Entry {
    std::uint8_t seat = 0;
    CommandBytes bytes;
  };
  std::vector<Entry> commands;
};
// Host → sites: ticks first_tick..last_tick are closed and these commands run on them.
struct TurnBundle {
  std::int32_t first_tick = 0;
  std::int32_t last_tick = 0;
  std::uint8_t input_delay = 0;       // ticks, for the sites' statistics
  std::vector<TurnCommand> commands;  // ordered by tick
};
// Site → host: the sim checksum after `tick`.
struct ChecksumReport {
  std::int32_t tick = 0;
  std::uint64_t checksum = 0;
  bool final = false;  // the site ran the game's last tick
};
// Host → site: the sim state after `tick`, to start from (join) or reload (desync).
struct Snapshot {
  enum class Reason : std::uint8_t { join = 0, resync = 1 };
  Reason reason = Reason::join;
  std::int32_t desync_tick = -1;  // resync: the tick whose checksum differed
  std::int32_t tick = 0;
  std::vector<std::uint8_t> state;
};
// Host → sites: the game ends after `last_tick`.
struct End {
  std::int32_t last_tick = 0;
};
// Site → host (unreliable): clock and link probe, carrying what the site measured.
struct Ping {
  std::int64_t site_time_us = 0;
  std::uint16_t rtt_ms = 0;
  std::uint16_t jitter_ms = 0;
};
// Host → site (unreliable): the echo and the host's game clock when it answered.
struct Pong {
  std::int64_t site_time_us = 0;
  std::int64_t host_time_us = 0;  // since the game started (negative before)
};

// Site → host → every other site (the voice channel, unreliable): one voice
// frame of `seat`. Opaque here like commands; the host forwards it only from
// the site that plays `seat`.
struct Voice {
  std::uint8_t seat = 0;
  std::vector<std::uint8_t> frame;  // 1..kMaxVoiceBytes
};

using Message = std::variant<Hello, Welcome, Ready, Refuse, Input, TurnBundle, ChecksumReport, Snapshot, End,
                             Ping, Pong, Voice>;

// Appends the encoding of `m` to `out`. Structs over their capacities are a
// programmer error (asserted): the host and site build them within bounds.
void encode(const Message& m, std::vector<std::uint8_t>& out);
// The same bytes as encode(Voice{seat, frame}), straight from the caller's
// frame: a site sends one every 20 ms and builds no Voice (no vector) for it.
void encode_voice(std::uint8_t seat, std::span<const std::uint8_t> frame, std::vector<std::uint8_t>& out);

// Decodes one whole message. Refuses another wire version (the error says
// which), an unknown type, a count over its capacity, ticks out of order,
// truncation and trailing bytes, naming the field and byte offset.
Expected<Message> decode(std::span<const std::uint8_t> bytes);

const char* message_name(const Message& m);

// Fields other net formats (the replay log) store exactly as the wire does;
// reads check the same capacities and fail `r` the same way.
void write_text(BinaryWriter& w, const std::string& s);
std::string read_text(BinaryReader& r, std::string_view field);
void write_setup(BinaryWriter& w, const GameSetup& s);
GameSetup read_setup(BinaryReader& r);
void write_fingerprint(BinaryWriter& w, const Fingerprint& f);
Fingerprint read_fingerprint(BinaryReader& r);

}  // namespace rhp::net
