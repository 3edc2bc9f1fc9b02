#include "rhp/symbol/transfer_rules.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using rhp::body::BodyPart;
using rhp::body::PartMask;
using rhp::symbol::Label;
using rhp::symbol::Parameter;
using rhp::symbol::Side;
using rhp::symbol::Situation;
using rhp::symbol::Symbol;
using rhp::symbol::TargetForm;
using rhp::symbol::TransferRules;
using ::testing::HasSubstr;
using ::testing::StartsWith;

const std::string kDefaultFile = std::string(RHP_SOURCE_DIR) + "/assets/transfer_rules/default.json";

rhp::Expected<TransferRules> from_text(std::string_view text, std::string_view source = "test.json") {
  auto raw = rhp::symbol::parse_transfer_rules(text, source);
  if (!raw) return raw.error();
  return rhp::symbol::build(*raw);
}

TransferRules must(rhp::Expected<TransferRules> rules) {
  if (!rules) ADD_FAILURE() << rules.error().message;
  return std::move(rules).value();
}

std::string message_of(std::string_view text) {
  auto rules = from_text(text, "bad.json");
  return rules ? std::string("(no error)") : rules.error().message;
}

Symbol untargeted(Label l) {
  Symbol s;
  s.label = l;
  return s;
}

// Every label and form, with non-zero parameters so zeroing shows.
std::vector<Symbol> one_of_each() {
  return {
      Symbol::pointing_at(3),       Symbol::pointing_toward(12, -3, 120), untargeted(Label::pointing),
      Symbol::hands_up(),           Symbol::raise_hand(Side::right),      Symbol::head_turn_to(2),
      Symbol::head_turn_by(30, -5), untargeted(Label::head_turn),         Symbol::walking(120, -40, 30, 5),
      Symbol::folding_arms(),       Symbol::hand_to_waist(Side::left),    Symbol::say(7)};
}

TEST(Parameter, NamesAndLabelsMatchTheTable) {
  const std::vector<std::string> names = {"participant", "direction", "yaw", "pitch", "position", "velocity"};
  for (int i = 0; i < rhp::symbol::kParameterCount; ++i) {
    EXPECT_EQ(rhp::symbol::parameter_name(static_cast<Parameter>(i)), names[i]);
    EXPECT_EQ(rhp::symbol::parameter_from_name(names[i]), static_cast<Parameter>(i));
  }
  EXPECT_FALSE(rhp::symbol::parameter_from_name("speed").has_value());
  int pairs = 0;
  for (int l = 0; l < rhp::symbol::kLabelCount; ++l) {
    for (int p = 0; p < rhp::symbol::kParameterCount; ++p) {
      pairs += rhp::symbol::has_parameter(static_cast<Label>(l), static_cast<Parameter>(p)) ? 1 : 0;
    }
  }
  EXPECT_EQ(pairs, 7);  // pointing 2, head_turn 3, walking 2
  EXPECT_TRUE(rhp::symbol::has_parameter(Label::head_turn, Parameter::yaw));
  EXPECT_FALSE(rhp::symbol::has_parameter(Label::pointing, Parameter::yaw));
  EXPECT_FALSE(rhp::symbol::has_parameter(Label::raise_hand, Parameter::participant));
}

