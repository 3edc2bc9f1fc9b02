#include "rhp/behavior/behavior_model.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <limits>
#include <utility>

#include "rhp/core/binary.h"
#include "rhp/json/json_reader.h"

namespace rhp::behavior {
namespace {

using json::Json;
using json::kOptional;
using json::kRequired;

constexpr int kFormatVersion = 1;
constexpr std::string_view kFormatName = "rhp.behavior";
// A behavior model is a few kilobytes; the caps keep a hostile file from
// costing more than a bounded parse.
constexpr std::size_t kMaxModelBytes = 1 << 20;
constexpr std::string_view kFileKind = "behavior model";  // as messages name it: "... for a behavior model"
constexpr std::size_t kMaxJsonDepth = 16;
constexpr std::int64_t kMaxImportance = 1'000'000;
constexpr std::int64_t kMaxIdleTicks = std::int64_t{30} * 60 * 10;  // ten minutes at 30 Hz
static_assert(kMaxIdleTicks <= std::numeric_limits<std::uint16_t>::max());

// Labels are spelt as the symbol vocabulary spells them (symbol::label_name):
// one vocabulary for model files, transfer rules and transcripts.
bool takes_side(symbol::Label l) {
  return l == symbol::Label::raise_hand || l == symbol::Label::hand_to_waist;
}

std::string in_quotes(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string fixed_text(Fixed v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v.to_double());
  return buf;
}

// --- parse ---------------------------------------------------------------

bool parse_action(json::Reader& p, const Json& j, const std::string& where, RawBehaviorModel::RawAction& a) {
  a.where = where;
  if (!p.object(j, where)) return false;
  if (!p.only_keys(j, where, {"name", "parts", "importance", "trigger", "spontaneous", "ticks"}))
    return false;
  if (!p.string_member(j, "name", where, a.name, kRequired)) return false;

  const Json* parts = p.member(j, "parts", where, kRequired);
  if (parts == nullptr) return false;
  if (!p.array(*parts, where + "/parts")) return false;
  if (parts->size() > static_cast<std::size_t>(body::kBodyPartCount)) {
    return p.error_at(where + "/parts", std::to_string(parts->size()) + " parts, but a body has only " +
                                            std::to_string(body::kBodyPartCount));
  }
  for (std::size_t i = 0; i < parts->size(); ++i) {
    std::string name;
    if (!p.string((*parts)[i], where + "/parts/" + std::to_string(i), name)) return false;
    a.parts.push_back(std::move(name));
  }

  if (!p.integer_member(j, "importance", where, a.importance, kOptional)) return false;

  if (const Json* t = p.member(j, "trigger", where, kOptional)) {
    const std::string tw = where + "/trigger";
    if (!p.object(*t, tw) || !p.only_keys(*t, tw, {"symbol", "side"})) return false;
    if (!p.string_member(*t, "symbol", tw, a.trigger_symbol, kRequired)) return false;
    if (a.trigger_symbol.empty()) return p.error_at(tw + "/symbol", "empty symbol label");
    if (!p.string_member(*t, "side", tw, a.trigger_side, kOptional)) return false;
    if (t->contains("side") && a.trigger_side.empty()) return p.error_at(tw + "/side", "empty side");
  } else if (p.failed()) {
    return false;
  }

  if (const Json* s = p.member(j, "spontaneous", where, kOptional)) {
    const std::string sw = where + "/spontaneous";
    if (!p.object(*s, sw) || !p.only_keys(*s, sw, {"importance", "weight", "mental", "hold"})) return false;
    a.spontaneous = true;
    if (!p.integer_member(*s, "importance", sw, a.spontaneous_importance, kRequired)) return false;
    if (!p.fixed_member(*s, "weight", sw, a.spontaneous_weight, kRequired)) return false;
    if (!p.integer_member(*s, "hold", sw, a.spontaneous_hold, kRequired)) return false;
    if (const Json* m = p.member(*s, "mental", sw, kOptional)) {
      const std::string mw = sw + "/mental";
      if (!p.object(*m, mw)) return false;
      if (m->size() > kMaxMentalParameters) {
        return p.error_at(mw, std::to_string(m->size()) + " weights, over the limit of " +
                                  std::to_string(kMaxMentalParameters));
      }
      // nlohmann's object is a std::map: keys come out sorted, so the order is canonical.
      for (auto it = m->begin(); it != m->end(); ++it) {
        Fixed w;
        if (!p.fixed(it.value(), p.child(mw, it.key()), w)) return false;
        a.spontaneous_mental.emplace_back(it.key(), w);
      }
    } else if (p.failed()) {
      return false;
    }
  } else if (p.failed()) {
    return false;
  }

  const Json* ticks = p.member(j, "ticks", where, kRequired);
  if (ticks == nullptr) return false;
  const std::string kw = where + "/ticks";
  if (!p.object(*ticks, kw) || !p.only_keys(*ticks, kw, {"outward", "hold", "homeward"})) return false;
  if (!p.integer_member(*ticks, "outward", kw, a.outward, kRequired)) return false;
  if (!p.integer_member(*ticks, "hold", kw, a.hold, kOptional)) return false;
  if (!p.integer_member(*ticks, "homeward", kw, a.homeward, kRequired)) return false;
  return true;
}

Expected<RawBehaviorModel> parse_document(const Json& doc, std::string_view source) {
  json::Reader p(source);
  RawBehaviorModel raw;
  raw.source = std::string(source);
  if (!p.object(doc, "")) return p.error();
  if (!p.only_keys(doc, "", {"format", "version", "mental_parameters", "spontaneous", "actions"}))
    return p.error();

  // The version is checked here as well as in build(): another version may be
  // shaped differently, and "unsupported version" says more than the first
  // unknown key would.
  std::int64_t version = 0;
  if (!p.format_and_version(doc, kFormatName, kFormatVersion, version)) return p.error();
  raw.version = kFormatVersion;

  if (const Json* mp = p.member(doc, "mental_parameters", "", kOptional)) {
    if (!p.array(*mp, "/mental_parameters")) return p.error();
    if (mp->size() > kMaxMentalParameters) {
      p.error_at("/mental_parameters", std::to_string(mp->size()) + " mental parameters, over the limit of " +
                                           std::to_string(kMaxMentalParameters));
      return p.error();
    }
    for (std::size_t i = 0; i < mp->size(); ++i) {
      const std::string where = "/mental_parameters/" + std::to_string(i);
      const Json& m = (*mp)[i];
      MentalParameter param;
      if (!p.object(m, where) || !p.only_keys(m, where, {"name", "initial"})) return p.error();
      if (!p.string_member(m, "name", where, param.name, kRequired)) return p.error();
      if (!p.fixed_member(m, "initial", where, param.initial, kRequired)) return p.error();
      raw.mental_parameters.push_back(std::move(param));
    }
  } else if (p.failed()) {
    return p.error();
  }

  if (const Json* sp = p.member(doc, "spontaneous", "", kOptional)) {
    if (!p.object(*sp, "/spontaneous") ||
        !p.only_keys(*sp, "/spontaneous", {"idle_ticks", "chance_per_tick"})) {
      return p.error();
    }
    if (!p.integer_member(*sp, "idle_ticks", "/spontaneous", raw.idle_ticks, kRequired)) return p.error();
    if (!p.fixed_member(*sp, "chance_per_tick", "/spontaneous", raw.spontaneous_chance, kRequired)) {
      return p.error();
    }
  } else if (p.failed()) {
    return p.error();
  }

  const Json* actions = p.member(doc, "actions", "", kRequired);
  if (actions == nullptr) return p.error();
  if (!p.array(*actions, "/actions")) return p.error();
  if (actions->size() > kMaxActions) {
    p.error_at("/actions", std::to_string(actions->size()) + " actions, over the limit of " +
                               std::to_string(kMaxActions));
    return p.error();
  }
  for (std::size_t i = 0; i < actions->size(); ++i) {
    RawBehaviorModel::RawAction a;
    if (!parse_action(p, (*actions)[i], "/actions/" + std::to_string(i), a)) return p.error();
    raw.actions.push_back(std::move(a));
  }
  return raw;
}

// --- build ---------------------------------------------------------------

std::string range_text(std::int64_t v, std::int64_t lo, std::int64_t hi) {
  return std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi);
}

void write_canonical(BinaryWriter& w, const BehaviorModel& m) {
  // The source file name is left out: sites load the same model from different paths.
  w.u32(0x4d504852);  // "RHPM"
  w.u8(static_cast<std::uint8_t>(kFormatVersion));
  auto text = [&w](std::string_view s) {
    w.varuint(s.size());
    w.bytes({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  };
  w.varuint(m.mental_parameters().size());
  for (const MentalParameter& p : m.mental_parameters()) {
    text(p.name);
    w.fixed(p.initial);
  }
  w.u16(m.idle_ticks());
  w.fixed(m.spontaneous_chance());
  w.varuint(m.actions().size());
  for (const Action& a : m.actions()) {
    text(a.name);
    w.u16(a.parts.bits());
    w.i32(a.importance);
    w.boolean(a.symbol_trigger.has_value());
    if (a.symbol_trigger) {
      w.u8(static_cast<std::uint8_t>(a.symbol_trigger->label));
      w.u8(a.symbol_trigger->side ? static_cast<std::uint8_t>(1 + static_cast<int>(*a.symbol_trigger->side))
                                  : 0);
    }
    w.boolean(a.spontaneous.has_value());
    if (a.spontaneous) {
      w.i32(a.spontaneous->importance);
      w.fixed(a.spontaneous->base_weight);
      w.varuint(a.spontaneous->mental_weights.size());
      for (const MentalWeight& mw : a.spontaneous->mental_weights) {
        w.u8(mw.parameter);
        w.fixed(mw.weight);
      }
      w.u16(a.spontaneous->hold);
    }
    w.u16(a.durations.outward);
    w.u16(a.durations.hold);
    w.u16(a.durations.homeward);
  }
}

}  // namespace

const Action& BehaviorModel::action(ActionId id) const {
  RHP_ASSERT(id < actions_.size(), "BehaviorModel::action: id out of range");
  return actions_[id];
}

std::optional<ActionId> BehaviorModel::find(std::string_view name) const {
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (actions_[i].name == name) return static_cast<ActionId>(i);
  }
  return std::nullopt;
}

std::optional<ActionId> BehaviorModel::action_for(const symbol::Symbol& s) const {
  std::optional<symbol::Side> side;
  if (takes_side(s.label)) {
    // A side outside 0/1 cannot be answered; the codec should not let one through.
    if (s.param[0] != 0 && s.param[0] != 1) return std::nullopt;
    side = s.param[0] == 0 ? symbol::Side::left : symbol::Side::right;
  }
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    const auto& t = actions_[i].symbol_trigger;
    if (!t || t->label != s.label) continue;
    // A trigger without a side answers both sides.
    if (!t->side || t->side == side) return static_cast<ActionId>(i);
  }
  return std::nullopt;
}

