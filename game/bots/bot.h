// game::bots — players the computer plays, in any seat of any scenario. A bot
// reads what the scenario expects of its participant (the prompt, see
// scripts/README.md), waits a reaction time, and sends the symbols a person
// would, through the same command path as a person's input. With its error
// rate it sometimes says the wrong word, points at itself, does the wrong
// action or is too slow. Deterministic from its seed, so a local game with
// bots gives the same transcript every time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "game/sim/sim.h"
#include "rhp/core/random.h"

namespace game::bots {

struct BotConfig {
  int reaction_ticks = 24;  // 0.8 s at 30 Hz before the first gesture
  int jitter_ticks = 12;    // plus up to this much at random
  int error_per_mille = 0;  // chance of a mistake per prompt, in 1/1000
  int hold_ticks = 30;      // how long a gesture is held before its release
  std::uint64_t seed = 1;
};

class Bot {
 public:
  Bot(int who, BotConfig config);

  int who() const { return who_; }
  // Reads the sim after a tick: a new prompt schedules this bot's answer.
  void observe(const sim::Sim& sim);
  // The commands this bot sends for `tick` (appended to `out`).
  void commands_for(std::int32_t tick, std::vector<sim::Command>& out);
  // What the bot decided for its latest prompt, for the transcript ("" when nothing).
  const std::string& last_plan() const { return last_plan_; }

 private:
  struct Scheduled {
    std::int32_t tick = 0;
    rhp::symbol::Symbol symbol;
  };
  void plan(const sim::Sim& sim, const std::string& prompt);
  void schedule(std::int32_t tick, const rhp::symbol::Symbol& s, bool hold);

  int who_;
  BotConfig config_;
  rhp::Pcg32 rng_;
  std::uint32_t seen_serial_ = 0;
  std::vector<Scheduled> pending_;
  std::string last_plan_;
};

}  // namespace game::bots
