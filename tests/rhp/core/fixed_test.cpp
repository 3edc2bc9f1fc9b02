#include "rhp/core/fixed.h"

#include <gtest/gtest.h>

namespace {

using rhp::Fixed;

TEST(Fixed, IntegerRoundTrip) {
  EXPECT_EQ(Fixed::from_int(3).raw(), 3 * 65536);
  EXPECT_EQ(Fixed::from_int(-2).floor_int(), -2);
}

TEST(Fixed, ArithmeticIsExact) {
  const Fixed half = Fixed::from_ratio(1, 2);
  const Fixed quarter = Fixed::from_ratio(1, 4);
  EXPECT_EQ((half * half).raw(), quarter.raw());
  EXPECT_EQ((half + quarter).raw(), 49152);
  EXPECT_EQ((quarter - half).raw(), -16384);
  EXPECT_EQ((Fixed::from_int(3) / Fixed::from_int(4)).raw(), 49152);
  EXPECT_EQ((-half).raw(), -32768);
}

TEST(Fixed, NegativeMultiplicationFloors) {
  // -1/65536 * 1/2 floors to -1/65536, not 0: the rule is fixed, so every site agrees.
  EXPECT_EQ((Fixed::from_raw(-1) * Fixed::from_ratio(1, 2)).raw(), -1);
}

TEST(Fixed, Saturates) {
  EXPECT_EQ(Fixed::from_int(40000), Fixed::max());
  EXPECT_EQ(Fixed::max() + Fixed::from_int(1), Fixed::max());
  EXPECT_EQ(Fixed::min() - Fixed::from_int(1), Fixed::min());
  EXPECT_EQ(Fixed::from_int(30000) * Fixed::from_int(30000), Fixed::max());
}

TEST(Fixed, FromDoubleRoundsToNearest) {
  EXPECT_EQ(Fixed::from_double(0.5).raw(), 32768);
  EXPECT_EQ(Fixed::from_double(-0.25).raw(), -16384);
  EXPECT_EQ(Fixed::from_double(1.0 / 3.0).raw(), 21845);
  EXPECT_EQ(Fixed::from_double(1e12), Fixed::max());
}

TEST(Fixed, Ordering) {
  EXPECT_LT(Fixed::from_ratio(1, 3), Fixed::from_ratio(1, 2));
  EXPECT_EQ(rhp::clamp(Fixed::from_int(5), Fixed(), Fixed::from_int(1)), Fixed::from_int(1));
}

TEST(FixedDeathTest, DivisionByZeroAsserts) {
  EXPECT_DEATH((void)(Fixed::from_int(1) / Fixed()), "Fixed division by zero");
}

}  // namespace