Expected<RawBehaviorModel> parse_behavior_model(std::string_view json_text, std::string_view source) {
  const std::string src(source);
  try {
    if (Status s = json::check_size(src, json_text.size(), kMaxModelBytes, kFileKind); !s) return s.error();
    Json doc;
    if (const auto e = json::parse(json_text, kMaxJsonDepth, doc)) return fail(src + ": " + e->message);
    return parse_document(doc, source);
  } catch (const std::exception& e) {
    // Only allocation failure should get here; the edge of the module stops it.
    return fail(src + ": cannot parse the behavior model: " + e.what());
  }
}

Expected<BehaviorModel> build(const RawBehaviorModel& raw) {
  const std::string& src = raw.source;
  auto err = [&src](const std::string& where, const std::string& what) {
    return json::MessageStyle{}.error_at(src, where, what);
  };

  if (raw.version != kFormatVersion) {
    return err("/version", json::unsupported_version(raw.version, kFormatVersion));
  }

  BehaviorModel m;
  m.source_ = raw.source;

  if (raw.mental_parameters.size() > kMaxMentalParameters) {
    return err("/mental_parameters", std::to_string(raw.mental_parameters.size()) +
                                         " mental parameters, over the limit of " +
                                         std::to_string(kMaxMentalParameters));
  }
  for (std::size_t i = 0; i < raw.mental_parameters.size(); ++i) {
    const std::string where = "/mental_parameters/" + std::to_string(i);
    const MentalParameter& p = raw.mental_parameters[i];
    if (p.name.empty()) return err(where + "/name", "empty name");
    for (std::size_t k = 0; k < i; ++k) {
      if (raw.mental_parameters[k].name == p.name) {
        return err(where + "/name", "duplicate mental parameter " + in_quotes(p.name) +
                                        " (also /mental_parameters/" + std::to_string(k) + ")");
      }
    }
    m.mental_.push_back(p);
  }

  if (raw.idle_ticks < 0 || raw.idle_ticks > kMaxIdleTicks) {
    return err("/spontaneous/idle_ticks", range_text(raw.idle_ticks, 0, kMaxIdleTicks));
  }
  m.idle_ticks_ = static_cast<std::uint16_t>(raw.idle_ticks);
  if (raw.spontaneous_chance < Fixed() || Fixed::from_int(1) < raw.spontaneous_chance) {
    return err("/spontaneous/chance_per_tick", fixed_text(raw.spontaneous_chance) + " is outside 0..1");
  }
  m.spontaneous_chance_ = raw.spontaneous_chance;

  if (raw.actions.empty()) return err("/actions", "no actions: the avatar could never move");
  if (raw.actions.size() > kMaxActions) {
    return err("/actions", std::to_string(raw.actions.size()) + " actions, over the limit of " +
                               std::to_string(kMaxActions));
  }

  // The lowest symbol importance, for the spontaneous < symbol rule below.
  std::optional<std::int64_t> lowest_symbol;
  std::string lowest_where;
  for (std::size_t i = 0; i < raw.actions.size(); ++i) {
    const auto& a = raw.actions[i];
    if (!a.trigger_symbol.empty() && (!lowest_symbol || a.importance < *lowest_symbol)) {
      lowest_symbol = a.importance;
      lowest_where = a.where.empty() ? "/actions/" + std::to_string(i) : a.where;
    }
  }

  for (std::size_t i = 0; i < raw.actions.size(); ++i) {
    const auto& ra = raw.actions[i];
    const std::string where = ra.where.empty() ? "/actions/" + std::to_string(i) : ra.where;
    Action a;

    if (ra.name.empty()) return err(where + "/name", "empty name");
    for (std::size_t k = 0; k < i; ++k) {
      if (raw.actions[k].name == ra.name) {
        return err(where + "/name", "duplicate action name " + in_quotes(ra.name) + " (also " +
                                        (raw.actions[k].where.empty() ? "/actions/" + std::to_string(k)
                                                                      : raw.actions[k].where) +
                                        ")");
      }
    }
    a.name = ra.name;

    if (ra.parts.empty()) return err(where + "/parts", "no body parts: an action must move something");
    for (std::size_t k = 0; k < ra.parts.size(); ++k) {
      const std::string pw = where + "/parts/" + std::to_string(k);
      const auto part = body::part_from_name(ra.parts[k]);
      if (!part) {
        return err(pw, "unknown body part " + in_quotes(ra.parts[k]) +
                           " (head, torso, left_arm, right_arm, left_hand, right_hand, left_leg, right_leg)");
      }
      if (a.parts.contains(*part)) return err(pw, "duplicate body part " + in_quotes(ra.parts[k]));
      a.parts = a.parts | body::PartMask{*part};
    }

    const bool has_symbol = !ra.trigger_symbol.empty();
    if (!has_symbol && !ra.spontaneous) {
      return err(where, "neither a trigger nor a spontaneous block: nothing would ever plan it");
    }

    if (has_symbol) {
      const auto label = symbol::label_from_name(ra.trigger_symbol);
      if (!label)
        return err(where + "/trigger/symbol", "unknown symbol label " + in_quotes(ra.trigger_symbol));
      SymbolTrigger t;
      t.label = *label;
      if (!ra.trigger_side.empty()) {
        if (!takes_side(*label)) {
          return err(where + "/trigger/side", "only raise_hand and hand_to_waist take a side, not " +
                                                  std::string(symbol::label_name(*label)));
        }
        if (ra.trigger_side == "left") {
          t.side = symbol::Side::left;
        } else if (ra.trigger_side == "right") {
          t.side = symbol::Side::right;
        } else {
          return err(where + "/trigger/side",
                     "unknown side " + in_quotes(ra.trigger_side) + " (left or right)");
        }
      }
      if (ra.importance < 0 || ra.importance > kMaxImportance) {
        return err(where + "/importance", range_text(ra.importance, 0, kMaxImportance));
      }
      a.importance = static_cast<std::int32_t>(ra.importance);
      a.symbol_trigger = t;
    } else if (ra.importance != 0) {
      return err(where + "/importance",
                 "a spontaneous-only action has no symbol importance; set spontaneous.importance instead");
    }

    if (ra.spontaneous) {
      const std::string sw = where + "/spontaneous";
      SpontaneousTrigger s;
      if (ra.spontaneous_importance < 0 || ra.spontaneous_importance > kMaxImportance) {
        return err(sw + "/importance", range_text(ra.spontaneous_importance, 0, kMaxImportance));
      }
      if (lowest_symbol && ra.spontaneous_importance >= *lowest_symbol) {
        return err(sw + "/importance", std::to_string(ra.spontaneous_importance) +
                                           " must be below every symbol importance (the lowest is " +
                                           std::to_string(*lowest_symbol) + ", at " + lowest_where + ")");
      }
      s.importance = static_cast<std::int32_t>(ra.spontaneous_importance);
      s.base_weight = ra.spontaneous_weight;
      for (std::size_t k = 0; k < ra.spontaneous_mental.size(); ++k) {
        const auto& [name, weight] = ra.spontaneous_mental[k];
        const std::string mw = json::child(sw + "/mental", name);
        std::optional<std::size_t> index;
        for (std::size_t p = 0; p < m.mental_.size(); ++p) {
          if (m.mental_[p].name == name) index = p;
        }
        if (!index) return err(mw, "unknown mental parameter " + in_quotes(name));
        for (const MentalWeight& seen : s.mental_weights) {
          if (seen.parameter == *index) return err(mw, "duplicate mental parameter " + in_quotes(name));
        }
        s.mental_weights.push_back({static_cast<std::uint8_t>(*index), weight});
      }
      // Canonical order (by parameter), whatever order the raw model listed them in.
      std::sort(s.mental_weights.begin(), s.mental_weights.end(),
                [](const MentalWeight& x, const MentalWeight& y) { return x.parameter < y.parameter; });
      if (ra.spontaneous_hold < 1 || ra.spontaneous_hold > kMaxDurationTicks) {
        return err(sw + "/hold", range_text(ra.spontaneous_hold, 1, kMaxDurationTicks) +
                                     " (a spontaneous action must end by itself)");
      }
      s.hold = static_cast<std::uint16_t>(ra.spontaneous_hold);
      if (!has_symbol) a.importance = s.importance;
      a.spontaneous = std::move(s);
    }

    const std::string kw = where + "/ticks";
    if (ra.outward < 1 || ra.outward > kMaxDurationTicks) {
      return err(kw + "/outward", range_text(ra.outward, 1, kMaxDurationTicks));
    }
    if (ra.homeward < 1 || ra.homeward > kMaxDurationTicks) {
      return err(kw + "/homeward", range_text(ra.homeward, 1, kMaxDurationTicks));
    }
    if (has_symbol) {
      if (ra.hold < 0 || ra.hold > kMaxDurationTicks) {
        return err(kw + "/hold",
                   range_text(ra.hold, 0, kMaxDurationTicks) + " (0 = until the symbol is released)");
      }
      a.durations.hold = static_cast<std::uint16_t>(ra.hold);
    } else {
      if (ra.hold != 0) {
        return err(kw + "/hold", "a spontaneous-only action holds for spontaneous.hold; remove ticks.hold");
      }
      a.durations.hold = a.spontaneous->hold;
    }
    a.durations.outward = static_cast<std::uint16_t>(ra.outward);
    a.durations.homeward = static_cast<std::uint16_t>(ra.homeward);

    // Two actions answering one symbol would make the choice depend on file order.
    if (a.symbol_trigger) {
      for (std::size_t k = 0; k < m.actions_.size(); ++k) {
        const auto& other = m.actions_[k].symbol_trigger;
        if (!other || other->label != a.symbol_trigger->label) continue;
        if (other->side && a.symbol_trigger->side && other->side != a.symbol_trigger->side) continue;
        const auto& ok = raw.actions[k];
        return err(where + "/trigger",
                   std::string(symbol::label_name(a.symbol_trigger->label)) +
                       (a.symbol_trigger->side ? std::string(" ") + ra.trigger_side : "") +
                       " is already answered by " + in_quotes(m.actions_[k].name) + " (" +
                       (ok.where.empty() ? "/actions/" + std::to_string(k) : ok.where) + ")");
      }
    }
    m.actions_.push_back(std::move(a));
  }

  std::vector<std::uint8_t> bytes;
  BinaryWriter w(bytes);
  write_canonical(w, m);
  m.checksum_ = checksum(bytes);
  return m;
}

Expected<BehaviorModel> load_behavior_model(const std::string& path) {
  try {
    std::string text;
    if (Status s = json::read_file(path, kMaxModelBytes, kFileKind, text); !s) return s.error();
    auto raw = parse_behavior_model(text, path);
    if (!raw) return raw.error();
    return build(*raw);
  } catch (const std::exception& e) {
    return fail(path + ": cannot load the behavior model: " + e.what());
  }
}

}  // namespace rhp::behavior
