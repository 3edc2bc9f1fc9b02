// Tests of the replay file (net/replay_log.h) with real files: what a site
// writes reads back tick for tick, a file cut by a kill keeps every whole
// record, and damage is refused with a message naming the byte.
#include "net/replay_log.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "rhp/core/binary.h"

namespace rhp::net {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

ReplayHeader header() {
  return {GameSetup{"pointing", 2, 42, 900, {"human", "fish"}}, Fingerprint{"build-7", 1, 2, 3}, {1}};
}

TurnCommand command(std::int32_t tick, std::uint8_t seat, std::uint8_t first) {
  const std::uint8_t b[] = {first, static_cast<std::uint8_t>(first + 1)};
  return {tick, seat, CommandBytes::of(b)};
}

std::vector<std::uint8_t> file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A record as the writer frames it, for hand-made damage.
std::vector<std::uint8_t> record(std::uint8_t type, const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out;
  BinaryWriter w(out);
  w.u8(type);
  w.varuint(payload.size());
  w.bytes(payload);
  return out;
}
std::vector<std::uint8_t> ticks_record(
    std::int32_t first, std::uint32_t span,
    std::vector<std::pair<std::uint32_t, std::uint8_t>> steps_and_seats = {}) {
  std::vector<std::uint8_t> payload;
  BinaryWriter w(payload);
  w.i32(first);
  w.varuint(span);
  w.varuint(steps_and_seats.size());
  for (const auto& [step, seat] : steps_and_seats) {
    w.varuint(step);
    w.u8(seat);
    w.u8(0);  // no command bytes
  }
  return record(3, payload);
}
std::vector<std::uint8_t> end_record(std::int32_t last_tick) {
  std::vector<std::uint8_t> payload;
  BinaryWriter w(payload);
  w.i32(last_tick);
  w.u64(7);
  return record(4, payload);
}
void append(std::vector<std::uint8_t>& to, const std::vector<std::uint8_t>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

class ReplayLog : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("rhp-replay-test-" + std::to_string(::getpid()) + "-" + std::string(info->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::unique_ptr<ReplayWriter> writer(const std::string& name, const ReplayHeader& h = header()) {
    auto w = ReplayWriter::create(path(name), h);
    EXPECT_TRUE(w.ok()) << w.error().message;
    return w.ok() ? std::move(w).value() : nullptr;
  }

  // The bytes of a file holding only the header: preamble (10 bytes) and a 58-byte header record.
  std::vector<std::uint8_t> header_only() {
    writer("header.rhpreplay").reset();
    return file_bytes(path("header.rhpreplay"));
  }

  static std::string parse_error(const std::vector<std::uint8_t>& bytes) {
    auto r = parse_replay(bytes, "game.rhpreplay");
    return r.ok() ? "parsed" : r.error().message;
  }

  fs::path dir_;
};

TEST_F(ReplayLog, RoundTripsAGame) {
  auto w = writer("game.rhpreplay");
  const std::vector<TurnCommand> at5 = {command(5, 0, 10), command(5, 1, 20)};
  const std::vector<TurnCommand> at50 = {command(50, 1, 30)};
  const std::vector<TurnCommand> at100 = {command(100, 0, 40)};
  for (std::int32_t t = 1; t <= 100; ++t) {
    std::span<const TurnCommand> cmds;
    if (t == 5) cmds = at5;
    if (t == 50) cmds = at50;
    if (t == 100) cmds = at100;
    ASSERT_TRUE(w->tick(t, cmds).ok()) << t;
  }
  ASSERT_TRUE(w->end(100, 0xabcdef0123456789ULL).ok());
  w.reset();

  auto r = read_replay(path("game.rhpreplay"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->header.setup, header().setup);
  EXPECT_EQ(r->header.fingerprint, header().fingerprint);
  EXPECT_EQ(r->header.seats, header().seats);
  ASSERT_EQ(r->segments.size(), 1u);
  EXPECT_EQ(r->segments[0].start_tick, 0);
  EXPECT_TRUE(r->segments[0].state.empty());
  EXPECT_EQ(r->segments[0].commands, (std::vector<TurnCommand>{at5[0], at5[1], at50[0], at100[0]}));
  EXPECT_EQ(r->last_tick, 100);
  EXPECT_EQ(r->final_checksum, 0xabcdef0123456789ULL);
  EXPECT_TRUE(r->complete);
}

TEST_F(ReplayLog, VoiceFramesRoundTripBetweenTheTicks) {
  auto w = writer("voice.rhpreplay");
  const std::vector<std::uint8_t> a = {1, 2, 3}, b(kMaxVoiceBytes, 7);
  ASSERT_TRUE(w->tick(1, {}).ok());
  ASSERT_TRUE(w->voice(2, a).ok());
  ASSERT_TRUE(w->tick(2, {}).ok());
  ASSERT_TRUE(w->voice(0, b).ok());
  // Refused as the reader would refuse them, and the writer stays usable.
  EXPECT_THAT(w->voice(static_cast<std::uint8_t>(kMaxSeats), a).error().message, HasSubstr("of seat 64"));
  EXPECT_THAT(w->voice(0, {}).error().message, HasSubstr("of 0 bytes"));
  ASSERT_TRUE(w->end(2, 5).ok());
  EXPECT_THAT(w->voice(0, a).error().message, HasSubstr("after the end"));
  w.reset();
  auto r = read_replay(path("voice.rhpreplay"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->voice.size(), 2u);
  EXPECT_EQ(r->voice[0].seat, 2);
  EXPECT_EQ(r->voice[0].frame, a);
  EXPECT_EQ(r->voice[1].seat, 0);
  EXPECT_EQ(r->voice[1].frame, b);
  EXPECT_EQ(r->last_tick, 2);
  EXPECT_TRUE(r->complete);
}

// Voice is not flushed record by record (50 frames a second per speaker); it
// reaches the file with the next tick record, and reads back as written.
TEST_F(ReplayLog, VoiceWrittenBetweenTickRecordsReadsBackTheSame) {
  auto w = writer("voice-ticks.rhpreplay");
  const std::vector<std::uint8_t> a = {4, 5}, b = {6}, c(kMaxVoiceBytes, 9);
  const TurnCommand at1[] = {command(1, 0, 10)};
  const TurnCommand at3[] = {command(3, 1, 20)};
  ASSERT_TRUE(w->tick(1, at1).ok());
  ASSERT_TRUE(w->voice(0, a).ok());
  ASSERT_TRUE(w->voice(1, b).ok());
  // Not yet flushed: on disk the file still ends at tick 1's record.
  auto before = parse_replay(file_bytes(path("voice-ticks.rhpreplay")), "before");
  ASSERT_TRUE(before.ok()) << before.error().message;
  EXPECT_EQ(before->voice.size(), 0u);
  EXPECT_EQ(before->last_tick, 1);
  ASSERT_TRUE(w->tick(2, {}).ok());  // buffered: no record yet
  ASSERT_TRUE(w->tick(3, at3).ok());
  // As a kill now would leave it: both frames are there, after tick 1's commands.
  auto cut = parse_replay(file_bytes(path("voice-ticks.rhpreplay")), "cut");
  ASSERT_TRUE(cut.ok()) << cut.error().message;
  ASSERT_EQ(cut->voice.size(), 2u);
  EXPECT_EQ(cut->last_tick, 3);
  ASSERT_TRUE(w->voice(1, c).ok());
  ASSERT_TRUE(w->end(3, 77).ok());
  w.reset();
  auto r = read_replay(path("voice-ticks.rhpreplay"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->voice.size(), 3u);
  EXPECT_EQ(r->voice[0].seat, 0);
  EXPECT_EQ(r->voice[0].frame, a);
  EXPECT_EQ(r->voice[1].seat, 1);
  EXPECT_EQ(r->voice[1].frame, b);
  EXPECT_EQ(r->voice[2].seat, 1);
  EXPECT_EQ(r->voice[2].frame, c);
  ASSERT_EQ(r->segments.size(), 1u);
  EXPECT_EQ(r->segments[0].commands, (std::vector<TurnCommand>{at1[0], at3[0]}));
  EXPECT_EQ(r->last_tick, 3);
  EXPECT_EQ(r->final_checksum, 77u);
  EXPECT_TRUE(r->complete);
}

TEST_F(ReplayLog, HeaderOnlyFileHasNoTicks) {
  const auto bytes = header_only();
  ASSERT_EQ(bytes.size(), 80u);
  auto r = parse_replay(bytes, "h");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->segments.empty());
  EXPECT_EQ(r->last_tick, -1);
  EXPECT_FALSE(r->final_checksum.has_value());
  EXPECT_FALSE(r->complete);
}

TEST_F(ReplayLog, WritesEmptyTicksEveryThirtyAndCommandsAtOnce) {
  auto w = writer("live.rhpreplay");
  const auto last_tick_on_disk = [&] {
    auto r = read_replay(path("live.rhpreplay"));
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r.ok() ? r->last_tick : -2;
  };
  for (std::int32_t t = 1; t <= 29; ++t) ASSERT_TRUE(w->tick(t, {}).ok());
  EXPECT_EQ(last_tick_on_disk(), -1);  // still buffered
  ASSERT_TRUE(w->tick(30, {}).ok());
  EXPECT_EQ(last_tick_on_disk(), 30);
  for (std::int32_t t = 31; t <= 40; ++t) ASSERT_TRUE(w->tick(t, {}).ok());
  EXPECT_EQ(last_tick_on_disk(), 30);
  const std::vector<TurnCommand> at41 = {command(41, 1, 5)};
  ASSERT_TRUE(w->tick(41, at41).ok());
  EXPECT_EQ(last_tick_on_disk(), 41);  // a command is on disk as soon as its tick ran
  for (std::int32_t t = 42; t <= 50; ++t) ASSERT_TRUE(w->tick(t, {}).ok());
  EXPECT_EQ(last_tick_on_disk(), 41);
  w.reset();  // the destructor writes the pending ticks
  EXPECT_EQ(last_tick_on_disk(), 50);

  auto r = read_replay(path("live.rhpreplay"));
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->complete);
  ASSERT_EQ(r->segments.size(), 1u);
  EXPECT_EQ(r->segments[0].commands, at41);
}

TEST_F(ReplayLog, KilledMidRecordKeepsTheTicksBefore) {
  auto w = writer("killed.rhpreplay");
  const std::vector<TurnCommand> at40 = {command(40, 1, 3)};
  const std::vector<TurnCommand> at70 = {command(70, 0, 9), command(70, 1, 11)};
  for (std::int32_t t = 1; t <= 40; ++t)
    ASSERT_TRUE(w->tick(t, t == 40 ? at40 : std::vector<TurnCommand>{}).ok());
  const auto after40 = fs::file_size(path("killed.rhpreplay"));
  for (std::int32_t t = 41; t <= 70; ++t)
    ASSERT_TRUE(w->tick(t, t == 70 ? at70 : std::vector<TurnCommand>{}).ok());
  const auto after70 = fs::file_size(path("killed.rhpreplay"));
  ASSERT_TRUE(w->end(70, 99).ok());
  w.reset();
  const auto bytes = file_bytes(path("killed.rhpreplay"));
  // The record of ticks 41..70: type, length, i32, span, count, 2 x (step, seat, size, 2 bytes).
  ASSERT_EQ(after70 - after40, 18u);

  for (std::size_t cut = after40; cut < after70; ++cut) {
    auto r = parse_replay(std::span(bytes).first(cut), "killed");
    ASSERT_TRUE(r.ok()) << "cut at " << cut << ": " << r.error().message;
    EXPECT_FALSE(r->complete) << cut;
    EXPECT_EQ(r->last_tick, 40) << cut;
    ASSERT_EQ(r->segments.size(), 1u) << cut;
    EXPECT_EQ(r->segments[0].commands, at40) << cut;
  }
  // Cut inside the end record: every tick is there, the end is not.
  for (std::size_t cut = after70; cut < bytes.size(); ++cut) {
    auto r = parse_replay(std::span(bytes).first(cut), "killed");
    ASSERT_TRUE(r.ok()) << "cut at " << cut << ": " << r.error().message;
    EXPECT_FALSE(r->complete) << cut;
    EXPECT_FALSE(r->final_checksum.has_value()) << cut;
    EXPECT_EQ(r->last_tick, 70) << cut;
    EXPECT_EQ(r->segments[0].commands, (std::vector<TurnCommand>{at40[0], at70[0], at70[1]})) << cut;
  }
  auto whole = parse_replay(bytes, "killed");
  ASSERT_TRUE(whole.ok());
  EXPECT_TRUE(whole->complete);
  EXPECT_EQ(whole->final_checksum, 99u);
}

// The real thing: a recording process killed with SIGKILL at some moment of its
// writing leaves a file that reads back every tick up to the last whole record.
TEST_F(ReplayLog, ProcessKilledWithSigkillLeavesAReadablePrefix) {
  const std::string p = path("sigkill.rhpreplay");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto w = ReplayWriter::create(p, header());
    if (!w.ok()) ::_exit(1);
    for (std::int32_t t = 1; t <= 2'000'000; ++t) {
      std::vector<TurnCommand> c;
      if (t % 7 == 0) c = {command(t, static_cast<std::uint8_t>(t % 3), static_cast<std::uint8_t>(t))};
      if (!(*w)->tick(t, c).ok()) ::_exit(2);
    }
    ::_exit(0);  // no destructor: as if killed after the last record
  }
  std::error_code ec;
  while (!(fs::exists(p, ec) && fs::file_size(p, ec) > 64 * 1024)) {
    int status = 0;
    if (::waitpid(child, &status, WNOHANG) == child) break;  // finished first: still a valid prefix
  }
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);

  auto r = read_replay(p);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_FALSE(r->complete);
  ASSERT_EQ(r->segments.size(), 1u);
  EXPECT_GE(r->last_tick, 7);
  // Commands are written the tick they run, so every one up to the last tick covered is there.
  const auto& commands = r->segments[0].commands;
  ASSERT_EQ(commands.size(), static_cast<std::size_t>(r->last_tick / 7));
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto t = static_cast<std::int32_t>(7 * (i + 1));
    ASSERT_EQ(commands[i], command(t, static_cast<std::uint8_t>(t % 3), static_cast<std::uint8_t>(t))) << i;
  }
  std::printf("killed after %d ticks, %zu commands, %ju bytes\n", r->last_tick, commands.size(),
              static_cast<std::uintmax_t>(fs::file_size(p)));
}

TEST_F(ReplayLog, CutInsideTheHeaderIsRefused) {
  const auto bytes = header_only();
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    EXPECT_EQ(parse_error({bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)}),
              "game.rhpreplay: the file ends before its header is whole (the recording stopped as it began) "
              "at byte " +
                  std::to_string(cut));
  }
}

