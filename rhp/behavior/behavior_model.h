// rhp::behavior — the behavior model (paper 4.1): the actions an avatar can
// plan, each with the body parts it uses, an importance, a trigger (a symbol,
// or spontaneous with weights over the mental parameters) and its durations in
// ticks. JSON text → RawBehaviorModel → build() → immutable BehaviorModel.
// Shared by every avatar at every site, so everything in it is an integer or Fixed.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/body/humanoid.h"
#include "rhp/core/expected.h"
#include "rhp/core/fixed.h"
#include "rhp/symbol/symbol.h"

namespace rhp::behavior {

using ActionId = std::uint16_t;
inline constexpr std::size_t kMaxActions = 64;
inline constexpr std::size_t kMaxMentalParameters = 8;
inline constexpr std::uint16_t kMaxDurationTicks = 30 * 60;  // one minute at 30 Hz

struct MentalWeight {
  std::uint8_t parameter = 0;  // index into BehaviorModel::mental_parameters()
  Fixed weight;
};

struct Durations {
  std::uint16_t outward = 0;   // ticks, > 0
  std::uint16_t hold = 0;      // ticks; 0 with a symbol trigger = hold until the symbol is released
                               // (a spontaneous-only action: its spontaneous hold)
  std::uint16_t homeward = 0;  // ticks, > 0
};

// An action may be triggered by a symbol, planned spontaneously, or both
// (folding arms is a symbol and an idle habit). Its importance depends on why
// it was planned: a symbol-planned instance has `importance`, a spontaneous
// one `spontaneous->importance`, which the builder requires to be lower than
// every symbol importance (paper 4.1.2: symbols express intention).
struct SymbolTrigger {
  symbol::Label label = symbol::Label::hands_up;
  std::optional<symbol::Side> side;  // raise_hand / hand_to_waist: the side it answers to
};

struct SpontaneousTrigger {
  std::int32_t importance = 0;
  // weight = base_weight + sum(weight_k * mental_k), clamped at 0.
  Fixed base_weight;
  std::vector<MentalWeight> mental_weights;
  std::uint16_t hold = 0;  // ticks, > 0
};

struct Action {
  std::string name;
  body::PartMask parts;
  std::int32_t importance = 0;  // of symbol-planned instances (spontaneous-only: its spontaneous importance)
  std::optional<SymbolTrigger> symbol_trigger;
  std::optional<SpontaneousTrigger> spontaneous;
  Durations durations;
};

struct MentalParameter {
  std::string name;
  Fixed initial;
};

// Plain parsed data: JSON types checked, meaning not yet (build() does that).
struct RawBehaviorModel {
  std::string source;  // file name, for messages
  int version = 0;
  std::vector<MentalParameter> mental_parameters;
  // Ticks with no symbol before spontaneous actions may start, and the chance
  // per tick (0..1) that an idle avatar starts one.
  std::int64_t idle_ticks = 0;
  Fixed spontaneous_chance;
  struct RawAction {
    std::string where;  // JSON pointer of the action, for messages ("/actions/3")
    std::string name;
    std::vector<std::string> parts;
    std::int64_t importance = 0;
    std::string trigger_symbol;  // empty = no symbol trigger
    std::string trigger_side;    // "", "left", "right"
    bool spontaneous = false;
    std::int64_t spontaneous_importance = 0;
    Fixed spontaneous_weight;
    std::vector<std::pair<std::string, Fixed>> spontaneous_mental;
    std::int64_t spontaneous_hold = 0;
    std::int64_t outward = 0, hold = 0, homeward = 0;
  };
  std::vector<RawAction> actions;
};

class BehaviorModel {
 public:
  std::string_view source() const { return source_; }
  std::span<const Action> actions() const { return actions_; }
  const Action& action(ActionId id) const;
  std::optional<ActionId> find(std::string_view name) const;
  std::span<const MentalParameter> mental_parameters() const { return mental_; }
  std::uint16_t idle_ticks() const { return idle_ticks_; }
  Fixed spontaneous_chance() const { return spontaneous_chance_; }
  // The symbol-triggered action for a symbol, if the model has one.
  std::optional<ActionId> action_for(const symbol::Symbol& s) const;
  // Hash of the model's canonical form (sites compare it at join).
  std::uint64_t checksum() const { return checksum_; }

 private:
  friend Expected<BehaviorModel> build(const RawBehaviorModel& raw);
  std::string source_;
  std::vector<Action> actions_;
  std::vector<MentalParameter> mental_;
  std::uint16_t idle_ticks_ = 0;
  Fixed spontaneous_chance_;
  std::uint64_t checksum_ = 0;
};

// Parses JSON text. `source` names the file in every message:
// "assets/behavior/default.json: /actions/2/parts/0: unknown body part \"tail\"".
Expected<RawBehaviorModel> parse_behavior_model(std::string_view json_text, std::string_view source);
// Validates: names unique and non-empty, parts known and non-empty, durations in
// range, symbol triggers known, symbol actions more important than every
// spontaneous one, mental parameter names known, counts under the caps.
Expected<BehaviorModel> build(const RawBehaviorModel& raw);
// Reads a file and does both.
Expected<BehaviorModel> load_behavior_model(const std::string& path);

}  // namespace rhp::behavior
