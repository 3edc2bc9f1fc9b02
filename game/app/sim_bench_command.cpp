// `rhp bench sim`: what the deterministic sim costs. A game is played once
// with bots to record its commands; then the recorded commands are replayed
// from the start into a fresh sim (fast-forward, as a late joiner or
// `rhp replay` does), timed over several runs. The same commands replayed into
// a sim whose scenario does nothing give the cost without the rules, so the
// difference is the Lua scenario's time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "game/app/commands.h"
#include "game/app/play_session.h"
#include "game/app/site_assets.h"

namespace rhp::app {

namespace {

using CommandLog = std::vector<std::vector<game::sim::Command>>;

struct Replay {
  double seconds = 0.0;
  std::uint64_t instructions = 0;
  std::uint64_t checksum = 0;
};

Expected<Replay> replay(const game::sim::SimSetup& setup, const CommandLog& log) {
  auto sim = game::sim::Sim::create(setup);
  if (!sim.ok()) return sim.error();
  Replay r;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t t = 0; t < log.size(); ++t) {
    sim.value()->advance(static_cast<std::int32_t>(t + 1), log[t]);
    r.instructions += sim.value()->last_script_instructions();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.checksum = sim.value()->checksum();
  return r;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int run_sim_bench(const SimBenchOptions& o) {
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp bench sim: %s\n", models.error().message.c_str());
    return 1;
  }
  PlayOptions play;
  play.scenario = o.scenario;
  play.players = o.participants;
  play.seed = o.seed;
  play.bot_error_per_mille = 0;
  auto session = PlaySession::create(play, models.value(), -1);
  if (!session.ok()) {
    std::fprintf(stderr, "rhp bench sim: %s\n", session.error().message.c_str());
    return 1;
  }
  // Record.
  CommandLog log;
  const auto ticks = static_cast<std::size_t>(o.seconds) * game::sim::kTicksPerSecond;
  std::size_t commands = 0;
  while (log.size() < ticks && !session.value()->sim().finished()) {
    session.value()->step();
    log.push_back(session.value()->last_commands());
    commands += log.back().size();
  }
  game::sim::SimSetup setup;
  setup.behavior = &session.value()->behavior();
  auto source = load_scenario_source(o.scenario);
  if (!source.ok()) {
    std::fprintf(stderr, "rhp bench sim: %s\n", source.error().message.c_str());
    return 1;
  }
  setup.scenario_source = source.value().text;
  setup.scenario_name = source.value().name;
  setup.seed = o.seed;
  setup.participants = session.value()->sim().setup_participants();
  game::sim::SimSetup empty = setup;
  empty.scenario_source = "return {name = 'empty', max_players = 64}";
  empty.scenario_name = "empty.lua";

  std::vector<double> full, bare;
  Replay last;
  for (int run = 0; run < std::max(1, o.runs); ++run) {
    auto a = replay(setup, log);
    auto b = replay(empty, log);
    if (!a.ok() || !b.ok()) {
      std::fprintf(stderr, "rhp bench sim: %s\n", (a.ok() ? b.error() : a.error()).message.c_str());
      return 1;
    }
    if (run > 0 && a.value().checksum != last.checksum) {
      std::fprintf(stderr, "rhp bench sim: replays disagree (checksum %016llx vs %016llx)\n",
                   static_cast<unsigned long long>(a.value().checksum),
                   static_cast<unsigned long long>(last.checksum));
      return 1;
    }
    last = a.value();
    full.push_back(a.value().seconds);
    bare.push_back(b.value().seconds);
  }
  const double n = static_cast<double>(log.size());
  const double us_tick = median(full) * 1e6 / n;
  const double us_bare = median(bare) * 1e6 / n;
  const double lua_us = std::max(0.0, us_tick - us_bare);
  const double game_seconds = n / game::sim::kTicksPerSecond;
  if (o.json) {
    std::printf(
        "{\"benchmark\":\"sim\",\"scenario\":\"%s\",\"participants\":%d,\"ticks\":%zu,\"commands\":%zu,"
        "\"us_per_tick\":%.3f,\"us_per_tick_without_rules\":%.3f,\"lua_us_per_tick\":%.3f,"
        "\"lua_instructions_per_tick\":%.1f,\"replay_seconds\":%.4f,\"game_seconds\":%.1f,"
        "\"checksum\":\"%016llx\"}\n",
        o.scenario.c_str(), o.participants, log.size(), commands, us_tick, us_bare, lua_us,
        static_cast<double>(last.instructions) / n, median(full), game_seconds,
        static_cast<unsigned long long>(last.checksum));
  } else {
    std::printf("sim: %s, %d participants, %zu ticks (%.0f s of game), %zu commands, median of %d replays\n",
                o.scenario.c_str(), o.participants, log.size(), game_seconds, commands, std::max(1, o.runs));
    std::printf(
        "  %.2f us per tick (%.2f us without the scenario's rules: Lua %.2f us, %.0f instructions per "
        "tick)\n",
        us_tick, us_bare, lua_us, static_cast<double>(last.instructions) / n);
    std::printf("  fast-forward from the start: %.3f s for %.0f s of game (%.0fx real time)\n", median(full),
                game_seconds, game_seconds / median(full));
  }
  return 0;
}

}  // namespace rhp::app