TEST(TransferRules, DefaultFileHasTheThreeSituations) {
  const TransferRules rules = must(rhp::symbol::load_transfer_rules(kDefaultFile));
  EXPECT_EQ(rules.source(), kDefaultFile);
  ASSERT_EQ(rules.situations().size(), 3u);
  // Sorted by name, not in file order.
  EXPECT_EQ(rules.situations()[0].name(), "dance_lesson");
  EXPECT_EQ(rules.situations()[1].name(), "seated");
  EXPECT_EQ(rules.situations()[2].name(), "standing");
  EXPECT_EQ(rules.situation("nope"), nullptr);
  EXPECT_EQ(rules.situation(""), nullptr);

  const Situation* seated = rules.situation("seated");
  ASSERT_NE(seated, nullptr);
  EXPECT_FALSE(seated->sends(Label::walking));
  EXPECT_TRUE(seated->raw_parts().empty());
  EXPECT_EQ(seated->raw_rate_divisor(), 1);

  const Situation* standing = rules.situation("standing");
  ASSERT_NE(standing, nullptr);
  for (int l = 0; l < rhp::symbol::kLabelCount; ++l) {
    const auto label = static_cast<Label>(l);
    EXPECT_TRUE(standing->sends(label)) << l;
    for (int p = 0; p < rhp::symbol::kParameterCount; ++p) {
      const auto param = static_cast<Parameter>(p);
      EXPECT_EQ(standing->sends(label, param), rhp::symbol::has_parameter(label, param)) << l << "/" << p;
    }
  }
  EXPECT_TRUE(standing->raw_parts().empty());

  const Situation* dance = rules.situation("dance_lesson");
  ASSERT_NE(dance, nullptr);
  EXPECT_EQ(dance->raw_parts(), (PartMask{BodyPart::left_leg, BodyPart::right_leg}));
  EXPECT_EQ(dance->raw_rate_divisor(), 1);
  EXPECT_TRUE(dance->sends(Label::walking, Parameter::position));
  EXPECT_FALSE(dance->sends(Label::walking, Parameter::velocity));
}

TEST(TransferRules, ApplyUnderTheDefaultSituations) {
  const TransferRules rules = must(rhp::symbol::load_transfer_rules(kDefaultFile));
  const Situation& seated = *rules.situation("seated");
  const Situation& standing = *rules.situation("standing");
  const Situation& dance = *rules.situation("dance_lesson");

  EXPECT_EQ(rhp::symbol::apply(seated, Symbol::walking(120, -40, 30, 5)), std::nullopt);
  EXPECT_EQ(rhp::symbol::apply(seated, Symbol::walking(120, -40, 30, 5).released()), std::nullopt);
  EXPECT_EQ(rhp::symbol::apply(standing, Symbol::walking(120, -40, 30, 5)), Symbol::walking(120, -40, 30, 5));
  EXPECT_EQ(rhp::symbol::apply(dance, Symbol::walking(120, -40, 30, 5)), Symbol::walking(120, -40, 0, 0));
  for (const Symbol& s : one_of_each()) {
    if (s.label == Label::walking) continue;
    for (const Situation* situation : {&seated, &standing, &dance}) {
      EXPECT_EQ(rhp::symbol::apply(*situation, s), s)
          << situation->name() << " " << rhp::symbol::to_string(s);
      EXPECT_EQ(rhp::symbol::apply(*situation, s.released()), s.released()) << situation->name();
    }
  }
}

TEST(TransferRules, ApplyZeroesWithheldParameters) {
  const TransferRules rules = must(from_text(R"({"version": 1, "situations": [
      {"name": "some", "symbols": {"pointing": ["participant"], "head_turn": ["yaw"], "walking": ["velocity"],
                                   "raise_hand": [], "say": []}},
      {"name": "none", "symbols": {"pointing": [], "head_turn": [], "walking": []}},
      {"name": "pitch", "symbols": {"pointing": ["direction"], "head_turn": ["pitch", "participant"]}}]})"));
  const Situation& some = *rules.situation("some");
  const Situation& none = *rules.situation("none");
  const Situation& pitch = *rules.situation("pitch");
  struct Case {
    const Situation* situation;
    Symbol in;
    std::optional<Symbol> out;
  };
  const std::vector<Case> cases = {
      {&some, Symbol::pointing_at(3), Symbol::pointing_at(3)},
      {&some, Symbol::pointing_toward(12, -3, 120), untargeted(Label::pointing)},
      {&some, untargeted(Label::pointing), untargeted(Label::pointing)},
      {&some, Symbol::head_turn_by(30, -5), Symbol::head_turn_by(30, 0)},
      {&some, Symbol::head_turn_to(2), untargeted(Label::head_turn)},
      {&some, Symbol::walking(120, -40, 30, 5), Symbol::walking(0, 0, 30, 5)},
      {&some, Symbol::raise_hand(Side::right), Symbol::raise_hand(Side::right)},  // side always travels
      {&some, Symbol::say(7), Symbol::say(7)},                                    // so does the token
      {&some, Symbol::hands_up(), std::nullopt},
      {&some, Symbol::folding_arms().released(), std::nullopt},
      {&none, Symbol::pointing_at(3), untargeted(Label::pointing)},
      {&none, Symbol::pointing_toward(12, -3, 120).released(), untargeted(Label::pointing).released()},
      {&none, Symbol::head_turn_by(30, -5), untargeted(Label::head_turn)},
      {&none, Symbol::walking(120, -40, 30, 5), Symbol::walking(0, 0, 0, 0)},
      {&none, Symbol::say(7), std::nullopt},
      {&pitch, Symbol::pointing_at(3), untargeted(Label::pointing)},
      {&pitch, Symbol::pointing_toward(12, -3, 120), Symbol::pointing_toward(12, -3, 120)},
      {&pitch, Symbol::head_turn_by(30, -5), Symbol::head_turn_by(0, -5)},
      {&pitch, Symbol::head_turn_to(2), Symbol::head_turn_to(2)},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.situation->name() + " " + rhp::symbol::to_string(c.in));
    EXPECT_EQ(rhp::symbol::apply(*c.situation, c.in), c.out);
  }
  // Whatever is withheld, a valid symbol stays valid (the codec asserts on invalid ones).
  for (const Situation& situation : rules.situations()) {
    for (const Symbol& s : one_of_each()) {
      if (auto out = rhp::symbol::apply(situation, s)) {
        EXPECT_TRUE(rhp::symbol::validate(*out).ok()) << situation.name() << " " << rhp::symbol::to_string(s);
      }
    }
  }
}

