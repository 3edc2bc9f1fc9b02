#include "rhp/behavior/action_planner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace {

using rhp::Fixed;
using rhp::behavior::ActionEvent;
using rhp::behavior::ActionEvents;
using rhp::behavior::ActionPlanner;
using rhp::behavior::BehaviorModel;
using rhp::behavior::Phase;
using rhp::body::BodyPart;
using rhp::symbol::Side;
using rhp::symbol::Symbol;
using Events = std::vector<ActionEvent>;

BehaviorModel must_load(const std::string& text) {
  auto raw = rhp::behavior::parse_behavior_model(text, "test.json");
  RHP_ASSERT(raw.ok(), raw.ok() ? "" : raw.error().message);
  auto m = rhp::behavior::build(*raw);
  RHP_ASSERT(m.ok(), m.ok() ? "" : m.error().message);
  return std::move(m).value();
}

const BehaviorModel& default_model() {
  static const auto m =
      rhp::behavior::load_behavior_model(std::string(RHP_SOURCE_DIR) + "/assets/behavior/default.json");
  RHP_ASSERT(m.ok(), m.ok() ? "" : m.error().message);
  return *m;
}

// Importances differ; no spontaneous actions ever (chance 0).
const BehaviorModel& rules_model() {
  static const BehaviorModel m = must_load(R"({"format":"rhp.behavior","version":1,
    "spontaneous":{"idle_ticks":0,"chance_per_tick":0},
    "actions":[
      {"name":"pointing","parts":["right_arm","right_hand"],"importance":100,"trigger":{"symbol":"pointing"},
       "ticks":{"outward":9,"hold":0,"homeward":9}},
      {"name":"hands_up","parts":["left_arm","right_arm","left_hand","right_hand"],"importance":200,
       "trigger":{"symbol":"hands_up"},"ticks":{"outward":12,"hold":0,"homeward":12}},
      {"name":"salute","parts":["right_arm","right_hand"],"importance":100,
       "trigger":{"symbol":"raise_hand","side":"right"},"ticks":{"outward":6,"hold":20,"homeward":6}}]})");
  return m;
}

// One habit that always starts once the avatar has been idle for 10 ticks.
const BehaviorModel& habit_model() {
  static const BehaviorModel m = must_load(R"({"format":"rhp.behavior","version":1,
    "mental_parameters":[{"name":"boredom","initial":1}],
    "spontaneous":{"idle_ticks":10,"chance_per_tick":1},
    "actions":[
      {"name":"pointing","parts":["right_arm","right_hand"],"importance":100,"trigger":{"symbol":"pointing"},
       "ticks":{"outward":9,"hold":0,"homeward":9}},
      {"name":"folding_arms","parts":["left_arm","right_arm","left_hand","right_hand"],"importance":100,
       "trigger":{"symbol":"folding_arms"},"spontaneous":{"importance":10,"weight":1,"hold":20},
       "ticks":{"outward":15,"hold":0,"homeward":15}}]})");
  return m;
}

// Two habits on the head, each weighted only by one mental parameter.
const BehaviorModel& mood_model() {
  static const BehaviorModel m = must_load(R"({"format":"rhp.behavior","version":1,
    "mental_parameters":[{"name":"arousal","initial":0},{"name":"boredom","initial":0}],
    "spontaneous":{"idle_ticks":0,"chance_per_tick":1},
    "actions":[
      {"name":"yawn","parts":["head"],"spontaneous":{"importance":1,"weight":0,"mental":{"boredom":1},"hold":3},
       "ticks":{"outward":2,"homeward":2}},
      {"name":"look_around","parts":["head"],"spontaneous":{"importance":1,"weight":0,"mental":{"arousal":1},"hold":3},
       "ticks":{"outward":2,"homeward":2}}]})");
  return m;
}

// Drives one planner tick by tick and keeps what it said.
class Driver {
 public:
  Driver(const BehaviorModel& m, std::uint64_t seed, std::int32_t first_tick = 0)
      : model_(m), planner_(m, seed), tick_(first_tick) {}

  Events step(std::vector<Symbol> symbols = {}) {
    ActionEvents out;
    planner_.advance(tick_++, symbols, out);
    return {out.begin(), out.end()};
  }
  // Advances with no symbols until `tick` is the next one; returns the events.
  Events until(std::int32_t tick) {
    Events all;
    while (tick_ < tick) {
      for (const ActionEvent& e : step()) all.push_back(e);
    }
    return all;
  }
  std::int32_t tick() const { return tick_; }
  ActionPlanner& planner() { return planner_; }
  std::optional<std::string> holder(BodyPart p) const {
    const auto id = planner_.holder(p);
    if (!id) return std::nullopt;
    return model_.action(*id).name;
  }

