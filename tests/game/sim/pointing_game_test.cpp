// scripts/pointing_game.lua move by move, and whole games with bots: every
// kind of failure, the leader handover, the synctest, same seed same game.
#include <gtest/gtest.h>

#include "game/bots/bot.h"
#include "sim_test_support.h"

namespace game::sim {
namespace {

using rhp::symbol::Symbol;

std::unique_ptr<Sim> pointing_game(int players, std::uint64_t seed = 7) {
  const std::string path = std::string(RHP_SOURCE_DIR) + "/scripts/pointing_game.lua";
  return test::make_sim(test::setup_for(test::read_text(path), "scripts/pointing_game.lua", players, seed));
}

int whose_turn(const Sim& sim) {
  for (int i = 0; i < static_cast<int>(sim.participants().size()); ++i)
    if (!sim.prompt_of(i).empty()) return i;
  return -1;
}

void act(Sim& sim, std::vector<Command> commands) { sim.advance(sim.tick() + 1, commands); }
Command say(int who, std::uint16_t token) { return {static_cast<std::uint8_t>(who), Symbol::say(token)}; }
Command point(int who, int target) {
  return {static_cast<std::uint8_t>(who), Symbol::pointing_at(static_cast<std::uint8_t>(target))};
}
Command hands_up(int who) { return {static_cast<std::uint8_t>(who), Symbol::hands_up()}; }
constexpr std::uint16_t A = 0, B = 1, C = 2;

TEST(PointingGame, AFullRoundHandsTheLeadToWhoeverSaidC) {
  auto sim = pointing_game(4);
  ASSERT_TRUE(sim);
  const int leader = whose_turn(*sim);
  ASSERT_GE(leader, 0);
  EXPECT_EQ(sim->prompt_of(leader), "say:A point:other");
  EXPECT_NE(sim->screen_text().find("say A and point"), std::string::npos) << sim->screen_text();
  const int second = (leader + 1) % 4, third = (leader + 2) % 4;

  act(*sim, {say(leader, A)});
  EXPECT_EQ(whose_turn(*sim), leader) << "half a turn is not a turn";
  act(*sim, {point(leader, second)});
  EXPECT_EQ(whose_turn(*sim), second);
  EXPECT_EQ(sim->prompt_of(second), "say:B point:other");
  EXPECT_EQ(sim->score(leader), 1);

  act(*sim, {point(second, third), say(second, B)});  // either order
  EXPECT_EQ(sim->prompt_of(third), "say:C hands_up");
  act(*sim, {say(third, C), hands_up(third)});
  EXPECT_FALSE(sim->finished());
  EXPECT_EQ(whose_turn(*sim), third) << "who said C leads the next round";
  EXPECT_EQ(sim->prompt_of(third), "say:A point:other");
  EXPECT_NE(sim->screen_text().find("Round 2"), std::string::npos);
  EXPECT_EQ(sim->score(second), 1);
  EXPECT_EQ(sim->score(third), 1);
}

struct FailureCase {
  const char* name;
  // Given the leader and the next player, the commands that fail.
  std::vector<Command> (*moves)(int leader, int next);
  int (*failer)(int leader, int next);
  const char* why;
};

TEST(PointingGame, EveryKindOfFailureEndsTheGameNamingWhoAndWhy) {
  const FailureCase cases[] = {
      {"out of turn", [](int, int next) { return std::vector<Command>{say(next, A)}; },
       [](int, int next) { return next; }, "acted out of turn"},
      {"wrong word", [](int leader, int) { return std::vector<Command>{say(leader, B)}; },
       [](int leader, int) { return leader; }, "said B instead of A"},
      {"points at themself", [](int leader, int) { return std::vector<Command>{point(leader, leader)}; },
       [](int leader, int) { return leader; }, "pointed at themself"},
      {"hands up instead of pointing", [](int leader, int) { return std::vector<Command>{hands_up(leader)}; },
       [](int leader, int) { return leader; }, "did hands_up instead of pointing"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    auto sim = pointing_game(3);
    ASSERT_TRUE(sim);
    const int leader = whose_turn(*sim);
    const int next = (leader + 1) % 3;
    act(*sim, c.moves(leader, next));
    ASSERT_TRUE(sim->finished());
    const std::string failer = "P" + std::to_string(c.failer(leader, next) + 1);
    EXPECT_NE(sim->result().find(failer + " " + c.why), std::string::npos) << sim->result();
    EXPECT_EQ(sim->score(c.failer(leader, next)), -1);
  }
}

TEST(PointingGame, PointingWhenHandsUpAreDueIsTheWrongAction) {
  auto sim = pointing_game(3);
  const int p0 = whose_turn(*sim), p1 = (p0 + 1) % 3, p2 = (p0 + 2) % 3;
  act(*sim, {say(p0, A), point(p0, p1)});
  act(*sim, {say(p1, B), point(p1, p2)});
  act(*sim, {say(p2, C), point(p2, p0)});
  ASSERT_TRUE(sim->finished());
  EXPECT_NE(sim->result().find("did pointing instead of putting both hands up"), std::string::npos)
      << sim->result();
}

TEST(PointingGame, TooSlowAfterFiveSeconds) {
  auto sim = pointing_game(3);
  const int leader = whose_turn(*sim);
  for (int t = 0; t < 149; ++t) act(*sim, {});
  EXPECT_FALSE(sim->finished());
  act(*sim, {});
  ASSERT_TRUE(sim->finished());
  EXPECT_NE(sim->result().find("P" + std::to_string(leader + 1) + " was too slow"), std::string::npos)
      << sim->result();
}

TEST(PointingGame, RefusesTooFewOrTooManyPlayers) {
  const std::string src = test::read_text(std::string(RHP_SOURCE_DIR) + "/scripts/pointing_game.lua");
  EXPECT_FALSE(Sim::create(test::setup_for(src, "pointing_game.lua", 2)).ok());
  EXPECT_FALSE(Sim::create(test::setup_for(src, "pointing_game.lua", 9)).ok());
}

// A whole game with bots in every seat; returns each tick's checksum.
std::vector<std::uint64_t> play_with_bots(std::uint64_t seed, int players, int error_per_mille,
                                          Sim** keep = nullptr, std::unique_ptr<Sim>* owner = nullptr) {
  auto sim = pointing_game(players, seed);
  std::vector<bots::Bot> bots;
  for (int i = 0; i < players; ++i) {
    bots::BotConfig c;
    c.seed = seed;
    c.error_per_mille = error_per_mille;
    bots.emplace_back(i, c);
  }
  std::vector<std::uint64_t> sums;
  std::vector<Command> commands;
  while (!sim->finished() && sim->tick() < 30 * 600) {
    for (auto& b : bots) b.observe(*sim);
    commands.clear();
    for (auto& b : bots) b.commands_for(sim->tick() + 1, commands);
    sim->advance(sim->tick() + 1, commands);
    sums.push_back(sim->checksum());
  }
  if (keep) *keep = sim.get();
  if (owner) *owner = std::move(sim);
  return sums;
}

TEST(PointingGame, PerfectBotsPlayEveryRound) {
  std::unique_ptr<Sim> sim;
  play_with_bots(3, 5, 0, nullptr, &sim);
  ASSERT_TRUE(sim->finished());
  EXPECT_NE(sim->result().find("All 6 rounds played"), std::string::npos) << sim->result();
  std::int64_t total = 0;
  for (int i = 0; i < 5; ++i) total += sim->score(i);
  EXPECT_EQ(total, 18) << "three good turns a round";
}

TEST(PointingGame, ClumsyBotsFailAndTheSameSeedGivesTheSameGame) {
  std::unique_ptr<Sim> a, b, c;
  const auto sums_a = play_with_bots(11, 4, 300, nullptr, &a);
  const auto sums_b = play_with_bots(11, 4, 300, nullptr, &b);
  EXPECT_EQ(sums_a, sums_b);
  EXPECT_EQ(a->result(), b->result());
  EXPECT_EQ(a->result().find("All 6 rounds"), std::string::npos) << "30% errors should end a game early";
  const auto sums_c = play_with_bots(12, 4, 300, nullptr, &c);
  EXPECT_NE(sums_a, sums_c);
}

// The deterministic boundary's synctest over a whole game: at every tick,
// save, advance, load, advance again; both advances must agree.
TEST(PointingGame, SynctestOverWholeGames) {
  int compared = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    auto sim = pointing_game(4, seed);
    std::vector<bots::Bot> bots;
    for (int i = 0; i < 4; ++i) bots.emplace_back(i, bots::BotConfig{.error_per_mille = 30, .seed = seed});
    std::vector<Command> commands;
    std::vector<std::uint8_t> before;
    while (!sim->finished() && sim->tick() < 30 * 600) {
      for (auto& b : bots) b.observe(*sim);
      commands.clear();
      for (auto& b : bots) b.commands_for(sim->tick() + 1, commands);
      ASSERT_TRUE(sim->save(before).ok());
      const std::int32_t next = sim->tick() + 1;
      sim->advance(next, commands);
      const std::uint64_t first = sim->checksum();
      const std::string first_events = test::all_events(*sim);
      ASSERT_TRUE(sim->load(before).ok());
      sim->advance(next, commands);
      ASSERT_EQ(sim->checksum(), first) << "seed " << seed << " tick " << next;
      ASSERT_EQ(test::all_events(*sim), first_events) << "seed " << seed << " tick " << next;
      ++compared;
    }
    EXPECT_TRUE(sim->finished()) << "seed " << seed;
  }
  EXPECT_GT(compared, 400);
}

TEST(SimCommands, BadCommandsAreDroppedAndTheSimGoesOn) {
  auto sim = pointing_game(3);
  const int leader = whose_turn(*sim);
  Symbol bad = Symbol::pointing_at(1);
  bad.param[3] = 9;  // an unused parameter set: invalid
  std::vector<Command> cmds = {{200, Symbol::hands_up()}, {static_cast<std::uint8_t>(leader), bad}};
  for (int i = 0; i < 5; ++i)
    cmds.push_back({static_cast<std::uint8_t>((leader + 1) % 3), Symbol::folding_arms()});
  act(*sim, cmds);
  const auto dropped = test::texts(*sim, SimEvent::Kind::dropped);
  ASSERT_EQ(dropped.size(), 3u) << test::all_events(*sim);
  EXPECT_NE(test::all_events(*sim).find("unknown participant 200"), std::string::npos);
  EXPECT_NE(test::all_events(*sim).find("invalid symbol: pointing: unused parameter 3"), std::string::npos);
  EXPECT_NE(test::all_events(*sim).find("more than 4 commands on one tick"), std::string::npos);
  EXPECT_FALSE(sim->finished()) << "folding arms is no game action and dropped commands are not moves";
}

}  // namespace
}  // namespace game::sim
