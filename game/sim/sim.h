// game::sim — the shared world every site runs identically: participants
// (id, seat, role, name, declared avatar pack), one action planner per
// participant, and the scenario's Lua rules, advanced in fixed 30 Hz ticks from
// the commands (symbols) that execute on each tick. Obeys the deterministic
// boundary of ARCHITECTURE.md: integer/Fixed state, canonical iteration, no
// clocks, no presentation. save / load / advance / checksum make lockstep,
// late join and replays possible.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "game/sim/scenario.h"
#include "rhp/behavior/action_event.h"
#include "rhp/behavior/action_planner.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/core/expected.h"
#include "rhp/core/random.h"
#include "rhp/symbol/symbol.h"

namespace game::sim {

inline constexpr int kTicksPerSecond = 30;
// Commands one participant may have execute on one tick; more are dropped (and reported).
inline constexpr std::size_t kMaxCommandsPerParticipantPerTick = 4;

struct ParticipantSetup {
  std::string name;
  std::string role;  // e.g. "player", "teacher", "student"
  int seat = 0;
  std::string pack = "human";  // the avatar pack it declares
};

struct SimSetup {
  const rhp::behavior::BehaviorModel* behavior = nullptr;  // must outlive the sim
  std::string scenario_source;                             // Lua text
  std::string scenario_name;                               // e.g. "scripts/pointing_game.lua"
  std::vector<ParticipantSetup> participants;              // ids are their indices
  std::uint64_t seed = 1;
  ScriptLimits limits;
};

struct Command {
  rhp::symbol::ParticipantId who = 0;
  rhp::symbol::Symbol symbol;
  friend bool operator==(const Command&, const Command&) = default;
};

// What a tick did, for the transcript, the HUD and presentation. Not state.
struct SimEvent {
  enum class Kind : std::uint8_t {
    show,
    bubble,
    feedback,
    score,
    prompt,
    finish,
    log,
    script_error,
    dropped
  };
  std::int32_t tick = 0;
  Kind kind = Kind::log;
  int who = -1;  // -1: everyone / nobody in particular
  std::string text;
  std::int64_t value = 0;  // score: the new total
};
std::string_view kind_name(SimEvent::Kind kind);

class Sim final : private ScenarioEngine {
 public:
  // Loads the scenario and runs its start handler as tick 0. Errors name the
  // script (and line) or the bad setup.
  static rhp::Expected<std::unique_ptr<Sim>> create(const SimSetup& setup);

  // Runs tick `tick`, which must be tick() + 1, with the commands executing on
  // it (any order: they are ordered by participant, keeping each one's order).
  // A command for an unknown participant, an invalid symbol or one over the
  // per-tick cap is dropped and reported as an event; it never stops the sim.
  void advance(std::int32_t tick, std::span<const Command> commands);

  std::int32_t tick() const override { return tick_; }
  bool finished() const { return finished_; }
  const std::string& result() const { return result_; }
  // Events of the last advance (or of start, before the first).
  std::span<const SimEvent> events() const { return events_; }
  // Planner events of the last tick, per participant (for presentation).
  const rhp::behavior::ActionEvents& action_events(std::size_t participant) const {
    return action_events_[participant];
  }
  const std::vector<ParticipantInfo>& participants() const override { return participant_info_; }
  const std::vector<ParticipantSetup>& setup_participants() const { return setup_.participants; }
  const ScenarioInfo& scenario_info() const { return scenario_->info(); }
  const rhp::behavior::ActionPlanner& planner(std::size_t participant) const {
    return *planners_[participant];
  }

  // Presentation state the scenario set (also part of the saved state).
  const std::string& screen_text() const { return screen_; }
  std::int64_t score(int who) const override;
  const std::string& prompt_of(int who) const { return prompts_[static_cast<std::size_t>(who)]; }
  // Counts the prompts given to `who`, so a repeated prompt is still a new one.
  std::uint32_t prompt_serial(int who) const { return prompt_serials_[static_cast<std::size_t>(who)]; }
  // Lua instructions the last advance ran (all handlers).
  std::uint64_t last_script_instructions() const { return last_instructions_; }

  // Canonical bytes of the whole state; an error only when the script put
  // something unsaveable (a function) into game.state.
  rhp::Status save(std::vector<std::uint8_t>& out) const;
  // Restores a state save() wrote for the same setup (same scenario, model,
  // participants); refuses anything else and stays unchanged on an error.
  rhp::Status load(std::span<const std::uint8_t> bytes);
  // Checksum of save()'s bytes (0 if the state cannot be saved).
  std::uint64_t checksum() const;

 private:
  explicit Sim(const SimSetup& setup);

  // ScenarioEngine
  void show(std::string_view text) override;
  void bubble(int who, std::string_view text) override;
  void feedback(int who, std::string_view text) override;
  void add_score(int who, std::int64_t delta) override;
  void set_timer(std::string_view name, std::int32_t ticks) override;
  void cancel_timer(std::string_view name) override;
  void prompt(int who, std::string_view expectation) override;
  void finish(std::string_view result) override;
  void log(std::string_view text) override;
  std::uint32_t random_below(std::uint32_t bound) override;

  void emit(SimEvent::Kind kind, int who, std::string text, std::int64_t value = 0);
  void handle(const rhp::Status& st);
  void write_state(rhp::BinaryWriter& w) const;
  std::uint64_t setup_fingerprint() const;

  SimSetup setup_;
  std::vector<ParticipantInfo> participant_info_;
  std::unique_ptr<Scenario> scenario_;
  std::vector<std::unique_ptr<rhp::behavior::ActionPlanner>> planners_;
  std::vector<rhp::behavior::ActionEvents> action_events_;
  rhp::Pcg32 rng_;
  std::int32_t tick_ = 0;
  bool finished_ = false;
  std::string result_;
  std::string screen_;
  std::vector<std::int64_t> scores_;
  std::vector<std::string> prompts_;
  std::vector<std::uint32_t> prompt_serials_;
  std::vector<std::pair<std::string, std::int32_t>> timers_;  // (name, due tick), sorted by name
  std::vector<SimEvent> events_;
  std::uint64_t last_instructions_ = 0;
  // Scratch of advance(), kept so a tick does not allocate; not state.
  std::vector<Command> ordered_;
  std::vector<Command> accepted_;
  std::vector<std::string> due_;
};

}  // namespace game::sim