 private:
  const BehaviorModel& model_;
  ActionPlanner planner_;
  std::int32_t tick_;
};

ActionEvent outward(const BehaviorModel& m, std::int32_t tick, const char* name, std::optional<Symbol> sym) {
  ActionEvent e;
  e.tick = tick;
  e.action = *m.find(name);
  e.phase = Phase::outward;
  e.parts = m.action(e.action).parts;
  e.duration_ticks = m.action(e.action).durations.outward;
  e.from_symbol = sym.has_value();
  e.symbol = sym.value_or(Symbol{});
  return e;
}

ActionEvent homeward(const BehaviorModel& m, std::int32_t tick, const char* name, std::optional<Symbol> sym) {
  ActionEvent e = outward(m, tick, name, sym);
  e.phase = Phase::homeward;
  e.duration_ticks = m.action(e.action).durations.homeward;
  return e;
}

// --- phases ------------------------------------------------------------------

TEST(ActionPlanner, OutwardThenHoldUntilReleaseThenHomeward) {
  const auto& m = default_model();
  Driver d(m, 1, 100);
  const Symbol p3 = Symbol::pointing_at(3);
  EXPECT_EQ(d.step({p3}), Events{outward(m, 100, "pointing", p3)});
  EXPECT_EQ(d.until(130), Events{});
  EXPECT_EQ(d.holder(BodyPart::right_arm), "pointing");
  EXPECT_EQ(d.holder(BodyPart::right_hand), "pointing");
  EXPECT_EQ(d.holder(BodyPart::left_arm), std::nullopt);
  EXPECT_EQ(d.step({p3.released()}), Events{homeward(m, 130, "pointing", p3)});
  EXPECT_EQ(d.until(139), Events{});
  EXPECT_EQ(d.holder(BodyPart::right_arm), "pointing");  // homeward runs ticks 130..138
  d.step();
  EXPECT_EQ(d.holder(BodyPart::right_arm), std::nullopt);
}

TEST(ActionPlanner, ReleaseDuringOutwardStartsHomewardWhenTheOutwardEnds) {
  const auto& m = default_model();
  Driver d(m, 1, 10);
  const Symbol p = Symbol::pointing_at(1);
  EXPECT_EQ(d.step({p}), Events{outward(m, 10, "pointing", p)});
  d.step();
  EXPECT_EQ(d.step({p.released()}), Events{});  // tick 12, still in the outward
  EXPECT_EQ(d.until(19), Events{});
  EXPECT_EQ(d.step(), Events{homeward(m, 19, "pointing", p)});  // 10 + 9
}

TEST(ActionPlanner, StartAndReleaseOnOneTickStillPlaysTheGesture) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol h = Symbol::hands_up();
  EXPECT_EQ(d.step({h, h.released()}), Events{outward(m, 0, "hands_up", h)});
  EXPECT_EQ(d.until(12), Events{});
  EXPECT_EQ(d.step(), Events{homeward(m, 12, "hands_up", h)});
}

TEST(ActionPlanner, FiniteHoldEndsByItselfAndIgnoresTheRelease) {
  const auto& m = rules_model();
  Driver d(m, 1);
  const Symbol salute = Symbol::raise_hand(Side::right);
  EXPECT_EQ(d.step({salute}), Events{outward(m, 0, "salute", salute)});
  d.until(3);
  EXPECT_EQ(d.step({salute.released()}), Events{});
  EXPECT_EQ(d.until(26), Events{});
  EXPECT_EQ(d.step(), Events{homeward(m, 26, "salute", salute)});  // 6 outward + 20 hold
  d.until(32);
  EXPECT_EQ(d.holder(BodyPart::right_arm), "salute");  // homeward runs ticks 26..31
  d.step();
  EXPECT_EQ(d.holder(BodyPart::right_arm), std::nullopt);
}

TEST(ActionPlanner, SymbolsWithoutAnActionOrInvalidAreIgnored) {
  const auto& m = default_model();
  Driver d(m, 1);
  Symbol bad = Symbol::pointing_at(3);
  bad.param[0] = 99;  // no such participant
  EXPECT_EQ(d.step({Symbol::say(4), bad, Symbol::hands_up().released()}), Events{});
  EXPECT_EQ(d.holder(BodyPart::right_arm), std::nullopt);
}

