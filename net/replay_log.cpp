#include "net/replay_log.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "rhp/core/binary.h"
#include "rhp/core/log.h"

namespace rhp::net {

namespace {

constexpr std::string_view kMagic = "RHPREPLAY";
constexpr std::size_t kPreambleBytes = 10;  // magic and format version
constexpr std::size_t kMaxVaruintBytes = 10;

enum class Record : std::uint8_t { header = 1, state = 2, ticks = 3, end = 4, voice = 5 };

const char* record_name(std::uint8_t type) {
  switch (static_cast<Record>(type)) {
    case Record::header:
      return "header";
    case Record::state:
      return "state";
    case Record::ticks:
      return "ticks";
    case Record::end:
      return "end";
    case Record::voice:
      return "voice";
  }
  return nullptr;
}

// "" when the header is within the capacities the reader checks.
std::string header_problem(const ReplayHeader& h) {
  if (h.setup.scenario.size() > kMaxTextBytes)
    return "scenario name over " + std::to_string(kMaxTextBytes) + " bytes";
  if (h.fingerprint.build.size() > kMaxTextBytes)
    return "build id over " + std::to_string(kMaxTextBytes) + " bytes";
  if (h.setup.players > kMaxSeats) return "players over " + std::to_string(kMaxSeats);
  if (h.setup.packs.size() > kMaxSeats) return "more than " + std::to_string(kMaxSeats) + " packs";
  for (const auto& p : h.setup.packs)
    if (p.size() > kMaxTextBytes) return "pack name over " + std::to_string(kMaxTextBytes) + " bytes";
  if (h.seats.size() > kMaxSeats) return "more than " + std::to_string(kMaxSeats) + " seats";
  for (const auto s : h.seats)
    if (s >= kMaxSeats) return "seat " + std::to_string(s) + " is not below " + std::to_string(kMaxSeats);
  return "";
}

void put_header(BinaryWriter& w, const ReplayHeader& h) {
  write_setup(w, h.setup);
  write_fingerprint(w, h.fingerprint);
  w.varuint(h.seats.size());
  for (const auto s : h.seats) w.u8(s);
}

ReplayHeader get_header(BinaryReader& r) {
  ReplayHeader h;
  h.setup = read_setup(r);
  h.fingerprint = read_fingerprint(r);
  const std::uint32_t n = r.count(kMaxSeats, "seats");
  for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
    const std::uint8_t s = r.u8();
    if (r.ok() && s >= kMaxSeats)
      r.fail("seat " + std::to_string(s) + " is not below " + std::to_string(kMaxSeats));
    h.seats.push_back(s);
  }
  return h;
}

// True when the varint at `at` runs off the end of the data: the last record was cut there.
bool varuint_cut(std::span<const std::uint8_t> bytes, std::size_t at) {
  for (std::size_t i = at; i < bytes.size() && i - at < kMaxVaruintBytes; ++i)
    if ((bytes[i] & 0x80) == 0) return false;
  return bytes.size() - at < kMaxVaruintBytes;
}

}  // namespace

// ---------------------------------------------------------------- writer

ReplayWriter::ReplayWriter(std::FILE* file, std::string path) : file_(file), path_(std::move(path)) {}

ReplayWriter::~ReplayWriter() {
  if (error_.empty() && pending_first_ != 0)
    if (auto st = flush_ticks(); !st.ok()) log_warn("net", st.error().message);
  std::fclose(file_);
}

Expected<std::unique_ptr<ReplayWriter>> ReplayWriter::create(const std::string& path,
                                                             const ReplayHeader& header) {
  if (const std::string problem = header_problem(header); !problem.empty())
    return fail("replay " + path + ": header: " + problem);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr)
    return fail("replay " + path + ": cannot create: " + std::strerror(errno) +
                " (check that its folder exists and is writable)");
  std::unique_ptr<ReplayWriter> w(new ReplayWriter(file, path));
  std::vector<std::uint8_t> preamble(kMagic.begin(), kMagic.end());
  preamble.push_back(kReplayFormatVersion);
  if (std::fwrite(preamble.data(), 1, preamble.size(), file) != preamble.size())
    return fail("replay " + path + ": cannot write: " + std::strerror(errno));
  BinaryWriter bw(w->record_);
  put_header(bw, header);
  if (auto st = w->write_record(static_cast<std::uint8_t>(Record::header), w->record_); !st.ok())
    return st.error();
  return w;
}

Status ReplayWriter::broken(std::string message) {
  error_ = std::move(message);
  return fail(error_);
}

