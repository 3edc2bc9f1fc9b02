#include "game/app/presented_tick.h"

#include <algorithm>

#include "rhp/core/assert.h"

namespace rhp::app {

double presented_tick(std::int32_t ran_tick, std::int64_t since_tick_us, double motion_delay_ticks,
                      std::int64_t tick_us) {
  RHP_ASSERT(tick_us > 0, "presented_tick: the tick length must be positive");
  const double since =
      static_cast<double>(std::max<std::int64_t>(since_tick_us, 0)) / static_cast<double>(tick_us);
  return static_cast<double>(ran_tick) + std::min(since, 1.0) - motion_delay_ticks;
}

}  // namespace rhp::app