// --- importance (paper 4.1.2) ------------------------------------------------

TEST(ActionPlanner, LowerImportanceRequestDuringAHigherHoldIsIgnored) {
  const auto& m = rules_model();
  Driver d(m, 1);
  const Symbol up = Symbol::hands_up();
  EXPECT_EQ(d.step({up}), Events{outward(m, 0, "hands_up", up)});
  d.until(20);
  EXPECT_EQ(d.step({Symbol::pointing_at(2)}), Events{});  // in hold
  EXPECT_EQ(d.step({Symbol::raise_hand(Side::right)}), Events{});
  EXPECT_EQ(d.holder(BodyPart::right_arm), "hands_up");
  EXPECT_EQ(d.holder(BodyPart::left_arm), "hands_up");
  // During the outward as well.
  Driver e(m, 1);
  e.step({up});
  EXPECT_EQ(e.step({Symbol::pointing_at(2)}), Events{});
  // Its release still ends it, and nothing of the ignored request is left.
  EXPECT_EQ(d.step({up.released()}), Events{homeward(m, 22, "hands_up", up)});
  EXPECT_EQ(d.until(40), Events{});
}

TEST(ActionPlanner, HigherImportancePreemptsWithHomewardThenOutwardOnTheSameTick) {
  const auto& m = rules_model();
  Driver d(m, 1);
  const Symbol p = Symbol::pointing_at(4);
  const Symbol up = Symbol::hands_up();
  d.step({p});
  d.until(20);
  EXPECT_EQ(d.step({up}), (Events{homeward(m, 20, "pointing", p), outward(m, 20, "hands_up", up)}));
  EXPECT_EQ(d.holder(BodyPart::right_arm), "hands_up");
  EXPECT_EQ(d.holder(BodyPart::left_hand), "hands_up");
  // The pointing is gone for good: no homeward of it later.
  EXPECT_EQ(d.until(60), Events{});
}

TEST(ActionPlanner, PreemptionDuringTheOutward) {
  const auto& m = rules_model();
  Driver d(m, 1);
  const Symbol p = Symbol::pointing_at(4);
  const Symbol up = Symbol::hands_up();
  d.step({p});
  d.until(3);
  EXPECT_EQ(d.step({up}), (Events{homeward(m, 3, "pointing", p), outward(m, 3, "hands_up", up)}));
}

TEST(ActionPlanner, PreemptionOnThePlanningTickWithdrawsTheOutward) {
  const auto& m = rules_model();
  Driver d(m, 1);
  const Symbol p = Symbol::pointing_at(4);
  const Symbol up = Symbol::hands_up();
  // The pointing never started, so there is nothing to bring home.
  EXPECT_EQ(d.step({p, up}), Events{outward(m, 0, "hands_up", up)});
  EXPECT_EQ(d.holder(BodyPart::right_arm), "hands_up");
}

TEST(ActionPlanner, NewTargetOfEqualImportanceReplans) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol p3 = Symbol::pointing_at(3);
  const Symbol p5 = Symbol::pointing_at(5);
  d.step({p3});
  d.until(20);
  EXPECT_EQ(d.step({p5}), (Events{homeward(m, 20, "pointing", p3), outward(m, 20, "pointing", p5)}));
  // Another action of equal importance on the same parts replans too.
  const Symbol r = Symbol::raise_hand(Side::right);
  d.until(40);
  EXPECT_EQ(d.step({r}), (Events{homeward(m, 40, "pointing", p5), outward(m, 40, "raise_right_hand", r)}));
}

TEST(ActionPlanner, TheSameRequestAgainKeepsHolding) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol p3 = Symbol::pointing_at(3);
  d.step({p3});
  d.until(5);
  EXPECT_EQ(d.step({p3}), Events{});  // during the outward
  d.until(20);
  EXPECT_EQ(d.step({p3}), Events{});  // during the hold
  d.until(40);
  EXPECT_EQ(d.step({p3.released()}), Events{homeward(m, 40, "pointing", p3)});
}