TEST_F(ReplayLog, AStateRecordStartsANewSegment) {
  auto w = writer("reload.rhpreplay");
  const std::vector<std::uint8_t> start = {1, 2, 3};
  const std::vector<std::uint8_t> reload = {9, 9};
  const std::vector<TurnCommand> at3 = {command(3, 1, 1)};
  const std::vector<TurnCommand> at27 = {command(27, 0, 2)};
  ASSERT_TRUE(w->state(0, start).ok());
  for (std::int32_t t = 1; t <= 10; ++t)
    ASSERT_TRUE(w->tick(t, t == 3 ? at3 : std::vector<TurnCommand>{}).ok());
  // A desync reload from the host's tick 25; ticks 4..10 are still pending and go first.
  ASSERT_TRUE(w->state(25, reload).ok());
  for (std::int32_t t = 26; t <= 30; ++t)
    ASSERT_TRUE(w->tick(t, t == 27 ? at27 : std::vector<TurnCommand>{}).ok());
  ASSERT_TRUE(w->end(30, 5).ok());
  w.reset();

  auto r = read_replay(path("reload.rhpreplay"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->segments.size(), 2u);
  EXPECT_EQ(r->segments[0].start_tick, 0);
  EXPECT_EQ(r->segments[0].state, start);
  EXPECT_EQ(r->segments[0].commands, at3);
  EXPECT_EQ(r->segments[1].start_tick, 25);
  EXPECT_EQ(r->segments[1].state, reload);
  EXPECT_EQ(r->segments[1].commands, at27);
  EXPECT_EQ(r->last_tick, 30);
  EXPECT_TRUE(r->complete);
}

TEST_F(ReplayLog, ALateJoinStartsFromItsSnapshot) {
  auto w = writer("late.rhpreplay");
  const std::vector<std::uint8_t> snapshot(kMaxStateBytes, 0x5a);
  ASSERT_TRUE(w->state(500, snapshot).ok());
  EXPECT_EQ(w->tick(1, {}).error().message, "replay " + path("late.rhpreplay") +
                                                ": tick 1 after tick 500 (every tick is recorded, in order)");
  ASSERT_TRUE(w->tick(501, {}).ok());
  w.reset();
  auto r = read_replay(path("late.rhpreplay"));
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->segments.size(), 1u);
  EXPECT_EQ(r->segments[0].start_tick, 500);
  EXPECT_EQ(r->segments[0].state, snapshot);
  EXPECT_TRUE(r->segments[0].commands.empty());
  EXPECT_EQ(r->last_tick, 501);
}

