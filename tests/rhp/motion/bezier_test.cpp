#include "rhp/motion/bezier.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>

namespace rhp::motion {
namespace {

const std::array<Bezier, 9> kCurves = {Bezier::linear(),
                                       Bezier::ease(),
                                       Bezier::ease_in(),
                                       Bezier::ease_out(),
                                       Bezier::ease_in_out(),
                                       Bezier{1.0f, 0.0f, 0.0f, 1.0f},
                                       Bezier{0.0f, 1.0f, 1.0f, 0.0f},
                                       Bezier{1.0f, 1.0f, 0.0f, 0.0f},
                                       Bezier{0.9f, 0.05f, 0.95f, 0.1f}};

TEST(Bezier, EndsAreExact) {
  for (const Bezier& b : kCurves) {
    EXPECT_EQ(evaluate(b, 0.0f), 0.0f);
    EXPECT_EQ(evaluate(b, 1.0f), 1.0f);
    EXPECT_EQ(evaluate(b, -0.5f), 0.0f);
    EXPECT_EQ(evaluate(b, 1.5f), 1.0f);
  }
  EXPECT_EQ(evaluate(Bezier::ease(), std::numeric_limits<float>::quiet_NaN()), 0.0f);
}

TEST(Bezier, MonotoneOverTheFramesOfAMotion) {
  // f(i) over the M frames of a motion: f(0) = 0, f(M-1) = 1, never decreasing.
  constexpr int kFrames = 61;
  for (const Bezier& b : kCurves) {
    float previous = evaluate(b, 0.0f);
    EXPECT_EQ(previous, 0.0f);
    for (int i = 1; i < kFrames; ++i) {
      const float f = evaluate(b, static_cast<float>(i) / (kFrames - 1));
      EXPECT_GE(f, previous) << "curve " << b.x1 << "," << b.y1 << "," << b.x2 << "," << b.y2 << " frame "
                             << i;
      previous = f;
    }
    EXPECT_EQ(previous, 1.0f);
  }
}

TEST(Bezier, LinearIsTheIdentity) {
  for (float s : {0.1f, 0.37f, 0.5f, 0.999f}) EXPECT_EQ(evaluate(Bezier::linear(), s), s);
  EXPECT_TRUE(Bezier::linear().is_linear());
  EXPECT_TRUE((Bezier{0.3f, 0.3f, 0.6f, 0.6f}).is_linear());
  EXPECT_FALSE(Bezier::ease().is_linear());
}

TEST(Bezier, MatchesKnownCssValues) {
  // cubic-bezier(0.25, 0.1, 0.25, 1) ("ease") at x = 0.5 is 0.8024033877 (WebKit UnitBezier).
  EXPECT_NEAR(evaluate(Bezier::ease(), 0.5f), 0.8024034f, 1e-5f);
  // A symmetric curve passes through the middle.
  EXPECT_NEAR(evaluate(Bezier::ease_in_out(), 0.5f), 0.5f, 1e-6f);
  // ease-in starts slow, ease-out starts fast.
  EXPECT_LT(evaluate(Bezier::ease_in(), 0.25f), 0.25f);
  EXPECT_GT(evaluate(Bezier::ease_out(), 0.25f), 0.25f);
}

TEST(Bezier, ValidityAndClamping) {
  EXPECT_TRUE(is_valid(Bezier::ease()));
  EXPECT_FALSE(is_valid(Bezier{-0.1f, 0.0f, 1.0f, 1.0f}));
  EXPECT_FALSE(is_valid(Bezier{0.0f, 1.2f, 1.0f, 1.0f}));
  EXPECT_FALSE(is_valid(Bezier{0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f}));
  const Bezier c = clamped(Bezier{-0.5f, 1.5f, std::numeric_limits<float>::quiet_NaN(), 2.0f});
  EXPECT_EQ(c, (Bezier{0.0f, 1.0f, 1.0f, 1.0f}));
  EXPECT_TRUE(is_valid(c));
}

TEST(Bezier, MentalParametersMoveTheControlPoints) {
  const std::array<BezierOffset, 2> offsets = {BezierOffset{-0.3f, 0.3f, -0.2f, 0.0f},   // arousal: snaps
                                               BezierOffset{0.3f, -0.1f, 0.25f, 0.0f}};  // fatigue: eases
  const Bezier base = Bezier::ease_in_out();
  const std::array<Fixed, 2> calm = {Fixed(), Fixed()};
  const std::array<Fixed, 2> excited = {Fixed::from_int(1), Fixed()};
  const std::array<Fixed, 2> tired = {Fixed(), Fixed::from_int(1)};

  EXPECT_EQ(shifted(base, offsets, calm), base);
  const Bezier snappy = shifted(base, offsets, excited);
  EXPECT_FLOAT_EQ(snappy.x1, 0.12f);
  EXPECT_FLOAT_EQ(snappy.y1, 0.3f);
  EXPECT_FLOAT_EQ(snappy.x2, 0.38f);
  EXPECT_FLOAT_EQ(snappy.y2, 1.0f);
  const Bezier slow = shifted(base, offsets, tired);
  EXPECT_FLOAT_EQ(slow.x1, 0.72f);
  EXPECT_FLOAT_EQ(slow.y1, 0.0f);  // -0.1 clamped to 0
  EXPECT_FLOAT_EQ(slow.x2, 0.83f);
  // An excited avatar is further along early on, a tired one less.
  EXPECT_GT(evaluate(snappy, 0.25f), evaluate(base, 0.25f) + 0.05f);
  EXPECT_LT(evaluate(slow, 0.25f), evaluate(base, 0.25f) - 0.02f);
  // Values the offsets do not cover count as 0; so do offsets without a value.
  EXPECT_EQ(shifted(base, offsets, std::span<const Fixed>(excited.data(), 0)), base);
  EXPECT_EQ(shifted(base, std::span<const BezierOffset>(offsets.data(), 1), tired), base);
  // Far out of range values are clamped to a valid curve.
  const std::array<Fixed, 2> extreme = {Fixed::from_int(100), Fixed::from_int(-100)};
  EXPECT_TRUE(is_valid(shifted(base, offsets, extreme)));
}

}  // namespace
}  // namespace rhp::motion
