#include "rhp/symbol/transfer_rules.h"

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <system_error>

#include "rhp/json/json_reader.h"

namespace rhp::symbol {
namespace {

using json::Json;
using json::kRequired;

constexpr std::array<std::string_view, kParameterCount> kParameterNames = {
    "participant", "direction", "yaw", "pitch", "position", "velocity"};

// Messages quote names from the file; a pathological name is shortened so the
// message stays readable, and invalid UTF-8 (possible from a hand-built Raw) is
// replaced rather than thrown on. The root is "(root)", and an unknown key is
// named at its object.
constexpr std::size_t kMaxQuotedLength = 64;
constexpr json::MessageStyle kStyle{"(root)", kMaxQuotedLength, json::UnknownKeyAt::object,
                                    json::Quoting::json};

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
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'; });
}

// ---- JSON → Raw ----

// nlohmann keeps the last of duplicate keys silently; a rules file that lists
// "walking" twice is a mistake to report, so the parse callback tracks the keys
// of every open object and remembers the first duplicate with its pointer.
class DuplicateKeyFinder {
 public:
  bool on_event(Json::parse_event_t event, const Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        frames_.emplace_back();
        break;
      case Json::parse_event_t::array_start:
        frames_.emplace_back();
        frames_.back().array = true;
        break;
      case Json::parse_event_t::key: {
        Frame& top = frames_.back();
        const auto& key = parsed.get_ref<const std::string&>();
        if (!top.keys.insert(key).second && !found_)
          found_ = pointer() + ": duplicate key " + kStyle.quote(key);
        top.key = key;
        break;
      }
      case Json::parse_event_t::value:
        element_done();
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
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
      out = frames_[i].array ? kStyle.child(out, frames_[i].index) : kStyle.child(out, frames_[i].key);
    }
    return kStyle.place(out);
  }
  std::vector<Frame> frames_;
  std::optional<std::string> found_;
};

class RawParser {
 public:
  explicit RawParser(std::string_view source) : source_(source), p_(source, kStyle) {}

  Expected<RawTransferRules> parse(const Json& root) {
    RawTransferRules raw;
    raw.source = std::string(source_);
    if (!object(root, "", {"version", "situations", "description"})) return p_.error();
    // Both required members are looked for before either is read, so a file
    // missing one hears of that first.
    const Json* version = p_.member(root, "version", "", kRequired);
    if (version == nullptr || p_.member(root, "situations", "", kRequired) == nullptr) return p_.error();
    if (!p_.integer(*version, "/version", raw.version)) return p_.error();
    if (!description(root, "")) return p_.error();
    const Json& situations = root["situations"];
    if (!p_.array(situations, "/situations")) return p_.error();
    // Checked before reading, so a huge list is not copied first.
    if (situations.size() > kMaxSituations) {
      p_.error_at("/situations", std::to_string(situations.size()) + " situations, the limit is " +
                                     std::to_string(kMaxSituations));
      return p_.error();
    }
    for (std::size_t i = 0; i < situations.size(); ++i) {
      RawTransferRules::RawSituation s;
      if (!situation(situations[i], kStyle.child("/situations", i), s)) return p_.error();
      raw.situations.push_back(std::move(s));
    }
    return raw;
  }

