#include "game/app/lockstep_game.h"

#include <sys/resource.h>

#include <cinttypes>

#include "rhp/core/binary.h"
#include "rhp/symbol/codec.h"

namespace rhp::app {

net::GameSetup game_setup(const PlayOptions& o) {
  net::GameSetup g;
  g.scenario = o.scenario;
  g.players = static_cast<std::uint8_t>(o.players);
  g.seed = o.seed;
  g.end_tick = o.max_seconds * game::sim::kTicksPerSecond;
  g.packs = o.packs;
  return g;
}

PlayOptions site_options(const net::GameSetup& setup, const PlayOptions& site) {
  PlayOptions o = site;
  o.scenario = setup.scenario;
  o.players = setup.players;
  o.seed = setup.seed;
  o.max_seconds = setup.end_tick / game::sim::kTicksPerSecond;
  o.packs = setup.packs;
  return o;
}

net::CommandBytes encode_command(const symbol::Symbol& s) {
  std::vector<std::uint8_t> bytes;
  BinaryWriter w(bytes);
  symbol::encode_symbols({&s, 1}, w);
  return net::CommandBytes::of(bytes);
}

void SimWorld::advance(std::int32_t tick, std::span<const net::TurnCommand> commands) {
  commands_.clear();
  symbol::SymbolList symbols;
  for (const auto& c : commands) {
    // Every site gets the same bytes, so every site drops the same bad ones.
    if (auto st = symbol::decode_symbols(c.bytes.span(), symbols); !st.ok()) {
      if (transcript_ != nullptr && tick > printed_)
        std::fprintf(transcript_, "tick %5d  %-9s %s: %s\n", tick, "dropped",
                     session_->participant_name(c.seat).c_str(), st.error().message.c_str());
      continue;
    }
    for (const auto& s : symbols) commands_.push_back({c.seat, s});
  }
  const std::size_t shown = commands_.size();
  if (tick == desync_tick_) {
    symbol::Symbol extra;
    extra.label = symbol::Label::hands_up;
    commands_.push_back({static_cast<symbol::ParticipantId>(desync_seat_), extra});
  }
  session_->execute(tick, commands_, shown);
  if (replay_) record_problem(replay_->tick(tick, commands));
  if (transcript_ != nullptr && tick > printed_) {
    session_->print_tick(transcript_);
    if (checksum_lines_ && tick % game::sim::kTicksPerSecond == 0)
      std::fprintf(transcript_, "tick %5d  checksum  %016llx\n", tick,
                   static_cast<unsigned long long>(session_->sim().checksum()));
    printed_ = tick;
  }
  if (after_tick) after_tick(tick);
  if (present) present(tick);
}

Status SimWorld::load(std::span<const std::uint8_t> state) {
  if (auto st = session_->load(state); !st.ok()) return st;
  if (replay_) record_problem(replay_->state(tick(), state));
  return {};
}

void SimWorld::end_replay() {
  if (replay_) record_problem(replay_->end(tick(), checksum()));
  replay_.reset();
}

void SimWorld::record_voice(int seat, std::span<const std::uint8_t> frame) {
  if (!replay_ || !record_voice_) return;
  const Status st = replay_->voice(static_cast<std::uint8_t>(seat), frame);
  if (st.ok()) return;
  if (replay_->failed()) {
    record_problem(st);
    return;
  }
  // Refused, but the file is sound (kMaxReplayVoiceFrames reached, a bad
  // frame): the commands are the replay and voice an extra, so only voice
  // stops, said once.
  std::fprintf(stderr, "rhp: the replay records no more voice (the game's commands still go in): %s\n",
               st.error().message.c_str());
  record_voice_ = false;
}

void SimWorld::record_problem(const Status& st) {
  if (st.ok()) return;
  std::fprintf(stderr, "rhp: the replay stops: %s\n", st.error().message.c_str());
  replay_.reset();  // the game goes on without it
}

net::OpenGame SiteGame::opener() {
  return [this](const net::Welcome& w) -> Expected<net::OpenedGame> {
    const PlayOptions o = site_options(w.setup, config_.options);
    std::vector<int> bots;
    if (config_.bots_play_my_seats)
      for (auto seat : w.seats)
        if (seat != config_.person_seat) bots.push_back(seat);
    const int local = config_.bots_play_my_seats ? config_.person_seat
                      : w.seats.empty()          ? -1
                                                 : w.seats.front();
    auto session = PlaySession::create(o, models_, local, bots);
    if (!session.ok()) return session.error();
    world_ = std::make_unique<SimWorld>(std::move(session).value());
    world_->set_transcript(config_.transcript, config_.options.checksums);
    if (!o.record.empty()) {
      auto writer = net::ReplayWriter::create(o.record, net::ReplayHeader{w.setup, w.host, w.seats});
      if (!writer.ok()) return writer.error();
      world_->set_replay(std::move(writer).value());
    }
    if (config_.inject_desync_at >= 0 && !w.seats.empty())
      world_->inject_desync_at(config_.inject_desync_at, w.seats.front());
    world_->after_tick = [this](std::int32_t tick) {
      if (ran) ran(tick, world_->session().last_commands());
      if (site_ == nullptr) return;
      scratch_.clear();
      world_->session().bot_commands(scratch_);
      for (const auto& c : scratch_) {
        if (c.symbol.label == symbol::Label::say && bot_says && bot_says(c.who, c.symbol)) continue;
        site_->submit(static_cast<std::uint8_t>(c.who), encode_command(c.symbol).span());
      }
    };
    if (config_.transcript != nullptr) {
      // The same first line at every site of the game, so transcripts compare whole.
      if (config_.header.empty())
        std::fprintf(config_.transcript, "game: %s, %d participants, seed %llu\n",
                     world_->session().sim().scenario_info().name.c_str(), o.players,
                     static_cast<unsigned long long>(o.seed));
      else
        std::fprintf(config_.transcript, "%s\n", config_.header.c_str());
      world_->session().print_tick(config_.transcript);
    }
    return net::OpenedGame{world_.get(), world_->session().fingerprint()};
  };
}

void SiteGame::submit(int seat, const symbol::Symbol& s) {
  if (site_ != nullptr) site_->submit(static_cast<std::uint8_t>(seat), encode_command(s).span());
}

namespace {
void print_end(const game::sim::Sim& sim, std::FILE* out) {
  if (!sim.finished())
    std::fprintf(out, "result: not finished after %d s\n", sim.tick() / game::sim::kTicksPerSecond);
  else
    std::fprintf(out, "result: %s\n", sim.result().c_str());
  std::fprintf(out, "ticks: %d, checksum: %016llx\n", sim.tick(),
               static_cast<unsigned long long>(sim.checksum()));
}
}  // namespace

void SiteGame::print_result(std::FILE* out) const {
  if (!world_) return;
  world_->end_replay();
  print_end(world_->session().sim(), out);
}

PlayOptions replay_options(const net::Replay& replay) {
  PlayOptions o;
  o = site_options(replay.header.setup, o);
  o.bots = 0;
  return o;
}

int replay_headless(const net::Replay& replay, const SiteModels& models, bool checksums) {
  const PlayOptions o = replay_options(replay);
  auto session = PlaySession::create(o, models, -1, {});
  if (!session.ok()) {
    std::fprintf(stderr, "rhp replay: %s\n", session.error().message.c_str());
    return 1;
  }
  SimWorld world(std::move(session).value());
  const std::string diff =
      net::fingerprint_difference(replay.header.fingerprint, world.session().fingerprint());
  if (!diff.empty()) std::fprintf(stderr, "rhp replay: recorded with another game: %s\n", diff.c_str());
  std::printf("game: %s, %d participants, seed %llu\n", world.session().sim().scenario_info().name.c_str(),
              o.players, static_cast<unsigned long long>(o.seed));
  world.session().print_tick(stdout);
  world.set_transcript(stdout, checksums);
  std::vector<net::TurnCommand> tick_commands;
  for (std::size_t i = 0; i < replay.segments.size(); ++i) {
    const auto& seg = replay.segments[i];
    if (!seg.state.empty()) {
      if (auto st = world.load(seg.state); !st.ok()) {
        std::fprintf(stderr, "rhp replay: the state of tick %d does not load: %s\n", seg.start_tick,
                     st.error().message.c_str());
        return 1;
      }
    }
    const std::int32_t until =
        i + 1 < replay.segments.size() ? replay.segments[i + 1].start_tick : replay.last_tick;
    std::size_t next = 0;
    while (world.tick() < until) {
      const std::int32_t t = world.tick() + 1;
      tick_commands.clear();
      while (next < seg.commands.size() && seg.commands[next].tick == t)
        tick_commands.push_back(seg.commands[next++]);
      world.advance(t, tick_commands);
    }
  }
  print_end(world.session().sim(), stdout);
  if (replay.final_checksum && *replay.final_checksum != world.checksum()) {
    std::fprintf(stderr, "rhp replay: ends on checksum %016llx, the recording ended on %016llx\n",
                 static_cast<unsigned long long>(world.checksum()),
                 static_cast<unsigned long long>(*replay.final_checksum));
    return 1;
  }
  if (!replay.complete)
    std::fprintf(stderr, "rhp replay: the recording stops at tick %d (cut short)\n", replay.last_tick);
  return 0;
}

Expected<std::unique_ptr<SimWorld>> host_world(const PlayOptions& o, const SiteModels& models) {
  auto session = PlaySession::create(o, models, -1, {});
  if (!session.ok()) return session.error();
  return std::make_unique<SimWorld>(std::move(session).value());
}

namespace {
long peak_memory_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024;  // KiB on Linux
}
}  // namespace

