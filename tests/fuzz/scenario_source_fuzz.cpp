// Arbitrary text as a scenario script (lessons are written by teachers, packs
// and scripts travel between sites): loading and a few ticks must end in a
// script error or a running game, never a crash, a hang past the budget, or
// memory past the cap.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "game/sim/sim.h"
#include "rhp/behavior/behavior_model.h"

namespace {

const rhp::behavior::BehaviorModel& behavior() {
  static const auto* m = new rhp::behavior::BehaviorModel(std::move(
      rhp::behavior::load_behavior_model(std::string(RHP_SOURCE_DIR) + "/assets/behavior/default.json")
          .value()));
  return *m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  game::sim::SimSetup setup;
  setup.behavior = &behavior();
  setup.scenario_source.assign(reinterpret_cast<const char*>(data), size);
  setup.scenario_name = "fuzz.lua";
  setup.limits.instructions_per_call = 200'000;
  setup.limits.memory_bytes = 8u << 20;
  for (int i = 0; i < 3; ++i)
    setup.participants.push_back({"P" + std::to_string(i + 1), "player", i, "human"});
  auto sim = game::sim::Sim::create(setup);
  if (!sim.ok()) {
    if (sim.error().message.empty()) std::abort();
    return 0;
  }
  const game::sim::Command c{1, rhp::symbol::Symbol::hands_up()};
  for (std::int32_t t = 1; t <= 3; ++t) sim.value()->advance(t, {&c, 1});
  std::vector<std::uint8_t> bytes;
  (void)sim.value()->save(bytes);
  return 0;
}
