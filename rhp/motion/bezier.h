// rhp::motion — the interpolation function f of a motion (paper 4.2.1): a
// CSS-like cubic Bezier from (0,0) to (1,1) whose control points (x1,y1),
// (x2,y2) lie in [0,1]², which makes f monotone with f(0)=0 and f(1)=1.
// Mental parameters move the control points: an excited avatar snaps, a tired one eases.
#pragma once

#include <span>

#include "rhp/core/fixed.h"

namespace rhp::motion {

struct Bezier {
  float x1 = 0.0f;
  float y1 = 0.0f;
  float x2 = 1.0f;
  float y2 = 1.0f;

  // The CSS named timing functions; authors may write these names in a motion model.
  static constexpr Bezier linear() { return {0.0f, 0.0f, 1.0f, 1.0f}; }
  static constexpr Bezier ease() { return {0.25f, 0.1f, 0.25f, 1.0f}; }
  static constexpr Bezier ease_in() { return {0.42f, 0.0f, 1.0f, 1.0f}; }
  static constexpr Bezier ease_out() { return {0.0f, 0.0f, 0.58f, 1.0f}; }
  static constexpr Bezier ease_in_out() { return {0.42f, 0.0f, 0.58f, 1.0f}; }

  // Control points on the diagonal make f the identity: evaluation skips the solve.
  constexpr bool is_linear() const { return x1 == y1 && x2 == y2; }
  friend constexpr bool operator==(const Bezier&, const Bezier&) = default;
};

// Every coordinate finite and in [0,1] (what keeps f monotone and inside [0,1]).
bool is_valid(const Bezier& b);
// The same curve with every coordinate clamped into [0,1]; a NaN coordinate
// takes the linear curve's value.
Bezier clamped(const Bezier& b);

// f(s): the curve's y where its x is s, for s in [0,1] (clamped outside, NaN
// gives 0). Exact at 0 and 1; monotone for a valid curve. Solves x(t)=s by
// Newton steps with a bisection fallback; no allocation, no trigonometry.
float evaluate(const Bezier& b, float s);

// How one mental parameter moves the control points: a parameter value v adds
// v * offset to each coordinate.
struct BezierOffset {
  float dx1 = 0.0f;
  float dy1 = 0.0f;
  float dx2 = 0.0f;
  float dy2 = 0.0f;
  friend constexpr bool operator==(const BezierOffset&, const BezierOffset&) = default;
};

// `b` moved by offsets[k] * mental[k] for every k both spans have, then
// clamped so the result is valid. Missing values count as 0.
Bezier shifted(const Bezier& b, std::span<const BezierOffset> offsets, std::span<const Fixed> mental);

}  // namespace rhp::motion
