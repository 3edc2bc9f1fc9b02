#include "rhp/core/expected.h"

#include <gtest/gtest.h>

#include <string>

namespace {

rhp::Expected<int> parse_digit(char c) {
  if (c < '0' || c > '9') return rhp::fail(std::string("not a digit: '") + c + "'");
  return c - '0';
}

TEST(Expected, CarriesValue) {
  auto r = parse_digit('7');
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(*r, 7);
}

TEST(Expected, CarriesMessage) {
  auto r = parse_digit('x');
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "not a digit: 'x'");
}

TEST(Expected, StatusDefaultsToSuccess) {
  rhp::Status s;
  EXPECT_TRUE(s.ok());
  rhp::Status bad = rhp::fail("disk full");
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "disk full");
}

TEST(ExpectedDeathTest, ValueOfErrorAsserts) {
  auto r = parse_digit('x');
  EXPECT_DEATH((void)r.value(), "Expected::value\\(\\) on an error: not a digit");
}

TEST(AssertDeathTest, MessageIsPrinted) {
  EXPECT_DEATH(RHP_ASSERT(1 + 1 == 3, "arithmetic is broken"),
               "RHP_ASSERT\\(1 \\+ 1 == 3\\) failed: arithmetic is broken");
}

}  // namespace
