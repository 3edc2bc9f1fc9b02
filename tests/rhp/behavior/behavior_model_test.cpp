#include "rhp/behavior/behavior_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace {

using rhp::behavior::BehaviorModel;
using rhp::body::BodyPart;
using rhp::body::PartMask;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr const char* kMental = R"([{"name":"arousal","initial":0.5},{"name":"boredom","initial":0.5}])";
constexpr const char* kPointing =
    R"({"name":"pointing","parts":["right_arm","right_hand"],"importance":100,"trigger":{"symbol":"pointing"},)"
    R"("ticks":{"outward":9,"hold":0,"homeward":9}})";

// A small model around `actions`; the other blocks are valid unless replaced.
std::string doc(const std::string& actions, const std::string& mental = kMental,
                const std::string& spontaneous = R"({"idle_ticks":60,"chance_per_tick":0.03})",
                const std::string& head = R"("format":"rhp.behavior","version":1)") {
  return "{" + head + ",\"mental_parameters\":" + mental + ",\"spontaneous\":" + spontaneous +
         ",\"actions\":[" + actions + "]}";
}

std::string action(const std::string& name, const std::string& parts, const std::string& rest) {
  return R"({"name":")" + name + R"(","parts":)" + parts + "," + rest + "}";
}

rhp::Expected<BehaviorModel> load_text(const std::string& text) {
  auto raw = rhp::behavior::parse_behavior_model(text, "t.json");
  if (!raw) return raw.error();
  return rhp::behavior::build(*raw);
}

std::string error_of(const std::string& text) {
  auto m = load_text(text);
  if (m) return "(loaded)";
  return m.error().message;
}

std::string default_path() { return std::string(RHP_SOURCE_DIR) + "/assets/behavior/default.json"; }

TEST(BehaviorModel, LoadsAMinimalModel) {
  auto m = load_text(doc(kPointing));
  ASSERT_TRUE(m) << m.error().message;
  ASSERT_EQ(m->actions().size(), 1u);
  const auto& a = m->action(0);
  EXPECT_EQ(a.name, "pointing");
  EXPECT_EQ(a.parts, (PartMask{BodyPart::right_arm, BodyPart::right_hand}));
  EXPECT_EQ(a.importance, 100);
  ASSERT_TRUE(a.symbol_trigger.has_value());
  EXPECT_EQ(a.symbol_trigger->label, rhp::symbol::Label::pointing);
  EXPECT_FALSE(a.symbol_trigger->side.has_value());
  EXPECT_FALSE(a.spontaneous.has_value());
  EXPECT_EQ(a.durations.outward, 9);
  EXPECT_EQ(a.durations.hold, 0);
  EXPECT_EQ(a.durations.homeward, 9);
  EXPECT_EQ(m->idle_ticks(), 60);
  EXPECT_EQ(m->spontaneous_chance(), rhp::Fixed::from_double(0.03));
  ASSERT_EQ(m->mental_parameters().size(), 2u);
  EXPECT_EQ(m->mental_parameters()[1].name, "boredom");
  EXPECT_EQ(m->mental_parameters()[1].initial, rhp::Fixed::from_ratio(1, 2));
  EXPECT_EQ(m->source(), "t.json");
}

TEST(BehaviorModel, SpontaneousBlockIsBuilt) {
  auto m = load_text(doc(action(
      "fold", R"(["left_arm","right_arm"])",
      R"("importance":100,"trigger":{"symbol":"folding_arms"},)"
      R"("spontaneous":{"importance":10,"weight":0.25,"mental":{"boredom":1.0,"arousal":-0.5},"hold":90},)"
      R"("ticks":{"outward":15,"homeward":15})")));
  ASSERT_TRUE(m) << m.error().message;
  const auto& s = m->action(0).spontaneous;
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->importance, 10);
  EXPECT_EQ(s->base_weight, rhp::Fixed::from_ratio(1, 4));
  EXPECT_EQ(s->hold, 90);
  ASSERT_EQ(s->mental_weights.size(), 2u);
  // Sorted by parameter index: arousal (0) first.
  EXPECT_EQ(s->mental_weights[0].parameter, 0);
  EXPECT_EQ(s->mental_weights[0].weight, rhp::Fixed::from_ratio(-1, 2));
  EXPECT_EQ(s->mental_weights[1].parameter, 1);
  EXPECT_EQ(s->mental_weights[1].weight, rhp::Fixed::from_int(1));
}

