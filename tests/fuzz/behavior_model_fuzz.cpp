// Fuzz target for the behavior model reader (rhp/behavior/behavior_model.h).
// Arbitrary text must be refused with a message that names the file, or build
// a model that a planner can run for a while, save and load back to the same
// bytes. Any mismatch aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "rhp/behavior/action_planner.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "behavior_model_fuzz: %s\n", what);
  std::abort();
}

using rhp::symbol::Side;
using rhp::symbol::Symbol;

// A few symbols of every label, so any trigger the model has gets exercised.
const std::vector<Symbol>& symbols() {
  static const std::vector<Symbol> kSymbols = {Symbol::pointing_at(1),
                                               Symbol::hands_up(),
                                               Symbol::raise_hand(Side::left),
                                               Symbol::raise_hand(Side::right),
                                               Symbol::head_turn_to(2),
                                               Symbol::walking(10, 0, 20, 0),
                                               Symbol::folding_arms(),
                                               Symbol::hand_to_waist(Side::left),
                                               Symbol::hand_to_waist(Side::right),
                                               Symbol::say(3),
                                               Symbol::pointing_at(2),
                                               Symbol::walking(30, 0, 20, 0)};
  return kSymbols;
}

void run_planner(const rhp::behavior::BehaviorModel& model, std::uint64_t seed) {
  rhp::behavior::ActionPlanner planner(model, seed);
  rhp::behavior::ActionEvents out;
  std::vector<Symbol> in;
  const auto& all = symbols();
  for (std::int32_t tick = 0; tick < 400; ++tick) {
    in.clear();
    // Busy for a while, then idle so spontaneous actions get planned too.
    if (tick < 200 && tick % 5 == 0) in.push_back(all[static_cast<std::size_t>(tick / 5) % all.size()]);
    if (tick < 200 && tick % 7 == 0)
      in.push_back(all[static_cast<std::size_t>(tick / 7) % all.size()].released());
    if (tick == 200) {
      for (std::size_t i = 0; i < 8; ++i) in.push_back(all[i].released());
    }
    planner.advance(tick, in, out);
    for (const auto& e : out) {
      if (e.action >= model.actions().size()) mismatch("event names an action outside the model");
      if (e.tick != tick) mismatch("event on another tick");
    }
  }
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  planner.save(w);
  rhp::behavior::ActionPlanner copy(model, seed + 1);
  rhp::BinaryReader r(bytes, "planner state");
  if (!copy.load(r).ok() || !r.at_end()) mismatch("a saved state does not load");
  if (copy.checksum() != planner.checksum()) mismatch("loaded state has another checksum");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto raw = rhp::behavior::parse_behavior_model(text, "fuzz.json");
  if (!raw) {
    if (raw.error().message.rfind("fuzz.json: ", 0) != 0) mismatch("parse error does not name the file");
    return 0;
  }
  auto model = rhp::behavior::build(*raw);
  if (!model) {
    if (model.error().message.rfind("fuzz.json: ", 0) != 0) mismatch("build error does not name the file");
    return 0;
  }
  // The same text builds the same model.
  auto again = rhp::behavior::parse_behavior_model(text, "other.json");
  if (!again) mismatch("the same text parsed differently");
  auto model2 = rhp::behavior::build(*again);
  if (!model2 || model2->checksum() != model->checksum()) mismatch("the same text built another model");
  for (const Symbol& s : symbols()) {
    if (const auto id = model->action_for(s)) {
      if (*id >= model->actions().size() || !model->action(*id).symbol_trigger)
        mismatch("action_for is wrong");
    }
  }
  run_planner(*model, size);
  return 0;
}
