#include "rhp/symbol/codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace {

using rhp::symbol::Label;
using rhp::symbol::Side;
using rhp::symbol::Symbol;
using rhp::symbol::SymbolList;
using rhp::symbol::TargetForm;
using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

Bytes encode(std::span<const Symbol> symbols) {
  Bytes out;
  rhp::BinaryWriter w(out);
  rhp::symbol::encode_symbols(symbols, w);
  return out;
}

Symbol untargeted(Label l) {
  Symbol s;
  s.label = l;
  return s;
}

// One case per label/form: the exact bytes after the version and count bytes.
struct WireCase {
  Symbol symbol;
  Bytes body;  // header byte + parameters, for edge = start
};

std::vector<WireCase> wire_cases() {
  return {
      {Symbol::pointing_at(3), {0x20, 0x03}},
      {Symbol::pointing_at(15), {0x20, 0x0f}},
      {Symbol::pointing_toward(12, -3, 120), {0x40, 0x0c, 0xfd, 0x78}},
      {Symbol::pointing_toward(-127, 127, 0), {0x40, 0x81, 0x7f, 0x00}},
      {untargeted(Label::pointing), {0x00}},
      {Symbol::hands_up(), {0x01}},
      {Symbol::raise_hand(Side::left), {0x02, 0x00}},
      {Symbol::raise_hand(Side::right), {0x02, 0x01}},
      {Symbol::head_turn_to(2), {0x23, 0x02}},
      {Symbol::head_turn_by(30, -5), {0x43, 0x1e, 0x00, 0xfb}},
      {Symbol::head_turn_by(-180, 90), {0x43, 0x4c, 0xff, 0x5a}},
      {untargeted(Label::head_turn), {0x03}},
      {Symbol::walking(120, -40, 30, 0), {0x04, 0x78, 0x00, 0xd8, 0xff, 0x1e, 0x00, 0x00, 0x00}},
      {Symbol::walking(-32768, 32767, 0, -1), {0x04, 0x00, 0x80, 0xff, 0x7f, 0x00, 0x00, 0xff, 0xff}},
      {Symbol::folding_arms(), {0x05}},
      {Symbol::hand_to_waist(Side::right), {0x06, 0x01}},
      {Symbol::say(7), {0x07, 0x07, 0x00}},
      {Symbol::say(32767), {0x07, 0xff, 0x7f}},
  };
}

TEST(SymbolCodec, EveryLabelAndFormRoundTripsWithExactBytes) {
  for (const auto& c : wire_cases()) {
    for (const Symbol& s : {c.symbol, c.symbol.released()}) {
      SCOPED_TRACE(rhp::symbol::to_string(s));
      Bytes expected = {rhp::symbol::kSymbolCodecVersion, 0x01};
      expected.insert(expected.end(), c.body.begin(), c.body.end());
      if (s.edge == rhp::symbol::Edge::release) expected[2] |= 0x10;

      const Bytes bytes = encode(std::span(&s, 1));
      EXPECT_EQ(bytes, expected);
      EXPECT_EQ(rhp::symbol::encoded_size(s), c.body.size());

      SymbolList out;
      const rhp::Status st = rhp::symbol::decode_symbols(bytes, out);
      ASSERT_TRUE(st.ok()) << st.error().message;
      ASSERT_EQ(out.size(), 1u);
      EXPECT_EQ(out[0], s);
    }
  }
}

TEST(SymbolCodec, EmptyMessageIsTwoBytes) {
  const Bytes bytes = encode({});
  EXPECT_EQ(bytes, (Bytes{0x01, 0x00}));
  SymbolList out;
  ASSERT_TRUE(out.push_back(Symbol::hands_up()));
  ASSERT_TRUE(rhp::symbol::decode_symbols(bytes, out).ok());
  EXPECT_TRUE(out.empty());
}

TEST(SymbolCodec, FullMessageOfWidestSymbolsFillsTheBound) {
  std::vector<Symbol> symbols(rhp::symbol::kMaxSymbolsPerMessage, Symbol::walking(1, 2, 3, 4));
  symbols[3] = Symbol::pointing_at(7).released();
  const Bytes bytes = encode(symbols);
  EXPECT_EQ(bytes.size(), rhp::symbol::kMaxSymbolMessageBytes - 7);  // one walking (9) became a pointing (2)
  symbols[3] = Symbol::walking(-1, -2, -3, -4);
  EXPECT_EQ(encode(symbols).size(), rhp::symbol::kMaxSymbolMessageBytes);

  SymbolList out;
  ASSERT_TRUE(rhp::symbol::decode_symbols(encode(symbols), out).ok());
  ASSERT_EQ(out.size(), symbols.size());
  for (std::size_t i = 0; i < symbols.size(); ++i) EXPECT_EQ(out[i], symbols[i]) << i;
}