TEST(TransferRules, ChecksumDependsOnMeaningOnly) {
  const TransferRules a = must(from_text(R"({"version": 1, "situations": [
      {"name": "b", "symbols": {"walking": ["position", "velocity"], "hands_up": []}},
      {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["head"], "rate_divisor": 3}}]})"));
  // Other order of situations, labels and parameters, descriptions, whitespace.
  const TransferRules same = must(from_text(R"({"description": "x", "situations": [
      {"name": "a", "raw": {"rate_divisor": 3, "parts": ["head"]}, "symbols": {"say": []}},
      {"symbols": {"hands_up": [], "walking": ["velocity", "position"]}, "name": "b", "description": "y"}],
      "version": 1})"));
  EXPECT_EQ(a.checksum(), same.checksum());
  EXPECT_NE(a.checksum(), 0u);

  const std::vector<std::string> different = {
      R"({"version": 1, "situations": [{"name": "b", "symbols": {"walking": ["position"], "hands_up": []}},
          {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["head"], "rate_divisor": 3}}]})",
      R"({"version": 1, "situations": [{"name": "b", "symbols": {"walking": ["position", "velocity"]}},
          {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["head"], "rate_divisor": 3}}]})",
      R"({"version": 1, "situations": [{"name": "b", "symbols": {"walking": ["position", "velocity"], "hands_up": []}},
          {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["head"], "rate_divisor": 2}}]})",
      R"({"version": 1, "situations": [{"name": "b", "symbols": {"walking": ["position", "velocity"], "hands_up": []}},
          {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["torso"], "rate_divisor": 3}}]})",
      R"({"version": 1, "situations": [{"name": "c", "symbols": {"walking": ["position", "velocity"], "hands_up": []}},
          {"name": "a", "symbols": {"say": []}, "raw": {"parts": ["head"], "rate_divisor": 3}}]})",
  };
  for (const auto& text : different) EXPECT_NE(must(from_text(text)).checksum(), a.checksum()) << text;
}

TEST(TransferRules, CanonicalBytesAreExact) {
  const TransferRules rules = must(from_text(
      R"({"version": 1, "situations": [{"name": "ab", "symbols": {"head_turn": ["yaw", "pitch"], "hands_up": []},
          "raw": {"parts": ["left_leg"], "rate_divisor": 2}}]})"));
  std::vector<std::uint8_t> bytes;
  rhp::BinaryWriter w(bytes);
  rules.write_canonical(w);
  const std::vector<std::uint8_t> expected = {
      0x01, 0x01, 0x02, 'a',  'b',  0x00, 0x00,                    // pointing
      0x01, 0x00,                                                  // hands_up
      0x00, 0x00,                                                  // raise_hand
      0x01, 0x0c,                                                  // head_turn: yaw (bit 2) | pitch (bit 3)
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x40, 0x00,  // raw parts: left_leg (bit 6)
      0x02,                                                        // rate divisor
  };
  EXPECT_EQ(bytes, expected);
  EXPECT_EQ(rules.checksum(), rhp::checksum(bytes));
}

