// rhp::motion — quaternion interpolation as in the paper's eqs (1)–(7): the
// difference of two keys as an axis and an angle taken the short way, and the
// posture at a fraction of that rotation. Everything a frame needs is made once
// per segment (make_segment), so a frame costs a polynomial sine and cosine and
// one quaternion product per bone: no acos, no atan.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace rhp::motion {

// One interpolation segment from key Q1 toward key Q2.
struct Segment {
  glm::quat start{1.0f, 0.0f, 0.0f, 0.0f};  // Q1
  glm::vec3 axis{1.0f, 0.0f, 0.0f};         // unit axis of Q_diff = Q2·conj(Q1)
  float half_angle = 0.0f;                  // θ_diff / 2, in [0, π/2] (the short way)
};

// Eqs (2)–(5), then (1) read backwards: the axis and angle of Q2·conj(Q1),
// flipped when its w < 0 so the segment takes the short way. Both inputs unit.
// Uses atan2: call it when a motion is built or starts, never per frame.
Segment make_segment(const glm::quat& q1, const glm::quat& q2);

namespace detail {
// sin and cos of a in [0, π/2] by Taylor polynomials of degree 11 and 12
// (error below 1e-7 there); sin(0) = 0 and cos(0) = 1 exactly, so a key
// comes back bit-exact at its own frame.
inline void sin_cos_quarter(float a, float& s, float& c) {
  const float a2 = a * a;
  s = a * (1.0f + a2 * (-1.0f / 6.0f +
                        a2 * (1.0f / 120.0f + a2 * (-1.0f / 5040.0f +
                                                    a2 * (1.0f / 362880.0f + a2 * (-1.0f / 39916800.0f))))));
  c = 1.0f +
      a2 * (-0.5f + a2 * (1.0f / 24.0f + a2 * (-1.0f / 720.0f +
                                               a2 * (1.0f / 40320.0f + a2 * (-1.0f / 3628800.0f +
                                                                             a2 * (1.0f / 479001600.0f))))));
}
}  // namespace detail

// Eqs (6)–(7): Q(t) = (axis·sin(θ_diff·t/2), cos(θ_diff·t/2)) · Q1 with t the
// interpolation function's value in [0,1] (clamped). t = 0 gives Q1 exactly.
inline glm::quat rotate_along(const Segment& seg, float t) {
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  float s = 0.0f;
  float c = 1.0f;
  detail::sin_cos_quarter(seg.half_angle * t, s, c);
  const glm::quat step(c, seg.axis.x * s, seg.axis.y * s, seg.axis.z * s);
  return step * seg.start;
}

// Fusion (paper 4.2.3): the posture a fraction t of the way from `from` to
// `to`, the short way. Mathematically eq (6) applied to Q_diff = to·conj(from);
// evaluated with Eberly's trig-free slerp polynomial (2011; weight error
// below 2e-5 rad, result renormalised), because it runs per bone per frame.
glm::quat blend(const glm::quat& from, const glm::quat& to, float t);

// The angle of the rotation that takes `a` to `b`, in [0, π] radians (either
// sign of either quaternion). For tests, validation and diagnostics.
float angle_between(const glm::quat& a, const glm::quat& b);

// Eq (1): the unit quaternion of a rotation by `radians` about `axis` (any
// non-zero length).
glm::quat from_axis_angle(const glm::vec3& axis, float radians);
// A rotation about X, then Y, then Z, all about the parent's fixed axes
// (q = qZ·qY·qX, the order of glm::quat(vec3)), angles in degrees.
glm::quat from_euler_degrees(const glm::vec3& degrees);

}  // namespace rhp::motion
