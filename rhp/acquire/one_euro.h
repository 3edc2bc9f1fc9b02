// rhp::acquire — the 1€ filter (Casiez, Roussel & Vogel, CHI 2012) for joint
// positions: a low-pass whose cutoff rises with speed, so a still hand does not
// jitter and a fast one does not lag. Timestamped: camera frames do not arrive
// at a fixed rate.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

namespace rhp::acquire {

class OneEuroFilter {
 public:
  struct Params {
    double min_cutoff_hz = 1.0;  // cutoff at rest: lower = less jitter, more lag when slow
    double beta = 0.007;         // cutoff gain per unit of speed (per m/s here): higher = less lag when fast
    double d_cutoff_hz = 1.0;    // cutoff of the speed estimate itself
  };

  OneEuroFilter() = default;
  explicit OneEuroFilter(Params params);

  // Filters sample `x` taken at `t_us` (microseconds, any epoch). The first
  // sample after construction or reset() passes through unchanged. A timestamp
  // not after the previous one (a duplicate or a reordered frame) changes
  // nothing and returns the previous output. The speed that drives the cutoff is
  // the length of the 3-D velocity, not a per-axis speed, so all three axes are
  // smoothed alike and a moving point is not pulled off its path.
  glm::dvec3 filter(glm::dvec3 x, std::int64_t t_us);

  // Forgets the history; the next sample passes through (after a tracking loss).
  void reset();

  const Params& params() const { return params_; }

 private:
  Params params_{};
  bool started_ = false;
  std::int64_t last_t_us_ = 0;
  glm::dvec3 x_hat_{0.0};   // last output
  glm::dvec3 dx_hat_{0.0};  // last filtered velocity (units per second)
};

}  // namespace rhp::acquire
