#include "rhp/json/json_reader.h"

#include <algorithm>
#include <fstream>

namespace rhp::json {
namespace {

// The "[json.exception.parse_error.101] " tag names the library, not the problem.
std::string without_library_tag(std::string what) {
  if (const auto p = what.find("] "); p != std::string::npos) what.erase(0, p + 2);
  return what;
}

// Only counts and keeps the first problem; every value is accepted unseen.
class SyntaxCheck final : public nlohmann::json_sax<Json> {
 public:
  explicit SyntaxCheck(std::size_t max_depth) : max_depth_(max_depth) {}

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return enter(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return leave(); }
  bool start_array(std::size_t) override { return enter(); }
  bool end_array() override { return leave(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
    SyntaxError e;
    // parse_error ids are 1xx; the others a text parse can raise (406, a
    // number overflow) are out_of_range.
    e.kind = ex.id / 100 == 1 ? SyntaxError::Kind::syntax : SyntaxError::Kind::out_of_range;
    e.library_text = ex.what();
    e.message = without_library_tag(e.library_text);
    e.byte = position;
    error = std::move(e);
    return false;
  }

  std::optional<SyntaxError> error;

 private:
  bool enter() {
    if (++depth_ > max_depth_) {
      SyntaxError e;
      e.kind = SyntaxError::Kind::too_deep;
      e.message = "nested deeper than " + std::to_string(max_depth_) + " levels";
      error = std::move(e);
      return false;
    }
    return true;
  }
  bool leave() {
    --depth_;
    return true;
  }

  std::size_t max_depth_;
  std::size_t depth_ = 0;
};

SyntaxError not_valid_json() {
  SyntaxError e;
  e.message = "not valid JSON";
  return e;
}

}  // namespace

std::optional<SyntaxError> check_syntax(std::string_view text, std::size_t max_depth) {
  SyntaxCheck check(max_depth);
  // sax_parse hands every problem to the handler instead of throwing.
  if (!Json::sax_parse(text.begin(), text.end(), &check) || check.error) {
    return check.error ? std::move(check.error) : not_valid_json();
  }
  return std::nullopt;
}

std::optional<SyntaxError> parse(std::string_view text, std::size_t max_depth, Json& out,
                                 const Json::parser_callback_t& callback) {
  if (auto e = check_syntax(text, max_depth)) return e;
  out = Json::parse(text.begin(), text.end(), callback, /*allow_exceptions=*/false);
  // The check passed, so the DOM parse should too; if the two ever disagree,
  // the text is refused rather than read as a discarded value.
  if (out.is_discarded()) return not_valid_json();
  return std::nullopt;
}

std::string pointer_token(std::string_view key, std::size_t max_length) {
  std::string out;
  for (char c : key.substr(0, max_length)) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  if (key.size() > max_length) out += "...";
  return out;
}

std::string child(std::string_view where, std::string_view key, std::size_t max_length) {
  return std::string(where) + "/" + pointer_token(key, max_length);
}

std::string child(std::string_view where, std::size_t index) {
  return std::string(where) + "/" + std::to_string(index);
}

std::string quoted(std::string_view name, std::size_t max_length) {
  const std::string text(name.substr(0, max_length));
  std::string out = Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
  if (name.size() > max_length) out.insert(out.size() - 1, "...");
  return out;
}

std::string MessageStyle::place(std::string_view where) const {
  return std::string(where.empty() ? root : where);
}

std::string MessageStyle::child(std::string_view where, std::string_view key) const {
  return json::child(where, key, max_key_length);
}

std::string MessageStyle::child(std::string_view where, std::size_t index) const {
  return json::child(where, index);
}

std::string MessageStyle::quote(std::string_view name) const {
  if (quoting == Quoting::json) return quoted(name, max_key_length);
  return "\"" + std::string(name.substr(0, max_key_length)) + (name.size() > max_key_length ? "..." : "") +
         "\"";
}

Error MessageStyle::error_at(std::string_view source, std::string_view where, std::string_view what) const {
  return fail(std::string(source) + ": " + place(where) + ": " + std::string(what));
}

std::string unsupported_version(std::int64_t version, std::int64_t supported) {
  return "unsupported version " + std::to_string(version) + " (this build reads version " +
         std::to_string(supported) + ")";
}

Status check_size(std::string_view source, std::uintmax_t bytes, std::size_t max_bytes,
                  std::string_view what) {
  if (bytes <= max_bytes) return {};
  return fail(std::string(source) + ": " + std::to_string(bytes) + " bytes, over the limit of " +
              std::to_string(max_bytes) + " for a " + std::string(what));
}

Status read_file(const std::string& path, std::size_t max_bytes, std::string_view what, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the file (does it exist and is it readable?)");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) return fail(path + ": cannot read the file size");
  if (Status s = check_size(path, static_cast<std::uintmax_t>(size), max_bytes, what); !s) return s;
  in.seekg(0, std::ios::beg);
  out.resize(static_cast<std::size_t>(size));
  if (size > 0 && !in.read(out.data(), size)) return fail(path + ": read error");
  return {};
}

Reader::Reader(std::string_view source, MessageStyle style) : source_(source), style_(style) {}

Error Reader::error() const {
  RHP_ASSERT(failed(), "json::Reader::error() without a problem");
  return fail(error_);
}

bool Reader::error_at(std::string_view where, std::string_view what) {
  if (error_.empty()) error_ = style_.error_at(source_, where, what).message;
  return false;
}

bool Reader::object(const Json& j, std::string_view where) {
  return j.is_object() ? true : error_at(where, "must be an object");
}

bool Reader::array(const Json& j, std::string_view where) {
  return j.is_array() ? true : error_at(where, "must be an array");
}

bool Reader::only_keys(const Json& j, std::string_view where, std::initializer_list<std::string_view> known) {
  // Iterating a non-object would visit the value itself and throw on key().
  if (!object(j, where)) return false;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    if (style_.unknown_key == UnknownKeyAt::object) {
      return error_at(where, "unknown key " + style_.quote(it.key()));
    }
    return error_at(child(where, it.key()), "unknown key");
  }
  return true;
}

const Json* Reader::member(const Json& j, std::string_view key, std::string_view where, Presence presence) {
  const auto it = j.find(key);
  if (it == j.end()) {
    if (presence == Presence::required) error_at(where, "missing " + style_.quote(key));
    return nullptr;
  }
  return &*it;
}

bool Reader::string(const Json& j, std::string_view where, std::string& out) {
  if (!j.is_string()) return error_at(where, "must be a string");
  out = j.get_ref<const std::string&>();
  return true;
}

bool Reader::integer(const Json& j, std::string_view where, std::int64_t& out) {
  if (j.is_number_unsigned()) {
    const auto u = j.get<std::uint64_t>();
    out = u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
              ? std::numeric_limits<std::int64_t>::max()
              : static_cast<std::int64_t>(u);
    return true;
  }
  if (j.is_number_integer()) {
    out = j.get<std::int64_t>();
    return true;
  }
  return error_at(where, "must be an integer");
}

bool Reader::number(const Json& j, std::string_view where, double& out) {
  if (!j.is_number()) return error_at(where, "must be a number");
  out = j.get<double>();
  return true;
}

bool Reader::fixed(const Json& j, std::string_view where, Fixed& out) {
  double v = 0.0;
  if (!number(j, where, v)) return false;
  // Q16.16 holds -32768 .. 32767.99998; a value outside would silently saturate.
  if (!(v > -32768.0 && v < 32767.0)) return error_at(where, "is outside -32768..32767");
  out = Fixed::from_double(v);
  return true;
}

bool Reader::string_member(const Json& j, std::string_view key, std::string_view where, std::string& out,
                           Presence presence) {
  const Json* m = member(j, key, where, presence);
  return m == nullptr ? !failed() : string(*m, child(where, key), out);
}

bool Reader::integer_member(const Json& j, std::string_view key, std::string_view where, std::int64_t& out,
                            Presence presence) {
  const Json* m = member(j, key, where, presence);
  return m == nullptr ? !failed() : integer(*m, child(where, key), out);
}

bool Reader::number_member(const Json& j, std::string_view key, std::string_view where, double& out,
                           Presence presence) {
  const Json* m = member(j, key, where, presence);
  return m == nullptr ? !failed() : number(*m, child(where, key), out);
}

bool Reader::fixed_member(const Json& j, std::string_view key, std::string_view where, Fixed& out,
                          Presence presence) {
  const Json* m = member(j, key, where, presence);
  return m == nullptr ? !failed() : fixed(*m, child(where, key), out);
}

bool Reader::format_and_version(const Json& doc, std::string_view format, std::int64_t supported,
                                std::int64_t& version) {
  std::string said;
  if (!string_member(doc, "format", "", said, kRequired)) return false;
  if (said != format) {
    return error_at(child("", "format"),
                    "unknown format " + style_.quote(said) + " (expected " + style_.quote(format) + ")");
  }
  if (!integer_member(doc, "version", "", version, kRequired)) return false;
  if (version != supported) return error_at(child("", "version"), unsupported_version(version, supported));
  return true;
}

}  // namespace rhp::json