TEST(BehaviorModel, SpontaneousOnlyActionTakesItsHoldAndImportanceFromTheBlock) {
  auto m = load_text(doc(action(
      "look", R"(["head"])",
      R"("spontaneous":{"importance":5,"weight":0.3,"hold":45},"ticks":{"outward":15,"homeward":15})")));
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_FALSE(m->action(0).symbol_trigger.has_value());
  EXPECT_EQ(m->action(0).durations.hold, 45);
  EXPECT_EQ(m->action(0).importance, 5);
}

TEST(BehaviorModel, DefaultModelLoads) {
  auto m = rhp::behavior::load_behavior_model(default_path());
  ASSERT_TRUE(m) << m.error().message;
  struct Row {
    const char* name;
    PartMask parts;
  };
  const PartMask arms{BodyPart::left_arm, BodyPart::right_arm, BodyPart::left_hand, BodyPart::right_hand};
  const PartMask left{BodyPart::left_arm, BodyPart::left_hand};
  const PartMask right{BodyPart::right_arm, BodyPart::right_hand};
  for (const Row& r : {Row{"pointing", right}, Row{"hands_up", arms}, Row{"raise_left_hand", left},
                       Row{"raise_right_hand", right}, Row{"head_turn", PartMask{BodyPart::head}},
                       Row{"walking", PartMask{BodyPart::left_leg, BodyPart::right_leg}},
                       Row{"folding_arms", arms}, Row{"left_hand_to_waist", left},
                       Row{"right_hand_to_waist", right}, Row{"look_around", PartMask{BodyPart::head}}}) {
    const auto id = m->find(r.name);
    ASSERT_TRUE(id.has_value()) << r.name;
    EXPECT_EQ(m->action(*id).parts, r.parts) << r.name;
  }
  EXPECT_EQ(m->actions().size(), 10u);
  const auto look = m->action(*m->find("look_around"));
  EXPECT_FALSE(look.symbol_trigger.has_value());
  ASSERT_TRUE(look.spontaneous.has_value());
  EXPECT_EQ(look.spontaneous->importance, 5);
  EXPECT_TRUE(m->action(*m->find("folding_arms")).symbol_trigger.has_value());
  EXPECT_TRUE(m->action(*m->find("folding_arms")).spontaneous.has_value());
  EXPECT_EQ(m->action(*m->find("walking")).durations.hold, 0);
  EXPECT_EQ(m->mental_parameters().size(), 3u);
  EXPECT_EQ(m->idle_ticks(), 60);
}

TEST(BehaviorModel, ActionForPicksByLabelAndSide) {
  auto m = rhp::behavior::load_behavior_model(default_path());
  ASSERT_TRUE(m) << m.error().message;
  using rhp::symbol::Label;
  auto sym = [](Label l, std::int16_t p0 = 0) {
    rhp::symbol::Symbol s;
    s.label = l;
    s.param[0] = p0;
    return s;
  };
  EXPECT_EQ(m->action_for(sym(Label::pointing, 3)), m->find("pointing"));
  EXPECT_EQ(m->action_for(sym(Label::raise_hand, 0)), m->find("raise_left_hand"));
  EXPECT_EQ(m->action_for(sym(Label::raise_hand, 1)), m->find("raise_right_hand"));
  EXPECT_EQ(m->action_for(sym(Label::hand_to_waist, 0)), m->find("left_hand_to_waist"));
  EXPECT_EQ(m->action_for(sym(Label::hand_to_waist, 1)), m->find("right_hand_to_waist"));
  EXPECT_EQ(m->action_for(sym(Label::raise_hand, 2)), std::nullopt);  // not a side
  EXPECT_EQ(m->action_for(sym(Label::walking)), m->find("walking"));
  EXPECT_EQ(m->action_for(sym(Label::say)), std::nullopt);  // no action answers say
  EXPECT_EQ(m->find("tail"), std::nullopt);
}

TEST(BehaviorModel, SidelessTriggerAnswersBothSides) {
  auto m = load_text(
      doc(action("raise", R"(["right_arm"])",
                 R"("importance":1,"trigger":{"symbol":"raise_hand"},"ticks":{"outward":9,"homeward":9})")));
  ASSERT_TRUE(m) << m.error().message;
  rhp::symbol::Symbol s;
  s.label = rhp::symbol::Label::raise_hand;
  s.param[0] = 0;
  EXPECT_EQ(m->action_for(s), rhp::behavior::ActionId{0});
  s.param[0] = 1;
  EXPECT_EQ(m->action_for(s), rhp::behavior::ActionId{0});
}

