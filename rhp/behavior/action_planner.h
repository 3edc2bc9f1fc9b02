// rhp::behavior — ActionPlanner (paper 4.1.1, 4.1.2): one per avatar, in the
// deterministic sim. Turns the symbols of a tick into outward and homeward
// action events under the behavior model's importance rules, and plans
// spontaneous actions from the mental parameters when no symbol arrives.
// Its state is integers only; save/load/checksum make it lockstep-safe.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "rhp/behavior/action_event.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/core/binary.h"
#include "rhp/core/fixed.h"
#include "rhp/core/random.h"

namespace rhp::behavior {

inline constexpr std::size_t kMaxSymbolsPerTick = 8;

class ActionPlanner {
 public:
  // `model` must outlive the planner. `seed` seeds its generator (part of its state).
  ActionPlanner(const BehaviorModel& model, std::uint64_t seed);

  // Plans tick `tick` (each call must be the previous tick + 1, starting anywhere)
  // from the symbols that execute on it, in order. Writes this tick's events
  // into `out` (cleared first). Symbols with no action in the model are ignored;
  // more than kMaxSymbolsPerTick is a programmer error (the sim caps commands).
  void advance(std::int32_t tick, std::span<const symbol::Symbol> symbols, ActionEvents& out);

  Fixed mental(std::size_t parameter) const;
  void set_mental(std::size_t parameter, Fixed value);

  void save(BinaryWriter& w) const;
  // Restores a state written by save() for the same model; refuses bad data.
  Status load(BinaryReader& r);
  std::uint64_t checksum() const;

  // Read-only view for presentation and tests: which action holds a part, if any.
  std::optional<ActionId> holder(body::BodyPart part) const;

 private:
  // Implementation-defined state; integers only.
  struct Slot;
  const BehaviorModel* model_;
  Pcg32 rng_;
  std::int32_t last_tick_ = 0;
  bool started_ = false;
  std::int32_t last_symbol_tick_ = 0;
  std::array<Fixed, kMaxMentalParameters> mental_{};
  struct ActiveAction {
    bool used = false;
    ActionId action = 0;
    std::uint8_t phase = 0;  // see action_planner.cpp
    std::int32_t phase_end_tick = 0;
    bool released = false;
    bool from_symbol = false;
    symbol::Symbol symbol;
  };
  std::array<ActiveAction, body::kBodyPartCount> active_{};
};

}  // namespace rhp::behavior
