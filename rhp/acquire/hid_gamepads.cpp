#include "rhp/acquire/hid_gamepads.h"

#include <hidapi/hidapi.h>

#include <algorithm>
#include <cstdio>
#include <cwchar>
#include <fstream>
#include <iterator>

#include "rhp/core/log.h"

namespace rhp::acquire {

namespace {

constexpr std::string_view kLogTag = "acquire";

// hid_init / hid_exit are process-wide: the last HidGamepads alive calls hid_exit.
int g_hidapi_users = 0;

std::string narrow(const wchar_t* w) {
  std::string s;
  if (!w) return s;
  for (; *w && s.size() < 128; ++w) s.push_back(*w >= 0x20 && *w < 0x7F ? static_cast<char>(*w) : '?');
  return s;
}

// The sysfs descriptor: hidapi 0.13 has no hid_get_report_descriptor.
Expected<std::vector<std::uint8_t>> read_descriptor(const std::string& device_path) {
  const std::string path = hidraw_descriptor_path(device_path);
  if (path.empty()) return rhp::fail("hid: " + device_path + ": not a /dev/hidrawN path");
  std::ifstream in(path, std::ios::binary);
  if (!in) return rhp::fail("hid: " + path + ": cannot open the report descriptor");
  std::vector<std::uint8_t> bytes(kMaxHidDescriptorBytes + 1);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (bytes.size() > kMaxHidDescriptorBytes) {
    return rhp::fail("hid: " + path + ": report descriptor over " + std::to_string(kMaxHidDescriptorBytes) +
                     " bytes");
  }
  return bytes;
}

}  // namespace

std::uint16_t linux_bus_of_hidapi(int hid_bus_type) {
  switch (hid_bus_type) {
    case HID_API_BUS_USB:
      return 0x03;
    case HID_API_BUS_BLUETOOTH:
      return 0x05;
    case HID_API_BUS_I2C:
      return 0x18;
    case HID_API_BUS_SPI:
      return 0x1C;
    default:
      return 0;
  }
}

std::string hidraw_descriptor_path(std::string_view device_path) {
  constexpr std::string_view kPrefix = "/dev/hidraw";
  if (device_path.substr(0, kPrefix.size()) != kPrefix || device_path.size() == kPrefix.size() ||
      device_path.size() > kPrefix.size() + 4) {
    return {};
  }
  const std::string_view n = device_path.substr(kPrefix.size());
  if (!std::all_of(n.begin(), n.end(), [](char c) { return c >= '0' && c <= '9'; })) return {};
  return "/sys/class/hidraw/hidraw" + std::string(n) + "/device/report_descriptor";
}

struct HidGamepads::State {
  struct Device {
    std::string path, name;
    hid_device* handle = nullptr;
    PadDecoder decoder;
    StandardPad pad;
    std::vector<std::uint8_t> buffer;
    std::uint64_t id = 0;
    bool logged_bad_report = false;
  };
  std::vector<PadMapping> mappings;
  std::vector<std::unique_ptr<Device>> devices;
  std::vector<std::string> skipped;  // paths not usable, until they leave the enumeration
  std::int64_t last_scan_us = 0;
  bool scanned = false;
  std::uint64_t next_id = 1;

  ~State() {
    for (auto& d : devices) hid_close(d->handle);
    if (--g_hidapi_users == 0) hid_exit();
  }

  void skip(const std::string& path, const std::string& why) {
    if (skipped.size() >= kMaxSkipped) return;  // still skipped, just not remembered: may log again
    skipped.push_back(path);
    log_info(kLogTag, why);
  }

  void rescan(std::vector<PadEvent>& events) {
    hid_device_info* list = hid_enumerate(0, 0);
    std::vector<std::string> seen;
    std::size_t looked = 0;
    for (hid_device_info* info = list; info && looked < kMaxEnumerated; info = info->next, ++looked) {
      if (!info->path) continue;
      const std::string path = info->path;
      seen.push_back(path);
      // hidraw 0.13 reports the top-level usage, but may leave it 0: then the
      // descriptor decides.
      const bool pad_usage = info->usage_page == 0x01 && (info->usage == 0x04 || info->usage == 0x05);
      const bool unknown_usage = info->usage_page == 0 && info->usage == 0;
      if (!pad_usage && !unknown_usage) continue;
      if (std::find(skipped.begin(), skipped.end(), path) != skipped.end()) continue;
      if (std::any_of(devices.begin(), devices.end(), [&](const auto& d) { return d->path == path; }))
        continue;
      if (devices.size() >= kMaxOpenPads) continue;
      open(*info, events);
    }
    hid_free_enumeration(list);
    std::erase_if(skipped,
                  [&](const std::string& p) { return std::find(seen.begin(), seen.end(), p) == seen.end(); });
  }

