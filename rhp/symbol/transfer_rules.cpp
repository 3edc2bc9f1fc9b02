#include "rhp/symbol/transfer_rules.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>

#include <nlohmann/json.hpp>

namespace rhp::symbol {
namespace {

using json = nlohmann::json;

constexpr std::array<std::string_view, kParameterCount> kParameterNames = {
    "participant", "direction", "yaw", "pitch", "position", "velocity"};

// Messages quote names from the file; a pathological name is shortened so the
// message stays readable, and invalid UTF-8 (possible from a hand-built Raw) is
// replaced rather than thrown on.
constexpr std::size_t kMaxQuotedLength = 64;

std::string quote_name(std::string_view s) {
  std::string text(s.substr(0, kMaxQuotedLength));
  std::string out = json(text).dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > kMaxQuotedLength) out.insert(out.size() - 1, "...");
  return out;
}

// One reference token of a JSON pointer (RFC 6901: ~ and / escaped).
std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key.substr(0, kMaxQuotedLength)) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  if (key.size() > kMaxQuotedLength) out += "...";
  return out;
}

std::string child(const std::string& where, std::string_view key) { return where + "/" + pointer_token(key); }
std::string child(const std::string& where, std::size_t i) { return where + "/" + std::to_string(i); }
std::string at(const std::string& where) { return where.empty() ? "(root)" : where; }

Error error_at(std::string_view source, const std::string& where, const std::string& what) {
  return fail(std::string(source) + ": " + at(where) + ": " + what);
}

// The parts a parameter's receiver synthesises motion for. Sending the
// parameter while such a part travels raw would have two sources drive one
// part (paper 3.2: for dance training the legs go raw *instead of* walking's
// synthesis). Position only places the avatar, so it is no conflict.
body::PartMask synthesised_parts(Label l, Parameter p) {
  if (l == Label::walking && p == Parameter::velocity) {
    return body::PartMask{body::BodyPart::left_leg, body::BodyPart::right_leg};
  }
  return {};
}

std::string part_list(body::PartMask parts) {
  std::string out;
  for (int i = 0; i < body::kBodyPartCount; ++i) {
    const auto p = static_cast<body::BodyPart>(i);
    if (!parts.contains(p)) continue;
    if (!out.empty()) out += ", ";
    out += body::part_name(p);
  }
  return out;
}

std::string parameter_list(Label l) {
  std::string out;
  for (int i = 0; i < kParameterCount; ++i) {
    const auto p = static_cast<Parameter>(i);
    if (!has_parameter(l, p)) continue;
    if (!out.empty()) out += ", ";
    out += parameter_name(p);
  }
  return out.empty() ? "none" : out;
}

bool valid_situation_name(std::string_view name) {
  if (name.empty() || name.size() > kMaxSituationNameLength) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// ---- JSON → Raw ----

// nlohmann keeps the last of duplicate keys silently; a rules file that lists
// "walking" twice is a mistake to report, so the parse callback tracks the keys
// of every open object and remembers the first duplicate with its pointer.
class DuplicateKeyFinder {
 public:
  bool on_event(json::parse_event_t event, const json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames_.emplace_back();
        break;
      case json::parse_event_t::array_start:
        frames_.emplace_back();
        frames_.back().array = true;
        break;
      case json::parse_event_t::key: {
        Frame& top = frames_.back();
        const auto& key = parsed.get_ref<const std::string&>();
        if (!top.keys.insert(key).second && !found_) found_ = pointer() + ": duplicate key " + quote_name(key);
        top.key = key;
        break;
      }
      case json::parse_event_t::value:
        element_done();
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames_.pop_back();
        element_done();
        break;
    }
    return true;
  }
  // "/situations/0: duplicate key "name"", once one is seen.
  const std::optional<std::string>& found() const { return found_; }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };
  void element_done() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  // Pointer of the innermost open object (the one holding the duplicate).
  std::string pointer() const {
    std::string out;
    for (std::size_t i = 0; i + 1 < frames_.size(); ++i) {
      out = frames_[i].array ? child(out, frames_[i].index) : child(out, frames_[i].key);
    }
    return at(out);
  }
  std::vector<Frame> frames_;
  std::optional<std::string> found_;
};

