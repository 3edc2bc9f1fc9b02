// The 1€ filter; the algorithm is the paper's, applied to a 3-vector.
#include "rhp/acquire/one_euro.h"

#include <cstdint>
#include <glm/geometric.hpp>
#include <numbers>

#include "rhp/core/assert.h"

namespace rhp::acquire {
namespace {

// Smoothing factor of a first-order low-pass with cutoff fc over a step dt (s).
double alpha(double cutoff_hz, double dt_s) {
  const double tau = 1.0 / (2.0 * std::numbers::pi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt_s);
}

}  // namespace

OneEuroFilter::OneEuroFilter(Params params) : params_(params) {
  RHP_ASSERT(params_.min_cutoff_hz > 0.0 && params_.d_cutoff_hz > 0.0 && params_.beta >= 0.0,
             "OneEuroFilter: cutoffs must be > 0 and beta >= 0");
}

glm::dvec3 OneEuroFilter::filter(glm::dvec3 x, std::int64_t t_us) {
  if (!started_) {
    started_ = true;
    last_t_us_ = t_us;
    x_hat_ = x;
    dx_hat_ = glm::dvec3(0.0);
    return x_hat_;
  }
  if (t_us <= last_t_us_) return x_hat_;
  // The difference in unsigned arithmetic: t_us > last_t_us_ here, and the true
  // gap always fits in 64 unsigned bits, while a signed subtraction of far-apart
  // timestamps (a clock jump) could overflow.
  const double dt =
      static_cast<double>(static_cast<std::uint64_t>(t_us) - static_cast<std::uint64_t>(last_t_us_)) * 1e-6;
  last_t_us_ = t_us;

  const glm::dvec3 dx = (x - x_hat_) / dt;
  // Written as prev + a·(new − prev) rather than glm::mix's (1 − a)·prev + a·new:
  // a constant input then gives exactly that constant back, not a rounding of it.
  dx_hat_ += alpha(params_.d_cutoff_hz, dt) * (dx - dx_hat_);
  const double cutoff = params_.min_cutoff_hz + params_.beta * glm::length(dx_hat_);
  x_hat_ += alpha(cutoff, dt) * (x - x_hat_);
  return x_hat_;
}

void OneEuroFilter::reset() {
  started_ = false;
  x_hat_ = glm::dvec3(0.0);
  dx_hat_ = glm::dvec3(0.0);
}

}  // namespace rhp::acquire
