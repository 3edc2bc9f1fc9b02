// Fuzz target for the JSON pre-check and checked reader (rhp/json/json_reader.h).
// Arbitrary text must get the library's verdict (check_syntax refuses exactly
// what nlohmann refuses, plus documents nested too deep), never an exception;
// a document that passes must walk through every Reader accessor with messages
// that name the source, and every pointer the reader makes must lead back to
// the value it names. Any mismatch aborts.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "rhp/json/json_reader.h"

namespace {

using rhp::json::Json;

constexpr std::size_t kMaxDepth = 16;

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "json_reader_fuzz: %s\n", what);
  std::abort();
}

void check_message(const rhp::json::Reader& r) {
  if (r.failed() && r.error().message.rfind("fuzz.json: ", 0) != 0)
    mismatch("a reader error does not name the source");
}

// Reads `j` with every accessor, then its children, in both message styles.
void walk(const Json& root, const Json& j, const std::string& where, std::size_t depth) {
  for (const rhp::json::MessageStyle& style :
       {rhp::json::MessageStyle{}, rhp::json::MessageStyle{"(root)", 8, rhp::json::UnknownKeyAt::object}}) {
    rhp::json::Reader r("fuzz.json", style);
    std::string s;
    std::int64_t i = 0;
    double d = 0.0;
    rhp::Fixed f;
    if (r.string(j, where, s) != j.is_string()) mismatch("string() disagrees with the type");
    if (rhp::json::Reader(r).integer(j, where, i) != j.is_number_integer()) mismatch("integer() disagrees");
    if (rhp::json::Reader(r).number(j, where, d) != j.is_number())
      mismatch("number() disagrees with the type");
    (void)r.fixed(j, where, f);
    (void)r.object(j, where);
    (void)r.array(j, where);
    (void)r.only_keys(j, where, {"name", "version", "a"});
    if (j.is_object()) {
      (void)r.member(j, "name", where, rhp::json::kRequired);
      (void)r.string_member(j, "name", where, s, rhp::json::kOptional);
      (void)r.integer_member(j, "version", where, i, rhp::json::kOptional);
      (void)r.number_member(j, "a", where, d, rhp::json::kOptional);
      (void)r.fixed_member(j, "w", where, f, rhp::json::kRequired);
    }
    check_message(r);
  }
  if (depth >= kMaxDepth) return;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string at = rhp::json::child(where, it.key());
      // The pointer names this very member (RFC 6901 escaping round-trips).
      if (root.at(Json::json_pointer(at)) != it.value()) mismatch("a key's pointer leads elsewhere");
      walk(root, it.value(), at, depth + 1);
    }
  } else if (j.is_array()) {
    for (std::size_t k = 0; k < j.size(); ++k) walk(root, j[k], rhp::json::child(where, k), depth + 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto unlimited = rhp::json::check_syntax(text, rhp::json::kUnlimitedDepth);
  if (unlimited.has_value() == Json::accept(text.begin(), text.end()))
    mismatch("check_syntax disagrees with accept");
  if (unlimited && unlimited->kind == rhp::json::SyntaxError::Kind::too_deep)
    mismatch("too deep without a cap");
  if (unlimited && unlimited->message.empty()) mismatch("an error without a message");

  Json doc;
  const auto bounded = rhp::json::parse(text, kMaxDepth, doc);
  if (unlimited && !bounded) mismatch("the depth cap let a bad text through");
  if (!unlimited && bounded && bounded->kind != rhp::json::SyntaxError::Kind::too_deep) {
    mismatch("a good text refused for something other than depth");
  }
  if (bounded) return 0;
  if (Json::parse(doc.dump()) != doc) mismatch("the document does not survive a round trip");
  walk(doc, doc, "", 0);
  // Pointer tokens cut long keys but still escape what they keep.
  for (std::size_t cap : {std::size_t{0}, std::size_t{3}, rhp::json::kWholeKey}) {
    const std::string token = rhp::json::pointer_token(text.substr(0, 256), cap);
    for (std::size_t k = 0; k < token.size(); ++k) {
      if (token[k] == '/') mismatch("an unescaped '/' in a token");
      if (token[k] == '~' && (k + 1 >= token.size() || (token[k + 1] != '0' && token[k + 1] != '1'))) {
        mismatch("a bad '~' escape in a token");
      }
    }
  }
  return 0;
}
