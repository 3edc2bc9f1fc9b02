// rhp::core — Fixed: a Q16.16 fixed-point number for deterministic sim state
// (mental parameters, weights). Arithmetic is integer-only, so every site gets
// the same bits; results saturate instead of wrapping, and division by zero is
// a programmer error.
#pragma once

#include <compare>
#include <cstdint>
#include <limits>

#include "rhp/core/assert.h"

namespace rhp {

class Fixed {
 public:
  static constexpr int kFractionBits = 16;
  static constexpr std::int32_t kOne = 1 << kFractionBits;

  constexpr Fixed() = default;
  static constexpr Fixed from_raw(std::int32_t raw) { return Fixed(raw); }
  static constexpr Fixed from_int(std::int32_t value) { return saturate(std::int64_t{value} * kOne); }
  // numerator / denominator, rounded toward zero.
  static constexpr Fixed from_ratio(std::int64_t numerator, std::int64_t denominator) {
    RHP_ASSERT(denominator != 0, "Fixed::from_ratio with a zero denominator");
    return saturate(numerator * kOne / denominator);
  }
  // Only for reading authored data (JSON): the same text gives the same double
  // on every IEEE-754 machine, and rounding to nearest makes the same raw value.
  static Fixed from_double(double value);

  constexpr std::int32_t raw() const { return raw_; }
  // Presentation only: never feed this back into synced state.
  constexpr double to_double() const { return static_cast<double>(raw_) / kOne; }
  // Rounds toward negative infinity.
  constexpr std::int32_t floor_int() const { return raw_ >> kFractionBits; }

  static constexpr Fixed max() { return Fixed(std::numeric_limits<std::int32_t>::max()); }
  static constexpr Fixed min() { return Fixed(std::numeric_limits<std::int32_t>::min()); }

  friend constexpr Fixed operator+(Fixed a, Fixed b) { return saturate(std::int64_t{a.raw_} + b.raw_); }
  friend constexpr Fixed operator-(Fixed a, Fixed b) { return saturate(std::int64_t{a.raw_} - b.raw_); }
  friend constexpr Fixed operator-(Fixed a) { return saturate(-std::int64_t{a.raw_}); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    // Arithmetic shift of a negative value is defined (floor) since C++20.
    return saturate((std::int64_t{a.raw_} * b.raw_) >> kFractionBits);
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    RHP_ASSERT(b.raw_ != 0, "Fixed division by zero");
    return saturate(std::int64_t{a.raw_} * kOne / b.raw_);
  }
  Fixed& operator+=(Fixed b) { return *this = *this + b; }
  Fixed& operator-=(Fixed b) { return *this = *this - b; }
  Fixed& operator*=(Fixed b) { return *this = *this * b; }

  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads defaulted <=>.
  friend constexpr auto operator<=>(Fixed a, Fixed b) = default;
  friend constexpr bool operator==(Fixed a, Fixed b) = default;

 private:
  constexpr explicit Fixed(std::int32_t raw) : raw_(raw) {}
  static constexpr Fixed saturate(std::int64_t raw) {
    if (raw > std::numeric_limits<std::int32_t>::max()) return max();
    if (raw < std::numeric_limits<std::int32_t>::min()) return min();
    return Fixed(static_cast<std::int32_t>(raw));
  }

  std::int32_t raw_ = 0;
};

constexpr Fixed clamp(Fixed v, Fixed lo, Fixed hi) { return v < lo ? lo : (hi < v ? hi : v); }

}  // namespace rhp