class RawParser {
 public:
  explicit RawParser(std::string_view source) : source_(source) {}

  Expected<RawTransferRules> parse(const json& root) {
    RawTransferRules raw;
    raw.source = std::string(source_);
    if (!object(root, "", {"version", "situations", "description"})) return take();
    if (!require(root, "", "version") || !require(root, "", "situations")) return take();
    if (!integer(root["version"], "/version", raw.version)) return take();
    if (root.contains("description") && !string(root["description"], "/description", nullptr)) return take();
    const json& situations = root["situations"];
    if (!situations.is_array()) return fail_at("/situations", "must be an array");
    // Checked before reading, so a huge list is not copied first.
    if (situations.size() > kMaxSituations) {
      return fail_at("/situations", std::to_string(situations.size()) + " situations, the limit is " +
                                         std::to_string(kMaxSituations));
    }
    for (std::size_t i = 0; i < situations.size(); ++i) {
      RawTransferRules::RawSituation s;
      if (!situation(situations[i], child("/situations", i), s)) return take();
      raw.situations.push_back(std::move(s));
    }
    return raw;
  }

 private:
  bool situation(const json& j, const std::string& where, RawTransferRules::RawSituation& out) {
    out.where = where;
    if (!object(j, where, {"name", "description", "symbols", "raw"})) return false;
    if (!require(j, where, "name") || !require(j, where, "symbols")) return false;
    if (!string(j["name"], child(where, "name"), &out.name)) return false;
    if (j.contains("description") && !string(j["description"], child(where, "description"), nullptr)) return false;
    const std::string symbols_at = child(where, "symbols");
    const json& symbols = j["symbols"];
    if (!symbols.is_object()) return error(symbols_at, "must be an object (symbol label -> parameters sent)");
    for (const auto& [label, params] : symbols.items()) {
      RawTransferRules::RawSymbolRule rule;
      rule.label = label;
      if (!strings(params, child(symbols_at, label), rule.parameters)) return false;
      out.symbols.push_back(std::move(rule));
    }
    if (j.contains("raw")) {
      const std::string raw_at = child(where, "raw");
      const json& raw = j["raw"];
      if (!object(raw, raw_at, {"parts", "rate_divisor"})) return false;
      if (!require(raw, raw_at, "parts")) return false;
      if (!strings(raw["parts"], child(raw_at, "parts"), out.raw_parts)) return false;
      if (raw.contains("rate_divisor") &&
          !integer(raw["rate_divisor"], child(raw_at, "rate_divisor"), out.raw_rate_divisor)) {
        return false;
      }
      // Said here, where the shape is known: an empty "raw" is a file mistake.
      if (out.raw_parts.empty()) {
        return error(child(raw_at, "parts"), "is empty; leave out \"raw\" when no part travels raw");
      }
    }
    return true;
  }

  bool object(const json& j, const std::string& where, std::initializer_list<std::string_view> keys) {
    if (!j.is_object()) return error(where, "must be an object");
    for (const auto& [key, value] : j.items()) {
      if (std::find(keys.begin(), keys.end(), key) == keys.end()) return error(where, "unknown key " + quote_name(key));
    }
    return true;
  }
  bool require(const json& j, const std::string& where, const char* key) {
    if (!j.contains(key)) return error(where, "missing " + quote_name(key));
    return true;
  }
  bool string(const json& j, const std::string& where, std::string* out) {
    if (!j.is_string()) return error(where, "must be a string");
    if (out != nullptr) *out = j.get<std::string>();
    return true;
  }
  bool strings(const json& j, const std::string& where, std::vector<std::string>& out) {
    if (!j.is_array()) return error(where, "must be an array of strings");
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string s;
      if (!string(j[i], child(where, i), &s)) return false;
      out.push_back(std::move(s));
    }
    return true;
  }
  bool integer(const json& j, const std::string& where, std::int64_t& out) {
    if (!j.is_number_integer()) return error(where, "must be an integer");
    // Unsigned values past int64 are out of every range anyway; clamp, do not wrap.
    out = j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)
              ? INT64_MAX
              : j.get<std::int64_t>();
    return true;
  }

  bool error(const std::string& where, const std::string& what) {
    error_ = error_at(source_, where, what);
    return false;
  }
  Error fail_at(const std::string& where, const std::string& what) {
    error(where, what);
    return take();
  }
  Error take() { return std::move(error_); }

  std::string_view source_;
  Error error_;
};

}  // namespace