TEST(SymbolCodec, MixedMessageKeepsOrder) {
  const std::vector<Symbol> symbols = {Symbol::say(12), Symbol::pointing_toward(0, 0, -127),
                                       Symbol::hands_up().released(), Symbol::head_turn_by(0, 0)};
  const Bytes bytes = encode(symbols);
  EXPECT_EQ(bytes,
            (Bytes{0x01, 0x04, 0x07, 0x0c, 0x00, 0x40, 0x00, 0x00, 0x81, 0x11, 0x43, 0x00, 0x00, 0x00}));
  SymbolList out;
  ASSERT_TRUE(rhp::symbol::decode_symbols(bytes, out).ok());
  ASSERT_EQ(out.size(), 4u);
  for (std::size_t i = 0; i < symbols.size(); ++i) EXPECT_EQ(out[i], symbols[i]) << i;
}

TEST(SymbolCodec, ReaderOverloadLeavesTheRestOfThePayload) {
  Bytes payload;
  rhp::BinaryWriter w(payload);
  const Symbol s = Symbol::raise_hand(Side::right);
  rhp::symbol::encode_symbols(std::span(&s, 1), w);
  w.u32(0xdeadbeef);

  rhp::BinaryReader r(payload, "command");
  SymbolList out;
  ASSERT_TRUE(rhp::symbol::decode_symbols(r, out).ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0], s);
  EXPECT_EQ(r.u32(), 0xdeadbeefu);
  EXPECT_TRUE(r.finish().ok());
}

struct DecodeError {
  const char* name;
  Bytes bytes;
  const char* message;  // the whole message
};

