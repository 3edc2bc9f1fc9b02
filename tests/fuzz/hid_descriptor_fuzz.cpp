// Fuzz target for the HID report descriptor parser and PadDecoder
// (rhp/acquire/hid_descriptor.h, gamepad.h). Input: a 2-byte little-endian
// descriptor length, the descriptor, then reports, each a 1-byte length and
// its bytes. A refused descriptor must say so with a message naming it; a
// parsed one must lay out fields inside their reports; every decoded pad
// must stay within -1..1, and refused reports must leave the pad untouched.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>

#include "rhp/acquire/gamepad.h"
#include "rhp/acquire/hid_descriptor.h"

namespace {

[[noreturn]] void mismatch(const char* what) {
  std::fprintf(stderr, "hid_descriptor_fuzz: %s\n", what);
  std::abort();
}

bool same(const rhp::acquire::StandardPad& a, const rhp::acquire::StandardPad& b) {
  for (std::size_t i = 0; i < a.axes.size(); ++i) {
    if (a.axes[i] != b.axes[i]) return false;
  }
  return a.buttons == b.buttons;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::span<const std::uint8_t> bytes(data, size);
  const std::size_t len = std::min<std::size_t>(bytes[0] | (std::size_t{bytes[1]} << 8), size - 2);
  const std::span<const std::uint8_t> descriptor = bytes.subspan(2, len);
  std::span<const std::uint8_t> rest = bytes.subspan(2 + len);

  rhp::Expected<rhp::acquire::HidReportLayout> layout =
      rhp::acquire::parse_hid_descriptor(descriptor, "fuzz");
  if (!layout) {
    if (layout.error().message.rfind("hid: fuzz: report descriptor byte ", 0) != 0) {
      mismatch("error message does not name the descriptor and a byte");
    }
    return 0;
  }
  if (layout->field_count() > rhp::acquire::kMaxHidFields) mismatch("more fields than kMaxHidFields");
  for (const auto& r : layout->reports) {
    if (r.byte_length > rhp::acquire::kMaxHidReportBytes) mismatch("report over kMaxHidReportBytes");
    for (const auto& f : r.fields) {
      if (f.bit_size < 1 || f.bit_size > 32) mismatch("field size outside 1..32");
      if (std::uint64_t{f.bit_offset} + f.bit_size > std::uint64_t{r.byte_length} * 8) {
        mismatch("field outside its report");
      }
      if (f.report_id != r.report_id) mismatch("field filed under another report");
    }
  }

  rhp::Expected<rhp::acquire::PadDecoder> decoder =
      rhp::acquire::PadDecoder::create(*layout, nullptr, "fuzz");
  if (!decoder) {
    if (rhp::acquire::is_gamepad(*layout) &&
        decoder.error().message.find("no axis, hat or button") == std::string::npos) {
      mismatch("a gamepad layout was refused for another reason");
    }
    return 0;
  }
  rhp::acquire::StandardPad pad;
  while (!rest.empty()) {
    const std::size_t n = std::min<std::size_t>(rest[0], rest.size() - 1);
    const std::span<const std::uint8_t> report = rest.subspan(1, n);
    rest = rest.subspan(1 + n);
    const rhp::acquire::StandardPad before = pad;
    const rhp::Status st = decoder->decode(report, pad);
    if (!st) {
      if (!same(before, pad)) mismatch("a refused report changed the pad");
      if (st.error().message.rfind("hid: fuzz: ", 0) != 0) mismatch("report error does not name the source");
      continue;
    }
    for (const float a : pad.axes) {
      if (!(a >= -1.0f && a <= 1.0f)) mismatch("axis outside -1..1");
    }
  }
  return 0;
}
