#include "rhp/acquire/gamepad.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace rhp::acquire {

namespace {

constexpr std::uint16_t kGenericDesktopPage = 0x01, kButtonPage = 0x09;
constexpr std::uint16_t kJoystickUsage = 0x04, kGamepadUsage = 0x05, kHatSwitchUsage = 0x39;
// SDL's axis numbering for this backend: the Generic Desktop axes in usage order.
constexpr std::array<std::uint16_t, kMaxPadRawAxes> kAxisUsages = {0x30, 0x31, 0x32, 0x33, 0x34,
                                                                   0x35, 0x36, 0x37, 0x38};
constexpr int kUsageX = 0, kUsageY = 1, kUsageZ = 2, kUsageRx = 3, kUsageRy = 4, kUsageRz = 5;
// Hat directions 0 (up) .. 7 (up-left), clockwise, as SDL hat masks.
constexpr std::array<std::uint8_t, 8> kHatMasks = {1, 1 | 2, 2, 2 | 4, 4, 4 | 8, 8, 8 | 1};
constexpr std::uint8_t kHatUp = 1, kHatRight = 2, kHatDown = 4, kHatLeft = 8;
constexpr int kMaxPadSourceIndex = 255;

bool is_pad_application(const HidField& f) {
  return f.application_page == kGenericDesktopPage &&
         (f.application_usage == kJoystickUsage || f.application_usage == kGamepadUsage);
}

struct ControlName {
  std::string_view name;
  bool is_axis;
  int index;
};
constexpr std::array<ControlName, 21> kControls = {{
    {"a", false, pad::kA},
    {"b", false, pad::kB},
    {"x", false, pad::kX},
    {"y", false, pad::kY},
    {"leftshoulder", false, pad::kLeftBumper},
    {"rightshoulder", false, pad::kRightBumper},
    {"back", false, pad::kBack},
    {"start", false, pad::kStart},
    {"guide", false, pad::kGuide},
    {"leftstick", false, pad::kLeftThumb},
    {"rightstick", false, pad::kRightThumb},
    {"dpup", false, pad::kDpadUp},
    {"dpright", false, pad::kDpadRight},
    {"dpdown", false, pad::kDpadDown},
    {"dpleft", false, pad::kDpadLeft},
    {"leftx", true, pad::kLeftX},
    {"lefty", true, pad::kLeftY},
    {"rightx", true, pad::kRightX},
    {"righty", true, pad::kRightY},
    {"lefttrigger", true, pad::kLeftTrigger},
    {"righttrigger", true, pad::kRightTrigger},
}};

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// Reads decimal digits at the front of `s` (at most 3, value <= kMaxPadSourceIndex).
std::optional<int> take_number(std::string_view& s) {
  int v = 0, digits = 0;
  while (!s.empty() && std::isdigit(static_cast<unsigned char>(s.front())) && digits < 4) {
    v = v * 10 + (s.front() - '0');
    ++digits;
    s.remove_prefix(1);
  }
  if (digits == 0 || v > kMaxPadSourceIndex) return std::nullopt;
  return v;
}

// `b3`, `a2`, `+a2`, `-a2`, `a2~`, `h0.4`; an error text on failure.
std::optional<std::string> parse_source(std::string_view text, PadSource& out) {
  std::string_view s = text;
  out = PadSource{};
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) {
    out.half = s.front() == '+' ? AxisHalf::positive : AxisHalf::negative;
    s.remove_prefix(1);
  }
  if (s.empty()) return "is empty";
  const char kind = s.front();
  s.remove_prefix(1);
  const std::optional<int> n = take_number(s);
  if (!n) return "needs an index 0.." + std::to_string(kMaxPadSourceIndex) + " after '" + kind + "'";
  out.index = static_cast<std::uint8_t>(*n);
  switch (kind) {
    case 'b':
      out.kind = PadSource::Kind::button;
      break;
    case 'a':
      out.kind = PadSource::Kind::axis;
      if (!s.empty() && s.front() == '~') {
        out.invert = true;
        s.remove_prefix(1);
      }
      break;
    case 'h': {
      out.kind = PadSource::Kind::hat;
      if (s.empty() || s.front() != '.') return "needs a hat mask: hN.M";
      s.remove_prefix(1);
      const std::optional<int> m = take_number(s);
      if (!m || *m < 1 || *m > 15) return "has a hat mask outside 1..15";
      out.hat_mask = static_cast<std::uint8_t>(*m);
      break;
    }
    default:
      return "is not a button (bN), axis (aN) or hat (hN.M)";
  }
  if (out.half != AxisHalf::full && out.kind != PadSource::Kind::axis) return "has +/- on a non-axis";
  if (!s.empty()) return "has trailing characters";
  return std::nullopt;
}

