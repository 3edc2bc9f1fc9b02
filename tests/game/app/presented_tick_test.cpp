#include "game/app/presented_tick.h"

#include <gtest/gtest.h>

#include "net/lockstep.h"

namespace rhp::app {
namespace {

TEST(PresentedTick, IsTheRanTickAtTheMomentItRan) { EXPECT_DOUBLE_EQ(presented_tick(12, 0, 0.0), 12.0); }

TEST(PresentedTick, AddsTheFractionOfTheLockstepTickSince) {
  // Half of net::kTickUs (33333 µs), not half of an exact 1/30 s.
  EXPECT_DOUBLE_EQ(presented_tick(12, net::kTickUs / 2, 0.0),
                   12.0 + static_cast<double>(net::kTickUs / 2) / static_cast<double>(net::kTickUs));
  // A whole lockstep tick later is exactly the next tick: with 1/30 s (33333.33 µs)
  // as the tick length this would be 12.99999.
  EXPECT_DOUBLE_EQ(presented_tick(12, net::kTickUs, 0.0), 13.0);
}

TEST(PresentedTick, HoldsAtOneTickWhenTheNextIsLate) {
  EXPECT_DOUBLE_EQ(presented_tick(12, 5 * net::kTickUs, 0.0), 13.0);
}

TEST(PresentedTick, IsHeldBackByTheMotionDelay) {
  EXPECT_DOUBLE_EQ(presented_tick(12, 0, 2.5), 9.5);
  EXPECT_DOUBLE_EQ(presented_tick(12, net::kTickUs, 2.5), 10.5);
}

TEST(PresentedTick, UsesTheTickLengthGiven) { EXPECT_DOUBLE_EQ(presented_tick(3, 500, 0.0, 1000), 3.5); }

TEST(PresentedTick, CountsTimeBeforeTheTickAsNone) { EXPECT_DOUBLE_EQ(presented_tick(7, -100, 0.0), 7.0); }

}  // namespace
}  // namespace rhp::app
