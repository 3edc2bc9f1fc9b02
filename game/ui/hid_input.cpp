#include "game/ui/hid_input.h"

namespace game::ui {

namespace acq = rhp::acquire;

GamepadState to_gamepad_state(const acq::StandardPad& p) {
  GamepadState g;
  g.axes = p.axes;
  g.buttons = p.buttons;
  return g;
}

rhp::Expected<HidInput> HidInput::create(InputMapper& mapper, std::vector<acq::PadMapping> mappings) {
  rhp::Expected<acq::HidGamepads> pads = acq::HidGamepads::create(std::move(mappings));
  if (!pads) return pads.error();
  return HidInput(mapper, std::move(pads).value());
}

void HidInput::poll(std::int64_t now_us, std::vector<rhp::symbol::Symbol>& out,
                    std::vector<acq::PadEvent>* events) {
  events_.clear();
  pads_.poll(now_us, events_);
  if (events) events->insert(events->end(), events_.begin(), events_.end());
  const std::uint64_t id = pads_.active_id();
  if (fed_id_ != 0 && id != fed_id_) mapper_->on_gamepad_disconnected(out);
  fed_id_ = id;
  if (const acq::StandardPad* p = pads_.active()) mapper_->on_gamepad(to_gamepad_state(*p), out);
}

std::string HidInput::source() const {
  const std::string name = pads_.active_name();
  return name.empty() ? "none" : "gamepad: " + name;
}

}  // namespace game::ui