TEST(ActionPlanner, OutwardOverAHomewardIsPlannedAtOnce) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol up = Symbol::hands_up();
  const Symbol p = Symbol::pointing_at(0);
  d.step({up});
  d.until(20);
  EXPECT_EQ(d.step({up.released()}), Events{homeward(m, 20, "hands_up", up)});  // homeward 20..31
  d.until(25);
  // The right arm is on its way home: the pointing is planned with no second homeward.
  EXPECT_EQ(d.step({p}), Events{outward(m, 25, "pointing", p)});
  EXPECT_EQ(d.holder(BodyPart::right_arm), "pointing");
  EXPECT_EQ(d.holder(BodyPart::left_arm), "hands_up");  // still going home
  EXPECT_EQ(d.until(32), Events{});
  EXPECT_EQ(d.holder(BodyPart::left_arm), "hands_up");
  d.step();
  EXPECT_EQ(d.holder(BodyPart::left_arm), std::nullopt);  // neutral at 20 + 12
  EXPECT_EQ(d.holder(BodyPart::right_arm), "pointing");
}

// --- concurrency (paper 4.1.1) -----------------------------------------------

TEST(ActionPlanner, ActionsOnDisjointPartsRunAtTheSameTime) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol walk = Symbol::walking(0, 0, 50, 0);
  const Symbol p = Symbol::pointing_at(2);
  const Symbol head = Symbol::head_turn_to(2);
  EXPECT_EQ(d.step({walk}), Events{outward(m, 0, "walking", walk)});
  EXPECT_EQ(d.step({p, head}), (Events{outward(m, 1, "pointing", p), outward(m, 1, "head_turn", head)}));
  EXPECT_EQ(d.holder(BodyPart::left_leg), "walking");
  EXPECT_EQ(d.holder(BodyPart::right_hand), "pointing");
  EXPECT_EQ(d.holder(BodyPart::head), "head_turn");
  d.until(20);
  EXPECT_EQ(d.step({p.released()}), Events{homeward(m, 20, "pointing", p)});
  EXPECT_EQ(d.holder(BodyPart::right_leg), "walking");
  EXPECT_EQ(d.holder(BodyPart::head), "head_turn");
}

TEST(ActionPlanner, WalkingSymbolsThatKeepComingRefreshTheHold) {
  const auto& m = default_model();
  Driver d(m, 1);
  const Symbol first = Symbol::walking(0, 0, 60, 0);
  EXPECT_EQ(d.step({first}), Events{outward(m, 0, "walking", first)});
  Events later;
  for (std::int16_t x = 2; d.tick() < 200; x = static_cast<std::int16_t>(x + 2)) {
    for (const auto& e : d.step({Symbol::walking(x, 0, 60, 0)})) later.push_back(e);
  }
  EXPECT_EQ(later, Events{});
  EXPECT_EQ(d.holder(BodyPart::left_leg), "walking");
  // The homeward carries the latest walking symbol (where the walk ended).
  EXPECT_EQ(d.step({Symbol::walking(400, 0, 0, 0).released()}),
            Events{homeward(m, 200, "walking", Symbol::walking(398, 0, 60, 0))});
}

// --- spontaneous actions (paper 4.1.1) -----------------------------------------

TEST(ActionPlanner, HabitStartsAfterIdleTicksAndRunsItsHold) {
  const auto& m = habit_model();
  Driver d(m, 7);
  EXPECT_EQ(d.until(60), (Events{outward(m, 10, "folding_arms", std::nullopt),
                                 homeward(m, 45, "folding_arms", std::nullopt)}));  // 10 + 15 + 20
  EXPECT_EQ(d.step(), Events{outward(m, 60, "folding_arms", std::nullopt)});        // 45 + 15: neutral again
}

TEST(ActionPlanner, SymbolPreemptsAHabit) {
  const auto& m = habit_model();
  Driver d(m, 7);
  d.until(30);  // the habit holds since tick 25
  const Symbol p = Symbol::pointing_at(1);
  EXPECT_EQ(d.step({p}),
            (Events{homeward(m, 30, "folding_arms", std::nullopt), outward(m, 30, "pointing", p)}));
  EXPECT_EQ(d.holder(BodyPart::left_arm), "folding_arms");  // homeward 30..44
  EXPECT_EQ(d.until(50), Events{});
  EXPECT_EQ(d.holder(BodyPart::left_arm), std::nullopt);
  EXPECT_EQ(d.step({p.released()}), Events{homeward(m, 50, "pointing", p)});
  // No habit while the pointing is active, and not before 10 idle ticks after its release.
  EXPECT_EQ(d.until(61), Events{outward(m, 60, "folding_arms", std::nullopt)});
}