TEST(BehaviorModel, ChecksumIsOfTheModelNotTheFile) {
  const std::string text = doc(kPointing);
  auto a = rhp::behavior::parse_behavior_model(text, "a.json");
  auto b = rhp::behavior::parse_behavior_model(text, "elsewhere/b.json");
  ASSERT_TRUE(a && b);
  auto ma = rhp::behavior::build(*a);
  auto mb = rhp::behavior::build(*b);
  ASSERT_TRUE(ma && mb);
  EXPECT_EQ(ma->checksum(), mb->checksum());
  EXPECT_NE(ma->checksum(), 0u);
  // Whitespace and key order do not matter; a changed tick count does.
  auto reordered = load_text(doc(
      R"({ "ticks":{"homeward":9,"outward":9,"hold":0}, "trigger":{"symbol":"pointing"}, "importance":100, "parts":["right_arm","right_hand"], "name":"pointing" })"));
  ASSERT_TRUE(reordered) << reordered.error().message;
  EXPECT_EQ(reordered->checksum(), ma->checksum());
  auto changed = load_text(doc(
      R"({"name":"pointing","parts":["right_arm","right_hand"],"importance":100,"trigger":{"symbol":"pointing"},"ticks":{"outward":10,"hold":0,"homeward":9}})"));
  ASSERT_TRUE(changed);
  EXPECT_NE(changed->checksum(), ma->checksum());
}

TEST(BehaviorModel, MissingFileIsRefusedWithItsPath) {
  auto m = rhp::behavior::load_behavior_model("/nonexistent/behavior.json");
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message,
            "/nonexistent/behavior.json: cannot open the file (does it exist and is it readable?)");
}

struct BadCase {
  const char* what;
  std::string text;
  std::string message;
};

std::string many_actions(int n) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ",";
    out += action("a" + std::to_string(i), R"(["head"])",
                  R"("spontaneous":{"importance":1,"weight":1,"hold":5},"ticks":{"outward":1,"homeward":1})");
  }
  return out;
}

std::string many_mental(int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i)
    out += (i > 0 ? "," : "") + std::string(R"({"name":"m)") + std::to_string(i) + R"(","initial":0})";
  return out + "]";
}

const std::string kTicks = R"("ticks":{"outward":9,"homeward":9})";

