#include "rhp/core/random.h"

#include <gtest/gtest.h>

#include <array>

namespace {

TEST(Pcg32, MatchesReferenceSequence) {
  // PCG32 reference output for seed 42, stream 54 (pcg32-demo of the PCG paper).
  rhp::Pcg32 rng(42u, 54u);
  const std::array<std::uint32_t, 6> expected = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                                                 0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (std::uint32_t e : expected) EXPECT_EQ(rng.next(), e);
}

TEST(Pcg32, SaveAndLoadResumeTheSequence) {
  rhp::Pcg32 a(7u, 1u);
  for (int i = 0; i < 10; ++i) a.next();
  const auto state = a.save();
  const std::uint32_t next1 = a.next();
  const std::uint32_t next2 = a.next();
  rhp::Pcg32 b;
  b.load(state);
  EXPECT_EQ(b.next(), next1);
  EXPECT_EQ(b.next(), next2);
}

TEST(Pcg32, BelowStaysInRangeAndCoversIt) {
  rhp::Pcg32 rng(1u, 2u);
  std::array<int, 5> seen{};
  for (int i = 0; i < 1000; ++i) {
    const std::uint32_t v = rng.below(5);
    ASSERT_LT(v, 5u);
    ++seen[v];
  }
  for (int count : seen) EXPECT_GT(count, 150);
}

TEST(Pcg32DeathTest, BelowZeroAsserts) {
  rhp::Pcg32 rng;
  EXPECT_DEATH((void)rng.below(0), "Pcg32::below\\(0\\)");
}

}  // namespace
