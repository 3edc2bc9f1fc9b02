#include "rhp/behavior/action_event.h"

#include <gtest/gtest.h>

#include <string>

namespace {

using rhp::behavior::ActionEvent;
using rhp::behavior::Phase;
using rhp::body::BodyPart;
using rhp::body::PartMask;

const rhp::behavior::BehaviorModel& model() {
  static const auto m =
      rhp::behavior::load_behavior_model(std::string(RHP_SOURCE_DIR) + "/assets/behavior/default.json");
  RHP_ASSERT(m.ok(), "default behavior model must load");
  return *m;
}

ActionEvent event(const char* action, Phase phase, std::int32_t tick, std::uint16_t ticks) {
  ActionEvent e;
  e.tick = tick;
  e.action = *model().find(action);
  e.phase = phase;
  e.parts = model().action(e.action).parts;
  e.duration_ticks = ticks;
  return e;
}

TEST(ActionEvent, OutwardFromASymbolShowsItsParameters) {
  ActionEvent e = event("pointing", Phase::outward, 42, 9);
  e.from_symbol = true;
  e.symbol = rhp::symbol::Symbol::pointing_at(3);
  EXPECT_EQ(to_string(e, model()), "tick 42: outward pointing(P3) on right_arm+right_hand for 9 ticks");
  e = event("walking", Phase::outward, 5, 12);
  e.from_symbol = true;
  e.symbol = rhp::symbol::Symbol::walking(120, -40, 30, 0);
  EXPECT_EQ(to_string(e, model()),
            "tick 5: outward walking(120,-40,30,0) on left_leg+right_leg for 12 ticks");
  e = event("hands_up", Phase::outward, 0, 12);
  e.from_symbol = true;
  e.symbol = rhp::symbol::Symbol::hands_up();
  EXPECT_EQ(to_string(e, model()),
            "tick 0: outward hands_up on left_arm+right_arm+left_hand+right_hand for 12 ticks");
}

TEST(ActionEvent, HomewardListsPartsInBodyPartOrder) {
  ActionEvent e = event("folding_arms", Phase::homeward, 60, 15);
  e.from_symbol = true;
  e.symbol = rhp::symbol::Symbol::folding_arms();
  EXPECT_EQ(to_string(e, model()),
            "tick 60: homeward folding_arms on left_arm+right_arm+left_hand+right_hand for 15 ticks");
}

TEST(ActionEvent, SpontaneousOutwardIsMarked) {
  const ActionEvent e = event("look_around", Phase::outward, 7, 15);
  EXPECT_EQ(to_string(e, model()), "tick 7: outward look_around on head for 15 ticks (spontaneous)");
}

TEST(ActionEvent, ToStringIsTotal) {
  ActionEvent e;
  e.tick = -3;
  e.action = 999;
  e.phase = Phase::homeward;
  e.parts = PartMask{BodyPart::torso};
  e.duration_ticks = 1;
  EXPECT_EQ(to_string(e, model()), "tick -3: homeward action#999 on torso for 1 tick");
  e.parts = PartMask{};
  EXPECT_EQ(to_string(e, model()), "tick -3: homeward action#999 on nothing for 1 tick");
}

TEST(ActionEvent, EqualityComparesEveryField) {
  ActionEvent a = event("pointing", Phase::outward, 1, 9);
  ActionEvent b = a;
  EXPECT_EQ(a, b);
  b.symbol = rhp::symbol::Symbol::pointing_at(2);
  EXPECT_NE(a, b);
  b = a;
  b.tick = 2;
  EXPECT_NE(a, b);
}

}  // namespace