TEST(ActionPlanner, SymbolForTheHabitsOwnActionKeepsThePosture) {
  const auto& m = habit_model();
  Driver d(m, 7);
  d.until(30);
  const Symbol fold = Symbol::folding_arms();
  EXPECT_EQ(d.step({fold}), Events{});
  // Now the participant's: held until released, not for the habit's 20 ticks.
  EXPECT_EQ(d.until(80), Events{});
  EXPECT_EQ(d.step({fold.released()}), Events{homeward(m, 80, "folding_arms", fold)});
  EXPECT_EQ(d.until(96), Events{outward(m, 95, "folding_arms", std::nullopt)});
}

TEST(ActionPlanner, NoHabitsWhileASymbolActionIsActive) {
  const auto& m = default_model();
  Driver d(m, 3);
  const Symbol p = Symbol::pointing_at(1);
  d.step({p});
  EXPECT_EQ(d.until(900), Events{});
}

TEST(ActionPlanner, SpontaneousActionsAppearWhenIdleAndFollowTheSeed) {
  const auto& m = default_model();
  Driver a(m, 11), b(m, 11), c(m, 12);
  const Events ea = a.until(900);  // 30 s at 30 Hz
  const Events eb = b.until(900);
  const Events ec = c.until(900);
  EXPECT_EQ(ea, eb);
  EXPECT_NE(ea, ec);
  int outwards = 0;
  for (const ActionEvent& e : ea) {
    EXPECT_FALSE(e.from_symbol) << to_string(e, m);
    EXPECT_GE(e.tick, 60) << to_string(e, m);  // idle_ticks
    if (e.phase != Phase::outward) continue;
    ++outwards;
    const auto& act = m.action(e.action);
    ASSERT_TRUE(act.spontaneous.has_value()) << to_string(e, m);
    // Each habit comes home exactly after its outward and its spontaneous hold.
    const ActionEvent home =
        homeward(m, e.tick + act.durations.outward + act.spontaneous->hold, act.name.c_str(), std::nullopt);
    if (home.tick < 900) {
      EXPECT_NE(std::find(ea.begin(), ea.end(), home), ea.end()) << to_string(e, m);
    }
  }
  EXPECT_GE(outwards, 3);
}

TEST(ActionPlanner, MentalParametersChooseTheHabit) {
  const auto& m = mood_model();
  auto habits = [&m](Fixed arousal, Fixed boredom) {
    Driver d(m, 5);
    d.planner().set_mental(0, arousal);
    d.planner().set_mental(1, boredom);
    std::vector<std::string> names;
    for (const ActionEvent& e : d.until(100)) {
      if (e.phase == Phase::outward) names.push_back(m.action(e.action).name);
    }
    return names;
  };
  // outward 2 + hold 3 + homeward 2: a new habit every 7 ticks from tick 0.
  const auto bored = habits(Fixed(), Fixed::from_int(1));
  EXPECT_EQ(bored.size(), 15u);
  EXPECT_EQ(std::count(bored.begin(), bored.end(), "yawn"), 15);
  const auto aroused = habits(Fixed::from_int(1), Fixed::from_int(-1));  // negative weight clamps to 0
  EXPECT_EQ(std::count(aroused.begin(), aroused.end(), "look_around"), 15);
  EXPECT_EQ(aroused.size(), 15u);
  EXPECT_TRUE(habits(Fixed(), Fixed()).empty());  // every weight 0: no habit
  Driver d(m, 5);
  d.planner().set_mental(1, Fixed::from_ratio(3, 4));
  EXPECT_EQ(d.planner().mental(1), Fixed::from_ratio(3, 4));
  EXPECT_EQ(d.planner().mental(0), Fixed());
}

// --- save / load / checksum ----------------------------------------------------

std::vector<std::uint8_t> saved(const ActionPlanner& p) {
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  p.save(w);
  return bytes;
}

rhp::Status load_into(ActionPlanner& p, const std::vector<std::uint8_t>& bytes) {
  rhp::BinaryReader r(bytes, "planner state");
  return p.load(r);
}