TEST_F(ReplayLog, WriterRefusesWhatTheReaderWould) {
  const std::string p = path("misuse.rhpreplay");
  auto w = writer("misuse.rhpreplay");
  EXPECT_EQ(w->tick(2, {}).error().message,
            "replay " + p + ": tick 2 after tick 0 (every tick is recorded, in order)");
  const std::vector<TurnCommand> wrong_tick = {command(7, 0, 0)};
  EXPECT_EQ(w->tick(1, wrong_tick).error().message, "replay " + p + ": tick 1: has a command of tick 7");
  const std::vector<TurnCommand> wrong_seat = {command(1, 64, 0)};
  EXPECT_EQ(w->tick(1, wrong_seat).error().message, "replay " + p + ": tick 1: command of seat 64");
  std::vector<TurnCommand> too_big = {command(1, 0, 0)};
  too_big[0].bytes.size = kMaxCommandBytes + 1;
  EXPECT_EQ(w->tick(1, too_big).error().message, "replay " + p + ": tick 1: a command of 33 bytes, over 32");
  ASSERT_TRUE(w->tick(1, {}).ok());
  ASSERT_TRUE(w->tick(2, {}).ok());
  EXPECT_EQ(w->state(1, {}).error().message, "replay " + p + ": state of tick 1 after tick 2 was recorded");
  const std::vector<std::uint8_t> huge(kMaxStateBytes + 1);
  EXPECT_EQ(w->state(2, huge).error().message,
            "replay " + p + ": state of tick 2: 524289 bytes, over 524288");
  EXPECT_EQ(w->end(3, 0).error().message,
            "replay " + p + ": the end is after tick 3, but the last tick recorded is 2");
  ASSERT_TRUE(w->end(2, 0).ok());
  EXPECT_EQ(w->tick(3, {}).error().message, "replay " + p + ": tick 3 after the end");
  EXPECT_EQ(w->end(2, 0).error().message, "replay " + p + ": ended twice");

  ReplayHeader bad = header();
  bad.seats = {64};
  EXPECT_EQ(ReplayWriter::create(path("bad.rhpreplay"), bad).error().message,
            "replay " + path("bad.rhpreplay") + ": header: seat 64 is not below 64");
  EXPECT_EQ(ReplayWriter::create(path("no/such/dir.rhpreplay"), header()).error().message,
            "replay " + path("no/such/dir.rhpreplay") +
                ": cannot create: No such file or directory (check that its folder exists and is writable)");
}

