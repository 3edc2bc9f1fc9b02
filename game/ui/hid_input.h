// game::ui — HID gamepads (rhp::acquire::HidGamepads, read through hidapi)
// as a source of symbols: each poll the active pad's state goes into an
// InputMapper, so its buttons point, raise hands, turn the head and say words.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "game/ui/input.h"
#include "rhp/acquire/hid_gamepads.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"

namespace game::ui {

// The same layout under another name: acquire may not include game/ui.
GamepadState to_gamepad_state(const rhp::acquire::StandardPad& pad);

// Feeds the first connected HID gamepad into an InputMapper the caller owns
// (it must outlive this object; GlfwInput::mapper() is fine when both sources
// share one mapper). When the pad in use goes away (or another one takes its
// place) the mapper hears on_gamepad_disconnected first, so every gesture it
// held is released. Main thread only.
class HidInput {
 public:
  // Fails when hidapi cannot start (the message says why). No device is fine.
  static rhp::Expected<HidInput> create(InputMapper& mapper,
                                        std::vector<rhp::acquire::PadMapping> mappings = {});

  // Polls the devices (rescanning once a second) and feeds the active pad;
  // appends symbol edges to `out` and hot-plug events to `events` (if given).
  void poll(std::int64_t now_us, std::vector<rhp::symbol::Symbol>& out,
            std::vector<rhp::acquire::PadEvent>* events = nullptr);

  // "gamepad: <name>" for the pad in use, "none" without one.
  std::string source() const;
  const rhp::acquire::HidGamepads& gamepads() const { return pads_; }

 private:
  HidInput(InputMapper& mapper, rhp::acquire::HidGamepads pads) : mapper_(&mapper), pads_(std::move(pads)) {}

  InputMapper* mapper_;
  rhp::acquire::HidGamepads pads_;
  std::uint64_t fed_id_ = 0;                    // the device the mapper last heard, 0: none
  std::vector<rhp::acquire::PadEvent> events_;  // reused between polls
};

}  // namespace game::ui