std::vector<BadCase> bad_cases() {
  const std::string sym = R"("importance":100,"trigger":{"symbol":"pointing"},)";
  return {
      {"format", doc(kPointing, kMental, "{}", R"("format":"rhp.motion","version":1)"),
       "t.json: /format: unknown format \"rhp.motion\" (expected \"rhp.behavior\")"},
      {"version", doc(kPointing, kMental, "{}", R"("format":"rhp.behavior","version":2)"),
       "t.json: /version: unsupported version 2 (this build reads version 1)"},
      {"missing format", R"({"version":1,"actions":[]})", "t.json: /: missing \"format\""},
      {"not an object", "[1,2]", "t.json: /: must be an object"},
      {"duplicate name", doc(std::string(kPointing) + "," + kPointing),
       "t.json: /actions/1/name: duplicate action name \"pointing\" (also /actions/0)"},
      {"empty name", doc(action("", R"(["head"])", sym + kTicks)), "t.json: /actions/0/name: empty name"},
      {"unknown part", doc(action("a", R"(["head","tail"])", sym + kTicks)),
       "t.json: /actions/0/parts/1: unknown body part \"tail\" (head, torso, left_arm, right_arm, left_hand, "
       "right_hand, left_leg, right_leg)"},
      {"duplicate part", doc(action("a", R"(["head","head"])", sym + kTicks)),
       "t.json: /actions/0/parts/1: duplicate body part \"head\""},
      {"no parts", doc(action("a", "[]", sym + kTicks)),
       "t.json: /actions/0/parts: no body parts: an action must move something"},
      {"part not a string", doc(action("a", "[3]", sym + kTicks)),
       "t.json: /actions/0/parts/0: must be a string"},
      {"unknown label",
       doc(action("a", R"(["head"])", R"("importance":1,"trigger":{"symbol":"juggling"},)" + kTicks)),
       "t.json: /actions/0/trigger/symbol: unknown symbol label \"juggling\""},
      {"side on pointing",
       doc(action("a", R"(["head"])",
                  R"("importance":1,"trigger":{"symbol":"pointing","side":"left"},)" + kTicks)),
       "t.json: /actions/0/trigger/side: only raise_hand and hand_to_waist take a side, not pointing"},
      {"unknown side",
       doc(action("a", R"(["head"])",
                  R"("importance":1,"trigger":{"symbol":"raise_hand","side":"up"},)" + kTicks)),
       "t.json: /actions/0/trigger/side: unknown side \"up\" (left or right)"},
      {"outward 0", doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":0,"homeward":9})")),
       "t.json: /actions/0/ticks/outward: 0 is outside 1..1800"},
      {"homeward too long", doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":9,"homeward":1801})")),
       "t.json: /actions/0/ticks/homeward: 1801 is outside 1..1800"},
      {"hold too long",
       doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":9,"hold":1801,"homeward":9})")),
       "t.json: /actions/0/ticks/hold: 1801 is outside 0..1800 (0 = until the symbol is released)"},
      {"negative hold",
       doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":9,"hold":-1,"homeward":9})")),
       "t.json: /actions/0/ticks/hold: -1 is outside 0..1800 (0 = until the symbol is released)"},
      {"huge integer",
       doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":18446744073709551615,"homeward":9})")),
       "t.json: /actions/0/ticks/outward: 9223372036854775807 is outside 1..1800"},
      {"spontaneous hold 0",
       doc(action("a", R"(["head"])", R"("spontaneous":{"importance":1,"weight":1,"hold":0},)" + kTicks)),
       "t.json: /actions/0/spontaneous/hold: 0 is outside 1..1800 (a spontaneous action must end by itself)"},
      {"spontaneous-only with ticks.hold",
       doc(action(
           "a", R"(["head"])",
           R"("spontaneous":{"importance":1,"weight":1,"hold":5},"ticks":{"outward":9,"hold":3,"homeward":9})")),
       "t.json: /actions/0/ticks/hold: a spontaneous-only action holds for spontaneous.hold; remove "
       "ticks.hold"},
      {"spontaneous not below symbol",
       doc(std::string(kPointing) + "," +
           action("a", R"(["head"])", R"("spontaneous":{"importance":100,"weight":1,"hold":5},)" + kTicks)),
       "t.json: /actions/1/spontaneous/importance: 100 must be below every symbol importance (the lowest is "
       "100, "
       "at /actions/0)"},
      {"unknown mental",
       doc(action(
           "a", R"(["head"])",
           R"("spontaneous":{"importance":1,"weight":1,"mental":{"happiness":1},"hold":5},)" + kTicks)),
       "t.json: /actions/0/spontaneous/mental/happiness: unknown mental parameter \"happiness\""},
      {"mental not a number",
       doc(action(
           "a", R"(["head"])",
           R"("spontaneous":{"importance":1,"weight":1,"mental":{"boredom":"x"},"hold":5},)" + kTicks)),
       "t.json: /actions/0/spontaneous/mental/boredom: must be a number"},
      {"weight out of fixed range",
       doc(action("a", R"(["head"])", R"("spontaneous":{"importance":1,"weight":1e9,"hold":5},)" + kTicks)),
       "t.json: /actions/0/spontaneous/weight: is outside -32768..32767"},
      {"neither trigger nor spontaneous", doc(action("a", R"(["head"])", kTicks)),
       "t.json: /actions/0: neither a trigger nor a spontaneous block: nothing would ever plan it"},
      {"importance on spontaneous-only",
       doc(action("a", R"(["head"])",
                  R"("importance":3,"spontaneous":{"importance":1,"weight":1,"hold":5},)" + kTicks)),
       "t.json: /actions/0/importance: a spontaneous-only action has no symbol importance; set "
       "spontaneous.importance instead"},
      {"too many actions", doc(many_actions(65)), "t.json: /actions: 65 actions, over the limit of 64"},
      {"too many mental parameters", doc(kPointing, many_mental(9)),
       "t.json: /mental_parameters: 9 mental parameters, over the limit of 8"},
      {"duplicate mental parameter", doc(kPointing, R"([{"name":"a","initial":0},{"name":"a","initial":1}])"),
       "t.json: /mental_parameters/1/name: duplicate mental parameter \"a\" (also /mental_parameters/0)"},
      {"empty mental name", doc(kPointing, R"([{"name":"","initial":0}])"),
       "t.json: /mental_parameters/0/name: empty name"},
      {"same label twice",
       doc(std::string(kPointing) + "," +
           action("b", R"(["left_arm"])", R"("importance":100,"trigger":{"symbol":"pointing"},)" + kTicks)),
       "t.json: /actions/1/trigger: pointing is already answered by \"pointing\" (/actions/0)"},
      {"same label and side twice",
       doc(action("l", R"(["left_arm"])",
                  R"("importance":1,"trigger":{"symbol":"raise_hand","side":"left"},)" + kTicks) +
           "," +
           action("l2", R"(["left_hand"])",
                  R"("importance":1,"trigger":{"symbol":"raise_hand","side":"left"},)" + kTicks)),
       "t.json: /actions/1/trigger: raise_hand left is already answered by \"l\" (/actions/0)"},
      {"sideless after sided",
       doc(action("l", R"(["left_arm"])",
                  R"("importance":1,"trigger":{"symbol":"raise_hand","side":"left"},)" + kTicks) +
           "," +
           action("any", R"(["left_hand"])",
                  R"("importance":1,"trigger":{"symbol":"raise_hand"},)" + kTicks)),
       "t.json: /actions/1/trigger: raise_hand is already answered by \"l\" (/actions/0)"},
      {"chance above 1", doc(kPointing, kMental, R"({"idle_ticks":60,"chance_per_tick":1.5})"),
       "t.json: /spontaneous/chance_per_tick: 1.5 is outside 0..1"},
      {"chance below 0", doc(kPointing, kMental, R"({"idle_ticks":60,"chance_per_tick":-0.25})"),
       "t.json: /spontaneous/chance_per_tick: -0.25 is outside 0..1"},
      {"idle ticks negative", doc(kPointing, kMental, R"({"idle_ticks":-1,"chance_per_tick":0.5})"),
       "t.json: /spontaneous/idle_ticks: -1 is outside 0..18000"},
      {"ticks not an integer",
       doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":"9","homeward":9})")),
       "t.json: /actions/0/ticks/outward: must be an integer"},
      {"fractional ticks", doc(action("a", R"(["head"])", sym + R"("ticks":{"outward":9.5,"homeward":9})")),
       "t.json: /actions/0/ticks/outward: must be an integer"},
      {"missing ticks", doc(action("a", R"(["head"])", R"("importance":1,"trigger":{"symbol":"pointing"})")),
       "t.json: /actions/0: missing \"ticks\""},
      {"misspelt key",
       doc(action("a", R"(["head"])", R"("improtance":1,"trigger":{"symbol":"pointing"},)" + kTicks)),
       "t.json: /actions/0/improtance: unknown key"},
      {"no actions", doc(""), "t.json: /actions: no actions: the avatar could never move"},
      {"deep nesting", doc(kPointing, std::string(40, '[') + std::string(40, ']')),
       "t.json: nested deeper than 16 levels"},
  };
}