TEST_F(ReplayLog, RefusesABadMagicOrVersion) {
  auto bytes = header_only();
  bytes[0] = 'X';
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: not an RHP replay (no RHPREPLAY magic) at byte 0");
  bytes = header_only();
  bytes[9] = 2;
  EXPECT_EQ(parse_error(bytes),
            "game.rhpreplay: replay format version 2, this build reads version 1 at byte 9");
  EXPECT_EQ(parse_error({'R', 'H', 'P', 'X'}),
            "game.rhpreplay: not an RHP replay (no RHPREPLAY magic) at byte 0");
}

TEST_F(ReplayLog, RefusesAnUnknownRecordType) {
  auto bytes = header_only();
  append(bytes, ticks_record(1, 0));
  bytes[80] = 9;
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: unknown record type 9 at byte 80");
  bytes[80] = 0;
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: unknown record type 0 at byte 80");
}

TEST_F(ReplayLog, RefusesBadRecordLengths) {
  // Over the limit: refused even though the file ends (it is not a cut record).
  auto bytes = header_only();
  std::vector<std::uint8_t> frame;
  BinaryWriter w(frame);
  w.u8(3);
  w.varuint(kMaxReplayRecordBytes + 1);
  append(bytes, frame);
  EXPECT_EQ(parse_error(bytes),
            "game.rhpreplay: record length 524353 is over the limit of 524352 at byte 81");

  // Over-long length varint.
  bytes = header_only();
  append(bytes, {3, 0x86, 0x00, 1, 0, 0, 0, 0, 0});
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: over-long varint at byte 83");

  // Too short: the ticks record's 6 bytes said to be 5, so its count is missing.
  bytes = header_only();
  auto ticks = ticks_record(1, 0);
  ASSERT_EQ(ticks[1], 6);
  ticks[1] = 5;
  append(bytes, ticks);
  EXPECT_EQ(parse_error(bytes),
            "game.rhpreplay: ticks record: truncated: needs 1 more bytes, has 0 at byte 87");

  // Too long: the record would swallow the next record's first byte.
  bytes = header_only();
  ticks[1] = 7;
  append(bytes, ticks);
  append(bytes, end_record(1));
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: ticks record: 1 bytes after its fields at byte 88");
}

