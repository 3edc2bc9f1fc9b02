// Analytic two-bone IK: law of cosines on the root–end axis.
#include "rhp/acquire/two_bone_ik.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "rhp/core/assert.h"

namespace rhp::acquire {
namespace {

// Below this (metres) a distance or a perpendicular component counts as zero.
constexpr double kTiny = 1e-12;

// A unit vector perpendicular to unit `u`, built from the world axis least
// aligned with it: stable, and the same answer for the same u every frame.
glm::dvec3 any_perpendicular(glm::dvec3 u) {
  const glm::dvec3 a = std::abs(u.x) <= std::abs(u.y) && std::abs(u.x) <= std::abs(u.z) ? glm::dvec3(1, 0, 0)
                       : std::abs(u.y) <= std::abs(u.z)                                 ? glm::dvec3(0, 1, 0)
                                                                                        : glm::dvec3(0, 0, 1);
  return glm::normalize(a - glm::dot(a, u) * u);
}

}  // namespace

glm::dvec3 solve_middle_joint(glm::dvec3 root, glm::dvec3 end, double upper_len, double lower_len,
                              glm::dvec3 swivel_hint) {
  RHP_ASSERT(upper_len > 0.0 && lower_len > 0.0 && std::isfinite(upper_len) && std::isfinite(lower_len),
             "solve_middle_joint: bone lengths must be positive and finite");
  const glm::dvec3 to_end = end - root;
  const double d = glm::length(to_end);
  const double hint_len = glm::length(swivel_hint);
  const glm::dvec3 hint = hint_len > kTiny ? swivel_hint / hint_len : glm::dvec3(0.0, -1.0, 0.0);

  // The limb axis. With end == root there is none: fold the limb so that the
  // middle joint lies along the hint (u perpendicular to it, bend along it).
  glm::dvec3 u;
  if (d > kTiny) {
    u = to_end / d;
  } else {
    u = any_perpendicular(hint);
  }

  // Bend direction: the hint with its along-axis part removed.
  glm::dvec3 n = hint - glm::dot(hint, u) * u;
  const double n_len = glm::length(n);
  n = n_len > 1e-9 ? n / n_len : any_perpendicular(u);

  const double dc = std::clamp(d, std::abs(upper_len - lower_len), upper_len + lower_len);
  double along = 0.0;  // distance of the middle joint's foot along the axis
  if (dc > kTiny) {
    along = (upper_len * upper_len - lower_len * lower_len + dc * dc) / (2.0 * dc);
  }
  const double radius = std::sqrt(std::max(0.0, upper_len * upper_len - along * along));
  return root + u * along + n * radius;
}

}  // namespace rhp::acquire
