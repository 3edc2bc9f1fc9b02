#include "rhp/motion/bezier.h"

#include <algorithm>
#include <cmath>

namespace rhp::motion {
namespace {

float clamp01(float v, float fallback) {
  if (std::isnan(v)) return fallback;
  return std::clamp(v, 0.0f, 1.0f);
}

// One coordinate of the curve in power form: ((a t + b) t + c) t, the
// Bernstein form with end points 0 and 1 folded in (as WebKit's UnitBezier).
struct Cubic {
  double a, b, c;
  explicit Cubic(double p1, double p2) : a(0.0), b(0.0), c(3.0 * p1) {
    b = 3.0 * (p2 - p1) - c;
    a = 1.0 - c - b;
  }
  double at(double t) const { return ((a * t + b) * t + c) * t; }
  double slope(double t) const { return (3.0 * a * t + 2.0 * b) * t + c; }
};

}  // namespace

bool is_valid(const Bezier& b) {
  for (float v : {b.x1, b.y1, b.x2, b.y2}) {
    if (!(v >= 0.0f && v <= 1.0f)) return false;  // also refuses NaN
  }
  return true;
}

Bezier clamped(const Bezier& b) {
  return {clamp01(b.x1, 0.0f), clamp01(b.y1, 0.0f), clamp01(b.x2, 1.0f), clamp01(b.y2, 1.0f)};
}

float evaluate(const Bezier& b, float s) {
  if (!(s > 0.0f)) return 0.0f;  // NaN too
  if (s >= 1.0f) return 1.0f;
  if (b.is_linear()) return s;
  const Cubic x(b.x1, b.x2);
  const Cubic y(b.y1, b.y2);
  const double target = s;
  constexpr double kTolerance = 1e-9;
  double t = target;
  // Newton converges in a few steps where the slope is not flat; with x1 or x2
  // at 0 or 1 the slope can vanish at an end, and bisection takes over.
  for (int i = 0; i < 8; ++i) {
    const double err = x.at(t) - target;
    if (std::fabs(err) < kTolerance) return static_cast<float>(std::clamp(y.at(t), 0.0, 1.0));
    const double d = x.slope(t);
    if (std::fabs(d) < 1e-7) break;
    t -= err / d;
    if (t < 0.0 || t > 1.0) break;
  }
  // x(t) is monotone on [0,1] for a valid curve, so bisection always converges.
  double lo = 0.0;
  double hi = 1.0;
  t = target;
  for (int i = 0; i < 60; ++i) {
    const double v = x.at(t);
    if (std::fabs(v - target) < kTolerance) break;
    if (v < target) {
      lo = t;
    } else {
      hi = t;
    }
    t = 0.5 * (lo + hi);
  }
  return static_cast<float>(std::clamp(y.at(t), 0.0, 1.0));
}

Bezier shifted(const Bezier& b, std::span<const BezierOffset> offsets, std::span<const Fixed> mental) {
  Bezier r = b;
  const std::size_t n = std::min(offsets.size(), mental.size());
  for (std::size_t k = 0; k < n; ++k) {
    const auto v = static_cast<float>(mental[k].to_double());
    r.x1 += v * offsets[k].dx1;
    r.y1 += v * offsets[k].dy1;
    r.x2 += v * offsets[k].dx2;
    r.y2 += v * offsets[k].dy2;
  }
  return clamped(r);
}

}  // namespace rhp::motion