TEST_F(ReplayLog, RefusesTicksThatDoNotIncrease) {
  auto bytes = header_only();
  append(bytes, ticks_record(1, 9));  // ticks 1..10, bytes 80..87
  auto backwards = bytes;
  append(backwards, ticks_record(5, 0));
  EXPECT_EQ(parse_error(backwards),
            "game.rhpreplay: ticks record: ticks from 5, not after tick 10 already recorded at byte 94");
  auto again = bytes;
  append(again, ticks_record(10, 0));
  EXPECT_EQ(parse_error(again),
            "game.rhpreplay: ticks record: ticks from 10, not after tick 10 already recorded at byte 94");
  auto gap = bytes;
  append(gap, ticks_record(12, 0));
  EXPECT_EQ(parse_error(gap),
            "game.rhpreplay: ticks record: ticks from 12, leaving a gap after tick 10 at byte 94");
  auto first = header_only();
  append(first, ticks_record(0, 3));
  EXPECT_EQ(parse_error(first),
            "game.rhpreplay: ticks record: ticks from 0, not after tick 0 already recorded at byte 86");

  // A state may not go back before what was recorded either.
  auto state = bytes;
  append(state, record(2, {5, 0, 0, 0, 0}));
  EXPECT_EQ(parse_error(state),
            "game.rhpreplay: state record: tick 5, before tick 10 already recorded at byte 94");
}