  void open(const hid_device_info& info, std::vector<PadEvent>& events) {
    const std::string path = info.path;
    std::string name = narrow(info.product_string);
    if (name.empty()) {
      char buf[16];
      std::snprintf(buf, sizeof buf, "%04x:%04x", info.vendor_id, info.product_id);
      name = buf;
    }
    Expected<std::vector<std::uint8_t>> descriptor = read_descriptor(path);
    if (!descriptor) return skip(path, descriptor.error().message);
    Expected<HidReportLayout> layout = parse_hid_descriptor(*descriptor, path);
    if (!layout) return skip(path, layout.error().message);
    if (!is_gamepad(*layout)) return skip(path, "hid: " + path + " (" + name + ") is not a gamepad");
    const std::string guid = sdl_guid(linux_bus_of_hidapi(static_cast<int>(info.bus_type)), info.vendor_id,
                                      info.product_id, info.release_number);
    const PadMapping* mapping = find_mapping(mappings, guid);
    Expected<PadDecoder> decoder = PadDecoder::create(*layout, mapping, path + " (" + name + ")");
    if (!decoder) return skip(path, decoder.error().message);
    hid_device* handle = hid_open_path(info.path);
    if (!handle) {
      return skip(path, "hid: cannot open " + path + " (" + name + "): " + narrow(hid_error(nullptr)) +
                            "; is /dev/hidraw* readable by this user (udev rule)?");
    }
    if (hid_set_nonblocking(handle, 1) != 0) {
      hid_close(handle);
      return skip(path, "hid: " + path + ": cannot make reads non-blocking");
    }
    auto d = std::make_unique<Device>(
        Device{path, name, handle, std::move(decoder).value(), {}, {}, next_id++, false});
    // One byte over the largest report, so an oversized report shows as such.
    d->buffer.resize(std::min<std::size_t>(d->decoder.max_report_bytes(), kMaxHidReportBytes) + 1);
    log_info(kLogTag, "hid: gamepad " + name + " at " + path +
                          (mapping ? " (mapping " + mapping->name + ")" : " (generic mapping)"));
    events.push_back(PadEvent{PadEvent::Kind::connected, name});
    devices.push_back(std::move(d));
  }

  void read_all(std::vector<PadEvent>& events) {
    for (std::size_t i = 0; i < devices.size();) {
      Device& d = *devices[i];
      bool failed = false;
      for (int n = 0; n < kMaxReadsPerPoll; ++n) {
        const int got = hid_read(d.handle, d.buffer.data(), d.buffer.size());
        if (got < 0) {
          failed = true;
          break;
        }
        if (got == 0) break;
        const Status st = d.decoder.decode(std::span(d.buffer.data(), static_cast<std::size_t>(got)), d.pad);
        if (!st && !d.logged_bad_report) {
          d.logged_bad_report = true;  // once per device: a chatty device must not flood the log
          log_warn(kLogTag, st.error().message);
        }
      }
      if (!failed) {
        ++i;
        continue;
      }
      log_info(kLogTag, "hid: gamepad " + d.name + " at " + d.path + " is gone");
      events.push_back(PadEvent{PadEvent::Kind::disconnected, d.name});
      hid_close(d.handle);
      devices.erase(devices.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
};

Expected<HidGamepads> HidGamepads::create(std::vector<PadMapping> mappings) {
  if (hid_init() != 0) return rhp::fail("hid: hid_init failed: " + narrow(hid_error(nullptr)));
  auto state = std::make_unique<State>();
  ++g_hidapi_users;
  state->mappings = std::move(mappings);
  return HidGamepads(std::move(state));
}

HidGamepads::HidGamepads(std::unique_ptr<State> state) : state_(std::move(state)) {}
HidGamepads::HidGamepads(HidGamepads&&) noexcept = default;
HidGamepads& HidGamepads::operator=(HidGamepads&&) noexcept = default;
HidGamepads::~HidGamepads() = default;

void HidGamepads::poll(std::int64_t now_us, std::vector<PadEvent>& events) {
  RHP_ASSERT(state_, "HidGamepads::poll on a moved-from object");
  if (!state_->scanned || now_us - state_->last_scan_us >= kRescanIntervalUs ||
      now_us < state_->last_scan_us) {
    state_->scanned = true;
    state_->last_scan_us = now_us;
    state_->rescan(events);
  }
  state_->read_all(events);
}

const StandardPad* HidGamepads::active() const {
  if (!state_ || state_->devices.empty()) return nullptr;
  return &state_->devices.front()->pad;
}

std::string HidGamepads::active_name() const {
  if (!state_ || state_->devices.empty()) return {};
  return state_->devices.front()->name;
}

std::uint64_t HidGamepads::active_id() const {
  if (!state_ || state_->devices.empty()) return 0;
  return state_->devices.front()->id;
}

std::size_t HidGamepads::open_count() const { return state_ ? state_->devices.size() : 0; }

}  // namespace rhp::acquire
