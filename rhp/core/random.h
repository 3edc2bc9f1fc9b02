// rhp::core — Pcg32: the seeded deterministic generator of synced state.
// PCG-XSH-RR 64/32 (O'Neill 2014). Hand-written because it is ten lines, its
// output is fixed by its definition (std:: distributions are not portable),
// and its whole state is two integers that go into save states and checksums.
#pragma once

#include <cstdint>

namespace rhp {

class Pcg32 {
 public:
  struct State {
    std::uint64_t state = 0;
    std::uint64_t increment = 0;
    friend bool operator==(const State&, const State&) = default;
  };

  explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL);

  std::uint32_t next();
  // Uniform in [0, bound) without modulo bias. bound must be > 0.
  std::uint32_t below(std::uint32_t bound);

  State save() const { return {state_, increment_}; }
  void load(const State& s) {
    state_ = s.state;
    increment_ = s.increment | 1u;
  }

 private:
  std::uint64_t state_ = 0;
  std::uint64_t increment_ = 1;
};

}  // namespace rhp
