#include "rhp/json/json_reader.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>

namespace {

using rhp::json::Json;
using rhp::json::kOptional;
using rhp::json::kRequired;
using rhp::json::MessageStyle;
using rhp::json::Reader;
using rhp::json::SyntaxError;
using rhp::json::UnknownKeyAt;

// Like the transfer rules' style, with keys cut at 4: "(root)", unknown keys
// named at their object, names quoted as JSON strings.
constexpr MessageStyle kRootStyle{"(root)", 4, UnknownKeyAt::object, rhp::json::Quoting::json};

std::string nested(int depth) {
  return std::string(static_cast<std::size_t>(depth), '[') +
         std::string(static_cast<std::size_t>(depth), ']');
}

// --- check_syntax / parse ---

TEST(CheckSyntax, AcceptsOneWellFormedValue) {
  EXPECT_FALSE(rhp::json::check_syntax(R"({"a": [1, 2.5, "x", true, null, {}]})", 16).has_value());
  EXPECT_FALSE(rhp::json::check_syntax("3", 0).has_value());
}

TEST(CheckSyntax, SyntaxErrorKeepsTheLibraryMessageWithoutItsTag) {
  const auto e = rhp::json::check_syntax("{\n  \"a\": 1,", 16);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, SyntaxError::Kind::syntax);
  EXPECT_EQ(
      e->message,
      "parse error at line 2, column 10: syntax error while parsing object key - unexpected end of input; "
      "expected string literal");
  EXPECT_EQ(e->library_text, "[json.exception.parse_error.101] " + e->message);
  EXPECT_EQ(e->byte, 12u);  // the library counts the end of input it read as a byte
}

TEST(CheckSyntax, EmptyTextAndTrailingTextAreSyntaxErrors) {
  const auto empty = rhp::json::check_syntax("", 16);
  ASSERT_TRUE(empty.has_value());
  EXPECT_EQ(
      empty->message,
      "parse error at line 1, column 1: syntax error while parsing value - unexpected end of input; expected "
      "'[', '{', or a literal");
  const auto trailing = rhp::json::check_syntax("{} x", 16);
  ASSERT_TRUE(trailing.has_value());
  EXPECT_EQ(trailing->message,
            "parse error at line 1, column 4: syntax error while parsing value - invalid literal; last read: "
            "'{} x'; "
            "expected end of input");
}

TEST(CheckSyntax, InvalidUtf8IsASyntaxErrorNotAnException) {
  const auto e = rhp::json::check_syntax("[\"\xff\"]", 16);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, SyntaxError::Kind::syntax);
  EXPECT_EQ(e->message.rfind(
                "parse error at line 1, column 3: syntax error while parsing value - invalid string", 0),
            0u)
      << e->message;
}

TEST(CheckSyntax, NumberOverflowIsOutOfRangeWithItsByte) {
  const auto e = rhp::json::check_syntax("[1, 1e999]", 16);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, SyntaxError::Kind::out_of_range);
  EXPECT_EQ(e->message, "number overflow parsing '1e999'");
  EXPECT_EQ(e->library_text, "[json.exception.out_of_range.406] number overflow parsing '1e999'");
  EXPECT_EQ(e->byte, 9u);
}

TEST(CheckSyntax, DepthCountsObjectsAndArraysUpToTheLimit) {
  EXPECT_FALSE(rhp::json::check_syntax(nested(16), 16).has_value());
  EXPECT_FALSE(rhp::json::check_syntax(R"({"a": {"b": [1]}})", 3).has_value());
  const auto deep = rhp::json::check_syntax(nested(17), 16);
  ASSERT_TRUE(deep.has_value());
  EXPECT_EQ(deep->kind, SyntaxError::Kind::too_deep);
  EXPECT_EQ(deep->message, "nested deeper than 16 levels");
  EXPECT_EQ(deep->library_text, "");
  const auto objects = rhp::json::check_syntax(R"({"a": {"b": [1]}})", 2);
  ASSERT_TRUE(objects.has_value());
  EXPECT_EQ(objects->message, "nested deeper than 2 levels");
  EXPECT_EQ(rhp::json::check_syntax("{}", 0)->message, "nested deeper than 0 levels");
}

