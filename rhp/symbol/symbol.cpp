#include "rhp/symbol/symbol.h"

#include <array>

namespace rhp::symbol {
namespace {

constexpr std::array<std::string_view, kLabelCount> kLabelNames = {
    "pointing", "hands_up", "raise_hand", "head_turn", "walking", "folding_arms", "hand_to_waist", "say",
};
constexpr std::array<std::string_view, kTargetFormCount> kFormNames = {"none", "participant", "direction"};

constexpr int kMaxDirection = 127;
constexpr int kMaxYaw = 180;
constexpr int kMaxPitch = 90;
constexpr int kMaxToken = 32767;

bool known(Label l) { return static_cast<int>(l) < kLabelCount; }
bool known(TargetForm f) { return static_cast<int>(f) < kTargetFormCount; }

// How many leading params a label/form uses; the rest must be 0.
int used_params(Label l, TargetForm f) {
  switch (l) {
    case Label::pointing:
      return f == TargetForm::participant ? 1 : f == TargetForm::direction ? 3 : 0;
    case Label::head_turn:
      return f == TargetForm::participant ? 1 : f == TargetForm::direction ? 2 : 0;
    case Label::raise_hand:
    case Label::hand_to_waist:
    case Label::say:
      return 1;
    case Label::walking:
      return 4;
    case Label::hands_up:
    case Label::folding_arms:
      return 0;
  }
  return 0;
}

std::string in_label(Label l, const std::string& reason) {
  return std::string(label_name(l)) + ": " + reason;
}

std::string join(const Symbol& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) {
    if (i > 0) out += ',';
    out += std::to_string(s.param[i]);
  }
  return out;
}

}  // namespace

std::string_view label_name(Label l) { return known(l) ? kLabelNames[static_cast<int>(l)] : "unknown"; }

std::optional<Label> label_from_name(std::string_view name) {
  for (int i = 0; i < kLabelCount; ++i) {
    if (kLabelNames[i] == name) return static_cast<Label>(i);
  }
  return std::nullopt;
}

std::string_view form_name(TargetForm f) { return known(f) ? kFormNames[static_cast<int>(f)] : "unknown"; }

std::string_view side_name(Side s) {
  switch (s) {
    case Side::left:
      return "left";
    case Side::right:
      return "right";
  }
  return "unknown";
}

bool takes_form(Label l, TargetForm f) {
  if (!known(f)) return false;
  if (l == Label::pointing || l == Label::head_turn) return true;
  return f == TargetForm::none;
}

Symbol Symbol::pointing_at(ParticipantId p) {
  Symbol s;
  s.label = Label::pointing;
  s.form = TargetForm::participant;
  s.param[0] = p;
  return s;
}

Symbol Symbol::pointing_toward(std::int16_t dx, std::int16_t dy, std::int16_t dz) {
  Symbol s;
  s.label = Label::pointing;
  s.form = TargetForm::direction;
  s.param = {dx, dy, dz, 0};
  return s;
}

Symbol Symbol::hands_up() {
  Symbol s;
  s.label = Label::hands_up;
  return s;
}

Symbol Symbol::raise_hand(Side side) {
  Symbol s;
  s.label = Label::raise_hand;
  s.param[0] = static_cast<std::int16_t>(side);
  return s;
}

Symbol Symbol::head_turn_to(ParticipantId p) {
  Symbol s;
  s.label = Label::head_turn;
  s.form = TargetForm::participant;
  s.param[0] = p;
  return s;
}

Symbol Symbol::head_turn_by(std::int16_t yaw_deg, std::int16_t pitch_deg) {
  Symbol s;
  s.label = Label::head_turn;
  s.form = TargetForm::direction;
  s.param = {yaw_deg, pitch_deg, 0, 0};
  return s;
}

Symbol Symbol::walking(std::int16_t px_cm, std::int16_t py_cm, std::int16_t vx_cm_s, std::int16_t vy_cm_s) {
  Symbol s;
  s.label = Label::walking;
  s.param = {px_cm, py_cm, vx_cm_s, vy_cm_s};
  return s;
}

Symbol Symbol::folding_arms() {
  Symbol s;
  s.label = Label::folding_arms;
  return s;
}

Symbol Symbol::hand_to_waist(Side side) {
  Symbol s;
  s.label = Label::hand_to_waist;
  s.param[0] = static_cast<std::int16_t>(side);
  return s;
}