Status ReplayWriter::write_record(std::uint8_t type, const std::vector<std::uint8_t>& payload, bool flush) {
  frame_.clear();
  BinaryWriter w(frame_);
  w.u8(type);
  w.varuint(payload.size());
  w.bytes(payload);
  // One write per record, and a flush for all but voice: a kill leaves whole records and at most a
  // cut last one. Voice frames (50 a second per speaker) wait in the stdio buffer for the next
  // flushed record, so a kill loses at most the voice since the last tick record.
  if (std::fwrite(frame_.data(), 1, frame_.size(), file_) != frame_.size() ||
      (flush && std::fflush(file_) != 0))
    return broken("replay " + path_ + ": cannot write: " + std::strerror(errno));
  return {};
}

Status ReplayWriter::flush_ticks() {
  if (!error_.empty()) return fail(error_);
  if (pending_first_ == 0) return {};
  record_.clear();
  BinaryWriter w(record_);
  w.i32(pending_first_);
  w.varuint(static_cast<std::uint32_t>(covered_ - pending_first_));
  w.varuint(pending_.size());
  std::int32_t at = pending_first_;
  for (const auto& c : pending_) {
    w.varuint(static_cast<std::uint32_t>(c.tick - at));
    at = c.tick;
    w.u8(c.seat);
    w.u8(c.bytes.size);
    w.bytes(c.bytes.span());
  }
  pending_first_ = 0;
  pending_.clear();
  return write_record(static_cast<std::uint8_t>(Record::ticks), record_);
}

Status ReplayWriter::state(std::int32_t tick, std::span<const std::uint8_t> state) {
  if (!error_.empty()) return fail(error_);
  const std::string where = "replay " + path_ + ": state of tick " + std::to_string(tick);
  if (ended_) return fail(where + " after the end");
  if (tick < covered_) return fail(where + " after tick " + std::to_string(covered_) + " was recorded");
  if (state.size() > kMaxStateBytes)
    return fail(where + ": " + std::to_string(state.size()) + " bytes, over " +
                std::to_string(kMaxStateBytes));
  if (states_ >= kMaxReplaySegments)
    return fail(where + ": more than " + std::to_string(kMaxReplaySegments) + " states in one replay");
  if (auto st = flush_ticks(); !st.ok()) return st;
  record_.clear();
  BinaryWriter w(record_);
  w.i32(tick);
  w.varuint(state.size());
  w.bytes(state);
  if (auto st = write_record(static_cast<std::uint8_t>(Record::state), record_); !st.ok()) return st;
  ++states_;
  covered_ = tick;
  return {};
}

Status ReplayWriter::tick(std::int32_t tick, std::span<const TurnCommand> commands) {
  if (!error_.empty()) return fail(error_);
  const std::string where = "replay " + path_ + ": tick " + std::to_string(tick);
  if (ended_) return fail(where + " after the end");
  if (covered_ == INT32_MAX || tick != covered_ + 1)
    return fail(where + " after tick " + std::to_string(covered_) + " (every tick is recorded, in order)");
  if (commands.size() > kMaxReplayTickCommands)
    return fail(where + ": " + std::to_string(commands.size()) + " commands, over " +
                std::to_string(kMaxReplayTickCommands));
  if (commands_ + commands.size() > kMaxReplayCommands)
    return fail(where + ": more than " + std::to_string(kMaxReplayCommands) + " commands in one replay");
  for (const auto& c : commands) {
    if (c.tick != tick) return fail(where + ": has a command of tick " + std::to_string(c.tick));
    if (c.seat >= kMaxSeats) return fail(where + ": command of seat " + std::to_string(c.seat));
    if (c.bytes.size > kMaxCommandBytes)
      return fail(where + ": a command of " + std::to_string(c.bytes.size) + " bytes, over " +
                  std::to_string(kMaxCommandBytes));
  }
  if (pending_first_ == 0) pending_first_ = tick;
  pending_.insert(pending_.end(), commands.begin(), commands.end());
  commands_ += commands.size();
  covered_ = tick;
  if (!commands.empty() || tick - pending_first_ + 1 >= kReplayFlushTicks) return flush_ticks();
  return {};
}

