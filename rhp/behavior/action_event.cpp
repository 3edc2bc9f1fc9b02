#include "rhp/behavior/action_event.h"

namespace rhp::behavior {

std::string to_string(const ActionEvent& e, const BehaviorModel& model) {
  std::string out = "tick " + std::to_string(e.tick) + ": ";
  out += e.phase == Phase::outward ? "outward " : "homeward ";
  // Total, like symbol::to_string: an event that does not fit the model still prints.
  if (e.action < model.actions().size()) {
    out += model.action(e.action).name;
  } else {
    out += "action#" + std::to_string(e.action);
  }
  if (e.phase == Phase::outward && e.from_symbol) {
    // The symbol's parameters ("(P3)", "(120,-40,30,0)") after the action's own name.
    const std::string sym = symbol::to_string(e.symbol);
    if (const auto open = sym.find('('); open != std::string::npos) out += sym.substr(open);
  }
  out += " on ";
  bool first = true;
  for (int p = 0; p < body::kBodyPartCount; ++p) {
    const auto part = static_cast<body::BodyPart>(p);
    if (!e.parts.contains(part)) continue;
    if (!first) out += "+";
    out += body::part_name(part);
    first = false;
  }
  if (first) out += "nothing";
  out += " for " + std::to_string(e.duration_ticks) + (e.duration_ticks == 1 ? " tick" : " ticks");
  if (e.phase == Phase::outward && !e.from_symbol) out += " (spontaneous)";
  return out;
}

}  // namespace rhp::behavior