// ---- Raw → TransferRules ----

class TransferRulesBuilder {
 public:
  static Expected<TransferRules> build(const RawTransferRules& raw) {
    const std::string& src = raw.source;
    if (raw.version != kTransferRulesVersion) {
      return error_at(src, "/version", "unsupported version " + std::to_string(raw.version) +
                                           " (this build reads version " + std::to_string(kTransferRulesVersion) +
                                           ")");
    }
    if (raw.situations.size() > kMaxSituations) {
      return error_at(src, "/situations", std::to_string(raw.situations.size()) +
                                              " situations, the limit is " + std::to_string(kMaxSituations));
    }
    TransferRules rules;
    rules.source_ = src;
    for (std::size_t i = 0; i < raw.situations.size(); ++i) {
      const auto& rs = raw.situations[i];
      const std::string where = rs.where.empty() ? child("/situations", i) : rs.where;
      Situation s;
      if (!valid_situation_name(rs.name)) {
        return error_at(src, child(where, "name"),
                        "situation name " + quote_name(rs.name) + " must be 1.." +
                            std::to_string(kMaxSituationNameLength) + " characters of a-z, 0-9 and _");
      }
      for (std::size_t k = 0; k < i; ++k) {
        if (raw.situations[k].name == rs.name) {
          const auto& first = raw.situations[k].where.empty() ? child("/situations", k) : raw.situations[k].where;
          return error_at(src, child(where, "name"),
                          "duplicate situation " + quote_name(rs.name) + " (first at " + first + ")");
        }
      }
      s.name_ = rs.name;

      for (std::size_t k = 0; k < rs.raw_parts.size(); ++k) {
        const std::string part_at = child(child(child(where, "raw"), "parts"), k);
        const auto part = body::part_from_name(rs.raw_parts[k]);
        if (!part) {
          return error_at(src, part_at, "unknown body part " + quote_name(rs.raw_parts[k]) + " (body parts: " +
                                            part_list(body::PartMask::all()) + ")");
        }
        if (s.raw_parts_.contains(*part)) {
          return error_at(src, part_at, "body part " + quote_name(rs.raw_parts[k]) + " listed twice");
        }
        s.raw_parts_ = s.raw_parts_ | body::PartMask{*part};
      }
      if (rs.raw_rate_divisor < 1 || rs.raw_rate_divisor > kMaxRawRateDivisor) {
        return error_at(src, child(child(where, "raw"), "rate_divisor"),
                        std::to_string(rs.raw_rate_divisor) + " is outside 1.." + std::to_string(kMaxRawRateDivisor));
      }
      // Without raw parts the divisor means nothing; keep the canonical form unique.
      s.raw_rate_divisor_ = s.raw_parts_.empty() ? 1 : static_cast<int>(rs.raw_rate_divisor);

      const std::string symbols_at = child(where, "symbols");
      for (const auto& rule : rs.symbols) {
        const std::string label_at = child(symbols_at, rule.label);
        const auto label = label_from_name(rule.label);
        if (!label) return error_at(src, symbols_at, "unknown symbol label " + quote_name(rule.label));
        if (s.sends(*label)) return error_at(src, symbols_at, "symbol label " + quote_name(rule.label) + " listed twice");
        s.sent_labels_ = static_cast<std::uint8_t>(s.sent_labels_ | Situation::label_bit(*label));
        ParameterMask mask = 0;
        for (std::size_t k = 0; k < rule.parameters.size(); ++k) {
          const std::string param_at = child(label_at, k);
          const auto param = parameter_from_name(rule.parameters[k]);
          if (!param || !has_parameter(*label, *param)) {
            return error_at(src, param_at, "unknown parameter " + quote_name(rule.parameters[k]) + " for " +
                                               rule.label + " (" + rule.label + " has: " + parameter_list(*label) +
                                               ")");
          }
          if ((mask & parameter_bit(*param)) != 0) {
            return error_at(src, param_at, "parameter " + quote_name(rule.parameters[k]) + " listed twice");
          }
          const body::PartMask clash = synthesised_parts(*label, *param) & s.raw_parts_;
          if (!clash.empty()) {
            return error_at(src, param_at,
                            rule.label + " " + quote_name(rule.parameters[k]) + " synthesises " + part_list(clash) +
                                ", which this situation sends raw; withhold it or send those parts as symbols");
          }
          mask = static_cast<ParameterMask>(mask | parameter_bit(*param));
        }
        s.parameters_[Situation::index(*label)] = mask;
      }
      rules.situations_.push_back(std::move(s));
    }
    std::sort(rules.situations_.begin(), rules.situations_.end(),
              [](const Situation& a, const Situation& b) { return a.name_ < b.name_; });
    std::vector<std::uint8_t> bytes;
    BinaryWriter w(bytes);
    rules.write_canonical(w);
    rules.checksum_ = rhp::checksum(bytes);
    return rules;
  }
};