Symbol Symbol::say(std::uint16_t token) {
  Symbol s;
  s.label = Label::say;
  // Tokens above 32767 wrap negative here and validate() refuses them; the
  // constructor stays total so recognisers can build first and check once.
  s.param[0] = static_cast<std::int16_t>(token);
  return s;
}

std::string to_string(const Symbol& s) {
  std::string out = s.edge == Edge::release ? "release " : "";
  if (!validate(s).ok()) {
    // Raw fields, so a log of a bad symbol still shows what it held.
    out += "symbol(label=" + std::to_string(static_cast<int>(s.label)) +
           ",edge=" + std::to_string(static_cast<int>(s.edge)) +
           ",form=" + std::to_string(static_cast<int>(s.form)) + ",param=" + join(s, 4) + ")";
    return out;
  }
  out += label_name(s.label);
  switch (s.label) {
    case Label::pointing:
      if (s.form == TargetForm::participant) out += "(P" + std::to_string(s.param[0]) + ")";
      if (s.form == TargetForm::direction) out += "(d=" + join(s, 3) + ")";
      break;
    case Label::head_turn:
      if (s.form == TargetForm::participant) out += "(P" + std::to_string(s.param[0]) + ")";
      if (s.form == TargetForm::direction) {
        out += "(yaw=" + std::to_string(s.param[0]) + ",pitch=" + std::to_string(s.param[1]) + ")";
      }
      break;
    case Label::walking:
      out += "(" + join(s, 4) + ")";
      break;
    case Label::raise_hand:
    case Label::hand_to_waist:
      out += "(" + std::string(side_name(static_cast<Side>(s.param[0]))) + ")";
      break;
    case Label::say:
      out += "(" + std::to_string(s.param[0]) + ")";
      break;
    case Label::hands_up:
    case Label::folding_arms:
      break;
  }
  return out;
}

Status validate(const Symbol& s) {
  if (!known(s.label)) return fail("unknown label " + std::to_string(static_cast<int>(s.label)));
  const Label l = s.label;
  if (s.edge != Edge::start && s.edge != Edge::release) {
    return fail(in_label(l, "unknown edge " + std::to_string(static_cast<int>(s.edge))));
  }
  if (!known(s.form)) return fail(in_label(l, "unknown form " + std::to_string(static_cast<int>(s.form))));
  if (!takes_form(l, s.form)) {
    return fail(in_label(l, "does not take form " + std::string(form_name(s.form))));
  }
  const int used = used_params(l, s.form);
  for (int i = used; i < 4; ++i) {
    if (s.param[i] != 0) {
      return fail(in_label(
          l, "unused parameter " + std::to_string(i) + " is " + std::to_string(s.param[i]) + ", must be 0"));
    }
  }
  const auto& p = s.param;
  if (s.form == TargetForm::participant && (p[0] < 0 || p[0] >= kMaxParticipants)) {
    return fail(in_label(l, "participant " + std::to_string(p[0]) + " is out of range 0.." +
                                std::to_string(kMaxParticipants - 1)));
  }
  if (l == Label::pointing && s.form == TargetForm::direction) {
    for (int i = 0; i < 3; ++i) {
      if (p[i] < -kMaxDirection || p[i] > kMaxDirection) {
        return fail(in_label(l, "direction component " + std::to_string(p[i]) + " is outside -127..127"));
      }
    }
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) return fail(in_label(l, "direction is all zero"));
  }
  if (l == Label::head_turn && s.form == TargetForm::direction) {
    if (p[0] < -kMaxYaw || p[0] > kMaxYaw) {
      return fail(in_label(l, "yaw " + std::to_string(p[0]) + " is outside -180..180"));
    }
    if (p[1] < -kMaxPitch || p[1] > kMaxPitch) {
      return fail(in_label(l, "pitch " + std::to_string(p[1]) + " is outside -90..90"));
    }
  }
  if ((l == Label::raise_hand || l == Label::hand_to_waist) && p[0] != 0 && p[0] != 1) {
    return fail(in_label(l, "side " + std::to_string(p[0]) + " is not 0 (left) or 1 (right)"));
  }
  if (l == Label::say && (p[0] < 0 || p[0] > kMaxToken)) {
    // Shown as the unsigned id the recogniser passed to Symbol::say.
    return fail(in_label(l, "token " + std::to_string(static_cast<std::uint16_t>(p[0])) + " is over 32767"));
  }
  return {};
}

}  // namespace rhp::symbol
