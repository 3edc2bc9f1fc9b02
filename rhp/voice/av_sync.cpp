#include "rhp/voice/av_sync.h"

#include <algorithm>
#include <cmath>

namespace rhp::voice {

// Giving delay back is slower than taking it: the lateness p95 lags behind
// the delay just applied (its window holds older arrivals), and a delay that
// oscillates is more visible than one that is a little too long.
inline constexpr double kReleaseSlewFraction = 0.25;

MotionDelay::MotionDelay(AvSyncConfig c) : config_(c) {}

double MotionDelay::update(double worst_lateness_p95_ms, double dt_ms) {
  if (!std::isfinite(dt_ms) || dt_ms < 0.0) dt_ms = 0.0;
  if (!std::isfinite(worst_lateness_p95_ms)) return delay_ms_;
  const double max_step = config_.slew_ms_per_s * dt_ms / 1000.0;
  const double excess = worst_lateness_p95_ms - config_.max_voice_behind_ms;
  const double slack = (config_.max_voice_behind_ms - config_.release_below_ms) - worst_lateness_p95_ms;
  if (excess > 0.0) {
    delay_ms_ += std::min(excess, max_step);
  } else if (slack > 0.0) {
    delay_ms_ -= std::min(slack, kReleaseSlewFraction * max_step);
  }
  delay_ms_ = std::clamp(delay_ms_, 0.0, config_.max_motion_delay_ms);
  return delay_ms_;
}

}  // namespace rhp::voice
