#include "rhp/core/binary.h"

#include <xxhash.h>

namespace rhp {

void BinaryWriter::varuint(std::uint64_t v) {
  while (v >= 0x80) {
    out_.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out_.push_back(static_cast<std::uint8_t>(v));
}

std::uint64_t BinaryReader::get_le(int n) {
  if (!ok()) return 0;
  if (remaining() < static_cast<std::size_t>(n)) {
    fail("truncated: needs " + std::to_string(n) + " more bytes, has " + std::to_string(remaining()));
    return 0;
  }
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{data_[offset_ + i]} << (8 * i);
  offset_ += n;
  return v;
}

bool BinaryReader::boolean() {
  const std::uint8_t v = u8();
  if (v > 1) fail("a boolean byte must be 0 or 1, is " + std::to_string(v));
  return v == 1;
}

std::uint64_t BinaryReader::varuint() {
  std::uint64_t v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    const std::uint8_t byte = u8();
    if (!ok()) return 0;
    if (shift == 63 && byte > 1) break;
    v |= std::uint64_t{byte & 0x7fu} << shift;
    if ((byte & 0x80) == 0) {
      // Canonical form only: a trailing zero group means an over-long encoding.
      if (byte == 0 && shift != 0) {
        fail("over-long varint");
        return 0;
      }
      return v;
    }
  }
  fail("varint longer than 64 bits");
  return 0;
}

std::uint32_t BinaryReader::count(std::uint32_t max, std::string_view field) {
  const std::uint64_t n = varuint();
  if (!ok()) return 0;
  if (n > max) {
    fail(std::string(field) + " count " + std::to_string(n) + " is over the limit of " + std::to_string(max));
    return 0;
  }
  return static_cast<std::uint32_t>(n);
}

std::span<const std::uint8_t> BinaryReader::bytes(std::size_t n) {
  if (!ok()) return {};
  if (remaining() < n) {
    fail("truncated: needs " + std::to_string(n) + " more bytes, has " + std::to_string(remaining()));
    return {};
  }
  auto out = data_.subspan(offset_, n);
  offset_ += n;
  return out;
}

void BinaryReader::fail(std::string_view reason) {
  if (!ok()) return;
  error_ = std::string(what_) + ": " + std::string(reason) + " at byte " + std::to_string(offset_);
}

Status BinaryReader::finish() {
  if (ok() && !at_end()) fail(std::to_string(remaining()) + " trailing bytes");
  if (!ok()) return rhp::fail(error_);
  return {};
}

std::uint64_t checksum(std::span<const std::uint8_t> data) { return XXH3_64bits(data.data(), data.size()); }

}  // namespace rhp
