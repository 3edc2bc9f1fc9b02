// rhp::core — the canonical binary form of save states, checksums and wire
// payloads: fixed-width little-endian integers, LEB128 varints, length-checked
// reads. The same state always gives the same bytes, so a checksum of the bytes
// is a checksum of the state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/core/fixed.h"

namespace rhp {

// Appends to a caller-owned byte vector; reuse the vector (clear() keeps its
// capacity) and a steady frame does not allocate.
class BinaryWriter {
 public:
  explicit BinaryWriter(std::vector<std::uint8_t>& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { put_le(v, 2); }
  void u32(std::uint32_t v) { put_le(v, 4); }
  void u64(std::uint64_t v) { put_le(v, 8); }
  void i8(std::int8_t v) { u8(static_cast<std::uint8_t>(v)); }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }
  void fixed(Fixed v) { i32(v.raw()); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  void varuint(std::uint64_t v);
  void bytes(std::span<const std::uint8_t> data) { out_.insert(out_.end(), data.begin(), data.end()); }

  std::size_t size() const { return out_.size(); }

 private:
  void put_le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Reads what BinaryWriter wrote. Every read is bounds-checked; the first
// failure is remembered (with its byte offset) and every later read returns 0,
// so a decoder reads straight through and checks `ok()` once at the end.
class BinaryReader {
 public:
  // `what` names the data in error messages ("save state", "symbol packet").
  BinaryReader(std::span<const std::uint8_t> data, std::string_view what) : data_(data), what_(what) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(get_le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get_le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get_le(4)); }
  std::uint64_t u64() { return get_le(8); }
  std::int8_t i8() { return static_cast<std::int8_t>(u8()); }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  std::int64_t i64() { return static_cast<std::int64_t>(u64()); }
  Fixed fixed() { return Fixed::from_raw(i32()); }
  bool boolean();
  std::uint64_t varuint();
  // A count read from the data, refused when above `max` (the named capacity).
  std::uint32_t count(std::uint32_t max, std::string_view field);
  std::span<const std::uint8_t> bytes(std::size_t n);

  // Marks the data bad with a reason (a decoder's own validation).
  void fail(std::string_view reason);

  bool ok() const { return error_.empty(); }
  bool at_end() const { return offset_ == data_.size(); }
  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return data_.size() - offset_; }
  // "<what>: <reason> at byte <offset>", or empty when ok.
  const std::string& error_message() const { return error_; }
  // ok() and every byte consumed; otherwise the error (trailing bytes are one).
  Status finish();

 private:
  std::uint64_t get_le(int n);

  std::span<const std::uint8_t> data_;
  std::string_view what_;
  std::size_t offset_ = 0;
  std::string error_;
};

// 64-bit checksum of canonical bytes (XXH3, from Debian's libxxhash).
std::uint64_t checksum(std::span<const std::uint8_t> data);

}  // namespace rhp
