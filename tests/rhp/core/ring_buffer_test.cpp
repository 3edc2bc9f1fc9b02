#include "rhp/core/ring_buffer.h"

#include <gtest/gtest.h>

namespace {

TEST(RingBuffer, FifoOrderAcrossWrap) {
  rhp::RingBuffer<int, 3> rb;
  EXPECT_TRUE(rb.push_back(1));
  EXPECT_TRUE(rb.push_back(2));
  rb.pop_front();
  EXPECT_TRUE(rb.push_back(3));
  EXPECT_TRUE(rb.push_back(4));
  ASSERT_EQ(rb.size(), 3u);
  EXPECT_EQ(rb[0], 2);
  EXPECT_EQ(rb[1], 3);
  EXPECT_EQ(rb[2], 4);
  EXPECT_EQ(rb.back(), 4);
}

TEST(RingBuffer, FullRefusesPush) {
  rhp::RingBuffer<int, 2> rb;
  EXPECT_TRUE(rb.push_back(1));
  EXPECT_TRUE(rb.push_back(2));
  EXPECT_FALSE(rb.push_back(3));
  EXPECT_EQ(rb.front(), 1);
  EXPECT_EQ(rb.size(), 2u);
}

TEST(RingBuffer, OverwriteDropsOldest) {
  rhp::RingBuffer<int, 2> rb;
  EXPECT_FALSE(rb.push_back_overwrite(1));
  EXPECT_FALSE(rb.push_back_overwrite(2));
  EXPECT_TRUE(rb.push_back_overwrite(3));
  EXPECT_EQ(rb.front(), 2);
  EXPECT_EQ(rb.back(), 3);
}

TEST(RingBufferDeathTest, PopEmptyAsserts) {
  rhp::RingBuffer<int, 2> rb;
  EXPECT_DEATH(rb.pop_front(), "pop_front on an empty buffer");
}

}  // namespace