TEST(CheckSyntax, DepthIsOfNestingNotOfSiblings) {
  EXPECT_FALSE(
      rhp::json::check_syntax("[" + nested(15) + "," + nested(15) + "," + nested(15) + "]", 16).has_value());
}

TEST(CheckSyntax, TooDeepIsFoundBeforeALaterSyntaxError) {
  const auto e = rhp::json::check_syntax(nested(17) + " x", 16);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->kind, SyntaxError::Kind::too_deep);
}

TEST(CheckSyntax, UnlimitedDepthTakesAnyNesting) {
  EXPECT_FALSE(rhp::json::check_syntax(nested(5000), rhp::json::kUnlimitedDepth).has_value());
}

TEST(Parse, BuildsTheDocumentOfAWellFormedText) {
  Json doc;
  ASSERT_FALSE(rhp::json::parse(R"({"b": [1, 2], "a": "x"})", 16, doc).has_value());
  EXPECT_EQ(doc, Json::parse(R"({"a": "x", "b": [1, 2]})"));
}

TEST(Parse, RefusesWhatCheckSyntaxRefuses) {
  Json doc;
  const auto e = rhp::json::parse(nested(3), 2, doc);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message, "nested deeper than 2 levels");
}

TEST(Parse, HandsEveryEventToTheCallback) {
  int keys = 0;
  Json doc;
  // Dropping "b" shows the callback's verdict reaches the DOM.
  ASSERT_FALSE(
      rhp::json::parse(R"({"a": {"b": 1, "c": 2}})", 16, doc, [&](int, Json::parse_event_t event, Json& j) {
        if (event != Json::parse_event_t::key) return true;
        ++keys;
        return j != "b";
      }).has_value());
  EXPECT_EQ(keys, 3);
  EXPECT_EQ(doc, Json::parse(R"({"a": {"c": 2}})"));
}

// --- places ---

TEST(PointerToken, EscapesTildeAndSlashPerRfc6901) {
  EXPECT_EQ(rhp::json::pointer_token("plain"), "plain");
  EXPECT_EQ(rhp::json::pointer_token("a/b~c"), "a~1b~0c");
  EXPECT_EQ(rhp::json::pointer_token("~1"), "~01");
  EXPECT_EQ(rhp::json::pointer_token(""), "");
}

TEST(PointerToken, CutsLongKeysBeforeEscaping) {
  EXPECT_EQ(rhp::json::pointer_token("abcd", 4), "abcd");
  EXPECT_EQ(rhp::json::pointer_token("abcde", 4), "abcd...");
  EXPECT_EQ(rhp::json::pointer_token("a/b/c", 2), "a~1...");
}

TEST(Child, AppendsAKeyOrAnIndex) {
  EXPECT_EQ(rhp::json::child("", "actions"), "/actions");
  EXPECT_EQ(rhp::json::child("/actions", std::size_t{2}), "/actions/2");
  EXPECT_EQ(rhp::json::child("/mental", "a/b"), "/mental/a~1b");
  EXPECT_EQ(rhp::json::child("/x", "abcdef", 3), "/x/abc...");
}

TEST(Quoted, QuotesAsAJsonStringAndCuts) {
  EXPECT_EQ(rhp::json::quoted("walking"), "\"walking\"");
  EXPECT_EQ(rhp::json::quoted("a\"b\\"), R"("a\"b\\")");
  EXPECT_EQ(rhp::json::quoted("tab\there"), R"("tab\there")");
  EXPECT_EQ(rhp::json::quoted("\xff"), "\"\xef\xbf\xbd\"");  // U+FFFD, not an exception
  EXPECT_EQ(rhp::json::quoted("abcdef", 3), "\"abc...\"");
  EXPECT_EQ(rhp::json::quoted("abc", 3), "\"abc\"");
}