TEST(ActionPlanner, SaveLoadRoundTripsExactly) {
  const auto& m = default_model();
  Driver d(m, 9);
  d.step({Symbol::walking(0, 0, 10, 10), Symbol::pointing_at(2)});
  d.until(5);
  d.planner().set_mental(2, rhp::Fixed::from_ratio(1, 3));
  const auto bytes = saved(d.planner());
  ActionPlanner other(m, 1234);
  EXPECT_NE(other.checksum(), d.planner().checksum());
  ASSERT_TRUE(load_into(other, bytes).ok());
  EXPECT_EQ(other.checksum(), d.planner().checksum());
  EXPECT_EQ(saved(other), bytes);
  EXPECT_EQ(other.holder(BodyPart::left_leg), m.find("walking"));
  EXPECT_EQ(other.mental(2), rhp::Fixed::from_ratio(1, 3));
  // It continues where the original was: the next tick is 5.
  ActionEvents out_a, out_b;
  d.planner().advance(5, std::vector<Symbol>{Symbol::hands_up()}, out_a);
  other.advance(5, std::vector<Symbol>{Symbol::hands_up()}, out_b);
  EXPECT_EQ(out_a.size(), 2u);
  EXPECT_TRUE(std::equal(out_a.begin(), out_a.end(), out_b.begin(), out_b.end()));
}

TEST(ActionPlanner, LoadRefusesTruncatedStateAndKeepsItsOwn) {
  const auto& m = default_model();
  Driver d(m, 9);
  d.step({Symbol::walking(0, 0, 10, 10), Symbol::pointing_at(2)});
  const auto bytes = saved(d.planner());
  ActionPlanner p(m, 77);
  const auto before = saved(p);
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    const std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const auto s = load_into(p, cut);
    ASSERT_FALSE(s.ok()) << n;
    EXPECT_THAT(s.error().message, ::testing::StartsWith("planner state: truncated")) << n;
    EXPECT_EQ(saved(p), before) << n;
  }
  EXPECT_EQ(load_into(p, {}).error().message,
            "planner state: truncated: needs 4 more bytes, has 0 at byte 0");
}

TEST(ActionPlanner, LoadRefusesCorruptStateWithAMessage) {
  const auto& m = default_model();
  Driver d(m, 9);
  d.step({Symbol::pointing_at(2)});  // one slot, at byte 52
  const auto good = saved(d.planner());
  ASSERT_EQ(good.size(), 72u);
  struct Case {
    std::size_t offset;
    std::vector<std::uint8_t> patch;
    std::string message;
  };
  const std::vector<Case> cases = {
      {0, {0x00}, "planner state: not an action planner state (bad magic) at byte 4"},
      {4, {2}, "planner state: unsupported planner state version 2 (this build reads 1) at byte 5"},
      {5,
       {0xff},
       "planner state: the state was saved with another behavior model (checksum differs) at byte 13"},
      {21, {0x00}, "planner state: generator increment must be odd at byte 29"},
      {29, {2}, "planner state: a boolean byte must be 0 or 1, is 2 at byte 30"},
      {34, {0xff, 0xff, 0xff, 0x7f}, "planner state: last symbol tick is after the last tick at byte 38"},
      {38, {2}, "planner state: 2 mental parameters, the model has 3 at byte 39"},
      {38, {9}, "planner state: mental parameter count 9 is over the limit of 8 at byte 39"},
      {51, {9}, "planner state: slot count 9 is over the limit of 8 at byte 52"},
      {52, {99, 0}, "planner state: slot 0: action 99 is not in the model (10 actions) at byte 72"},
      {54, {3}, "planner state: slot 0: unknown phase 3 at byte 72"},
      {59, {0x01, 0x00}, "planner state: slot 0: parts are not a non-empty subset of pointing's at byte 72"},
      {59,
       {0x08, 0x00},
       "planner state: slot 0: an outward or hold must own all of pointing's parts at byte 72"},
      {57, {10, 0}, "planner state: slot 0: 10 ticks left is outside 1..9 at byte 72"},
      {55, {0}, "planner state: slot 0: pointing is not spontaneous at byte 72"},
      {61, {1}, "planner state: slot 0: its symbol does not start pointing at byte 72"},
      {56, {1, 0, 0}, "planner state: slot 0: 0 ticks left is outside 1..9 at byte 72"},
  };
  for (const Case& c : cases) {
    auto bad = good;
    for (std::size_t i = 0; i < c.patch.size(); ++i) bad[c.offset + i] = c.patch[i];
    ActionPlanner p(m, 5);
    const auto before = saved(p);
    const auto s = load_into(p, bad);
    ASSERT_FALSE(s.ok()) << c.message;
    EXPECT_EQ(s.error().message, c.message);
    EXPECT_EQ(saved(p), before) << c.message;
  }
  // Two slots over the same parts.
  Driver two(m, 9);
  two.step({Symbol::pointing_at(2), Symbol::head_turn_to(1)});
  auto overlap = saved(two.planner());
  ASSERT_EQ(overlap.size(), 92u);
  overlap[72 + 7] = 0x08;  // the head turn's parts := right_arm
  overlap[72 + 8] = 0x00;
  overlap[72 + 2] = 2;  // homeward, so a part subset is allowed
  ActionPlanner p(m, 5);
  const auto s = load_into(p, overlap);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message,
            "planner state: slot 1: parts are not a non-empty subset of head_turn's at byte 92");
}

