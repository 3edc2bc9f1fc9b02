// rhp::behavior — ActionEvent: what the action planner decides on a tick, and
// all the motion layer hears from it ("outward pointing(P3) on right_arm for
// 12 ticks", "homeward folding_arms for 15 ticks").
#pragma once

#include <cstdint>
#include <string>

#include "rhp/behavior/behavior_model.h"
#include "rhp/core/fixed_vector.h"
#include "rhp/symbol/symbol.h"

namespace rhp::behavior {

enum class Phase : std::uint8_t { outward, homeward };

struct ActionEvent {
  std::int32_t tick = 0;
  ActionId action = 0;
  Phase phase = Phase::outward;
  body::PartMask parts;
  std::uint16_t duration_ticks = 0;
  // The symbol that caused an outward (its target and parameters), if any; on
  // a homeward, the latest symbol of the instance it brings home.
  bool from_symbol = false;
  symbol::Symbol symbol;

  friend bool operator==(const ActionEvent&, const ActionEvent&) = default;
};

// Worst case per tick: every part preempted (a homeward each) plus the outwards.
inline constexpr std::size_t kMaxEventsPerTick = std::size_t{2} * body::kBodyPartCount;
using ActionEvents = FixedVector<ActionEvent, kMaxEventsPerTick>;

std::string to_string(const ActionEvent& e, const BehaviorModel& model);

}  // namespace rhp::behavior
