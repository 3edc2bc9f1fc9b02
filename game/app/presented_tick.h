// game::app — which tick the avatars are shown at between two lockstep ticks.
// The window's picture and the site's voice both ask this one function, so
// words and gestures are placed on the same clock.
#pragma once

#include <cstdint>

#include "net/lockstep.h"

namespace rhp::app {

// The last tick run plus the fraction of a tick since it ran (at most one
// whole tick: a late tick holds the picture rather than running ahead), held
// back by motion_delay_ticks. since_tick_us below zero counts as zero;
// tick_us must be positive (the lockstep's is net::kTickUs).
double presented_tick(std::int32_t ran_tick, std::int64_t since_tick_us, double motion_delay_ticks,
                      std::int64_t tick_us = net::kTickUs);

}  // namespace rhp::app