// The value of the line's `platform:` field, or empty.
std::string_view platform_of(std::string_view line) {
  std::size_t at = 0;
  while ((at = line.find("platform:", at)) != std::string_view::npos) {
    if (at == 0 || line[at - 1] == ',') {
      std::string_view v = line.substr(at + 9);
      return trim(v.substr(0, v.find(',')));
    }
    at += 9;
  }
  return {};
}

float normalise(std::int32_t v, std::int32_t lo, std::int32_t hi) {
  if (hi <= lo) return 0.0f;
  const double n = 2.0 * (static_cast<double>(v) - lo) / (static_cast<double>(hi) - lo) - 1.0;
  return static_cast<float>(std::clamp(n, -1.0, 1.0));
}

std::uint8_t hat_mask(std::int32_t v, std::int32_t lo, std::int32_t hi) {
  if (v < lo || v > hi) return 0;  // the null state: centred
  std::int64_t dir = std::int64_t{v} - lo;
  if (std::int64_t{hi} - lo == 3) dir *= 2;  // a 4-way hat: up, right, down, left
  if (dir > 7) return 0;
  return kHatMasks[static_cast<std::size_t>(dir)];
}

}  // namespace

Expected<std::vector<PadMapping>> parse_gamecontrollerdb(std::string_view text, std::string_view source) {
  std::vector<PadMapping> out;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t nl = text.find('\n');
    std::string_view line = trim(text.substr(0, nl));
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++line_no;
    if (line.empty() || line.front() == '#') continue;
    const auto error = [&](std::size_t field, std::string_view what) {
      return rhp::fail("hid: " + std::string(source) + ": line " + std::to_string(line_no) + " field " +
                       std::to_string(field) + ": " + std::string(what));
    };
    if (line.size() > kMaxPadMappingLine) {
      return error(0, "the line is longer than " + std::to_string(kMaxPadMappingLine) + " characters");
    }
    const std::string_view platform = platform_of(line);
    if (!platform.empty() && platform != "Linux") continue;
    if (out.size() >= kMaxPadMappings) {
      return error(0, "more than " + std::to_string(kMaxPadMappings) + " mappings");
    }
    PadMapping m;
    std::size_t field = 0;
    while (true) {
      const std::size_t comma = line.find(',');
      const std::string_view f = trim(line.substr(0, comma));
      ++field;
      if (field == 1) {
        if (f.size() != 32 || !std::all_of(f.begin(), f.end(), [](char c) {
              return std::isxdigit(static_cast<unsigned char>(c)) != 0;
            })) {
          return error(field, "GUID \"" + std::string(f) + "\" is not 32 hex digits");
        }
        for (const char c : f)
          m.guid.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
      } else if (field == 2) {
        if (f.empty()) return error(field, "the controller name is missing");
        m.name = std::string(f);
      } else if (!f.empty()) {
        const std::size_t colon = f.find(':');
        if (colon == std::string_view::npos) {
          return error(field, "\"" + std::string(f) + "\" is not name:value");
        }
        std::string_view key = f.substr(0, colon);
        const std::string_view value = f.substr(colon + 1);
        PadTarget target;
        if (!key.empty() && (key.front() == '+' || key.front() == '-')) {
          target.half = key.front() == '+' ? AxisHalf::positive : AxisHalf::negative;
          key.remove_prefix(1);
        }
        const auto known = std::find_if(kControls.begin(), kControls.end(),
                                        [&](const ControlName& c) { return c.name == key; });
        if (known != kControls.end()) {
          target.is_axis = known->is_axis;
          target.index = static_cast<std::uint8_t>(known->index);
          if (target.half != AxisHalf::full && !target.is_axis) {
            return error(field, "\"" + std::string(f) + "\": +/- on a button");
          }
          PadBind bind{target, {}};
          if (const auto bad = parse_source(value, bind.source)) {
            return error(field, "\"" + std::string(f) + "\": the source " + *bad);
          }
          if (m.binds.size() >= kMaxPadBinds) {
            return error(field, "more than " + std::to_string(kMaxPadBinds) + " controls");
          }
          m.binds.push_back(bind);
        }
        // Anything else (platform, crc, hint, misc1, paddles, touchpad) is not ours.
      }
      if (comma == std::string_view::npos) break;
      line = line.substr(comma + 1);
    }
    if (field < 2) return error(field + 1, "the controller name is missing");
    out.push_back(std::move(m));
  }
  return out;
}