TEST(MessageStyle, NamesTheRootAndFormatsErrors) {
  const MessageStyle slash;
  EXPECT_EQ(slash.place(""), "/");
  EXPECT_EQ(slash.place("/a"), "/a");
  EXPECT_EQ(slash.error_at("m.json", "", "must be an object").message, "m.json: /: must be an object");
  EXPECT_EQ(kRootStyle.place(""), "(root)");
  EXPECT_EQ(kRootStyle.error_at("r.json", "/situations/0", "missing \"name\"").message,
            "r.json: /situations/0: missing \"name\"");
  EXPECT_EQ(kRootStyle.error_at("r.json", "", "must be an object").message,
            "r.json: (root): must be an object");
  EXPECT_EQ(kRootStyle.child("/s", "abcdef"), "/s/abcd...");
  EXPECT_EQ(kRootStyle.child("/s", std::size_t{7}), "/s/7");
  EXPECT_EQ(kRootStyle.quote("abcdef"), "\"abcd...\"");
  EXPECT_EQ(kRootStyle.quote("a\"b"), R"("a\"b")");
}

TEST(MessageStyle, PlainQuotingKeepsTheNameAsItStands) {
  const MessageStyle plain;
  EXPECT_EQ(plain.quote("rhp.motion"), "\"rhp.motion\"");
  EXPECT_EQ(plain.quote("a\"b\\"), "\"a\"b\\\"");
  EXPECT_EQ(plain.quote(""), "\"\"");
  const MessageStyle cut{"/", 3};
  EXPECT_EQ(cut.quote("abcdef"), "\"abc...\"");
}

TEST(UnsupportedVersion, SaysWhatThisBuildReads) {
  EXPECT_EQ(rhp::json::unsupported_version(2, 1), "unsupported version 2 (this build reads version 1)");
  EXPECT_EQ(rhp::json::unsupported_version(-9223372036854775807 - 1, 3),
            "unsupported version -9223372036854775808 (this build reads version 3)");
}

// --- whole files ---

TEST(CheckSize, RefusesOnlyPastTheLimit) {
  EXPECT_TRUE(rhp::json::check_size("m.json", 100, 100, "motion model").ok());
  const rhp::Status s = rhp::json::check_size("m.json", 101, 100, "motion model");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "m.json: 101 bytes, over the limit of 100 for a motion model");
}

// A seed of the fuzz corpus: exactly the 10 bytes "[1, 1e999]".
std::string corpus_file() {
  return std::string(RHP_SOURCE_DIR) + "/tests/fuzz/corpus/json_reader/number_overflow.json";
}

TEST(ReadFile, ReadsTheWholeFileUpToTheLimit) {
  std::string text;
  const rhp::Status s = rhp::json::read_file(corpus_file(), 10, "behavior model", text);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(text, "[1, 1e999]");
}

TEST(ReadFile, RefusesAFileOverTheLimit) {
  std::string text;
  const rhp::Status s = rhp::json::read_file(corpus_file(), 9, "behavior model", text);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, corpus_file() + ": 10 bytes, over the limit of 9 for a behavior model");
}

TEST(ReadFile, NamesAMissingFile) {
  std::string text;
  const rhp::Status s = rhp::json::read_file("/nonexistent/model.json", 100, "motion model", text);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message,
            "/nonexistent/model.json: cannot open the file (does it exist and is it readable?)");
}

// --- Reader ---

std::string error_of(const Reader& r) { return r.failed() ? r.error().message : "(no error)"; }

