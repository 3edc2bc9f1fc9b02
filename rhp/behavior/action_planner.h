// rhp::behavior — ActionPlanner (paper 4.1.1, 4.1.2): one per avatar, in the
// deterministic sim. Turns the symbols of a tick into outward and homeward
// action events under the behavior model's importance rules, and plans
// spontaneous actions from the mental parameters when no symbol arrives.
// Its state is integers only; save/load/checksum make it lockstep-safe.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "rhp/behavior/action_event.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/core/binary.h"
#include "rhp/core/fixed.h"
#include "rhp/core/fixed_vector.h"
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
  // Restores a state written by save() for the same model; refuses bad data
  // (truncated, another model, ids or phases out of range, overlapping parts)
  // with a message and leaves the planner unchanged. Reads only its own bytes:
  // `r` may hold more (the caller checks the end).
  Status load(BinaryReader& r);
  std::uint64_t checksum() const;

  // Read-only view for presentation and tests: which action holds a part, if any.
  std::optional<ActionId> holder(body::BodyPart part) const;

 private:
  // Where a planned action instance is. Neutral parts have no slot at all.
  enum class SlotPhase : std::uint8_t { outward, hold, homeward };
  static constexpr std::uint8_t kSlotPhaseCount = 3;

  // One planned action instance. Slots own disjoint part sets, so there are
  // never more than kBodyPartCount of them. A slot in outward or hold owns all
  // of its action's parts; a homeward slot loses parts to the outwards planned
  // over it (the motion layer fuses the two) and is dropped when it has none.
  struct Slot {
    ActionId action = 0;
    SlotPhase phase = SlotPhase::outward;
    bool from_symbol = false;
    // The symbol was released during the outward: go homeward when it ends.
    bool released = false;
    // Ticks left in the phase (>= 1); 0 only in an open hold (until released).
    std::uint16_t remaining = 0;
    body::PartMask parts;
    symbol::Symbol symbol;  // its latest start symbol (walking updates it); default when spontaneous
    // Planned on the latest advanced tick. Only read inside advance() (a slot
    // preempted on its own planning tick has its outward withdrawn); not saved.
    bool fresh = false;
  };
  using Slots = FixedVector<Slot, body::kBodyPartCount>;

  std::int32_t importance(const Slot& s) const;
  void finish_phases(ActionEvents& out);
  void plan_symbol(std::int32_t tick, const symbol::Symbol& s, ActionEvents& out);
  void release_symbol(std::int32_t tick, const symbol::Symbol& s, ActionEvents& out);
  void plan_spontaneous(std::int32_t tick, ActionEvents& out);
  void start_homeward(std::int32_t tick, Slot& s, ActionEvents& out) const;
  void start_outward(std::int32_t tick, ActionId action, bool from_symbol, const symbol::Symbol& sym,
                     ActionEvents& out);
  void write_state(BinaryWriter& w) const;

  const BehaviorModel* model_;
  Pcg32 rng_;
  bool started_ = false;
  std::int32_t last_tick_ = 0;
  // The last tick a symbol with an action in the model arrived (start or release).
  std::int32_t last_symbol_tick_ = 0;
  std::array<Fixed, kMaxMentalParameters> mental_{};
  Slots slots_;  // in planning order, which is also the order of their events
};

}  // namespace rhp::behavior