std::string_view parameter_name(Parameter p) {
  const auto i = static_cast<std::size_t>(p);
  return i < kParameterNames.size() ? kParameterNames[i] : "unknown";
}

std::optional<Parameter> parameter_from_name(std::string_view name) {
  for (int i = 0; i < kParameterCount; ++i) {
    if (kParameterNames[i] == name) return static_cast<Parameter>(i);
  }
  return std::nullopt;
}

bool has_parameter(Label l, Parameter p) {
  switch (l) {
    case Label::pointing:
      return p == Parameter::participant || p == Parameter::direction;
    case Label::head_turn:
      return p == Parameter::participant || p == Parameter::yaw || p == Parameter::pitch;
    case Label::walking:
      return p == Parameter::position || p == Parameter::velocity;
    case Label::hands_up:
    case Label::raise_hand:
    case Label::folding_arms:
    case Label::hand_to_waist:
    case Label::say:
      return false;
  }
  return false;
}

std::optional<Symbol> apply(const Situation& situation, const Symbol& s) {
  if (!situation.sends(s.label)) return std::nullopt;
  Symbol out = s;
  const auto sends = [&](Parameter p) { return situation.sends(s.label, p); };
  const auto drop_target = [&] {
    out.form = TargetForm::none;
    out.param = {};
  };
  switch (s.label) {
    case Label::pointing:
      if (s.form == TargetForm::participant && !sends(Parameter::participant)) drop_target();
      if (s.form == TargetForm::direction && !sends(Parameter::direction)) drop_target();
      break;
    case Label::head_turn:
      if (s.form == TargetForm::participant && !sends(Parameter::participant)) drop_target();
      if (s.form == TargetForm::direction) {
        if (!sends(Parameter::yaw) && !sends(Parameter::pitch)) {
          drop_target();
        } else {
          if (!sends(Parameter::yaw)) out.param[0] = 0;
          if (!sends(Parameter::pitch)) out.param[1] = 0;
        }
      }
      break;
    case Label::walking:
      if (!sends(Parameter::position)) out.param[0] = out.param[1] = 0;
      if (!sends(Parameter::velocity)) out.param[2] = out.param[3] = 0;
      break;
    case Label::hands_up:
    case Label::raise_hand:
    case Label::folding_arms:
    case Label::hand_to_waist:
    case Label::say:
      break;
  }
  return out;
}

const Situation* TransferRules::situation(std::string_view name) const {
  const auto it = std::lower_bound(situations_.begin(), situations_.end(), name,
                                   [](const Situation& s, std::string_view n) { return s.name() < n; });
  return it != situations_.end() && it->name() == name ? &*it : nullptr;
}