TEST(TransferRules, ToJsonIsCanonicalAndParsesBack) {
  const TransferRules rules = must(from_text(R"({"version": 1, "situations": [
      {"name": "z", "symbols": {"walking": ["velocity", "position"], "hands_up": []}},
      {"name": "a", "symbols": {}, "raw": {"parts": ["right_leg", "head"], "rate_divisor": 4}}]})"));
  const std::string text = rhp::symbol::to_json(rules);
  EXPECT_EQ(text, R"({
  "situations": [
    {
      "name": "a",
      "raw": {
        "parts": [
          "head",
          "right_leg"
        ],
        "rate_divisor": 4
      },
      "symbols": {}
    },
    {
      "name": "z",
      "symbols": {
        "hands_up": [],
        "walking": [
          "position",
          "velocity"
        ]
      }
    }
  ],
  "version": 1
}
)");
  const TransferRules back = must(from_text(text));
  EXPECT_EQ(back.checksum(), rules.checksum());
  EXPECT_EQ(rhp::symbol::to_json(back), text);

  const TransferRules defaults = must(rhp::symbol::load_transfer_rules(kDefaultFile));
  EXPECT_EQ(must(from_text(rhp::symbol::to_json(defaults))).checksum(), defaults.checksum());
}

struct BadCase {
  const char* name;
  std::string text;
  std::string message;  // the whole message
};

std::string situation_with(const std::string& body) {
  return R"({"version": 1, "situations": [)" + body + "]}";
}