Status ReplayWriter::end(std::int32_t last_tick, std::uint64_t checksum) {
  if (!error_.empty()) return fail(error_);
  if (ended_) return fail("replay " + path_ + ": ended twice");
  if (last_tick != covered_)
    return fail("replay " + path_ + ": the end is after tick " + std::to_string(last_tick) +
                ", but the last tick recorded is " + std::to_string(covered_));
  if (auto st = flush_ticks(); !st.ok()) return st;
  record_.clear();
  BinaryWriter w(record_);
  w.i32(last_tick);
  w.u64(checksum);
  if (auto st = write_record(static_cast<std::uint8_t>(Record::end), record_); !st.ok()) return st;
  ended_ = true;
  return {};
}

Status ReplayWriter::voice(std::uint8_t seat, std::span<const std::uint8_t> frame) {
  if (!error_.empty()) return fail(error_);
  // The message's start is built only for a refusal: a frame recorded allocates nothing.
  const auto where = [this] { return "replay " + path_ + ": voice frame"; };
  if (ended_) return fail(where() + " after the end");
  if (seat >= kMaxSeats) return fail(where() + " of seat " + std::to_string(seat));
  if (frame.empty() || frame.size() > kMaxVoiceBytes)
    return fail(where() + " of " + std::to_string(frame.size()) + " bytes (1 to " +
                std::to_string(kMaxVoiceBytes) + ")");
  if (voice_frames_ >= kMaxReplayVoiceFrames)
    return fail(where() + ": more than " + std::to_string(kMaxReplayVoiceFrames) + " in one file");
  record_.clear();
  BinaryWriter w(record_);
  w.u8(seat);
  w.varuint(frame.size());
  w.bytes(frame);
  if (auto st = write_record(static_cast<std::uint8_t>(Record::voice), record_, /*flush=*/false); !st.ok())
    return st;
  ++voice_frames_;
  return {};
}

// ---------------------------------------------------------------- reader

