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
  // Age the remembered delays and forget those older than the history; keep
  // one sample per history_ms / kHistory so the array is never outgrown.
  std::size_t kept = 0;
  double lowest = delay_ms_, highest = delay_ms_;
  for (std::size_t i = 0; i < past_count_; ++i) {
    Past p = past_[i];
    p.age_ms += dt_ms;
    if (p.age_ms > config_.history_ms) continue;
    lowest = std::min(lowest, p.delay_ms);
    highest = std::max(highest, p.delay_ms);
    past_[kept++] = p;
  }
  past_count_ = kept;
  since_sample_ms_ += dt_ms;
  if (since_sample_ms_ >= config_.history_ms / static_cast<double>(kHistory) && past_count_ < kHistory) {
    past_[past_count_++] = Past{0.0, delay_ms_};
    since_sample_ms_ = 0;
  }

  const double max_step = config_.slew_ms_per_s * dt_ms / 1000.0;
  const double excess = worst_lateness_p95_ms - (delay_ms_ - lowest) - config_.max_voice_behind_ms;
  const double slack = (config_.max_voice_behind_ms - config_.release_below_ms) -
                       (worst_lateness_p95_ms + (highest - delay_ms_));
  if (excess > 0.0) {
    delay_ms_ += std::min(excess, max_step);
  } else if (slack > 0.0) {
    delay_ms_ -= std::min(slack, kReleaseSlewFraction * max_step);
  }
  delay_ms_ = std::clamp(delay_ms_, 0.0, config_.max_motion_delay_ms);
  return delay_ms_;
}

}  // namespace rhp::voice
