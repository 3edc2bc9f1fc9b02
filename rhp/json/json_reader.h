// rhp::json — reading JSON that comes from outside (behavior and motion models,
// transfer rules, later avatar packs): a bounded syntax pre-check that reports the
// library's own words instead of throwing, and checked accessors over the
// nlohmann DOM that name the file and the RFC 6901 pointer of the first problem.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "rhp/core/expected.h"
#include "rhp/core/fixed.h"

// Nothing here throws: the library's parse errors and wrong-type reads become
// values. Only std::bad_alloc can leave (any std::string can throw it); the
// public edge of the module that reads the document catches it.
namespace rhp::json {

// The DOM the accessors walk. nlohmann's object is a std::map, so iterating an
// object gives its keys sorted: readers get a canonical order for free.
using Json = nlohmann::json;

// --- syntax and nesting depth -------------------------------------------------

inline constexpr std::size_t kUnlimitedDepth = std::numeric_limits<std::size_t>::max();

// Why a text is not a document.
struct SyntaxError {
  enum class Kind : std::uint8_t {
    syntax,        // the library's parse error: "parse error at line 2, column 13: syntax error ..."
    out_of_range,  // the library refused a value: "number overflow parsing '1e999'"
    too_deep,      // "nested deeper than 16 levels"
  };
  Kind kind = Kind::syntax;
  // The library's message without its "[json.exception.parse_error.101] " tag,
  // which names the library rather than the problem.
  std::string message;
  // The library's whole text, tag included (empty for too_deep).
  std::string library_text;
  // How far the library read, in bytes (0 for too_deep).
  std::size_t byte = 0;
};

// One pass over `text` that checks syntax and that no object or array nests
// deeper than `max_depth`, without building a DOM: a hostile document never
// reaches the DOM parse, and a syntax error gets the library's line/column
// message. nullopt when the text is one well-formed JSON value.
std::optional<SyntaxError> check_syntax(std::string_view text, std::size_t max_depth);

// check_syntax, then the DOM parse into `out`, handing nlohmann's parse
// callback, if given, every event (e.g. to find duplicate keys; a callback that
// drops the root leaves null, as the library does). On an error `out` is
// unspecified.
std::optional<SyntaxError> parse(std::string_view text, std::size_t max_depth, Json& out,
                                 const Json::parser_callback_t& callback = nullptr);

// --- places in a document -----------------------------------------------------

// A key longer than a cap is cut there and marked with "..."; kWholeKey never cuts.
inline constexpr std::size_t kWholeKey = std::numeric_limits<std::size_t>::max();

// One RFC 6901 reference token: '~' becomes "~0" and '/' "~1", so a location
// stays a pointer whatever the key holds.
std::string pointer_token(std::string_view key, std::size_t max_length = kWholeKey);
// where + "/" + the escaped key or the index: "/actions" + 2 -> "/actions/2".
std::string child(std::string_view where, std::string_view key, std::size_t max_length = kWholeKey);
std::string child(std::string_view where, std::size_t index);
// A name from a file, quoted as a JSON string (escapes kept, invalid UTF-8
// replaced rather than thrown on), cut like a key: "\"abc...\"".
std::string quoted(std::string_view name, std::size_t max_length = kWholeKey);

// How a name from a file is quoted in a message.
enum class Quoting : std::uint8_t {
  plain,  // between double quotes as it stands: "a"b"
  json,   // as a JSON string, escapes kept and invalid UTF-8 replaced: "a\"b" (see quoted())
};

// Where an unknown key is reported.
enum class UnknownKeyAt : std::uint8_t {
  key,     // at the key's own pointer:        "/actions/0/improtance: unknown key"
  object,  // at its object, naming the key:   "/situations/0: unknown key \"speed\""
};

// How one file format's messages name places. Formats written at different
// times chose differently; each keeps its wording, since tests and users match
// on the messages.
struct MessageStyle {
  // The name of the document itself (the empty pointer): "/" or "(root)".
  std::string_view root = "/";
  // Keys are cut to this length in pointers and quotes.
  std::size_t max_key_length = kWholeKey;
  UnknownKeyAt unknown_key = UnknownKeyAt::key;
  Quoting quoting = Quoting::plain;