TEST(Reader, ObjectAndArray) {
  Reader r("t.json");
  EXPECT_TRUE(r.object(Json::object(), ""));
  EXPECT_TRUE(r.array(Json::array(), "/a"));
  EXPECT_FALSE(r.failed());
  EXPECT_FALSE(r.object(Json::array(), ""));
  EXPECT_EQ(error_of(r), "t.json: /: must be an object");

  Reader a("t.json", kRootStyle);
  EXPECT_FALSE(a.array(Json::object(), "/situations"));
  EXPECT_EQ(error_of(a), "t.json: /situations: must be an array");
}

TEST(Reader, KeepsTheFirstProblem) {
  Reader r("t.json");
  EXPECT_FALSE(r.error_at("/a", "first"));
  EXPECT_FALSE(r.error_at("/b", "second"));
  EXPECT_FALSE(r.object(Json(3), "/c"));
  EXPECT_EQ(error_of(r), "t.json: /a: first");
}

TEST(Reader, UnknownKeyAtTheKey) {
  const Json j = Json::parse(R"({"name": 1, "improtance": 2})");
  Reader r("t.json");
  EXPECT_TRUE(r.only_keys(j, "/actions/0", {"name", "improtance"}));
  EXPECT_FALSE(r.only_keys(j, "/actions/0", {"name", "importance"}));
  EXPECT_EQ(error_of(r), "t.json: /actions/0/improtance: unknown key");

  Reader escaped("t.json");
  EXPECT_FALSE(escaped.only_keys(Json::parse(R"({"a/b~": 1})"), "", {}));
  EXPECT_EQ(error_of(escaped), "t.json: /a~1b~0: unknown key");
}

