// Fuzz target for the replay file reader (net/replay_log.h). Arbitrary bytes
// must be refused with an error naming the file, or parse to a replay that
// keeps the reader's promises: capacities held, segments in tick order,
// commands inside their segment and in order, last_tick covering them. Any
// broken promise aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "net/replay_log.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "replay_file_fuzz: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto replay = rhp::net::parse_replay(std::span<const std::uint8_t>(data, size), "fuzz.rhpreplay");
  if (!replay.ok()) {
    if (replay.error().message.rfind("fuzz.rhpreplay: ", 0) != 0)
      mismatch("error message does not name the file");
    if (replay.error().message.find(" at byte ") == std::string::npos)
      mismatch("error message names no byte");
    return 0;
  }
  const auto& r = *replay;
  if (r.header.seats.size() > rhp::net::kMaxSeats) mismatch("too many seats");
  for (const auto s : r.header.seats)
    if (s >= rhp::net::kMaxSeats) mismatch("seat out of range in the header");
  if (r.segments.size() > rhp::net::kMaxReplaySegments) mismatch("too many segments");
  if (r.complete != r.final_checksum.has_value()) mismatch("complete without a checksum, or the reverse");
  std::int32_t covered = 0;
  std::size_t commands = 0;
  for (const auto& segment : r.segments) {
    if (segment.start_tick < covered) mismatch("a segment starts before the previous one's ticks");
    if (segment.state.size() > rhp::net::kMaxStateBytes) mismatch("state over kMaxStateBytes");
    std::int32_t at = segment.start_tick + 1;
    for (const auto& c : segment.commands) {
      if (c.tick < at) mismatch("commands out of tick order or before their segment");
      if (c.tick > r.last_tick) mismatch("a command after last_tick");
      if (c.seat >= rhp::net::kMaxSeats) mismatch("seat out of range");
      if (c.bytes.size > rhp::net::kMaxCommandBytes) mismatch("command over kMaxCommandBytes");
      at = c.tick;
    }
    commands += segment.commands.size();
    covered = segment.start_tick;
  }
  if (commands > rhp::net::kMaxReplayCommands) mismatch("too many commands");
  if (!r.segments.empty() && r.last_tick < r.segments.back().start_tick)
    mismatch("last_tick before the last segment");
  return 0;
}