TEST(SymbolCodec, DecodeRefusesBadBytesWithTheReason) {
  const std::vector<DecodeError> cases = {
      {"empty", {}, "symbol message: truncated: needs 1 more bytes, has 0 at byte 0"},
      {"no count", {0x01}, "symbol message: truncated: needs 1 more bytes, has 0 at byte 1"},
      {"version 0",
       {0x00, 0x00},
       "symbol message: unsupported version 0 (this build reads version 1) at byte 1"},
      {"version 2",
       {0x02, 0x00},
       "symbol message: unsupported version 2 (this build reads version 1) at byte 1"},
      {"count over cap", {0x01, 0x09}, "symbol message: symbol count 9 is over the limit of 8 at byte 2"},
      {"huge count",
       {0x01, 0xff, 0x7f},
       "symbol message: symbol count 16383 is over the limit of 8 at byte 3"},
      {"over-long count", {0x01, 0x81, 0x00}, "symbol message: over-long varint at byte 3"},
      {"missing symbol",
       {0x01, 0x02, 0x01},
       "symbol message: truncated: needs 1 more bytes, has 0 at byte 3"},
      {"truncated walking",
       {0x01, 0x01, 0x04, 0x78},
       "symbol message: truncated: needs 2 more bytes, has 1 at byte 3"},
      {"truncated direction",
       {0x01, 0x01, 0x40, 0x01, 0x02},
       "symbol message: truncated: needs 1 more bytes, has 0 at byte 5"},
      {"unknown label 8", {0x01, 0x01, 0x08}, "symbol message: symbol 0: unknown label 8 at byte 3"},
      {"unknown label 15", {0x01, 0x01, 0x0f}, "symbol message: symbol 0: unknown label 15 at byte 3"},
      {"unknown form",
       {0x01, 0x01, 0x60, 0x01},
       "symbol message: symbol 0: pointing: unknown form 3 at byte 3"},
      {"form not taken",
       {0x01, 0x01, 0x41},
       "symbol message: symbol 0: hands_up: does not take form direction at byte 3"},
      {"participant form on walking",
       {0x01, 0x01, 0x24},
       "symbol message: symbol 0: walking: does not take form participant at byte 3"},
      {"reserved bit",
       {0x01, 0x01, 0x81},
       "symbol message: symbol 0: reserved header bit 7 is set at byte 3"},
      {"participant 64",
       {0x01, 0x01, 0x20, 0x40},
       "symbol message: symbol 0: pointing: participant 64 is out of range 0..63 at byte 4"},
      {"head_turn participant 255",
       {0x01, 0x01, 0x23, 0xff},
       "symbol message: symbol 0: head_turn: participant 255 is out of range 0..63 at byte 4"},
      {"side 2",
       {0x01, 0x01, 0x02, 0x02},
       "symbol message: symbol 0: raise_hand: side 2 is not 0 (left) or 1 (right) at byte 4"},
      {"waist side 255",
       {0x01, 0x01, 0x06, 0xff},
       "symbol message: symbol 0: hand_to_waist: side 255 is not 0 (left) or 1 (right) at byte 4"},
      {"zero direction",
       {0x01, 0x01, 0x40, 0x00, 0x00, 0x00},
       "symbol message: symbol 0: pointing: direction is all zero at byte 6"},
      {"direction -128",
       {0x01, 0x01, 0x40, 0x01, 0x80, 0x00},
       "symbol message: symbol 0: pointing: direction component -128 is outside -127..127 at byte 6"},
      {"yaw 181",
       {0x01, 0x01, 0x43, 0xb5, 0x00, 0x00},
       "symbol message: symbol 0: head_turn: yaw 181 is outside -180..180 at byte 6"},
      {"yaw -181",
       {0x01, 0x01, 0x43, 0x4b, 0xff, 0x00},
       "symbol message: symbol 0: head_turn: yaw -181 is outside -180..180 at byte 6"},
      {"pitch 91",
       {0x01, 0x01, 0x43, 0x00, 0x00, 0x5b},
       "symbol message: symbol 0: head_turn: pitch 91 is outside -90..90 at byte 6"},
      {"pitch -128",
       {0x01, 0x01, 0x43, 0x00, 0x00, 0x80},
       "symbol message: symbol 0: head_turn: pitch -128 is outside -90..90 at byte 6"},
      {"token 32768",
       {0x01, 0x01, 0x07, 0x00, 0x80},
       "symbol message: symbol 0: say: token 32768 is over 32767 at byte 5"},
      {"token 65535",
       {0x01, 0x01, 0x07, 0xff, 0xff},
       "symbol message: symbol 0: say: token 65535 is over 32767 at byte 5"},
      {"second symbol bad", {0x01, 0x02, 0x01, 0x09}, "symbol message: symbol 1: unknown label 9 at byte 4"},
      {"trailing byte", {0x01, 0x00, 0xaa}, "symbol message: 1 trailing bytes at byte 2"},
      {"trailing after symbol", {0x01, 0x01, 0x01, 0x00, 0x00}, "symbol message: 2 trailing bytes at byte 3"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    SymbolList out;
    ASSERT_TRUE(out.push_back(Symbol::hands_up()));
    const rhp::Status st = rhp::symbol::decode_symbols(c.bytes, out);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().message, c.message);
    EXPECT_TRUE(out.empty()) << "a refused message must leave no symbols";
  }
}

TEST(SymbolCodec, RefusedMessageNamesTheReadersData) {
  const Bytes bytes = {0x01, 0x01, 0x20, 0x50};
  rhp::BinaryReader r(bytes, "turn 41 command 2");
  SymbolList out;
  const rhp::Status st = rhp::symbol::decode_symbols(r, out);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("turn 41 command 2: symbol 0: pointing: participant 80"));
  EXPECT_FALSE(r.ok());
}

TEST(SymbolCodecDeathTest, EncodingAnInvalidSymbolAsserts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const Symbol bad = Symbol::pointing_at(64);
  EXPECT_DEATH(encode(std::span(&bad, 1)),
               "RHP_ASSERT.*encode_symbols: invalid symbol .*pointing: participant 64 is out of range");
  const Symbol zero = Symbol::pointing_toward(0, 0, 0);
  EXPECT_DEATH((void)rhp::symbol::encoded_size(zero), "direction is all zero");
}

TEST(SymbolCodecDeathTest, EncodingTooManySymbolsAsserts) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const std::vector<Symbol> symbols(rhp::symbol::kMaxSymbolsPerMessage + 1, Symbol::hands_up());
  EXPECT_DEATH(encode(symbols), "encode_symbols: 9 symbols, the cap is 8");
}

}  // namespace