std::string sdl_guid(std::uint16_t bus, std::uint16_t vendor, std::uint16_t product, std::uint16_t version) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  s.reserve(32);
  for (const std::uint16_t word : {bus, vendor, product, version}) {
    for (const int byte : {word & 0xFF, word >> 8}) {
      s.push_back(kDigits[(byte >> 4) & 0xF]);
      s.push_back(kDigits[byte & 0xF]);
    }
    s += "0000";
  }
  return s;
}

const PadMapping* find_mapping(std::span<const PadMapping> mappings, std::string_view guid) {
  if (guid.size() != 32) return nullptr;
  for (const PadMapping& m : mappings) {
    if (m.guid.size() == 32 && m.guid.compare(0, 4, guid.substr(0, 4)) == 0 &&
        m.guid.compare(8, 24, guid.substr(8)) == 0) {
      return &m;
    }
  }
  return nullptr;
}

bool is_gamepad(const HidReportLayout& layout) {
  for (const HidReport& r : layout.reports) {
    for (const HidField& f : r.fields) {
      if (is_pad_application(f)) return true;
    }
  }
  return false;
}

Expected<PadDecoder> PadDecoder::create(const HidReportLayout& layout, const PadMapping* mapping,
                                        std::string_view source) {
  PadDecoder d;
  d.source_ = std::string(source);
  d.uses_ids_ = layout.uses_report_ids;
  d.max_bytes_ = layout.max_report_bytes();
  // The first Gamepad / Joystick application is the pad (a multi-pad adapter
  // shows one application per pad; this decoder reads one).
  std::optional<std::uint8_t> app;
  for (const HidReport& r : layout.reports) {
    for (const HidField& f : r.fields) {
      if (!app && is_pad_application(f)) app = f.application_index;
    }
  }
  if (!app) {
    return rhp::fail("hid: " + d.source_ +
                     ": the report descriptor has no Generic Desktop Gamepad or Joystick collection");
  }
  std::array<bool, kMaxPadRawAxes> present{};
  for (const HidReport& r : layout.reports) {
    for (const HidField& f : r.fields) {
      if (!is_pad_application(f) || f.application_index != *app || !f.is_variable) continue;
      if (f.usage_page != kGenericDesktopPage) continue;
      for (std::size_t a = 0; a < kAxisUsages.size(); ++a)
        present[a] = present[a] || f.usage == kAxisUsages[a];
    }
  }
  const auto raw_axis = [&](int usage_slot) -> std::optional<std::uint8_t> {
    if (!present[static_cast<std::size_t>(usage_slot)]) return std::nullopt;
    return static_cast<std::uint8_t>(std::count(present.begin(), present.begin() + usage_slot, true));
  };

  std::array<bool, kMaxPadRawAxes> axis_taken{};
  int hats = 0;
  std::size_t controls = 0;
  for (const HidReport& r : layout.reports) {
    Report rep;
    rep.id = r.report_id;
    rep.byte_length = r.byte_length;
    for (const HidField& f : r.fields) {
      if (!is_pad_application(f) || f.application_index != *app) continue;
      Control c{f, Role::axis, 0};
      if (f.usage_page == kGenericDesktopPage && f.is_variable) {
        const auto slot = std::find(kAxisUsages.begin(), kAxisUsages.end(), f.usage);
        if (slot != kAxisUsages.end()) {
          const auto s = static_cast<std::size_t>(slot - kAxisUsages.begin());
          if (axis_taken[s]) continue;  // a second X: SDL numbers only the first
          axis_taken[s] = true;
          c.index = *raw_axis(static_cast<int>(s));
        } else if (f.usage == kHatSwitchUsage && hats < kMaxPadHats) {
          c.role = Role::hat;
          c.index = static_cast<std::uint8_t>(hats++);
        } else {
          continue;
        }
      } else if (f.usage_page == kButtonPage) {
        if (f.is_variable) {
          if (f.usage < 1 || f.usage > kMaxPadRawButtons) continue;
          c.role = Role::button;
          c.index = static_cast<std::uint8_t>(f.usage - 1);
        } else {
          c.role = Role::button_array;
        }
      } else {
        continue;
      }
      rep.controls.push_back(c);
      ++controls;
    }
    d.reports_.push_back(std::move(rep));
  }
  if (controls == 0) {
    return rhp::fail("hid: " + d.source_ + ": the gamepad collection has no axis, hat or button");
  }

  if (mapping) {
    d.has_mapping_ = true;
    d.binds_ = mapping->binds;
    return d;
  }
  const auto bind_axis = [&](int usage_slot, int target) {
    if (const auto a = raw_axis(usage_slot)) {
      PadBind b;
      b.target = {true, static_cast<std::uint8_t>(target), AxisHalf::full};
      b.source.kind = PadSource::Kind::axis;
      b.source.index = *a;
      d.binds_.push_back(b);
    }
  };
  bind_axis(kUsageX, pad::kLeftX);
  bind_axis(kUsageY, pad::kLeftY);
  if (present[kUsageRx] && present[kUsageRy]) {
    bind_axis(kUsageRx, pad::kRightX);
    bind_axis(kUsageRy, pad::kRightY);
    bind_axis(kUsageZ, pad::kLeftTrigger);
    bind_axis(kUsageRz, pad::kRightTrigger);
  } else {
    bind_axis(kUsageZ, pad::kRightX);
    bind_axis(kUsageRz, pad::kRightY);
  }
  for (const auto& [mask, target] :
       std::array<std::pair<std::uint8_t, int>, 4>{{{kHatUp, pad::kDpadUp},
                                                    {kHatRight, pad::kDpadRight},
                                                    {kHatDown, pad::kDpadDown},
                                                    {kHatLeft, pad::kDpadLeft}}}) {
    PadBind b;
    b.target = {false, static_cast<std::uint8_t>(target), AxisHalf::full};
    b.source.kind = PadSource::Kind::hat;
    b.source.index = 0;
    b.source.hat_mask = mask;
    d.binds_.push_back(b);
  }
  static constexpr std::array<int, 11> kButtonOrder = {
      pad::kA,    pad::kB,     pad::kX,         pad::kY,          pad::kLeftBumper, pad::kRightBumper,
      pad::kBack, pad::kStart, pad::kLeftThumb, pad::kRightThumb, pad::kGuide};
  for (std::size_t i = 0; i < kButtonOrder.size(); ++i) {
    PadBind b;
    b.target = {false, static_cast<std::uint8_t>(kButtonOrder[i]), AxisHalf::full};
    b.source.kind = PadSource::Kind::button;
    b.source.index = static_cast<std::uint8_t>(i);
    d.binds_.push_back(b);
  }
  return d;
}