Expected<Replay> parse_replay(std::span<const std::uint8_t> bytes, std::string_view name) {
  const auto damage = [name](const std::string& what, std::size_t at) {
    return fail(std::string(name) + ": " + what + " at byte " + std::to_string(at));
  };
  const std::size_t magic_seen = std::min(bytes.size(), kMagic.size());
  if (!std::equal(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(magic_seen), kMagic.begin()))
    return damage("not an RHP replay (no RHPREPLAY magic)", 0);
  if (bytes.size() >= kPreambleBytes && bytes[kMagic.size()] != kReplayFormatVersion)
    return damage("replay format version " + std::to_string(bytes[kMagic.size()]) +
                      ", this build reads version " + std::to_string(kReplayFormatVersion),
                  kMagic.size());

  Replay replay;
  bool have_header = false;
  std::int32_t covered = 0;  // the last tick covered; the game starts at tick 0
  std::size_t commands = 0;
  std::size_t offset = std::min(bytes.size(), kPreambleBytes);
  bool cut = bytes.size() < kPreambleBytes;
  while (!cut && offset < bytes.size()) {
    const std::size_t start = offset;
    const std::uint8_t type = bytes[offset];
    const char* type_name = record_name(type);
    if (type_name == nullptr) return damage("unknown record type " + std::to_string(type), start);
    if (replay.complete) return damage(std::string("a ") + type_name + " record after the end record", start);
    if (!have_header && static_cast<Record>(type) != Record::header)
      return damage(std::string("a ") + type_name + " record before the header", start);
    if (have_header && static_cast<Record>(type) == Record::header)
      return damage("a second header record", start);
    if (varuint_cut(bytes, start + 1)) {
      cut = true;
      break;
    }
    BinaryReader framing(bytes, name);
    (void)framing.bytes(start + 1);
    const std::uint64_t length = framing.varuint();
    if (!framing.ok()) return fail(framing.error_message());
    if (length > kMaxReplayRecordBytes)
      return damage("record length " + std::to_string(length) + " is over the limit of " +
                        std::to_string(kMaxReplayRecordBytes),
                    start + 1);
    if (length > framing.remaining()) {
      cut = true;
      break;
    }
    const std::size_t end = framing.offset() + static_cast<std::size_t>(length);
    // Bounded to the record, with offsets counted from the start of the file.
    const std::string what = std::string(name) + ": " + type_name + " record";
    BinaryReader r(bytes.first(end), what);
    (void)r.bytes(framing.offset());

    switch (static_cast<Record>(type)) {
      case Record::header:
        replay.header = get_header(r);
        have_header = true;
        break;
      case Record::state: {
        Replay::Segment s;
        s.start_tick = r.i32();
        if (r.ok() && s.start_tick < covered)
          r.fail("tick " + std::to_string(s.start_tick) + ", before tick " + std::to_string(covered) +
                 " already recorded");
        if (r.ok() && replay.segments.size() >= kMaxReplaySegments)
          r.fail("more than " + std::to_string(kMaxReplaySegments) + " segments");
        const std::uint32_t n = r.count(kMaxStateBytes, "state bytes");
        const auto b = r.bytes(n);
        s.state.assign(b.begin(), b.end());
        if (r.ok()) {
          covered = s.start_tick;
          replay.last_tick = covered;
          replay.segments.push_back(std::move(s));
        }
        break;
      }
      case Record::ticks: {
        const std::int32_t first = r.i32();
        const std::int64_t next = std::int64_t{covered} + 1;
        if (r.ok() && first < next)
          r.fail("ticks from " + std::to_string(first) + ", not after tick " + std::to_string(covered) +
                 " already recorded");
        if (r.ok() && first > next)
          r.fail("ticks from " + std::to_string(first) + ", leaving a gap after tick " +
                 std::to_string(covered));
        const std::uint32_t span = r.count(kMaxReplayRecordTicks - 1, "tick span");
        if (r.ok() && first > INT32_MAX - static_cast<std::int32_t>(span))
          r.fail("ticks past the last tick there is");
        const std::uint32_t n = r.count(kMaxReplayTickCommands, "commands");
        if (r.ok() && commands + n > kMaxReplayCommands)
          r.fail("more than " + std::to_string(kMaxReplayCommands) + " commands in the file");
        if (!r.ok()) break;
        const std::int32_t last = first + static_cast<std::int32_t>(span);
        if (replay.segments.empty()) replay.segments.push_back({});  // the game's start
        auto& out = replay.segments.back().commands;
        std::int32_t at = first;
        for (std::uint32_t i = 0; i < n && r.ok(); ++i) {
          const std::uint64_t step = r.varuint();
          if (r.ok() && step > static_cast<std::uint64_t>(last - at)) {
            r.fail("a command after the record's last tick " + std::to_string(last));
            break;
          }
          at += static_cast<std::int32_t>(step);
          TurnCommand c;
          c.tick = at;
          c.seat = r.u8();
          if (r.ok() && c.seat >= kMaxSeats)
            r.fail("seat " + std::to_string(c.seat) + " is not below " + std::to_string(kMaxSeats));
          const std::uint32_t size = r.count(kMaxCommandBytes, "command bytes");
          const auto b = r.bytes(size);
          if (r.ok()) c.bytes = CommandBytes::of(b);
          out.push_back(c);
        }
        commands += n;
        covered = last;
        replay.last_tick = covered;
        break;
      }
      case Record::voice: {
        Replay::VoiceFrame v;
        v.seat = r.u8();
        if (r.ok() && v.seat >= kMaxSeats)
          r.fail("seat " + std::to_string(v.seat) + " is not below " + std::to_string(kMaxSeats));
        if (r.ok() && replay.voice.size() >= kMaxReplayVoiceFrames)
          r.fail("more than " + std::to_string(kMaxReplayVoiceFrames) + " voice frames");
        const std::uint32_t n = r.count(kMaxVoiceBytes, "voice bytes");
        if (r.ok() && n == 0) r.fail("an empty voice frame");
        const auto b = r.bytes(n);
        v.frame.assign(b.begin(), b.end());
        if (r.ok()) replay.voice.push_back(std::move(v));
        break;
      }
      case Record::end: {
        const std::int32_t last = r.i32();
        const std::uint64_t checksum = r.u64();
        if (r.ok() && last != covered)
          r.fail("the last tick is " + std::to_string(last) + ", but the ticks recorded end at " +
                 std::to_string(covered));
        replay.final_checksum = checksum;
        replay.last_tick = covered;
        replay.complete = true;
        break;
      }
    }
    if (r.ok() && !r.at_end()) r.fail(std::to_string(r.remaining()) + " bytes after its fields");
    if (!r.ok()) return fail(r.error_message());
    offset = end;
  }
  if (!have_header)
    return damage("the file ends before its header is whole (the recording stopped as it began)",
                  bytes.size());
  return replay;
}

Expected<Replay> read_replay(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fail(path + ": cannot read: " + ec.message());
  if (size > kMaxReplayFileBytes)
    return fail(path + ": " + std::to_string(size) + " bytes, over the limit of " +
                std::to_string(kMaxReplayFileBytes) + " for a replay file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  // A file still being written may have grown or shrunk since file_size: parse what was read.
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  return parse_replay(bytes, path);
}

}  // namespace rhp::net