TEST(TransferRules, RefusesBadFilesNamingFileAndLocation) {
  const std::string ok = R"({"name": "seated", "symbols": {}})";
  std::string many = R"({"version": 1, "situations": [)";
  for (int i = 0; i < 33; ++i)
    many += std::string(i ? "," : "") + R"({"name": "s)" + std::to_string(i) + R"(", "symbols": {}})";
  many += "]}";
  const std::vector<BadCase> cases = {
      {"syntax", R"({"version": 1,)",
       "bad.json: invalid JSON: parse error at line 1, column 15: syntax error while parsing object key - "
       "unexpected end of input; expected string literal"},
      {"root array", "[]", "bad.json: (root): must be an object"},
      {"unknown top key", R"({"version": 1, "situations": [], "situation": []})",
       "bad.json: (root): unknown key \"situation\""},
      {"missing version", R"({"situations": []})", "bad.json: (root): missing \"version\""},
      {"missing situations", R"({"version": 1})", "bad.json: (root): missing \"situations\""},
      {"version string", R"({"version": "1", "situations": []})", "bad.json: /version: must be an integer"},
      {"version float", R"({"version": 1.0, "situations": []})", "bad.json: /version: must be an integer"},
      {"version 2", R"({"version": 2, "situations": []})",
       "bad.json: /version: unsupported version 2 (this build reads version 1)"},
      {"description number", R"({"version": 1, "situations": [], "description": 3})",
       "bad.json: /description: must be a string"},
      {"situations object", R"({"version": 1, "situations": {}})", "bad.json: /situations: must be an array"},
      {"too many situations", many, "bad.json: /situations: 33 situations, the limit is 32"},
      {"situation string", situation_with(R"("seated")"), "bad.json: /situations/0: must be an object"},
      {"missing name", situation_with(R"({"symbols": {}})"), "bad.json: /situations/0: missing \"name\""},
      {"missing symbols", situation_with(ok + R"(, {"name": "x"})"),
       "bad.json: /situations/1: missing \"symbols\""},
      {"unknown situation key", situation_with(R"({"name": "x", "symbols": {}, "speed": 1})"),
       "bad.json: /situations/0: unknown key \"speed\""},
      {"name number", situation_with(R"({"name": 3, "symbols": {}})"),
       "bad.json: /situations/0/name: must be a string"},
      {"name capitals", situation_with(R"({"name": "Seated", "symbols": {}})"),
       "bad.json: /situations/0/name: situation name \"Seated\" must be 1..32 characters of a-z, 0-9 and _"},
      {"name empty", situation_with(R"({"name": "", "symbols": {}})"),
       "bad.json: /situations/0/name: situation name \"\" must be 1..32 characters of a-z, 0-9 and _"},
      {"name too long", situation_with(R"({"name": "abcdefghijklmnopqrstuvwxyz0123456", "symbols": {}})"),
       "bad.json: /situations/0/name: situation name \"abcdefghijklmnopqrstuvwxyz0123456\" must be 1..32 "
       "characters of a-z, 0-9 and _"},
      {"duplicate situation", situation_with(ok + "," + R"({"name": "x", "symbols": {}},)" + ok),
       "bad.json: /situations/2/name: duplicate situation \"seated\" (first at /situations/0)"},
      {"symbols array", situation_with(R"({"name": "x", "symbols": []})"),
       "bad.json: /situations/0/symbols: must be an object (symbol label -> parameters sent)"},
      {"unknown label", situation_with(R"({"name": "x", "symbols": {"jumping": []}})"),
       "bad.json: /situations/0/symbols: unknown symbol label \"jumping\""},
      {"parameters string", situation_with(R"({"name": "x", "symbols": {"walking": "position"}})"),
       "bad.json: /situations/0/symbols/walking: must be an array of strings"},
      {"parameter number", situation_with(R"({"name": "x", "symbols": {"walking": ["position", 2]}})"),
       "bad.json: /situations/0/symbols/walking/1: must be a string"},
      {"unknown parameter", situation_with(ok + R"(, {"name": "x", "symbols": {"walking": ["speed"]}})"),
       "bad.json: /situations/1/symbols/walking/0: unknown parameter \"speed\" for walking (walking has: "
       "position, "
       "velocity)"},
      {"parameter of another label", situation_with(R"({"name": "x", "symbols": {"hands_up": ["yaw"]}})"),
       "bad.json: /situations/0/symbols/hands_up/0: unknown parameter \"yaw\" for hands_up (hands_up has: "
       "none)"},
      {"side is not withholdable", situation_with(R"({"name": "x", "symbols": {"raise_hand": ["side"]}})"),
       "bad.json: /situations/0/symbols/raise_hand/0: unknown parameter \"side\" for raise_hand (raise_hand "
       "has: "
       "none)"},
      {"duplicate parameter", situation_with(R"({"name": "x", "symbols": {"head_turn": ["yaw", "yaw"]}})"),
       "bad.json: /situations/0/symbols/head_turn/1: parameter \"yaw\" listed twice"},
      {"duplicate label",
       situation_with(R"({"name": "x", "symbols": {"walking": [], "say": [], "walking": []}})"),
       "bad.json: /situations/0/symbols: duplicate key \"walking\""},
      {"duplicate top key", R"({"version": 1, "version": 1, "situations": []})",
       "bad.json: (root): duplicate key \"version\""},
      {"duplicate key escaped", R"({"version": 1, "situations": [], "a/b~": {"k": 1, "k": 2}})",
       "bad.json: /a~1b~0: duplicate key \"k\""},
      {"raw not object", situation_with(R"({"name": "x", "symbols": {}, "raw": ["head"]})"),
       "bad.json: /situations/0/raw: must be an object"},
      {"raw unknown key",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate": 2}})"),
       "bad.json: /situations/0/raw: unknown key \"rate\""},
      {"raw missing parts", situation_with(R"({"name": "x", "symbols": {}, "raw": {"rate_divisor": 2}})"),
       "bad.json: /situations/0/raw: missing \"parts\""},
      {"raw parts empty", situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": []}})"),
       "bad.json: /situations/0/raw/parts: is empty; leave out \"raw\" when no part travels raw"},
      {"unknown part", situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head", "tail"]}})"),
       "bad.json: /situations/0/raw/parts/1: unknown body part \"tail\" (body parts: head, torso, left_arm, "
       "right_arm, left_hand, right_hand, left_leg, right_leg)"},
      {"duplicate part",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["left_leg", "left_leg"]}})"),
       "bad.json: /situations/0/raw/parts/1: body part \"left_leg\" listed twice"},
      {"divisor 0",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate_divisor": 0}})"),
       "bad.json: /situations/0/raw/rate_divisor: 0 is outside 1..60"},
      {"divisor 61",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate_divisor": 61}})"),
       "bad.json: /situations/0/raw/rate_divisor: 61 is outside 1..60"},
      {"divisor -1",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate_divisor": -1}})"),
       "bad.json: /situations/0/raw/rate_divisor: -1 is outside 1..60"},
      {"divisor huge",
       situation_with(
           R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate_divisor": 18446744073709551615}})"),
       "bad.json: /situations/0/raw/rate_divisor: 9223372036854775807 is outside 1..60"},
      {"divisor fraction",
       situation_with(R"({"name": "x", "symbols": {}, "raw": {"parts": ["head"], "rate_divisor": 1.5}})"),
       "bad.json: /situations/0/raw/rate_divisor: must be an integer"},
      {"velocity with raw leg",
       situation_with(
           R"({"name": "x", "symbols": {"walking": ["position", "velocity"]}, "raw": {"parts": ["right_leg"]}})"),
       "bad.json: /situations/0/symbols/walking/1: walking \"velocity\" synthesises right_leg, which this "
       "situation "
       "sends raw; withhold it or send those parts as symbols"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    EXPECT_EQ(message_of(c.text), c.message);
  }
}

