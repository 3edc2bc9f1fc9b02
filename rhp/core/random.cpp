#include "rhp/core/random.h"

#include "rhp/core/assert.h"

namespace rhp {

Pcg32::Pcg32(std::uint64_t seed, std::uint64_t stream) {
  increment_ = (stream << 1u) | 1u;
  state_ = 0;
  next();
  state_ += seed;
  next();
}

std::uint32_t Pcg32::next() {
  const std::uint64_t old = state_;
  state_ = old * 6364136223846793005ULL + increment_;
  const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
  const auto rot = static_cast<std::uint32_t>(old >> 59u);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

std::uint32_t Pcg32::below(std::uint32_t bound) {
  RHP_ASSERT(bound > 0, "Pcg32::below(0)");
  // Lemire-style rejection: values below `threshold` would bias the modulo.
  const std::uint32_t threshold = (0u - bound) % bound;
  for (;;) {
    const std::uint32_t r = next();
    if (r >= threshold) return r % bound;
  }
}

}  // namespace rhp