TEST(ActionPlanner, LoadRefusesAStateOfAnotherModel) {
  Driver d(rules_model(), 1);
  d.step({Symbol::hands_up()});
  ActionPlanner p(default_model(), 1);
  const auto s = load_into(p, saved(d.planner()));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message,
            "planner state: the state was saved with another behavior model (checksum differs) at byte 13");
}

// GGPO-style synctest: four avatars, a long seeded symbol stream; at random
// ticks save -> advance N -> load -> advance the same N again, and the second
// run must match the first tick for tick, and the whole run must match a
// reference run that never loaded.
struct TickInput {
  std::vector<Symbol> symbols;
  std::optional<std::pair<std::size_t, rhp::Fixed>> mental;
};

Symbol random_symbol(rhp::Pcg32& g) {
  const auto small = [&g](std::uint32_t n) { return static_cast<std::int16_t>(g.below(n)); };
  const auto side = [&g] { return g.below(2) == 0 ? Side::left : Side::right; };
  Symbol s;
  switch (g.below(11)) {
    case 0:
      s = Symbol::pointing_at(static_cast<std::uint8_t>(g.below(4)));
      break;
    case 1:
      s = Symbol::pointing_toward(small(127), 10, 5);
      break;
    case 2:
      s = Symbol::hands_up();
      break;
    case 3:
      s = Symbol::raise_hand(side());
      break;
    case 4:
      s = Symbol::head_turn_to(static_cast<std::uint8_t>(g.below(4)));
      break;
    case 5:
      s = Symbol::head_turn_by(small(90), 0);
      break;
    case 6:
      s = Symbol::walking(small(500), small(500), small(100), 0);
      break;
    case 7:
      s = Symbol::folding_arms();
      break;
    case 8:
      s = Symbol::hand_to_waist(side());
      break;
    case 9:
      s = Symbol::say(static_cast<std::uint16_t>(g.below(100)));
      break;
    default:
      s = Symbol::hands_up();
      break;
  }
  if (g.below(3) == 0) s = s.released();
  return s;
}

std::vector<TickInput> random_stream(std::uint64_t seed, int ticks) {
  rhp::Pcg32 g(seed);
  std::vector<TickInput> stream(static_cast<std::size_t>(ticks));
  for (int t = 0; t < ticks; ++t) {
    auto& in = stream[static_cast<std::size_t>(t)];
    // Busy stretches and quiet ones, so habits get their turn too.
    const bool quiet = (t / 400) % 2 == 1;
    if (quiet && t % 400 < 2) {
      // Let go of everything (over two ticks: nine releases), so nothing open-ended blocks the habits.
      const std::vector<Symbol> all = {Symbol::pointing_at(0),
                                       Symbol::hands_up(),
                                       Symbol::raise_hand(Side::left),
                                       Symbol::raise_hand(Side::right),
                                       Symbol::head_turn_to(0),
                                       Symbol::walking(0, 0, 0, 0),
                                       Symbol::folding_arms(),
                                       Symbol::hand_to_waist(Side::left),
                                       Symbol::hand_to_waist(Side::right)};
      for (std::size_t i = (t % 400 == 0 ? 0 : 5); i < (t % 400 == 0 ? 5 : all.size()); ++i) {
        in.symbols.push_back(all[i].released());
      }
    }
    if (!quiet && g.below(8) == 0) {
      const std::uint32_t n = 1 + g.below(3);
      for (std::uint32_t i = 0; i < n; ++i) in.symbols.push_back(random_symbol(g));
    }
    if (g.below(97) == 0) in.mental = {{g.below(3), rhp::Fixed::from_ratio(g.below(3) - 1, 2)}};
  }
  return stream;
}

