// rhp::voice — how far to hold back the avatars' motion so voice that arrives
// late can still be heard with it. Voice may trail its motion by up to
// max_voice_behind_ms on its own (the jitter buffer's delay); beyond that the
// site presents the avatars later instead, within max_motion_delay_ms.
#pragma once

#include <array>
#include <cstddef>

namespace rhp::voice {

struct AvSyncConfig {
  double max_voice_behind_ms = 30.0;
  double max_motion_delay_ms = 250.0;
  double slew_ms_per_s = 100.0;    // the delay changes at most this fast (10 %: a barely visible slow-motion)
  double release_below_ms = 10.0;  // hysteresis before giving delay back
  // How far back the lateness p95 reaches (the jitter buffer's window of 200
  // frames is 4 s of speech; silences stretch it). Samples in it were measured
  // under older delays; see update().
  double history_ms = 8000.0;
};

class MotionDelay {
 public:
  explicit MotionDelay(AvSyncConfig c = {});

  // `worst_lateness_p95_ms`: the max of every remote stream's lateness_p95
  // (measured against the presentation *with* the current delay); `dt_ms`
  // since the last update (negative or non-finite values count as 0). Returns
  // the delay (ms) to present the avatars behind the sim: it moves toward
  // current + (lateness - max_voice_behind) when that is positive, and back
  // toward 0 at a quarter of the slew when the lateness is under
  // max_voice_behind - release_below, never faster than the slew, within
  // [0, max_motion_delay].
  //
  // The p95 lags: its window holds arrivals measured under the delays of the
  // last few seconds, and feeding that stale lateness back each update would
  // integrate it into a large overshoot. So the lateness is first corrected
  // by the delay change since then, conservatively: for growing, as if every
  // sample was taken at the smallest delay of the last history_ms; for
  // shrinking, at the largest. It under-reacts rather than oscillates.
  double update(double worst_lateness_p95_ms, double dt_ms);
  double delay_ms() const { return delay_ms_; }

 private:
  static constexpr std::size_t kHistory = 256;  // delay samples over history_ms
  struct Past {
    double age_ms = 0;
    double delay_ms = 0;
  };

  AvSyncConfig config_;
  double delay_ms_ = 0;
  std::array<Past, kHistory> past_{};
  std::size_t past_count_ = 0;
  double since_sample_ms_ = 0;
};

}  // namespace rhp::voice