void TransferRules::write_canonical(BinaryWriter& w) const {
  w.u8(static_cast<std::uint8_t>(kTransferRulesVersion));
  w.varuint(situations_.size());
  for (const Situation& s : situations_) {
    w.varuint(s.name().size());
    w.bytes(std::span(reinterpret_cast<const std::uint8_t*>(s.name().data()), s.name().size()));
    for (int l = 0; l < kLabelCount; ++l) {
      const auto label = static_cast<Label>(l);
      w.boolean(s.sends(label));
      w.u8(s.parameters(label));
    }
    w.u16(s.raw_parts().bits());
    w.u8(static_cast<std::uint8_t>(s.raw_rate_divisor()));
  }
}

Expected<RawTransferRules> parse_transfer_rules(std::string_view json_text, std::string_view source) {
  // nlohmann throws; nothing of it leaves this function.
  try {
    DuplicateKeyFinder duplicates;
    const json root = json::parse(
        json_text.begin(), json_text.end(),
        [&](int, json::parse_event_t event, json& parsed) { return duplicates.on_event(event, parsed); });
    if (duplicates.found()) return fail(std::string(source) + ": " + *duplicates.found());
    return RawParser(source).parse(root);
  } catch (const json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 3, column 5: ..."; keep from "parse error".
    std::string_view what = e.what();
    if (const auto pos = what.find("] "); pos != std::string_view::npos) what.remove_prefix(pos + 2);
    return fail(std::string(source) + ": invalid JSON: " + std::string(what));
  } catch (const std::exception& e) {
    return fail(std::string(source) + ": cannot read the transfer rules: " + e.what());
  }
}

Expected<TransferRules> build(const RawTransferRules& raw) {
  try {
    return TransferRulesBuilder::build(raw);
  } catch (const std::exception& e) {  // only allocation can throw here
    return fail(raw.source + ": cannot build the transfer rules: " + e.what());
  }
}

Expected<TransferRules> load_transfer_rules(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fail(path + ": cannot read the transfer rules file (" + ec.message() + ")");
  if (size > kMaxTransferRulesFileBytes) {
    return fail(path + ": " + std::to_string(size) + " bytes is over the limit of " +
                std::to_string(kMaxTransferRulesFileBytes) + " for a transfer rules file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open the transfer rules file");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return fail(path + ": error while reading the transfer rules file");
  auto raw = parse_transfer_rules(text, path);
  if (!raw) return raw.error();
  return build(*raw);
}

std::string to_json(const TransferRules& rules) {
  json root = json::object();
  root["version"] = kTransferRulesVersion;
  json situations = json::array();
  for (const Situation& s : rules.situations()) {
    json j = json::object();
    j["name"] = s.name();
    json symbols = json::object();
    for (int l = 0; l < kLabelCount; ++l) {
      const auto label = static_cast<Label>(l);
      if (!s.sends(label)) continue;
      json params = json::array();
      for (int p = 0; p < kParameterCount; ++p) {
        if (s.sends(label, static_cast<Parameter>(p))) params.push_back(parameter_name(static_cast<Parameter>(p)));
      }
      symbols[std::string(label_name(label))] = std::move(params);
    }
    j["symbols"] = std::move(symbols);
    if (!s.raw_parts().empty()) {
      json parts = json::array();
      for (int p = 0; p < body::kBodyPartCount; ++p) {
        const auto part = static_cast<body::BodyPart>(p);
        if (s.raw_parts().contains(part)) parts.push_back(body::part_name(part));
      }
      j["raw"] = {{"parts", std::move(parts)}, {"rate_divisor", s.raw_rate_divisor()}};
    }
    situations.push_back(std::move(j));
  }
  root["situations"] = std::move(situations);
  // Names were validated as a-z 0-9 _, so dumping cannot meet invalid UTF-8.
  return root.dump(2) + "\n";
}

}  // namespace rhp::symbol
