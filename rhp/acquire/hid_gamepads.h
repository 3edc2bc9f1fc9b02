// rhp::acquire — HID gamepads read directly through hidapi (hidraw backend),
// the fallback for a player without a camera. Devices are found by a rescan
// once a second, decoded by PadDecoder, and dropped when they are unplugged.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rhp/acquire/gamepad.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

struct PadEvent {
  enum class Kind : std::uint8_t { connected, disconnected };
  Kind kind = Kind::connected;
  std::string name;  // the product string, or "vvvv:pppp" when it has none
};

// Owns every open gamepad. Main thread only; poll never blocks. A device that
// cannot be used (not a gamepad, no permission on /dev/hidrawN, an unreadable
// descriptor) is logged once and skipped until it leaves and comes back.
class HidGamepads {
 public:
  static constexpr std::int64_t kRescanIntervalUs = 1'000'000;
  static constexpr std::size_t kMaxOpenPads = 8;
  static constexpr int kMaxReadsPerPoll = 16;         // reports read per device per poll
  static constexpr std::size_t kMaxSkipped = 64;      // devices remembered as not usable
  static constexpr std::size_t kMaxEnumerated = 256;  // hidapi entries looked at per rescan

  // Calls hid_init; fails (with hidapi's reason) if it does. `mappings` are
  // SDL GameControllerDB lines (parse_gamecontrollerdb) chosen by sdl_guid.
  static Expected<HidGamepads> create(std::vector<PadMapping> mappings = {});

  HidGamepads(HidGamepads&&) noexcept;
  HidGamepads& operator=(HidGamepads&&) noexcept;
  HidGamepads(const HidGamepads&) = delete;
  HidGamepads& operator=(const HidGamepads&) = delete;
  ~HidGamepads();

  // Rescans when kRescanIntervalUs has passed since the last rescan (the first
  // poll always does), then reads each open device's pending reports. Appends
  // connects and disconnects to `events`. No device at all is not an error.
  void poll(std::int64_t now_us, std::vector<PadEvent>& events);

  // The first connected pad, or nullptr.
  const StandardPad* active() const;
  std::string active_name() const;
  // Changes whenever a different device becomes the active one (0: none), so a
  // caller can tell a replugged pad from the one it was reading.
  std::uint64_t active_id() const;
  std::size_t open_count() const;

  struct State;  // opaque: keeps hidapi types out of this header

 private:
  explicit HidGamepads(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// Linux's input bus number (BUS_USB 0x03, BUS_BLUETOOTH 0x05, BUS_I2C 0x18,
// BUS_SPI 0x1C) for hidapi's hid_bus_type value, as SDL's GUID wants it; 0 if unknown.
std::uint16_t linux_bus_of_hidapi(int hid_bus_type);

// "/sys/class/hidraw/hidrawN/device/report_descriptor" for "/dev/hidrawN";
// empty if `device_path` is not a hidraw node.
std::string hidraw_descriptor_path(std::string_view device_path);

}  // namespace rhp::acquire