TEST(TransferRules, BuildNamesLocationsOfHandMadeRawRules) {
  rhp::symbol::RawTransferRules raw;
  raw.source = "made in code";
  raw.version = 1;
  raw.situations.push_back({"", "ok", {{"walking", {"position"}}}, {}, 1});
  raw.situations.push_back({"", "bad", {{"walking", {"position"}}, {"walking", {}}}, {}, 1});
  auto rules = rhp::symbol::build(raw);
  ASSERT_FALSE(rules.ok());
  EXPECT_EQ(rules.error().message,
            "made in code: /situations/1/symbols: symbol label \"walking\" listed twice");

  raw.situations.pop_back();
  raw.situations.push_back({"", "bad", {{"hands_up", {"\xff"}}}, {}, 1});
  rules = rhp::symbol::build(raw);
  ASSERT_FALSE(rules.ok());
  EXPECT_THAT(rules.error().message,
              StartsWith("made in code: /situations/1/symbols/hands_up/0: unknown parameter"));

  raw.situations.pop_back();
  raw.situations[0].raw_rate_divisor = 7;  // without raw parts it is canonicalised away
  rules = rhp::symbol::build(raw);
  ASSERT_TRUE(rules.ok()) << rules.error().message;
  EXPECT_EQ(rules->situation("ok")->raw_rate_divisor(), 1);
}

class TransferRulesFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rhp_transfer_rules_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(TransferRulesFile, MessagesNameThePath) {
  const std::string path =
      write("rules.json", situation_with(R"({"name": "x", "symbols": {"walking": ["speed"]}})"));
  auto rules = rhp::symbol::load_transfer_rules(path);
  ASSERT_FALSE(rules.ok());
  EXPECT_EQ(rules.error().message,
            path +
                ": /situations/0/symbols/walking/0: unknown parameter \"speed\" for walking (walking has: "
                "position, velocity)");
}

TEST_F(TransferRulesFile, MissingFileIsAnError) {
  const std::string path = (dir_ / "missing.json").string();
  auto rules = rhp::symbol::load_transfer_rules(path);
  ASSERT_FALSE(rules.ok());
  EXPECT_THAT(rules.error().message, StartsWith(path + ": cannot read the transfer rules file ("));
  EXPECT_THAT(rules.error().message, HasSubstr("No such file"));
}

TEST_F(TransferRulesFile, OversizedFileIsRefusedUnread) {
  const std::string path = write("big.json", std::string(rhp::symbol::kMaxTransferRulesFileBytes + 1, ' '));
  auto rules = rhp::symbol::load_transfer_rules(path);
  ASSERT_FALSE(rules.ok());
  EXPECT_EQ(rules.error().message,
            path + ": 1048577 bytes is over the limit of 1048576 for a transfer rules file");
}

}  // namespace
