// The Lua scenario host: sandbox, budget, errors with script and line,
// canonical iteration and state.
#include "game/sim/scenario.h"

#include <gtest/gtest.h>

#include "sim_test_support.h"

namespace game::sim {
namespace {

using test::make_inline;
using test::texts;

TEST(ScenarioSandbox, DangerousLibrariesAndFunctionsAreAbsent) {
  auto sim = make_inline(R"(
    local S = {name = "sandbox"}
    function S.start(game)
      local names = {"os", "io", "debug", "package", "require", "dofile", "loadfile", "load",
                     "collectgarbage", "next", "coroutine"}
      local present = {}
      for _, n in ipairs(names) do
        if _G[n] ~= nil then present[#present + 1] = n end
      end
      if string.dump ~= nil then present[#present + 1] = "string.dump" end
      if math.random ~= nil then present[#present + 1] = "math.random" end
      rhp.log("present: " .. table.concat(present, ","))
    end
    return S)");
  ASSERT_TRUE(sim);
  EXPECT_EQ(texts(*sim, SimEvent::Kind::log), std::vector<std::string>{"present: "});
}

TEST(ScenarioSandbox, BinaryChunksAreRefused) {
  SimSetup s = test::setup_for(std::string("\x1bLua\x54\x00", 6) + "junk", "binary.lua", 2);
  auto sim = Sim::create(s);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.error().message.find("binary"), std::string::npos) << sim.error().message;
}

TEST(ScenarioSandbox, MetatablesWithCollectorHooksAreRefused) {
  auto sim = make_inline(R"(
    local S = {name = "gc", on_error = "continue"}
    function S.start(game)
      setmetatable({}, {__gc = function() end})
    end
    return S)");
  ASSERT_TRUE(sim);
  const auto errors = texts(*sim, SimEvent::Kind::script_error);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("__gc is not allowed"), std::string::npos) << errors[0];
  EXPECT_FALSE(sim->finished());
}

TEST(ScenarioErrors, ARunawayLoopIsStoppedAtItsLine) {
  auto sim = make_inline(
      "local S = {name = 'runaway'}\n"
      "function S.on_tick(game, tick)\n"
      "  local n = 0\n"
      "  while true do n = n + 1 end\n"
      "end\n"
      "return S\n");
  ASSERT_TRUE(sim);
  sim->advance(1, {});
  ASSERT_TRUE(sim->finished());
  EXPECT_NE(sim->result().find("test.lua:4: stopped: over the budget"), std::string::npos) << sim->result();
  EXPECT_NE(sim->result().find("(in on_tick)"), std::string::npos) << sim->result();
  // The sim goes on ticking (avatars still move) without calling the script.
  sim->advance(2, {});
  EXPECT_TRUE(sim->events().empty());
}

TEST(ScenarioErrors, AnErrorNamesScriptAndLineAndContinueKeepsTheGameGoing) {
  auto sim = make_inline(
      "local S = {name = 'oops', on_error = 'continue'}\n"
      "function S.on_symbol(game, who, sym)\n"
      "  local t = nil\n"
      "  return t.field\n"
      "end\n"
      "function S.on_tick(game, tick) game.state.ticks = tick end\n"
      "return S\n");
  ASSERT_TRUE(sim);
  const Command c{0, rhp::symbol::Symbol::hands_up()};
  sim->advance(1, std::span(&c, 1));
  const auto errors = texts(*sim, SimEvent::Kind::script_error);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("test.lua:4: attempt to index a nil value"), std::string::npos) << errors[0];
  EXPECT_FALSE(sim->finished());
  sim->advance(2, {});
  EXPECT_TRUE(texts(*sim, SimEvent::Kind::script_error).empty());
}

TEST(ScenarioErrors, MemoryCapStopsTheScript) {
  ScriptLimits limits;
  limits.memory_bytes = 2u << 20;
  limits.instructions_per_call = 1'000'000'000;
  auto sim = make_inline(R"(
    local S = {name = "hog"}
    function S.on_tick(game)
      local t = {}
      for i = 1, 100000000 do t[i] = string.rep("x", 100) .. i end
    end
    return S)",
                         2, limits);
  ASSERT_TRUE(sim);
  sim->advance(1, {});
  ASSERT_TRUE(sim->finished());
  EXPECT_NE(sim->result().find("memory"), std::string::npos) << sim->result();
}

TEST(ScenarioErrors, ABadDeclarationIsRefusedAtLoad) {
  auto s = test::setup_for("return {name = 'x', min_players = 5}", "decl.lua", 2);
  auto sim = Sim::create(s);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.error().message.find("for 5 to 64 participants, not 2"), std::string::npos)
      << sim.error().message;
  s.scenario_source = "return 42";
  sim = Sim::create(s);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.error().message.find("must return its scenario table"), std::string::npos);
  s.scenario_source = "local S = {name = 'x'\n  broken";
  sim = Sim::create(s);
  ASSERT_FALSE(sim.ok());
  EXPECT_NE(sim.error().message.find("decl.lua:2:"), std::string::npos) << sim.error().message;
}

