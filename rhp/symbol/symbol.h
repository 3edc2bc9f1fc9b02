// rhp::symbol — the vocabulary of symbols: what a person did, compressed to a
// label and a few quantised integers ("pointing(P3)", "walking(px,py,vx,vy)").
// Symbols are what cross into the deterministic sim, so every parameter is an
// integer with a fixed unit and range (see the table at `Symbol`).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "rhp/core/expected.h"

namespace rhp::symbol {

using ParticipantId = std::uint8_t;
inline constexpr int kMaxParticipants = 64;  // a 40-student classroom fits

enum class Label : std::uint8_t {
  pointing,
  hands_up,
  raise_hand,
  head_turn,
  walking,
  folding_arms,
  hand_to_waist,
  say,
};
inline constexpr int kLabelCount = 8;

std::string_view label_name(Label l);
std::optional<Label> label_from_name(std::string_view name);

// A symbol starts when the gesture is recognised and is released when it ends;
// the planner holds the action in between (paper 4.1: a homeward follows its
// outward when the symbol is released).
enum class Edge : std::uint8_t { start, release };

// How a pointing or head-turn symbol names its target. `none` on pointing or
// head_turn means the target was not transferred (the situation's transfer
// rules drop it): the avatar makes the gesture toward no one in particular.
enum class TargetForm : std::uint8_t { none, participant, direction };
inline constexpr int kTargetFormCount = 3;

enum class Side : std::uint8_t { left, right };

std::string_view form_name(TargetForm f);
std::string_view side_name(Side s);
// Whether a label takes a form: pointing and head_turn take all three, every
// other label only `none`.
bool takes_form(Label l, TargetForm f);

// Parameters, by label (all integers; units fixed here, ranges checked by the codec):
//   pointing, form none        : no parameters (target not transferred)
//   pointing, form participant : param[0] = P_n            (0 .. kMaxParticipants-1)
//   pointing, form direction   : param[0..2] = d_x,d_y,d_z (unit vector x 127, each -127..127, not all 0)
//   raise_hand, hand_to_waist  : param[0] = Side           (0 left, 1 right)
//   head_turn, form none       : no parameters (target not transferred)
//   head_turn, form participant: param[0] = P_n
//   head_turn, form direction  : param[0] = yaw, param[1] = pitch (degrees, -180..180 / -90..90)
//   walking                    : param[0..1] = p_x,p_y (cm), param[2..3] = v_x,v_y (cm/s)
//   say                        : param[0] = token id       (0 .. 32767; the game's word list)
//   hands_up, folding_arms     : none
// Only pointing and head_turn take a form other than none. Parameters a
// label/form does not use are 0, so equal symbols have equal bytes.
struct Symbol {
  Label label = Label::hands_up;
  Edge edge = Edge::start;
  TargetForm form = TargetForm::none;
  std::array<std::int16_t, 4> param{};

  static Symbol pointing_at(ParticipantId p);
  static Symbol pointing_toward(std::int16_t dx, std::int16_t dy, std::int16_t dz);
  static Symbol hands_up();
  static Symbol raise_hand(Side side);
  static Symbol head_turn_to(ParticipantId p);
  static Symbol head_turn_by(std::int16_t yaw_deg, std::int16_t pitch_deg);
  static Symbol walking(std::int16_t px_cm, std::int16_t py_cm, std::int16_t vx_cm_s, std::int16_t vy_cm_s);
  static Symbol folding_arms();
  static Symbol hand_to_waist(Side side);
  static Symbol say(std::uint16_t token);

  // The same symbol with edge = release.
  Symbol released() const {
    Symbol s = *this;
    s.edge = Edge::release;
    return s;
  }

  friend bool operator==(const Symbol&, const Symbol&) = default;
};

// "pointing(P3)", "walking(120,-40,30,0)", "release hands_up" — for logs and
// transcripts. Total: an invalid symbol prints its raw fields instead of failing.
std::string to_string(const Symbol& s);

// Whether `s` obeys the table above: a known label, edge and form, a form the
// label takes, every used parameter in range, every unused parameter 0. The
// message names the first problem ("pointing: participant 64 is out of range
// 0..63"). Encoders require valid symbols; decoders refuse invalid ones.
Status validate(const Symbol& s);

}  // namespace rhp::symbol
