#include "rhp/motion/quaternion_interp.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace rhp::motion {

Segment make_segment(const glm::quat& q1, const glm::quat& q2) {
  glm::quat diff = q2 * glm::conjugate(q1);
  if (diff.w < 0.0f) diff = -diff;  // the short way: θ_diff <= π
  const glm::vec3 v(diff.x, diff.y, diff.z);
  const float len = glm::length(v);
  Segment seg;
  seg.start = q1;
  if (len < 1e-9f) return seg;  // same rotation: zero angle, any axis
  seg.axis = v / len;
  seg.half_angle = std::atan2(len, diff.w);
  return seg;
}

glm::quat blend(const glm::quat& from, const glm::quat& to, float t) {
  t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
  if (t == 0.0f) return from;
  float x = glm::dot(from, to);
  glm::quat target = to;
  if (x < 0.0f) {  // the short way
    x = -x;
    target = -to;
  }
  if (t == 1.0f) return target;
  // sin(tθ)/sin(θ) as a series in (cos θ − 1) (Eberly 2011), eight terms; the
  // last is scaled by 1 + µ so the truncation error is spread over [0, π/2].
  constexpr float kOnePlusMu = 1.85298109f;
  constexpr float kU[8] = {1.0f / (1 * 3),  1.0f / (2 * 5),  1.0f / (3 * 7),  1.0f / (4 * 9),
                           1.0f / (5 * 11), 1.0f / (6 * 13), 1.0f / (7 * 15), kOnePlusMu / (8 * 17)};
  constexpr float kV[8] = {1.0f / 3,  2.0f / 5,  3.0f / 7,  4.0f / 9,
                           5.0f / 11, 6.0f / 13, 7.0f / 15, kOnePlusMu * 8.0f / 17.0f};
  const float xm1 = x - 1.0f;
  const float d = 1.0f - t;
  const float t2 = t * t;
  const float d2 = d * d;
  float ct = 1.0f;
  float cd = 1.0f;
  for (int i = 7; i >= 0; --i) {
    ct = 1.0f + (kU[i] * t2 - kV[i]) * xm1 * ct;
    cd = 1.0f + (kU[i] * d2 - kV[i]) * xm1 * cd;
  }
  ct *= t;
  cd *= d;
  const glm::quat r(cd * from.w + ct * target.w, cd * from.x + ct * target.x, cd * from.y + ct * target.y,
                    cd * from.z + ct * target.z);
  return glm::normalize(r);
}

float angle_between(const glm::quat& a, const glm::quat& b) {
  const glm::quat diff = b * glm::conjugate(a);
  const float len = glm::length(glm::vec3(diff.x, diff.y, diff.z));
  return 2.0f * std::atan2(len, std::fabs(diff.w));
}

glm::quat from_axis_angle(const glm::vec3& axis, float radians) {
  const glm::vec3 n = glm::normalize(axis);
  const float s = std::sin(0.5f * radians);
  return {std::cos(0.5f * radians), n.x * s, n.y * s, n.z * s};
}

glm::quat from_euler_degrees(const glm::vec3& degrees) {
  constexpr float kRad = 3.14159265358979f / 180.0f;
  const glm::quat qx = from_axis_angle({1.0f, 0.0f, 0.0f}, degrees.x * kRad);
  const glm::quat qy = from_axis_angle({0.0f, 1.0f, 0.0f}, degrees.y * kRad);
  const glm::quat qz = from_axis_angle({0.0f, 0.0f, 1.0f}, degrees.z * kRad);
  return qz * qy * qx;
}

}  // namespace rhp::motion