std::string stats_line(const net::SiteStats& s, double seconds) {
  const double t = seconds > 0.0 ? seconds : 1.0;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "net: rtt %d ms (jitter %d), input delay %d ticks, play-out lag %d, ticks behind %d, "
      "up %.0f B/s, down %.0f B/s, dropped %" PRIu64 ", resyncs %" PRIu64
      ", command delay median %.0f ms p95 %.0f ms (%zu), peak memory %ld MiB, voice frames sent %" PRIu64
      ", heard %" PRIu64,
      s.rtt_ms, s.jitter_ms, s.input_delay, s.playout_lag, s.ticks_behind,
      static_cast<double>(s.bytes_sent) / t, static_cast<double>(s.bytes_received) / t,
      s.malformed + s.unexpected, s.resyncs, s.command_delay_ms.median, s.command_delay_ms.p95,
      s.command_delay_ms.samples, peak_memory_mib(), s.voice_sent, s.voice_received);
  return line;
}

std::string stats_line(const net::HostStats& s, double seconds) {
  const double t = seconds > 0.0 ? seconds : 1.0;
  char line[512];
  std::snprintf(
      line, sizeof line,
      "net host: %d sites, %d seats, tick %d (closed %d), input delay %d, out %.0f B/s, in %.0f B/s, "
      "dropped %" PRIu64 " (malformed %" PRIu64 ", foreign seat %" PRIu64 ", out of order %" PRIu64
      "), refused %" PRIu64 ", desyncs %" PRIu64 ", recovered %" PRIu64
      ", peak memory %ld MiB, voice relayed %" PRIu64 " (refused %" PRIu64 ")",
      s.sites, s.seats_taken, s.now_tick, s.closed_tick, s.input_delay, static_cast<double>(s.bytes_sent) / t,
      static_cast<double>(s.bytes_received) / t, s.malformed + s.foreign_seat + s.out_of_order + s.unexpected,
      s.malformed, s.foreign_seat, s.out_of_order, s.refused, s.desyncs, s.resyncs_confirmed,
      peak_memory_mib(), s.voice_relayed, s.voice_refused);
  return line;
}

}  // namespace rhp::app
