#include "game/ui/input.h"

#include <cmath>
#include <limits>
#include <string>

#include "rhp/core/assert.h"

namespace game::ui {

using rhp::symbol::ParticipantId;
using rhp::symbol::Side;
using rhp::symbol::Symbol;

namespace {

bool is_gesture_key(int k) {
  return (k >= key::k1 && k <= key::k9) || k == key::kH || k == key::kL || k == key::kR || k == key::kT;
}
bool is_gesture_button(int b) { return b == pad::kA || b == pad::kB || b == pad::kX || b == pad::kY; }

// Smallest difference between two angles in degrees, 0 .. 180.
float angle_between(float a, float b) {
  float d = std::fmod(std::fabs(a - b), 360.0f);
  return d > 180.0f ? 360.0f - d : d;
}

}  // namespace

rhp::Expected<InputMapper> InputMapper::create(const InputBindings& bindings) {
  const auto word_error = [](std::size_t i, const std::string& what) {
    return rhp::fail("ui: input binding for word " + std::to_string(i) + " " + what);
  };
  if (bindings.words.size() > static_cast<std::size_t>(kMaxWords)) {
    return rhp::fail("ui: input bindings name " + std::to_string(bindings.words.size()) + " words; at most " +
                     std::to_string(kMaxWords) + " fit");
  }
  if (!(bindings.deadzone >= 0.0f && bindings.deadzone < 1.0f)) {
    return rhp::fail("ui: input deadzone " + std::to_string(bindings.deadzone) + " is outside 0..1");
  }
  for (std::size_t i = 0; i < bindings.words.size(); ++i) {
    const WordBinding& w = bindings.words[i];
    if (w.key != key::kNone && (w.key < 0 || w.key >= kKeyCodes)) {
      return word_error(i, "has key code " + std::to_string(w.key) + ", not a GLFW key (0.." +
                               std::to_string(kKeyCodes - 1) + ")");
    }
    if (is_gesture_key(w.key)) {
      return word_error(i, "uses key " + std::to_string(w.key) + ", which is a gesture key (1-9 H L R T)");
    }
    for (const int b : {w.button, w.other_button}) {
      if (b == pad::kNone) continue;
      if (b < 0 || b >= pad::kButtonCount) {
        return word_error(i, "has gamepad button " + std::to_string(b) + ", outside 0..14");
      }
      if (is_gesture_button(b)) {
        return word_error(
            i, "uses gamepad button " + std::to_string(b) + ", which is a gesture button (A B X Y)");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      const WordBinding& o = bindings.words[j];
      if (w.key != key::kNone && w.key == o.key) {
        return word_error(i,
                          "uses key " + std::to_string(w.key) + ", as word " + std::to_string(j) + " does");
      }
      for (const int b : {w.button, w.other_button}) {
        if (b != pad::kNone && (b == o.button || b == o.other_button)) {
          return word_error(
              i, "uses gamepad button " + std::to_string(b) + ", as word " + std::to_string(j) + " does");
        }
      }
    }
    if (w.button != pad::kNone && w.button == w.other_button) {
      return word_error(i, "names gamepad button " + std::to_string(w.button) + " twice");
    }
  }
  return InputMapper(bindings);
}

InputMapper::InputMapper(const InputBindings& bindings) : bindings_(bindings) {}

void InputMapper::set_room(int participant_count, ParticipantId local) {
  RHP_ASSERT(participant_count >= 0 && participant_count <= rhp::symbol::kMaxParticipants,
             "InputMapper::set_room: participant count out of range");
  participant_count_ = participant_count;
  local_ = local;
}

void InputMapper::set_aim_targets(const std::vector<AimTarget>& targets) {
  targets_ = targets;
  if (aimed_) {
    bool still = false;
    for (const AimTarget& t : targets_) still = still || t.participant == *aimed_;
    if (!still) aimed_.reset();
  }
}

void InputMapper::start(const Symbol& s, std::vector<Symbol>& out) {
  for (int i = 0; i < held_count_; ++i) {
    if (held_[i].start == s) {
      ++held_[i].holds;  // already held by another key or button: no second start
      return;
    }
  }
  RHP_ASSERT(held_count_ < kMaxHeld, "InputMapper: more gestures held than kMaxHeld");
  held_[held_count_++] = Held{s, 1};
  out.push_back(s);
}

void InputMapper::release(const Symbol& s, std::vector<Symbol>& out) {
  for (int i = 0; i < held_count_; ++i) {
    if (held_[i].start != s) continue;
    if (--held_[i].holds == 0) {
      held_[i] = held_[--held_count_];
      out.push_back(s.released());
    }
    return;
  }
  RHP_ASSERT(false, "InputMapper: a slot released a symbol nobody held");
}

void InputMapper::hold(std::optional<Symbol>& slot, std::optional<Symbol> next, std::vector<Symbol>& out) {
  if (slot == next) return;
  if (slot) release(*slot, out);
  slot = next;
  if (slot) start(*slot, out);
}

void InputMapper::release_source(bool keyboard, std::vector<Symbol>& out) {
  if (keyboard) {
    for (std::optional<Symbol>& slot : key_held_) hold(slot, std::nullopt, out);
  } else {
    for (std::optional<Symbol>& slot : pad_held_) hold(slot, std::nullopt, out);
  }
}

std::optional<ParticipantId> InputMapper::head_turn_target() const {
  if (last_pointed_) return last_pointed_;
  if (participant_count_ < 2) return std::nullopt;
  return static_cast<ParticipantId>((local_ + 1) % participant_count_);
}

std::optional<Symbol> InputMapper::key_gesture(int k) const {
  if (k >= key::k1 && k <= key::k9) {
    const int p = k - key::k1;
    if (p >= participant_count_) return std::nullopt;
    return Symbol::pointing_at(static_cast<ParticipantId>(p));
  }
  switch (k) {
    case key::kH:
      return Symbol::hands_up();
    case key::kL:
      return Symbol::raise_hand(Side::left);
    case key::kR:
      return Symbol::raise_hand(Side::right);
    case key::kT: {
      const std::optional<ParticipantId> p = head_turn_target();
      if (!p) return std::nullopt;
      return Symbol::head_turn_to(*p);
    }
    default:
      break;
  }
  for (std::size_t i = 0; i < bindings_.words.size(); ++i) {
    if (bindings_.words[i].key == k) return Symbol::say(static_cast<std::uint16_t>(i));
  }
  return std::nullopt;
}

void InputMapper::on_key(const KeyEvent& event, std::vector<Symbol>& out) {
  if (event.key < 0 || event.key >= kKeyCodes || event.action == KeyAction::repeat) return;
  std::optional<Symbol>& slot = key_held_[static_cast<std::size_t>(event.key)];
  if (event.action == KeyAction::release) {
    hold(slot, std::nullopt, out);
    return;
  }
  if (slot) return;  // a second press without a release: no repeat
  const std::optional<Symbol> s = key_gesture(event.key);
  if (!s) return;
  last_source_ = InputSource::keyboard;
  if (s->label == rhp::symbol::Label::pointing) {
    // One pointing per source: a new digit moves the point.
    for (int d = key::k1; d <= key::k9; ++d) hold(key_held_[d], std::nullopt, out);
    last_pointed_ = static_cast<ParticipantId>(s->param[0]);
  }
  hold(slot, s, out);
}

void InputMapper::update_aim(const GamepadState& state) {
  const float x = state.axes[pad::kLeftX], y = -state.axes[pad::kLeftY];  // y up
  if (std::hypot(x, y) < bindings_.deadzone || targets_.empty()) return;
  last_source_ = InputSource::gamepad;
  const float angle = std::atan2(y, x) * 180.0f / 3.14159265358979f;
  float best = std::numeric_limits<float>::max();
  for (const AimTarget& t : targets_) {
    const float d = angle_between(angle, t.angle_deg);
    if (d < best) {
      best = d;
      aimed_ = t.participant;
    }
  }
}

void InputMapper::on_gamepad(const GamepadState& state, std::vector<Symbol>& out) {
  update_aim(state);
  const auto pressed = [&](int b) { return state.buttons[static_cast<std::size_t>(b)]; };
  const auto went_down = [&](int b) { return pressed(b) && !pad_prev_.buttons[static_cast<std::size_t>(b)]; };
  const auto slot = [&](int b) -> std::optional<Symbol>& { return pad_held_[static_cast<std::size_t>(b)]; };

  // A: pointing follows the aim while held. `pad_point_live_` keeps a button
  // held across release_all() from starting again until it is pressed anew.
  if (!pressed(pad::kA)) {
    pad_point_live_ = false;
    hold(slot(pad::kA), std::nullopt, out);
  } else {
    if (went_down(pad::kA)) pad_point_live_ = true;
    if (pad_point_live_ && aimed_) {
      const Symbol s = Symbol::pointing_at(*aimed_);
      if (slot(pad::kA) != s) {
        last_source_ = InputSource::gamepad;
        last_pointed_ = aimed_;
        hold(slot(pad::kA), s, out);
      }
    }
  }

  // The rest start on the press edge and keep their symbol until the button is up.
  const auto edge = [&](int b, const std::optional<Symbol>& s) {
    if (!pressed(b)) {
      hold(slot(b), std::nullopt, out);
    } else if (went_down(b) && s && !slot(b)) {
      last_source_ = InputSource::gamepad;
      hold(slot(b), s, out);
    }
  };
  edge(pad::kY, Symbol::hands_up());
  edge(pad::kX, Symbol::raise_hand(bindings_.pad_raise_side));
  {
    const std::optional<ParticipantId> p = aimed_ ? aimed_ : head_turn_target();
    edge(pad::kB, p ? std::optional<Symbol>(Symbol::head_turn_to(*p)) : std::nullopt);
  }
  for (std::size_t i = 0; i < bindings_.words.size(); ++i) {
    const Symbol say = Symbol::say(static_cast<std::uint16_t>(i));
    for (const int b : {bindings_.words[i].button, bindings_.words[i].other_button}) {
      if (b != pad::kNone) edge(b, say);
    }
  }
  pad_prev_ = state;
}

void InputMapper::on_gamepad_disconnected(std::vector<Symbol>& out) {
  release_source(false, out);
  pad_prev_ = GamepadState{};  // the next gamepad starts from nothing pressed
  pad_point_live_ = false;
}

void InputMapper::release_all(std::vector<Symbol>& out) {
  // pad_prev_ stays: a button still held must be let go and pressed again.
  release_source(true, out);
  release_source(false, out);
  pad_point_live_ = false;
}

}  // namespace game::ui
