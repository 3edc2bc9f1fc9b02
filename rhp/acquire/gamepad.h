// rhp::acquire — a HID gamepad's reports as a standard pad. PadDecoder reads
// the fields a parsed report descriptor declares into GLFW's standard gamepad
// layout, by a generic rule for any Gamepad / Joystick or by an SDL
// GameControllerDB mapping line when one names the device.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/acquire/hid_descriptor.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

// GLFW's standard gamepad layout (GLFWgamepadstate); game::ui::pad is this
// namespace (the keyboard-and-gamepad mapper speaks the same layout).
namespace pad {
inline constexpr int kA = 0, kB = 1, kX = 2, kY = 3;
inline constexpr int kLeftBumper = 4, kRightBumper = 5, kBack = 6, kStart = 7, kGuide = 8;
inline constexpr int kLeftThumb = 9, kRightThumb = 10;
inline constexpr int kDpadUp = 11, kDpadRight = 12, kDpadDown = 13, kDpadLeft = 14;
inline constexpr int kButtonCount = 15;
inline constexpr int kLeftX = 0, kLeftY = 1, kRightX = 2, kRightY = 3, kLeftTrigger = 4, kRightTrigger = 5;
inline constexpr int kAxisCount = 6;
}  // namespace pad

// Axes in -1..1: sticks +1 right / down (as GLFW), triggers -1 released .. +1
// pressed. Buttons true while pressed.
struct StandardPad {
  std::array<float, pad::kAxisCount> axes{0, 0, 0, 0, -1, -1};
  std::array<bool, pad::kButtonCount> buttons{};
};

// The device's own controls, numbered as SDL's mapping lines number them for
// this backend: button N is Button-page usage N+1; axis N is the N-th of the
// Generic Desktop axes X, Y, Z, Rx, Ry, Rz, Slider, Dial, Wheel that the
// gamepad declares; hat N is its N-th Hat switch.
inline constexpr int kMaxPadRawButtons = 32;
inline constexpr int kMaxPadRawAxes = 9;
inline constexpr int kMaxPadHats = 4;
inline constexpr std::size_t kMaxPadBinds = 48;       // 15 buttons + 6 axes, each full or two halves
inline constexpr std::size_t kMaxPadMappings = 8192;  // lines kept from one GameControllerDB text
inline constexpr std::size_t kMaxPadMappingLine = 1024;

enum class AxisHalf : std::uint8_t { full, positive, negative };

// Where a standard control reads from: `b3`, `a2`, `+a2`, `-a2`, `a2~`, `h0.4`.
struct PadSource {
  enum class Kind : std::uint8_t { button, axis, hat };
  Kind kind = Kind::button;
  std::uint8_t index = 0;
  std::uint8_t hat_mask = 0;  // SDL's: 1 up, 2 right, 4 down, 8 left
  AxisHalf half = AxisHalf::full;
  bool invert = false;
};

// What it drives: a button, an axis, or half an axis (`+leftx`, `-lefty`).
struct PadTarget {
  bool is_axis = false;
  std::uint8_t index = 0;  // pad::k...
  AxisHalf half = AxisHalf::full;
};

struct PadBind {
  PadTarget target;
  PadSource source;
};

// One GameControllerDB line (for Linux or for no platform).
struct PadMapping {
  std::string guid;  // 32 lowercase hex digits
  std::string name;
  std::vector<PadBind> binds;
};

// Parses SDL GameControllerDB text: one mapping per line, `#` comments and
// blank lines skipped, lines for other platforms skipped. Unknown control
// names (misc1, paddle1, touchpad, later additions) and keys such as crc or
// hint are skipped; a known control with a malformed source, a bad GUID, a
// missing name, or more than kMaxPadBinds binds or kMaxPadMappings lines is
// refused with `source`, the line number and the field.
Expected<std::vector<PadMapping>> parse_gamecontrollerdb(std::string_view text, std::string_view source);

// SDL's Linux joystick GUID: bus, vendor, product and version, each as a
// little-endian 16-bit word followed by 16 zero bits, in lowercase hex.
// `bus` is Linux's input bus number (0x03 USB, 0x05 Bluetooth).
std::string sdl_guid(std::uint16_t bus, std::uint16_t vendor, std::uint16_t product, std::uint16_t version);

// The mapping for `guid` (bytes 2-3, where SDL 2.26+ puts a name CRC, are
// ignored), or nullptr.
const PadMapping* find_mapping(std::span<const PadMapping> mappings, std::string_view guid);

// Whether the layout has a Generic Desktop Gamepad (0x05) or Joystick (0x04)
// Application collection with at least one Input field in it.
bool is_gamepad(const HidReportLayout& layout);

// Reads one gamepad's reports into a StandardPad. Without a mapping the
// generic rule applies:
//   - sticks: X/Y left; Rx/Ry right when both exist, Z/Rz then the left / right
//     trigger; otherwise Z/Rz the right stick (the common DirectInput pad);
//   - the first Hat switch is the d-pad (8 directions, anything else centred);
//   - Button usages 1..11 are A, B, X, Y, LB, RB, back, start, left thumb,
//     right thumb, guide; higher ones are not used.
// Values are normalised from logical min .. max to -1..1. The decoder keeps
// the last value of every control, so a device with several input reports
// updates only what each report carries.
class PadDecoder {
 public:
  // Fails (naming `source`) when the layout is not a gamepad. `mapping` is
  // copied; nullptr selects the generic rule.
  static Expected<PadDecoder> create(const HidReportLayout& layout, const PadMapping* mapping,
                                     std::string_view source);

  // Reads `report` (bytes as read from the device, id byte first when the device
  // uses ids) and writes the whole pad to `out`. A report with an id the
  // descriptor does not declare, or of another length than declared, is refused
  // with a message naming the source, the id and the lengths; nothing is read out
  // of bounds and `out` is left as it was. A declared report that carries no
  // gamepad control is accepted and changes nothing. Does not allocate.
  Status decode(std::span<const std::uint8_t> report, StandardPad& out);

  bool uses_report_ids() const { return uses_ids_; }
  std::uint32_t max_report_bytes() const { return max_bytes_; }
  bool has_mapping() const { return has_mapping_; }

 private:
  enum class Role : std::uint8_t { axis, button, button_array, hat };
  struct Control {
    HidField field;
    Role role = Role::axis;
    std::uint8_t index = 0;  // raw axis, raw button or hat number
  };
  struct Report {
    std::uint8_t id = 0;
    std::uint32_t byte_length = 0;
    std::vector<Control> controls;
  };

  PadDecoder() = default;
  float source_value(const PadSource& s) const;

  std::string source_;
  bool uses_ids_ = false;
  bool has_mapping_ = false;
  std::uint32_t max_bytes_ = 0;
  std::vector<Report> reports_;
  std::vector<PadBind> binds_;
  std::array<float, kMaxPadRawAxes> raw_axes_{};
  std::array<bool, kMaxPadRawButtons> raw_buttons_{};
  std::array<std::uint8_t, kMaxPadHats> raw_hats_{};
};

}  // namespace rhp::acquire
