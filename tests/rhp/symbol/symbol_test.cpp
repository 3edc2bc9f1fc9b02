#include "rhp/symbol/symbol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using rhp::symbol::Edge;
using rhp::symbol::Label;
using rhp::symbol::Side;
using rhp::symbol::Symbol;
using rhp::symbol::TargetForm;
using ::testing::HasSubstr;

TEST(Label, NamesRoundTrip) {
  const std::vector<std::string> names = {"pointing", "hands_up",     "raise_hand",    "head_turn",
                                          "walking",  "folding_arms", "hand_to_waist", "say"};
  ASSERT_EQ(names.size(), static_cast<std::size_t>(rhp::symbol::kLabelCount));
  for (int i = 0; i < rhp::symbol::kLabelCount; ++i) {
    const auto l = static_cast<Label>(i);
    EXPECT_EQ(rhp::symbol::label_name(l), names[i]);
    EXPECT_EQ(rhp::symbol::label_from_name(names[i]), l);
  }
  EXPECT_FALSE(rhp::symbol::label_from_name("jumping").has_value());
  EXPECT_FALSE(rhp::symbol::label_from_name("").has_value());
  EXPECT_EQ(rhp::symbol::label_name(static_cast<Label>(9)), "unknown");
}

TEST(Symbol, ConstructorsFillLabelFormAndParameters) {
  struct Case {
    Symbol s;
    Label label;
    TargetForm form;
    std::array<std::int16_t, 4> param;
  };
  const std::vector<Case> cases = {
      {Symbol::pointing_at(3), Label::pointing, TargetForm::participant, {3, 0, 0, 0}},
      {Symbol::pointing_toward(12, -3, 120), Label::pointing, TargetForm::direction, {12, -3, 120, 0}},
      {Symbol::hands_up(), Label::hands_up, TargetForm::none, {0, 0, 0, 0}},
      {Symbol::raise_hand(Side::right), Label::raise_hand, TargetForm::none, {1, 0, 0, 0}},
      {Symbol::head_turn_to(2), Label::head_turn, TargetForm::participant, {2, 0, 0, 0}},
      {Symbol::head_turn_by(30, -5), Label::head_turn, TargetForm::direction, {30, -5, 0, 0}},
      {Symbol::walking(120, -40, 30, 0), Label::walking, TargetForm::none, {120, -40, 30, 0}},
      {Symbol::folding_arms(), Label::folding_arms, TargetForm::none, {0, 0, 0, 0}},
      {Symbol::hand_to_waist(Side::left), Label::hand_to_waist, TargetForm::none, {0, 0, 0, 0}},
      {Symbol::say(7), Label::say, TargetForm::none, {7, 0, 0, 0}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(rhp::symbol::to_string(c.s));
    EXPECT_EQ(c.s.label, c.label);
    EXPECT_EQ(c.s.edge, Edge::start);
    EXPECT_EQ(c.s.form, c.form);
    EXPECT_EQ(c.s.param, c.param);
    EXPECT_TRUE(rhp::symbol::validate(c.s).ok());
  }
}

TEST(Symbol, ReleasedKeepsEverythingButTheEdge) {
  const Symbol s = Symbol::pointing_at(3);
  const Symbol r = s.released();
  EXPECT_EQ(r.edge, Edge::release);
  EXPECT_EQ(r.label, s.label);
  EXPECT_EQ(r.form, s.form);
  EXPECT_EQ(r.param, s.param);
  EXPECT_NE(r, s);
  EXPECT_EQ(r.released(), r);
}

TEST(Symbol, ToStringNamesLabelAndParameters) {
  struct Case {
    Symbol s;
    const char* text;
  };
  Symbol untargeted = Symbol::hands_up();
  untargeted.label = Label::pointing;
  const std::vector<Case> cases = {
      {Symbol::pointing_at(3), "pointing(P3)"},
      {Symbol::pointing_toward(12, -3, 120), "pointing(d=12,-3,120)"},
      {untargeted, "pointing"},
      {Symbol::hands_up(), "hands_up"},
      {Symbol::raise_hand(Side::left), "raise_hand(left)"},
      {Symbol::head_turn_to(2), "head_turn(P2)"},
      {Symbol::head_turn_by(30, -5), "head_turn(yaw=30,pitch=-5)"},
      {Symbol::walking(120, -40, 30, 0), "walking(120,-40,30,0)"},
      {Symbol::folding_arms(), "folding_arms"},
      {Symbol::hand_to_waist(Side::right), "hand_to_waist(right)"},
      {Symbol::say(7), "say(7)"},
      {Symbol::hands_up().released(), "release hands_up"},
      {Symbol::pointing_at(3).released(), "release pointing(P3)"},
  };
  for (const auto& c : cases) EXPECT_EQ(rhp::symbol::to_string(c.s), c.text);
}

TEST(Symbol, ToStringOfAnInvalidSymbolShowsItsRawFields) {
  Symbol s = Symbol::raise_hand(Side::left);
  s.param[0] = 5;
  EXPECT_EQ(rhp::symbol::to_string(s), "symbol(label=2,edge=0,form=0,param=5,0,0,0)");
}

TEST(Symbol, TakesFormOnlyForPointingAndHeadTurn) {
  for (int i = 0; i < rhp::symbol::kLabelCount; ++i) {
    const auto l = static_cast<Label>(i);
    const bool targeted = l == Label::pointing || l == Label::head_turn;
    EXPECT_TRUE(rhp::symbol::takes_form(l, TargetForm::none)) << i;
    EXPECT_EQ(rhp::symbol::takes_form(l, TargetForm::participant), targeted) << i;
    EXPECT_EQ(rhp::symbol::takes_form(l, TargetForm::direction), targeted) << i;
    EXPECT_FALSE(rhp::symbol::takes_form(l, static_cast<TargetForm>(3))) << i;
  }
}

TEST(Validate, AcceptsRangeEnds) {
  const std::vector<Symbol> ok = {
      Symbol::pointing_at(0),
      Symbol::pointing_at(rhp::symbol::kMaxParticipants - 1),
      Symbol::pointing_toward(-127, 127, 0),
      Symbol::pointing_toward(0, 0, 1),
      Symbol::head_turn_by(-180, -90),
      Symbol::head_turn_by(180, 90),
      Symbol::head_turn_by(0, 0),
      Symbol::walking(-32768, 32767, -32768, 32767),
      Symbol::say(0),
      Symbol::say(32767),
  };
  for (const auto& s : ok) EXPECT_TRUE(rhp::symbol::validate(s).ok()) << rhp::symbol::to_string(s);
}

TEST(Validate, RefusesWithTheFirstProblemNamed) {
  struct Case {
    Symbol s;
    const char* message;
  };
  auto with = [](Symbol s, auto edit) {
    edit(s);
    return s;
  };
  const std::vector<Case> cases = {
      {with(Symbol::hands_up(), [](Symbol& s) { s.label = static_cast<Label>(8); }), "unknown label 8"},
      {with(Symbol::hands_up(), [](Symbol& s) { s.edge = static_cast<Edge>(2); }),
       "hands_up: unknown edge 2"},
      {with(Symbol::pointing_at(1), [](Symbol& s) { s.form = static_cast<TargetForm>(3); }),
       "pointing: unknown form 3"},
      {with(Symbol::hands_up(), [](Symbol& s) { s.form = TargetForm::direction; }),
       "hands_up: does not take form direction"},
      {with(Symbol::pointing_at(1), [](Symbol& s) { s.param[3] = 4; }),
       "pointing: unused parameter 3 is 4, must be 0"},
      {with(Symbol::folding_arms(), [](Symbol& s) { s.param[0] = 1; }),
       "folding_arms: unused parameter 0 is 1, must be 0"},
      {Symbol::pointing_at(64), "pointing: participant 64 is out of range 0..63"},
      {with(Symbol::head_turn_to(0), [](Symbol& s) { s.param[0] = -1; }),
       "head_turn: participant -1 is out of range 0..63"},
      {Symbol::pointing_toward(0, 0, 0), "pointing: direction is all zero"},
      {Symbol::pointing_toward(-128, 0, 0), "pointing: direction component -128 is outside -127..127"},
      {Symbol::pointing_toward(1, 300, 0), "pointing: direction component 300 is outside -127..127"},
      {Symbol::head_turn_by(181, 0), "head_turn: yaw 181 is outside -180..180"},
      {Symbol::head_turn_by(0, -91), "head_turn: pitch -91 is outside -90..90"},
      {with(Symbol::raise_hand(Side::left), [](Symbol& s) { s.param[0] = 2; }),
       "raise_hand: side 2 is not 0 (left) or 1 (right)"},
      {with(Symbol::hand_to_waist(Side::left), [](Symbol& s) { s.param[0] = -1; }),
       "hand_to_waist: side -1 is not 0 (left) or 1 (right)"},
      {Symbol::say(32768), "say: token 32768 is over 32767"},
      {Symbol::say(65535), "say: token 65535 is over 32767"},
  };
  for (const auto& c : cases) {
    const rhp::Status st = rhp::symbol::validate(c.s);
    ASSERT_FALSE(st.ok()) << c.message;
    EXPECT_EQ(st.error().message, c.message);
  }
}

}  // namespace