TEST_F(ReplayLog, RefusesCommandsOutsideTheirRecord) {
  auto bytes = header_only();
  append(bytes, ticks_record(1, 2, {{0, 0}, {2, 1}, {1, 0}}));  // ticks 1, 3, then 4 of 1..3
  EXPECT_EQ(parse_error(bytes),
            "game.rhpreplay: ticks record: a command after the record's last tick 3 at byte 95");
  bytes = header_only();
  append(bytes, ticks_record(1, 2, {{0, 64}}));
  EXPECT_EQ(parse_error(bytes), "game.rhpreplay: ticks record: seat 64 is not below 64 at byte 90");
}

TEST_F(ReplayLog, RefusesRecordsOutOfPlace) {
  const auto head = header_only();
  const std::vector<std::uint8_t> preamble(head.begin(), head.begin() + 10);
  auto no_header = preamble;
  append(no_header, ticks_record(1, 0));
  EXPECT_EQ(parse_error(no_header), "game.rhpreplay: a ticks record before the header at byte 10");
  EXPECT_EQ(parse_error(preamble),
            "game.rhpreplay: the file ends before its header is whole (the recording stopped as it began) at "
            "byte 10");

  auto two_headers = head;
  append(two_headers, {head.begin() + 10, head.end()});
  EXPECT_EQ(parse_error(two_headers), "game.rhpreplay: a second header record at byte 80");

  auto after_end = head;
  append(after_end, ticks_record(1, 0));
  append(after_end, end_record(1));
  append(after_end, ticks_record(2, 0));
  EXPECT_EQ(parse_error(after_end), "game.rhpreplay: a ticks record after the end record at byte 102");

  auto wrong_end = head;
  append(wrong_end, ticks_record(1, 4));
  append(wrong_end, end_record(3));
  EXPECT_EQ(parse_error(wrong_end),
            "game.rhpreplay: end record: the last tick is 3, but the ticks recorded end at 5 at byte 102");
}

TEST_F(ReplayLog, ReadReplaySaysWhyAFileCannotBeRead) {
  const std::string missing = path("missing.rhpreplay");
  EXPECT_EQ(read_replay(missing).error().message, missing + ": cannot read: No such file or directory");
}

}  // namespace
}  // namespace rhp::net