 private:
  bool situation(const Json& j, const std::string& where, RawTransferRules::RawSituation& out) {
    out.where = where;
    if (!object(j, where, {"name", "description", "symbols", "raw"})) return false;
    const Json* name = p_.member(j, "name", where, kRequired);
    if (name == nullptr || p_.member(j, "symbols", where, kRequired) == nullptr) return false;
    if (!p_.string(*name, kStyle.child(where, "name"), out.name)) return false;
    if (!description(j, where)) return false;
    const std::string symbols_at = kStyle.child(where, "symbols");
    const Json& symbols = j["symbols"];
    if (!symbols.is_object())
      return p_.error_at(symbols_at, "must be an object (symbol label -> parameters sent)");
    for (const auto& [label, params] : symbols.items()) {
      RawTransferRules::RawSymbolRule rule;
      rule.label = label;
      if (!strings(params, kStyle.child(symbols_at, label), rule.parameters)) return false;
      out.symbols.push_back(std::move(rule));
    }
    if (j.contains("raw")) {
      const std::string raw_at = kStyle.child(where, "raw");
      const Json& raw = j["raw"];
      if (!object(raw, raw_at, {"parts", "rate_divisor"})) return false;
      const Json* parts = p_.member(raw, "parts", raw_at, kRequired);
      if (parts == nullptr || !strings(*parts, kStyle.child(raw_at, "parts"), out.raw_parts)) return false;
      if (!p_.integer_member(raw, "rate_divisor", raw_at, out.raw_rate_divisor, json::kOptional))
        return false;
      // Said here, where the shape is known: an empty "raw" is a file mistake.
      if (out.raw_parts.empty()) {
        return p_.error_at(kStyle.child(raw_at, "parts"),
                           "is empty; leave out \"raw\" when no part travels raw");
      }
    }
    return true;
  }

  // An object with no key outside `keys`.
  bool object(const Json& j, const std::string& where, std::initializer_list<std::string_view> keys) {
    return p_.object(j, where) && p_.only_keys(j, where, keys);
  }
  // "description" is for people: any string, never read.
  bool description(const Json& j, const std::string& where) {
    std::string ignored;
    return p_.string_member(j, "description", where, ignored, json::kOptional);
  }
  bool strings(const Json& j, const std::string& where, std::vector<std::string>& out) {
    if (!j.is_array()) return p_.error_at(where, "must be an array of strings");
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string s;
      if (!p_.string(j[i], kStyle.child(where, i), s)) return false;
      out.push_back(std::move(s));
    }
    return true;
  }
  std::string_view source_;
  json::Reader p_;
};

}  // namespace

// ---- Raw → TransferRules ----

