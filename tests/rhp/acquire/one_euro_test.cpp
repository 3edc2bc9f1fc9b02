#include "rhp/acquire/one_euro.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <random>

namespace rhp::acquire {
namespace {

constexpr std::int64_t kFrameUs = 16'667;  // 60 Hz camera

TEST(OneEuroFilter, FirstSamplePassesThrough) {
  OneEuroFilter f;
  const glm::dvec3 x(0.3, 1.2, -0.4);
  EXPECT_EQ(f.filter(x, 123'456), x);
}

TEST(OneEuroFilter, ConstantSignalStaysConstant) {
  OneEuroFilter f;
  const glm::dvec3 x(0.25, 1.5, 0.125);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(f.filter(x, i * kFrameUs), x) << "frame " << i;
}

TEST(OneEuroFilter, ReducesJitterAtRestFourfold) {
  // 2 mm (1 sigma) of white jitter on a still hand at 60 Hz. A 1 Hz first-order
  // low-pass at 60 Hz keeps about alpha / (2 - alpha) of the noise variance,
  // alpha ≈ 0.095: the amplitude falls to about 0.22 of its input.
  OneEuroFilter f;
  std::mt19937 rng(42);
  std::normal_distribution<double> jitter(0.0, 0.002);
  const glm::dvec3 rest(0.1, 1.0, 0.2);
  double in_sq = 0.0, out_sq = 0.0;

  for (int i = 0; i < 2000; ++i) {
    const glm::dvec3 noisy = rest + glm::dvec3(jitter(rng), jitter(rng), jitter(rng));
    const glm::dvec3 out = f.filter(noisy, i * kFrameUs);
    if (i < 100) continue;  // let the filter settle
    in_sq += glm::dot(noisy - rest, noisy - rest);
    out_sq += glm::dot(out - rest, out - rest);
  }
  const double ratio = std::sqrt(out_sq / in_sq);
  EXPECT_LT(ratio, 0.25);  // at least a fourfold reduction (seeded: measured 0.225)
  EXPECT_GT(ratio, 0.1);   // and it is a filter, not a hold
}

TEST(OneEuroFilter, FollowsAFastMoveWithBoundedLag) {
  // A hand moving at 2 m/s: with beta the cutoff rises and the output trails
  // the input by far less than the plain 1 Hz low-pass would.
  const glm::dvec3 v(2.0, 0.0, 0.0);
  auto lag_after_half_second = [&](double beta) {
    OneEuroFilter f({.min_cutoff_hz = 1.0, .beta = beta, .d_cutoff_hz = 1.0});
    glm::dvec3 x(0.0), out(0.0);
    for (int i = 0; i <= 30; ++i) {
      x = v * (i * kFrameUs * 1e-6);
      out = f.filter(x, i * kFrameUs);
    }
    return glm::length(x - out);
  };
  const double lag_low_pass = lag_after_half_second(0.0);
  const double lag_one_euro = lag_after_half_second(1.0);
  EXPECT_GT(lag_low_pass, 0.2);   // 1 Hz alone lags ~0.3 m behind a 2 m/s move
  EXPECT_LT(lag_one_euro, 0.06);  // the beta term keeps it within a few cm
}

TEST(OneEuroFilter, FollowsAStepWhenBetaIsHigh) {
  OneEuroFilter f({.min_cutoff_hz = 1.0, .beta = 5.0, .d_cutoff_hz = 1.0});
  const glm::dvec3 a(0.0, 1.0, 0.0), b(0.5, 1.0, 0.0);
  for (int i = 0; i < 30; ++i) f.filter(a, i * kFrameUs);
  glm::dvec3 out(0.0);
  for (int i = 30; i < 45; ++i) out = f.filter(b, i * kFrameUs);  // 0.25 s after the step
  EXPECT_LT(glm::length(out - b), 0.05);
}

TEST(OneEuroFilter, NonIncreasingTimestampReturnsThePreviousOutput) {
  OneEuroFilter f;
  f.filter({0.0, 0.0, 0.0}, 1'000'000);
  const glm::dvec3 out = f.filter({1.0, 0.0, 0.0}, 1'000'000 + kFrameUs);
  EXPECT_EQ(f.filter({5.0, 5.0, 5.0}, 1'000'000 + kFrameUs), out);  // duplicate
  EXPECT_EQ(f.filter({5.0, 5.0, 5.0}, 1'000'000), out);             // reordered
  // The rejected samples did not disturb the state: the next one continues as
  // if they never came.
  OneEuroFilter g;
  g.filter({0.0, 0.0, 0.0}, 1'000'000);
  g.filter({1.0, 0.0, 0.0}, 1'000'000 + kFrameUs);
  EXPECT_EQ(f.filter({1.0, 0.0, 0.0}, 1'000'000 + 2 * kFrameUs),
            g.filter({1.0, 0.0, 0.0}, 1'000'000 + 2 * kFrameUs));
}

TEST(OneEuroFilter, ResetMakesTheNextSamplePassThrough) {
  OneEuroFilter f;
  f.filter({0.0, 0.0, 0.0}, 0);
  f.filter({0.0, 0.0, 0.0}, kFrameUs);
  f.reset();
  const glm::dvec3 x(3.0, 2.0, 1.0);
  EXPECT_EQ(f.filter(x, 0), x);  // an earlier timestamp is fine after a reset
}

}  // namespace
}  // namespace rhp::acquire