TEST(BehaviorModel, BadModelsNameFileAndLocation) {
  for (const BadCase& c : bad_cases()) {
    EXPECT_EQ(error_of(c.text), c.message) << c.what << "\n" << c.text;
  }
}

TEST(BehaviorModel, SyntaxErrorNamesFileAndLineAndColumn) {
  EXPECT_THAT(error_of("{\n  \"format\": rhp\n}"), StartsWith("t.json: parse error at line 2, column 13:"));
  EXPECT_THAT(error_of(""), StartsWith("t.json: parse error at line 1, column 1:"));
}

TEST(BehaviorModel, BuildChecksARawModelMadeInCode) {
  rhp::behavior::RawBehaviorModel raw;
  raw.source = "code";
  raw.version = 1;
  rhp::behavior::RawBehaviorModel::RawAction a;
  a.name = "wave";
  a.parts = {"right_arm"};
  a.importance = 1;
  a.trigger_symbol = "raise_hand";
  a.trigger_side = "right";
  a.outward = 3;
  a.homeward = 3;
  raw.actions.push_back(a);
  EXPECT_TRUE(rhp::behavior::build(raw));
  // where is empty for a raw model made in code: messages still give a location.
  raw.actions[0].outward = 0;
  auto m = rhp::behavior::build(raw);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "code: /actions/0/ticks/outward: 0 is outside 1..1800");
  raw.actions[0].outward = 3;
  raw.actions[0].spontaneous = true;
  raw.actions[0].spontaneous_hold = 4;
  raw.actions[0].spontaneous_mental = {{"x", rhp::Fixed::from_int(1)}};
  m = rhp::behavior::build(raw);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "code: /actions/0/spontaneous/mental/x: unknown mental parameter \"x\"");
  raw.mental_parameters = {{"x", rhp::Fixed()}};
  raw.actions[0].spontaneous_mental = {{"x", rhp::Fixed::from_int(1)}, {"x", rhp::Fixed::from_int(2)}};
  m = rhp::behavior::build(raw);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "code: /actions/0/spontaneous/mental/x: duplicate mental parameter \"x\"");
  raw.version = 0;
  m = rhp::behavior::build(raw);
  ASSERT_FALSE(m);
  EXPECT_EQ(m.error().message, "code: /version: unsupported version 0 (this build reads version 1)");
}

}  // namespace