float PadDecoder::source_value(const PadSource& s) const {
  switch (s.kind) {
    case PadSource::Kind::button:
      return s.index < kMaxPadRawButtons && raw_buttons_[s.index] ? 1.0f : -1.0f;
    case PadSource::Kind::hat:
      return s.index < kMaxPadHats && (raw_hats_[s.index] & s.hat_mask) != 0 ? 1.0f : -1.0f;
    case PadSource::Kind::axis:
      break;
  }
  float v = s.index < kMaxPadRawAxes ? raw_axes_[s.index] : 0.0f;
  // As GLFW reads SDL's modifiers: a half axis 0..1 spans -1..1, `~` inverts.
  if (s.half == AxisHalf::positive) v = std::clamp(v, 0.0f, 1.0f) * 2.0f - 1.0f;
  if (s.half == AxisHalf::negative) v = std::clamp(-v, 0.0f, 1.0f) * 2.0f - 1.0f;
  if (s.invert) v = -v;
  return v;
}

Status PadDecoder::decode(std::span<const std::uint8_t> report, StandardPad& out) {
  if (report.empty()) return rhp::fail("hid: " + source_ + ": empty input report");
  const std::uint8_t id = uses_ids_ ? report[0] : 0;
  const Report* rep = nullptr;
  for (const Report& r : reports_) {
    if (r.id == id) rep = &r;
  }
  if (!rep) {
    return rhp::fail("hid: " + source_ + ": input report id " + std::to_string(id) +
                     " (byte 0) is not declared by the report descriptor");
  }
  if (report.size() != rep->byte_length) {
    return rhp::fail("hid: " + source_ + ": input report " + std::to_string(id) + " has " +
                     std::to_string(report.size()) + " bytes; the descriptor declares " +
                     std::to_string(rep->byte_length));
  }
  bool arrays_cleared = false;
  for (const Control& c : rep->controls) {
    const std::optional<std::int32_t> v = extract(c.field, report);
    if (!v) continue;  // cannot happen after the length check; never read past the end
    switch (c.role) {
      case Role::axis:
        raw_axes_[c.index] = normalise(*v, c.field.logical_min, c.field.logical_max);
        break;
      case Role::button:
        raw_buttons_[c.index] = *v != 0;
        break;
      case Role::button_array: {
        // An array lists the buttons down now: whatever it does not list is up.
        // (A pad mixing array and variable buttons would lose the variable ones
        // until their report comes again; no common pad does.)
        if (!arrays_cleared) {
          raw_buttons_.fill(false);
          arrays_cleared = true;
        }
        if (*v < c.field.logical_min || *v > c.field.logical_max) break;
        const std::int64_t usage = std::int64_t{c.field.usage} + *v - c.field.logical_min;
        if (usage >= 1 && usage <= kMaxPadRawButtons)
          raw_buttons_[static_cast<std::size_t>(usage - 1)] = true;
        break;
      }
      case Role::hat:
        raw_hats_[c.index] = hat_mask(*v, c.field.logical_min, c.field.logical_max);
        break;
    }
  }
  StandardPad p;
  for (const PadBind& b : binds_) {
    const float v = source_value(b.source);
    if (!b.target.is_axis) {
      if (b.target.index < pad::kButtonCount && v > 0.0f) p.buttons[b.target.index] = true;
      continue;
    }
    if (b.target.index >= pad::kAxisCount) continue;
    if (b.target.half == AxisHalf::full) {
      p.axes[b.target.index] = std::clamp(v, -1.0f, 1.0f);
    } else {
      const float a = std::clamp((v + 1.0f) * 0.5f, 0.0f, 1.0f);
      if (a > 0.0f) p.axes[b.target.index] = b.target.half == AxisHalf::positive ? a : -a;
    }
  }
  out = p;
  return {};
}

}  // namespace rhp::acquire
