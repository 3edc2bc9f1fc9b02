// game::app — one local game: the sim, the bots in their seats, and (with a
// window) the presentation of every avatar. The loop around it decides how
// often step() runs; headless it runs flat out and prints a transcript.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "game/app/commands.h"
#include "game/app/site_assets.h"
#include "game/bots/bot.h"
#include "game/sim/sim.h"
#include "net/wire.h"

namespace rhp::app {

// Scenario text and its chunk name for "pointing" or "lesson:<name>".
struct ScenarioSource {
  std::string name;  // chunk name, e.g. "scripts/pointing_game.lua"
  std::string text;
};
Expected<ScenarioSource> load_scenario_source(const std::string& scenario);

// Where scenario scripts are: $RHP_SCRIPTS, else the source tree's scripts/.
std::string script_dir();

// This engine build, as the version gate compares it.
std::string build_id();

// The two ways `rhp play` runs (play_command.cpp, play_window.cpp).
int run_play_headless(const PlayOptions& o, const SiteModels& models);

class PlaySession {
 public:
  // `local_seat` is the seat a person plays (-1: none, bots everywhere).
  static Expected<std::unique_ptr<PlaySession>> create(const PlayOptions& options, const SiteModels& models,
                                                       int local_seat);
  // The same with bots in exactly `bot_seats` (a site of a networked game).
  static Expected<std::unique_ptr<PlaySession>> create(const PlayOptions& options, const SiteModels& models,
                                                       int local_seat, const std::vector<int>& bot_seats);

  // Runs the next tick with the bots' commands and `local` (the person's).
  void step(const std::vector<game::sim::Command>& local = {});
  // What this site's bots send after the tick just run (appended to `out`).
  void bot_commands(std::vector<game::sim::Command>& out);
  // Runs tick `tick` (== sim().tick() + 1) with exactly `commands` (the lockstep's);
  // only the first `shown` appear in the transcript (a test's hidden extra does not).
  void execute(std::int32_t tick, std::vector<game::sim::Command> commands, std::size_t shown = SIZE_MAX);
  // Loads a state of the same game (a snapshot from the host); the bots re-read it.
  Status load(std::span<const std::uint8_t> state);
  // What decides this game's sim, for the lockstep's version gate.
  const net::Fingerprint& fingerprint() const { return fingerprint_; }
  const game::sim::Sim& sim() const { return *sim_; }
  // The behavior model the scenario chose (the site's default unless it names one).
  const behavior::BehaviorModel& behavior() const { return *behavior_; }
  const std::shared_ptr<const behavior::BehaviorModel>& behavior_model() const { return behavior_; }
  const std::vector<game::sim::Command>& last_commands() const { return commands_; }
  int local_seat() const { return local_seat_; }
  // The scenario as named on the command line ("pointing", "lesson:introductions").
  const std::string& scenario() const { return scenario_; }

  // Transcript lines for the last tick (commands and events) to `out`.
  void print_tick(std::FILE* out) const;
  std::string participant_name(int who) const;

 private:
  PlaySession() = default;

  std::shared_ptr<const behavior::BehaviorModel> behavior_;
  std::unique_ptr<game::sim::Sim> sim_;
  std::vector<game::bots::Bot> bots_;
  std::vector<game::sim::Command> commands_;
  int local_seat_ = -1;
  net::Fingerprint fingerprint_;
  std::string scenario_;
};

}  // namespace rhp::app