TEST(Reader, UnknownKeyAtTheObject) {
  Reader r("t.json", kRootStyle);
  EXPECT_FALSE(r.only_keys(Json::parse(R"({"version": 1, "situation": []})"), "", {"version", "situations"}));
  EXPECT_EQ(error_of(r), "t.json: (root): unknown key \"situ...\"");

  Reader short_key("t.json", kRootStyle);
  EXPECT_FALSE(short_key.only_keys(Json::parse(R"({"a\"": 1})"), "/s/0", {}));
  EXPECT_EQ(error_of(short_key), "t.json: /s/0: unknown key \"a\\\"\"");
}

TEST(Reader, OnlyKeysOfANonObject) {
  Reader r("t.json");
  EXPECT_FALSE(r.only_keys(Json(3), "/x", {"a"}));
  EXPECT_EQ(error_of(r), "t.json: /x: must be an object");
}

TEST(Reader, MemberRequiredAndOptional) {
  const Json j = Json::parse(R"({"name": "x"})");
  Reader r("t.json");
  const Json* name = r.member(j, "name", "/a", kRequired);
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(*name, "x");
  EXPECT_EQ(r.member(j, "ticks", "/a", kOptional), nullptr);
  EXPECT_FALSE(r.failed());
  EXPECT_EQ(r.member(j, "ticks", "/a", kRequired), nullptr);
  EXPECT_EQ(error_of(r), "t.json: /a: missing \"ticks\"");

  Reader root("t.json", kRootStyle);
  EXPECT_EQ(root.member(Json::object(), "name", "", kRequired), nullptr);
  EXPECT_EQ(error_of(root), "t.json: (root): missing \"name\"");
}

TEST(Reader, String) {
  Reader r("t.json");
  std::string s = "kept";
  EXPECT_TRUE(r.string(Json("abc"), "/s", s));
  EXPECT_EQ(s, "abc");
  EXPECT_FALSE(r.string(Json(3), "/s", s));
  EXPECT_EQ(s, "abc");
  EXPECT_EQ(error_of(r), "t.json: /s: must be a string");
}

TEST(Reader, IntegerTakesSignedAndUnsignedAndKeepsHugeOutOfRange) {
  struct Case {
    const char* text;
    std::int64_t value;
  };
  const Case cases[] = {
      {"0", 0},
      {"-3", -3},
      {"9223372036854775807", std::numeric_limits<std::int64_t>::max()},
      {"9223372036854775808", std::numeric_limits<std::int64_t>::max()},
      {"18446744073709551615", std::numeric_limits<std::int64_t>::max()},
      {"-9223372036854775808", std::numeric_limits<std::int64_t>::min()},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    Reader r("t.json");
    std::int64_t v = 7;
    EXPECT_TRUE(r.integer(Json::parse(c.text), "/i", v));
    EXPECT_EQ(v, c.value);
  }
}

TEST(Reader, IntegerRefusesEverythingElse) {
  for (const char* text : {"1.0", "1.5", "\"1\"", "true", "null", "[1]", "1e3"}) {
    SCOPED_TRACE(text);
    Reader r("t.json");
    std::int64_t v = 7;
    EXPECT_FALSE(r.integer(Json::parse(text), "/version", v));
    EXPECT_EQ(v, 7);
    EXPECT_EQ(error_of(r), "t.json: /version: must be an integer");
  }
}

TEST(Reader, Number) {
  Reader r("t.json");
  double d = 0.0;
  EXPECT_TRUE(r.number(Json::parse("3"), "/d", d));
  EXPECT_EQ(d, 3.0);
  EXPECT_TRUE(r.number(Json::parse("-0.25"), "/d", d));
  EXPECT_EQ(d, -0.25);
  EXPECT_TRUE(r.number(Json::parse("18446744073709551615"), "/d", d));
  EXPECT_EQ(d, 18446744073709551615.0);
  EXPECT_FALSE(r.number(Json("0.5"), "/d", d));
  EXPECT_EQ(error_of(r), "t.json: /d: must be a number");
}

TEST(Reader, FixedTakesWhatQ16Holds) {
  struct Case {
    const char* text;
    std::int32_t raw;
  };
  const Case cases[] = {{"0.5", 32768},
                        {"-0.25", -16384},
                        {"1", 65536},
                        {"-32767.5", -32767 * 65536 - 32768},
                        {"32766.5", 32766 * 65536 + 32768}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    Reader r("t.json");
    rhp::Fixed f;
    EXPECT_TRUE(r.fixed(Json::parse(c.text), "/w", f));
    EXPECT_EQ(f.raw(), c.raw);
  }
}

TEST(Reader, FixedRefusesOutsideTheRangeAndNonNumbers) {
  for (const char* text : {"32767", "-32768", "1e30", "-1e30"}) {
    SCOPED_TRACE(text);
    Reader r("t.json");
    rhp::Fixed f = rhp::Fixed::from_int(9);
    EXPECT_FALSE(r.fixed(Json::parse(text), "/spontaneous/weight", f));
    EXPECT_EQ(f, rhp::Fixed::from_int(9));
    EXPECT_EQ(error_of(r), "t.json: /spontaneous/weight: is outside -32768..32767");
  }
  Reader r("t.json");
  rhp::Fixed f;
  EXPECT_FALSE(r.fixed(Json("0.5"), "/mental/boredom", f));
  EXPECT_EQ(error_of(r), "t.json: /mental/boredom: must be a number");
}

TEST(Reader, TypedMembersReadAtTheChildPointer) {
  const Json j = Json::parse(R"({"name": 3, "n": "x", "i": 1.5, "f": 40000, "a/b": 1})");
  {
    Reader r("t.json");
    std::string s;
    EXPECT_FALSE(r.string_member(j, "name", "/actions/0", s, kRequired));
    EXPECT_EQ(error_of(r), "t.json: /actions/0/name: must be a string");
  }
  {
    Reader r("t.json");
    double d = 0.0;
    EXPECT_FALSE(r.number_member(j, "n", "", d, kOptional));
    EXPECT_EQ(error_of(r), "t.json: /n: must be a number");
  }
  {
    Reader r("t.json");
    std::int64_t i = 0;
    EXPECT_FALSE(r.integer_member(j, "i", "/ticks", i, kRequired));
    EXPECT_EQ(error_of(r), "t.json: /ticks/i: must be an integer");
  }
  {
    Reader r("t.json");
    rhp::Fixed f;
    EXPECT_FALSE(r.fixed_member(j, "f", "", f, kRequired));
    EXPECT_EQ(error_of(r), "t.json: /f: is outside -32768..32767");
  }
  {
    Reader r("t.json");
    std::string s;
    EXPECT_FALSE(r.string_member(j, "a/b", "/x", s, kRequired));
    EXPECT_EQ(error_of(r), "t.json: /x/a~1b: must be a string");
  }
}

TEST(Reader, AbsentMembers) {
  const Json j = Json::object();
  Reader r("t.json");
  std::string s = "kept";
  std::int64_t i = 4;
  double d = 0.5;
  rhp::Fixed f = rhp::Fixed::from_int(2);
  EXPECT_TRUE(r.string_member(j, "side", "/t", s, kOptional));
  EXPECT_TRUE(r.integer_member(j, "hold", "/t", i, kOptional));
  EXPECT_TRUE(r.number_member(j, "share", "/t", d, kOptional));
  EXPECT_TRUE(r.fixed_member(j, "w", "/t", f, kOptional));
  EXPECT_EQ(s, "kept");
  EXPECT_EQ(i, 4);
  EXPECT_EQ(d, 0.5);
  EXPECT_EQ(f, rhp::Fixed::from_int(2));
  EXPECT_FALSE(r.failed());
  EXPECT_FALSE(r.integer_member(j, "outward", "/t", i, kRequired));
  EXPECT_EQ(error_of(r), "t.json: /t: missing \"outward\"");
  // Once failed, an absent optional member no longer reads as success.
  EXPECT_FALSE(r.string_member(j, "side", "/t", s, kOptional));
}

TEST(Reader, FormatAndVersion) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {R"({"format": "rhp.motion", "version": 1})", "(no error)"},
      {R"({"version": 1})", "m.json: /: missing \"format\""},
      {R"({"format": 1, "version": 1})", "m.json: /format: must be a string"},
      {R"({"format": "rhp.behavior", "version": 1})",
       "m.json: /format: unknown format \"rhp.behavior\" (expected \"rhp.motion\")"},
      {R"({"format": "a\"b", "version": 1})",
       "m.json: /format: unknown format \"a\"b\" (expected \"rhp.motion\")"},
      {R"({"format": "rhp.motion"})", "m.json: /: missing \"version\""},
      {R"({"format": "rhp.motion", "version": "1"})", "m.json: /version: must be an integer"},
      {R"({"format": "rhp.motion", "version": 2})",
       "m.json: /version: unsupported version 2 (this build reads version 1)"},
      // The format is checked first: another format's version means nothing here.
      {R"({"format": "x", "version": 2})", "m.json: /format: unknown format \"x\" (expected \"rhp.motion\")"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    Reader r("m.json");
    std::int64_t version = -1;
    const bool ok = r.format_and_version(Json::parse(c.text), "rhp.motion", 1, version);
    EXPECT_EQ(ok, !r.failed());
    EXPECT_EQ(error_of(r), c.message);
  }
  Reader r("m.json");
  std::int64_t version = -1;
  EXPECT_FALSE(r.format_and_version(Json::parse(R"({"format": "rhp.motion", "version": 3})"), "rhp.motion", 1,
                                    version));
  EXPECT_EQ(version, 3);
}

TEST(Reader, CopiesItsSource) {
  std::string source = "first.json";
  Reader r(source);
  source = "changed";
  r.error_at("", "x");
  EXPECT_EQ(error_of(r), "first.json: /: x");
}

TEST(ReaderDeathTest, ErrorWithoutAProblemIsAProgrammerError) {
  const Reader r("t.json");
  EXPECT_DEATH((void)r.error(), "json::Reader::error\\(\\) without a problem");
}

}  // namespace
