// rhp::acquire — a generic HID report descriptor parser (HID 1.11 §6.2.2). It
// turns the descriptor a device reports into the bit layout of its Input
// reports, so a gamepad can be read without a per-device table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"

namespace rhp::acquire {

// Caps on what a descriptor (outside data) may declare. Linux refuses
// descriptors over 4096 bytes (HID_MAX_DESCRIPTOR_SIZE) and reports over
// 16 KiB; a gamepad's are a few dozen bytes, so these are generous.
inline constexpr std::size_t kMaxHidDescriptorBytes = 4096;
inline constexpr std::uint32_t kMaxHidReportBytes = 1024;
inline constexpr std::uint32_t kMaxHidReportBits = kMaxHidReportBytes * 8;
inline constexpr std::size_t kMaxHidFields = 1024;        // Input fields over all reports
inline constexpr int kMaxHidCollectionDepth = 16;         // nested collections open at once
inline constexpr int kMaxHidPushDepth = 8;                // Push without Pop
inline constexpr std::uint32_t kMaxHidUsageRange = 1024;  // Usage Minimum .. Maximum, inclusive
inline constexpr std::size_t kMaxHidUsages = 1024;        // usages pending for one Main item

// One Input field: `bit_size` bits at `bit_offset` of the report *as read from
// the device*, i.e. when the report has an id, bit 0..7 are the id byte and the
// first field starts at bit 8 (hidraw delivers reports that way).
//
// Variable items (is_variable) give one field per Report Count, usage i from the
// usage list or range (the last usage repeats when the list is shorter, as HID
// 1.11 §6.2.2.8 says). Array items give one field per Report Count too, each a
// slot whose value selects a usage: `usage` is the usage that logical_min
// selects, so value v means usage + (v - logical_min) for a usage range.
// Constant items without usages are padding and are dropped (the report's byte
// length still counts them); constant items that name usages are kept with
// is_constant set, since some devices mark real data constant.
struct HidField {
  std::uint8_t report_id = 0;  // 0: the device uses no report ids
  std::uint32_t bit_offset = 0;
  std::uint8_t bit_size = 0;  // 1..32
  std::uint16_t usage_page = 0;
  std::uint16_t usage = 0;
  std::int32_t logical_min = 0, logical_max = 0;
  bool is_variable = false, is_relative = false, is_constant = false;
  // The innermost enclosing Application collection (page 0 / usage 0 when the
  // field is outside one) and its ordinal among the descriptor's Application
  // collections, so a multi-function device's gamepad fields can be told apart.
  std::uint16_t application_page = 0, application_usage = 0;
  std::uint8_t application_index = 0;
};

// One Input report: its id and its length in bytes as read (id byte included).
struct HidReport {
  std::uint8_t report_id = 0;
  std::uint32_t byte_length = 0;
  std::vector<HidField> fields;  // in descriptor order, i.e. by bit offset
};

struct HidReportLayout {
  std::vector<HidReport> reports;  // sorted by report id
  bool uses_report_ids = false;

  // The report with this id, or nullptr.
  const HidReport* find(std::uint8_t report_id) const;
  std::size_t field_count() const;
  std::uint32_t max_report_bytes() const;
};

// Parses a report descriptor. Long items and local items other than Usage,
// Usage Minimum and Usage Maximum are skipped; Output and Feature items are
// checked but not kept. Refuses, naming `source` and the byte offset of the
// item: a truncated item, Report Size 0 or over 32, a report over
// kMaxHidReportBits, collections nested over kMaxHidCollectionDepth or an
// unbalanced End Collection (or collections left open at the end), Push over
// kMaxHidPushDepth or Pop without Push, Report ID 0, more than kMaxHidFields
// fields, a usage range inverted or over kMaxHidUsageRange, an empty or
// oversized descriptor, a descriptor with no Input field.
Expected<HidReportLayout> parse_hid_descriptor(std::span<const std::uint8_t> descriptor,
                                               std::string_view source);

// The field's value in `report` (bytes as read from the device): little-endian
// bits, sign-extended when logical_min < 0 (a 32-bit unsigned field is returned
// as its bit pattern). nullopt when the report is too short for the field or,
// for a field of a report with an id, the first byte is another id.
std::optional<std::int32_t> extract(const HidField& field, std::span<const std::uint8_t> report);

}  // namespace rhp::acquire