TEST(ScenarioDeterminism, PairsVisitsKeysInCanonicalOrder) {
  auto sim = make_inline(R"(
    local S = {name = "order"}
    function S.start(game)
      local t = {}
      for _, k in ipairs({"zeta", "alpha", "mu"}) do t[k] = true end
      t[10] = true; t[2] = true; t[-1] = true; t[1.5] = true
      local seen = {}
      for k in pairs(t) do seen[#seen + 1] = tostring(k) end
      rhp.log(table.concat(seen, ","))
    end
    return S)");
  ASSERT_TRUE(sim);
  EXPECT_EQ(texts(*sim, SimEvent::Kind::log), std::vector<std::string>{"-1,1.5,2,10,alpha,mu,zeta"});
}

TEST(ScenarioState, StateRoundTripsAndAFunctionInItIsNamed) {
  auto sim = make_inline(R"(
    local S = {name = "state", on_error = "continue"}
    function S.start(game)
      game.state.n = 3; game.state.f = 0.25; game.state.list = {"a", "b", {deep = true}}
    end
    function S.on_tick(game, tick)
      game.state.n = game.state.n + 1
      if tick == 3 then game.state.bad = {fn = function() end} end
    end
    return S)");
  ASSERT_TRUE(sim);
  std::vector<std::uint8_t> at0;
  ASSERT_TRUE(sim->save(at0).ok());
  sim->advance(1, {});
  sim->advance(2, {});
  const std::uint64_t at2 = sim->checksum();
  {
    auto st = sim->load(at0);
    ASSERT_TRUE(st.ok()) << st.error().message;
  }
  EXPECT_EQ(sim->tick(), 0);
  sim->advance(1, {});
  sim->advance(2, {});
  EXPECT_EQ(sim->checksum(), at2);
  sim->advance(3, {});
  std::vector<std::uint8_t> bytes;
  const auto st = sim->save(bytes);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("game.state.bad.fn: a function cannot be saved"), std::string::npos)
      << st.error().message;
}

TEST(ScenarioState, ACorruptOrForeignStateIsRefusedAndChangesNothing) {
  auto a = make_inline("local S = {name = 'a'} function S.on_tick(g, t) g.state.t = t end return S");
  auto b = make_inline("local S = {name = 'b'} return S");
  ASSERT_TRUE(a && b);
  a->advance(1, {});
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(a->save(bytes).ok());
  const std::uint64_t before = b->checksum();
  auto st = b->load(bytes);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("another setup"), std::string::npos) << st.error().message;
  EXPECT_EQ(b->checksum(), before);
  // Truncated and garbage-tailed copies of a's own state.
  for (std::size_t cut : {std::size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
    std::vector<std::uint8_t> t(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    EXPECT_FALSE(a->load(t).ok()) << "cut at " << cut;
  }
  bytes.push_back(0);
  EXPECT_FALSE(a->load(bytes).ok());
  EXPECT_EQ(a->tick(), 1);
}

}  // namespace
}  // namespace game::sim
