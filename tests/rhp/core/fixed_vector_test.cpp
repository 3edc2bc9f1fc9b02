#include "rhp/core/fixed_vector.h"

#include <gtest/gtest.h>

namespace {

TEST(FixedVector, PushUntilFull) {
  rhp::FixedVector<int, 2> v;
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_FALSE(v.push_back(3));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], 2);
}

TEST(FixedVector, EraseKeepsOrder) {
  rhp::FixedVector<int, 4> v;
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(v.push_back(i));
  v.erase(1);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[0], 0);
  EXPECT_EQ(v[1], 2);
  EXPECT_EQ(v[2], 3);
}

TEST(FixedVectorDeathTest, IndexOutOfRangeAsserts) {
  rhp::FixedVector<int, 4> v;
  EXPECT_DEATH((void)v[0], "FixedVector index out of range");
}

}  // namespace
