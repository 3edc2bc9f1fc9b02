// Arbitrary bytes as a sim save state (what a late joiner receives): load must
// refuse or accept without crashing, and a refused state leaves the sim as it
// was (same checksum). An accepted state must save back to the same bytes.
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "game/sim/sim.h"
#include "rhp/behavior/behavior_model.h"

namespace {

struct World {
  rhp::behavior::BehaviorModel behavior;
  std::unique_ptr<game::sim::Sim> sim;
};

World& world() {
  static World* w = [] {
    auto* out = new World{std::move(rhp::behavior::load_behavior_model(std::string(RHP_SOURCE_DIR) +
                                                                       "/assets/behavior/default.json")
                                        .value()),
                          nullptr};
    std::ifstream in(std::string(RHP_SOURCE_DIR) + "/scripts/pointing_game.lua");
    std::stringstream ss;
    ss << in.rdbuf();
    game::sim::SimSetup setup;
    setup.behavior = &out->behavior;
    setup.scenario_source = ss.str();
    setup.scenario_name = "scripts/pointing_game.lua";
    for (int i = 0; i < 3; ++i)
      setup.participants.push_back({"P" + std::to_string(i + 1), "player", i, "human"});
    out->sim = std::move(game::sim::Sim::create(setup).value());
    return out;
  }();
  return *w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  game::sim::Sim& sim = *world().sim;
  std::vector<std::uint8_t> original;
  if (!sim.save(original).ok()) std::abort();
  const std::uint64_t before = sim.checksum();
  const auto st = sim.load({data, size});
  if (!st.ok()) {
    if (sim.checksum() != before) std::abort();  // a refused state changed the sim
    return 0;
  }
  std::vector<std::uint8_t> again;
  if (!sim.save(again).ok()) std::abort();
  if (again != std::vector<std::uint8_t>(data, data + size)) std::abort();  // not canonical
  if (!sim.load(original).ok()) std::abort();
  return 0;
}
