// Test helpers: a sim over a real behavior model and a real Lua script, and
// a way to find what its ticks emitted.
#pragma once

#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "game/sim/sim.h"
#include "rhp/behavior/behavior_model.h"

namespace game::sim::test {

inline const rhp::behavior::BehaviorModel& behavior() {
  static const rhp::behavior::BehaviorModel model = [] {
    auto m =
        rhp::behavior::load_behavior_model(std::string(RHP_SOURCE_DIR) + "/assets/behavior/default.json");
    if (!m.ok()) throw std::runtime_error(m.error().message);
    return std::move(m).value();
  }();
  return model;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline SimSetup setup_for(std::string source, std::string name, int players, std::uint64_t seed = 7) {
  SimSetup s;
  s.behavior = &behavior();
  s.scenario_source = std::move(source);
  s.scenario_name = std::move(name);
  s.seed = seed;
  for (int i = 0; i < players; ++i)
    s.participants.push_back({"P" + std::to_string(i + 1), "player", i, "human"});
  return s;
}

inline std::unique_ptr<Sim> make_sim(const SimSetup& setup) {
  auto sim = Sim::create(setup);
  EXPECT_TRUE(sim.ok()) << (sim.ok() ? "" : sim.error().message);
  return sim.ok() ? std::move(sim).value() : nullptr;
}

// A scenario from inline Lua.
inline std::unique_ptr<Sim> make_inline(const std::string& lua, int players = 2, ScriptLimits limits = {}) {
  SimSetup s = setup_for(lua, "test.lua", players);
  s.limits = limits;
  return make_sim(s);
}

// The text of every event of `kind` in the sim's last tick.
inline std::vector<std::string> texts(const Sim& sim, SimEvent::Kind kind) {
  std::vector<std::string> out;
  for (const auto& e : sim.events())
    if (e.kind == kind) out.push_back(e.text);
  return out;
}

inline std::string all_events(const Sim& sim) {
  std::string s;
  for (const auto& e : sim.events())
    s += std::string(kind_name(e.kind)) + "(" + std::to_string(e.who) + "): " + e.text + "\n";
  return s;
}

}  // namespace game::sim::test