constexpr int kAvatars = 4;

struct Sim {
  explicit Sim(const BehaviorModel& m) {
    for (int a = 0; a < kAvatars; ++a) planners.emplace_back(m, 1000 + static_cast<std::uint64_t>(a));
  }
  // Events and checksums of every avatar on one tick, as one comparable record.
  struct Record {
    std::vector<ActionEvent> events;
    std::vector<std::uint64_t> checksums;
    friend bool operator==(const Record&, const Record&) = default;
  };
  Record advance(std::int32_t tick, const std::vector<std::vector<TickInput>>& streams) {
    Record rec;
    for (int a = 0; a < kAvatars; ++a) {
      const TickInput& in = streams[static_cast<std::size_t>(a)][static_cast<std::size_t>(tick)];
      auto& p = planners[static_cast<std::size_t>(a)];
      if (in.mental) p.set_mental(in.mental->first, in.mental->second);
      ActionEvents out;
      p.advance(tick, in.symbols, out);
      rec.events.insert(rec.events.end(), out.begin(), out.end());
      rec.checksums.push_back(p.checksum());
    }
    return rec;
  }
  std::vector<ActionPlanner> planners;
};

TEST(ActionPlanner, SynctestSaveAdvanceLoadAdvanceIsIdentical) {
  const auto& m = default_model();
  constexpr int kTicks = 6000;
  std::vector<std::vector<TickInput>> streams;
  for (int a = 0; a < kAvatars; ++a)
    streams.push_back(random_stream(42 + static_cast<std::uint64_t>(a), kTicks));

  Sim reference(m);
  std::vector<Sim::Record> expected;
  for (std::int32_t t = 0; t < kTicks; ++t) expected.push_back(reference.advance(t, streams));

  Sim sim(m);
  rhp::Pcg32 g(2024);
  int checks = 0, events = 0, spontaneous = 0;
  std::int32_t t = 0;
  while (t < kTicks) {
    if (g.below(40) != 0) {
      const auto rec = sim.advance(t, streams);
      ASSERT_EQ(rec, expected[static_cast<std::size_t>(t)]) << "tick " << t;
      ++t;
      continue;
    }
    const std::int32_t n = std::min<std::int32_t>(1 + static_cast<std::int32_t>(g.below(120)), kTicks - t);
    std::vector<std::vector<std::uint8_t>> states;
    for (auto& p : sim.planners) states.push_back(saved(p));
    std::vector<Sim::Record> first;
    for (std::int32_t k = 0; k < n; ++k) first.push_back(sim.advance(t + k, streams));
    for (int a = 0; a < kAvatars; ++a) {
      ASSERT_TRUE(
          load_into(sim.planners[static_cast<std::size_t>(a)], states[static_cast<std::size_t>(a)]).ok());
    }
    for (std::int32_t k = 0; k < n; ++k) {
      const auto again = sim.advance(t + k, streams);
      ASSERT_EQ(again, first[static_cast<std::size_t>(k)]) << "tick " << t + k << " after load";
      ASSERT_EQ(again, expected[static_cast<std::size_t>(t + k)]) << "tick " << t + k;
      events += static_cast<int>(again.events.size());
      for (const auto& e : again.events) spontaneous += (e.phase == Phase::outward && !e.from_symbol) ? 1 : 0;
    }
    t += n;
    ++checks;
  }
  EXPECT_GT(checks, 50);
  // The stream must have exercised the planner, habits included.
  EXPECT_GT(events, 1000);
  EXPECT_GT(spontaneous, 50);
}

// --- programmer errors -------------------------------------------------------

TEST(ActionPlannerDeathTest, TicksMustFollowEachOther) {
  const auto& m = default_model();
  ActionPlanner p(m, 1);
  ActionEvents out;
  p.advance(10, {}, out);
  EXPECT_DEATH(p.advance(12, {}, out), "ticks must follow each other");
}

TEST(ActionPlannerDeathTest, TooManySymbolsInATick) {
  const auto& m = default_model();
  ActionPlanner p(m, 1);
  ActionEvents out;
  const std::vector<Symbol> nine(rhp::behavior::kMaxSymbolsPerTick + 1, Symbol::hands_up());
  EXPECT_DEATH(p.advance(0, nine, out), "more than kMaxSymbolsPerTick");
}

}  // namespace
