// rhp::net — the replay file of a game: its command log, written by a site as
// it runs ticks and read by `rhp replay`. It is append-only and flushed often,
// so a site killed mid-game still leaves a replay of every tick it recorded.
//
// File: "RHPREPLAY", u8 format version, then records [u8 type][varuint length][payload]:
//   header  the game's setup and fingerprint, and the seats the recording site played (first, once)
//   state   i32 tick, varuint n, n bytes: a sim state to start from (a late join, a desync reload)
//   ticks   i32 first tick, varuint span, varuint count, then per command varuint ticks since
//           the previous one, u8 seat, u8 n and n command bytes (like a TurnBundle body)
//   voice   u8 seat, varuint n, n bytes: one voice frame the site sent or heard (opaque here;
//           the frame carries the tick it was spoken on, so it is not ordered with the ticks)
//   end     i32 last tick, u64 final checksum (last, once)
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "net/wire.h"
#include "rhp/core/expected.h"

namespace rhp::net {

inline constexpr std::uint8_t kReplayFormatVersion = 1;
// The writer writes a record at least this often, so a kill loses at most this many empty ticks.
inline constexpr std::int32_t kReplayFlushTicks = 30;
inline constexpr std::int32_t kMaxReplayRecordTicks = kMaxBundleTicks;     // ticks one record covers
inline constexpr std::size_t kMaxReplayTickCommands = kMaxBundleEntries;   // commands one record holds
inline constexpr std::size_t kMaxReplayRecordBytes = kMaxStateBytes + 64;  // a state record and its fields
inline constexpr std::size_t kMaxReplayCommands = std::size_t{1} << 22;  // in one file (~40 B each in memory)
inline constexpr std::size_t kMaxReplaySegments = 1024;                  // state records in one file
inline constexpr std::size_t kMaxReplayVoiceFrames = std::size_t{1} << 21;  // ~11 h of one speaker
inline constexpr std::size_t kMaxReplayFileBytes = std::size_t{256}
                                                   << 20;  // read_replay refuses bigger files

struct ReplayHeader {
  GameSetup setup;
  Fingerprint fingerprint;
  std::vector<std::uint8_t> seats;  // the recording site's
};

// Records a game as a site runs it. Every call returns an error instead of
// writing something the reader would refuse (ticks out of order, a seat out of
// range); after a write fails, every later call returns that failure.
class ReplayWriter {
 public:
  // Creates (truncates) `path` and writes the header; the file is closed with the writer.
  static Expected<std::unique_ptr<ReplayWriter>> create(const std::string& path, const ReplayHeader& header);
  ~ReplayWriter();  // writes the pending ticks
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;

  // The sim state the site starts from or reloads after `tick` (a late join, a
  // desync). Not before the last tick recorded; the next tick is `tick + 1`.
  Status state(std::int32_t tick, std::span<const std::uint8_t> state);
  // Called for every tick run, in order (the game starts at tick 0, so the first is 1 or the
  // state's tick + 1), with that tick's commands (each has .tick == tick). Empty ticks are
  // buffered; a record is written, and flushed to the OS, when commands appear or every
  // kReplayFlushTicks ticks, so a process killed with kill -9 leaves a readable prefix.
  Status tick(std::int32_t tick, std::span<const TurnCommand> commands);
  // One voice frame of `seat` (sent by this site or heard from another), as
  // it went on the wire; written at once but flushed to the OS with the next
  // tick (or state, or end) record. Refused: a seat over kMaxSeats, a
  // frame empty or over kMaxVoiceBytes, more than kMaxReplayVoiceFrames.
  Status voice(std::uint8_t seat, std::span<const std::uint8_t> frame);
  // The game ended after `last_tick` (the last tick recorded) with this sim checksum.
  Status end(std::int32_t last_tick, std::uint64_t checksum);

  const std::string& path() const { return path_; }
  // A write failed: the file is broken and every later call fails. Until then
  // an error refused only the record asked for (a voice frame over the limit).
  bool failed() const { return !error_.empty(); }

 private:
  ReplayWriter(std::FILE* file, std::string path);
  // Writes one framed record; flush=false leaves it for the next flushed record.
  Status write_record(std::uint8_t type, const std::vector<std::uint8_t>& payload, bool flush = true);
  Status flush_ticks();
  Status broken(std::string message);

  std::FILE* file_;
  std::string path_;
  std::string error_;               // the first failure; every later call returns it
  std::int32_t covered_ = 0;        // the last tick recorded (0: the game's start)
  std::int32_t pending_first_ = 0;  // the first buffered tick (0: none buffered)
  std::vector<TurnCommand> pending_;
  std::vector<std::uint8_t> record_;  // reused payload buffer
  std::vector<std::uint8_t> frame_;   // reused buffer of the framed record
  std::size_t states_ = 0;            // state records written (the reader's kMaxReplaySegments)
  std::size_t commands_ = 0;          // commands recorded (the reader's kMaxReplayCommands)
  std::size_t voice_frames_ = 0;      // voice records written (the reader's kMaxReplayVoiceFrames)
  bool ended_ = false;
};

struct Replay {
  ReplayHeader header;
  struct Segment {
    std::int32_t start_tick = 0;
    std::vector<std::uint8_t> state;    // empty: the game's start (tick 0)
    std::vector<TurnCommand> commands;  // ticks > start_tick, in order
  };
  std::vector<Segment> segments;
  struct VoiceFrame {
    std::uint8_t seat = 0;
    std::vector<std::uint8_t> frame;
  };
  std::vector<VoiceFrame> voice;  // in file order
  std::int32_t last_tick = -1;    // the last tick covered; -1 when no tick or state was recorded
  std::optional<std::uint64_t> final_checksum;
  bool complete = false;  // an end record was read
};

// Reads a replay file's bytes; `name` (usually the path) starts every error.
// A truncated last record, as a killed process leaves, is accepted: `complete`
// is false and every whole record before it is kept. Any other damage (magic,
// version, record type or length, a field over its capacity, ticks not
// increasing, a record after the end) is refused with "<name>: <what> at byte N".
Expected<Replay> parse_replay(std::span<const std::uint8_t> bytes, std::string_view name);

// Reads and parses the file at `path` (refused above kMaxReplayFileBytes).
Expected<Replay> read_replay(const std::string& path);

}  // namespace rhp::net