  // `where`, or `root` for the empty pointer.
  std::string place(std::string_view where) const;
  std::string child(std::string_view where, std::string_view key) const;
  std::string child(std::string_view where, std::size_t index) const;
  // `name` quoted and cut as this style says.
  std::string quote(std::string_view name) const;
  // "<source>: <place>: <what>".
  Error error_at(std::string_view source, std::string_view where, std::string_view what) const;
};

// "unsupported version 2 (this build reads version 1)": the words every RHP
// file format uses for a version it cannot read.
std::string unsupported_version(std::int64_t version, std::int64_t supported);

// --- whole files --------------------------------------------------------------

// Refuses a text over `max_bytes` before anything parses it:
// "<source>: 5000000 bytes, over the limit of 4194304 for a motion model"
// (`what` names the kind of file).
Status check_size(std::string_view source, std::uintmax_t bytes, std::size_t max_bytes,
                  std::string_view what);

// Reads the whole file at `path` into `out`, refusing one over `max_bytes`
// (check_size); every message names the path. `out` is unspecified on an error.
Status read_file(const std::string& path, std::size_t max_bytes, std::string_view what, std::string& out);

// --- checked access -----------------------------------------------------------

enum class Presence : std::uint8_t { optional, required };
inline constexpr Presence kOptional = Presence::optional;
inline constexpr Presence kRequired = Presence::required;

// Checked access to a DOM: every read tests the type first (nlohmann throws on
// a wrong-type get) and keeps the first problem with its place. Each accessor
// returns false (or nullptr) on a problem; after one, the reader stays failed.
// The Reader borrows nothing: `source` is copied.
class Reader {
 public:
  explicit Reader(std::string_view source, MessageStyle style = {});

  bool failed() const { return !error_.empty(); }
  // The first problem: "<source>: <where>: <what>". Only when failed().
  Error error() const;
  const MessageStyle& style() const { return style_; }

  // Records a problem unless one is already kept; always returns false, so a
  // caller can `return reader.error_at(...)`.
  bool error_at(std::string_view where, std::string_view what);

  std::string child(std::string_view where, std::string_view key) const { return style_.child(where, key); }
  std::string child(std::string_view where, std::size_t index) const { return style_.child(where, index); }

  bool object(const Json& j, std::string_view where);  // "must be an object"
  bool array(const Json& j, std::string_view where);   // "must be an array"
  // Refuses keys outside `known` (a misspelt key would otherwise be silently
  // ignored), worded as the style says. A non-object is "must be an object".
  bool only_keys(const Json& j, std::string_view where, std::initializer_list<std::string_view> known);
  // The member `key` of object `j`, or nullptr when absent; a required member
  // that is absent is "missing \"key\"" at `where` (the object's place).
  const Json* member(const Json& j, std::string_view key, std::string_view where, Presence presence);

  bool string(const Json& j, std::string_view where, std::string& out);  // "must be a string"
  // Signed or unsigned integer; one past int64 reads as INT64_MAX, so it stays
  // out of every range and the range check names the allowed one.
  bool integer(const Json& j, std::string_view where, std::int64_t& out);  // "must be an integer"
  bool number(const Json& j, std::string_view where, double& out);         // "must be a number"
  // A number Q16.16 holds (-32768 < v < 32767): outside, it would saturate silently.
  bool fixed(const Json& j, std::string_view where, Fixed& out);  // "is outside -32768..32767"

  // member() then the typed read at child(where, key). An absent optional
  // member leaves `out` as it was and returns true.
  bool string_member(const Json& j, std::string_view key, std::string_view where, std::string& out,
                     Presence presence);
  bool integer_member(const Json& j, std::string_view key, std::string_view where, std::int64_t& out,
                      Presence presence);
  bool number_member(const Json& j, std::string_view key, std::string_view where, double& out,
                     Presence presence);
  bool fixed_member(const Json& j, std::string_view key, std::string_view where, Fixed& out,
                    Presence presence);

  // The header the behavior and motion models open with (new formats should
  // too), in root object `doc`: "format" must be the string `format`
  // ("unknown format \"x\" (expected \"rhp.motion\")") and "version" the
  // integer `supported` (unsupported_version); `version` gets what the file
  // says. Another version may be shaped differently, so callers check the
  // header before reading any other member.
  bool format_and_version(const Json& doc, std::string_view format, std::int64_t supported,
                          std::int64_t& version);

 private:
  std::string source_;
  MessageStyle style_;
  std::string error_;
};

}  // namespace rhp::json