class TransferRulesBuilder {
 public:
  static Expected<TransferRules> build(const RawTransferRules& raw) {
    const std::string& src = raw.source;
    if (raw.version != kTransferRulesVersion) {
      return kStyle.error_at(src, "/version", json::unsupported_version(raw.version, kTransferRulesVersion));
    }
    if (raw.situations.size() > kMaxSituations) {
      return kStyle.error_at(src, "/situations",
                             std::to_string(raw.situations.size()) + " situations, the limit is " +
                                 std::to_string(kMaxSituations));
    }
    TransferRules rules;
    rules.source_ = src;
    for (std::size_t i = 0; i < raw.situations.size(); ++i) {
      const auto& rs = raw.situations[i];
      const std::string where = rs.where.empty() ? kStyle.child("/situations", i) : rs.where;
      Situation s;
      if (!valid_situation_name(rs.name)) {
        return kStyle.error_at(src, kStyle.child(where, "name"),
                               "situation name " + kStyle.quote(rs.name) + " must be 1.." +
                                   std::to_string(kMaxSituationNameLength) + " characters of a-z, 0-9 and _");
      }
      for (std::size_t k = 0; k < i; ++k) {
        if (raw.situations[k].name == rs.name) {
          const auto& first =
              raw.situations[k].where.empty() ? kStyle.child("/situations", k) : raw.situations[k].where;
          return kStyle.error_at(
              src, kStyle.child(where, "name"),
              "duplicate situation " + kStyle.quote(rs.name) + " (first at " + first + ")");
        }
      }
      s.name_ = rs.name;

      for (std::size_t k = 0; k < rs.raw_parts.size(); ++k) {
        const std::string part_at = kStyle.child(kStyle.child(kStyle.child(where, "raw"), "parts"), k);
        const auto part = body::part_from_name(rs.raw_parts[k]);
        if (!part) {
          return kStyle.error_at(src, part_at,
                                 "unknown body part " + kStyle.quote(rs.raw_parts[k]) +
                                     " (body parts: " + body::to_string(body::PartMask::all()) + ")");
        }
        if (s.raw_parts_.contains(*part)) {
          return kStyle.error_at(src, part_at,
                                 "body part " + kStyle.quote(rs.raw_parts[k]) + " listed twice");
        }
        s.raw_parts_ = s.raw_parts_ | body::PartMask{*part};
      }
      if (rs.raw_rate_divisor < 1 || rs.raw_rate_divisor > kMaxRawRateDivisor) {
        return kStyle.error_at(
            src, kStyle.child(kStyle.child(where, "raw"), "rate_divisor"),
            std::to_string(rs.raw_rate_divisor) + " is outside 1.." + std::to_string(kMaxRawRateDivisor));
      }
      // Without raw parts the divisor means nothing; keep the canonical form unique.
      s.raw_rate_divisor_ = s.raw_parts_.empty() ? 1 : static_cast<int>(rs.raw_rate_divisor);

      const std::string symbols_at = kStyle.child(where, "symbols");
      for (const auto& rule : rs.symbols) {
        const std::string label_at = kStyle.child(symbols_at, rule.label);
        const auto label = label_from_name(rule.label);
        if (!label)
          return kStyle.error_at(src, symbols_at, "unknown symbol label " + kStyle.quote(rule.label));
        if (s.sends(*label))
          return kStyle.error_at(src, symbols_at,
                                 "symbol label " + kStyle.quote(rule.label) + " listed twice");
        s.sent_labels_ = static_cast<std::uint8_t>(s.sent_labels_ | Situation::label_bit(*label));
        ParameterMask mask = 0;
        for (std::size_t k = 0; k < rule.parameters.size(); ++k) {
          const std::string param_at = kStyle.child(label_at, k);
          const auto param = parameter_from_name(rule.parameters[k]);
          if (!param || !has_parameter(*label, *param)) {
            return kStyle.error_at(src, param_at,
                                   "unknown parameter " + kStyle.quote(rule.parameters[k]) + " for " +
                                       rule.label + " (" + rule.label + " has: " + parameter_list(*label) +
                                       ")");
          }
          if ((mask & parameter_bit(*param)) != 0) {
            return kStyle.error_at(src, param_at,
                                   "parameter " + kStyle.quote(rule.parameters[k]) + " listed twice");
          }
          const body::PartMask clash = synthesised_parts(*label, *param) & s.raw_parts_;
          if (!clash.empty()) {
            return kStyle.error_at(
                src, param_at,
                rule.label + " " + kStyle.quote(rule.parameters[k]) + " synthesises " +
                    body::to_string(clash) +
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
  // Only allocation can throw here; nothing of it leaves this function.
  try {
    DuplicateKeyFinder duplicates;
    Json root;
    // No depth cap, as before: a rules file's values are at most five deep, so
    // the reader refuses any deeper document, and nlohmann parses and frees
    // documents without recursion.
    const auto e = json::parse(
        json_text, json::kUnlimitedDepth, root,
        [&](int, Json::parse_event_t event, Json& parsed) { return duplicates.on_event(event, parsed); });
    if (e && e->kind == json::SyntaxError::Kind::out_of_range) {
      // A value the library refuses (a number overflow) has always been
      // reported in the library's full words.
      return fail(std::string(source) + ": cannot read the transfer rules: " + e->library_text);
    }
    if (e) return fail(std::string(source) + ": invalid JSON: " + e->message);
    if (duplicates.found()) return fail(std::string(source) + ": " + *duplicates.found());
    return RawParser(source).parse(root);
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
  Json root = Json::object();
  root["version"] = kTransferRulesVersion;
  Json situations = Json::array();
  for (const Situation& s : rules.situations()) {
    Json j = Json::object();
    j["name"] = s.name();
    Json symbols = Json::object();
    for (int l = 0; l < kLabelCount; ++l) {
      const auto label = static_cast<Label>(l);
      if (!s.sends(label)) continue;
      Json params = Json::array();
      for (int p = 0; p < kParameterCount; ++p) {
        if (s.sends(label, static_cast<Parameter>(p)))
          params.push_back(parameter_name(static_cast<Parameter>(p)));
      }
      symbols[std::string(label_name(label))] = std::move(params);
    }
    j["symbols"] = std::move(symbols);
    if (!s.raw_parts().empty()) {
      Json parts = Json::array();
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
