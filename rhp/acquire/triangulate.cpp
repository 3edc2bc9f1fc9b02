// Multi-view DLT triangulation; see triangulate.h for the conventions.
#include "rhp/acquire/triangulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "rhp/core/assert.h"
#include "rhp/core/log.h"

namespace rhp::acquire {
namespace {

// A used camera must see the point at least this far in front of it (metres):
// a point on or behind the image plane is a wrong association, not a joint.
constexpr double kMinDepth = 1e-6;
// The solution is a unit 4-vector (X, Y, Z, W); |W| below this means the point
// is some 1e8 units away — parallel rays, i.e. a point at infinity.
constexpr double kMinHomogeneousW = 1e-8;
// Second-smallest over largest singular value below this: the null space is two
// dimensional (all views share one centre, or one view is repeated) and the
// point slides along a ray, so there is no answer to give.
constexpr double kMinSingularRatio = 1e-12;

glm::dvec4 row(const glm::dmat3x4& p, int r) { return p[r]; }

struct Solution {
  Triangulated result;
  std::array<double, kMaxTriangulationViews> error_px{};  // per observation index, -1 when unused
};

std::optional<Solution> solve(std::span<const ViewObservation> obs,
                              const std::array<bool, kMaxTriangulationViews>& use) {
  // Caller-owned storage for the 2N×4 system: at most 32 rows, on the stack.
  std::array<double, 2 * kMaxTriangulationViews * 4> a_storage{};
  int rows = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!use[i] || !(obs[i].weight > 0.0)) continue;
    if (!std::isfinite(obs[i].weight)) return std::nullopt;
    const glm::dmat3x4& p = obs[i].projection;
    const glm::dvec4 eq[2] = {obs[i].pixel.x * row(p, 2) - row(p, 0), obs[i].pixel.y * row(p, 2) - row(p, 1)};
    for (const glm::dvec4& e : eq) {
      const double len = glm::length(e);
      if (!(len > 0.0) || !std::isfinite(len)) return std::nullopt;  // a zero or non-finite projection
      const glm::dvec4 n = e * (obs[i].weight / len);
      if (!std::isfinite(glm::length(n))) return std::nullopt;
      for (int c = 0; c < 4; ++c) a_storage[static_cast<std::size_t>(rows * 4 + c)] = n[c];
      ++rows;
    }
  }
  const int views = rows / 2;
  if (views < 2) return std::nullopt;

  glm::dvec4 x{0.0};
  try {
    cv::Mat a(rows, 4, CV_64F, a_storage.data());
    cv::Mat w, u, vt;
    cv::SVD::compute(a, w, u, vt);
    const double s0 = w.at<double>(0), s2 = w.at<double>(2);
    if (!(s0 > 0.0) || s2 / s0 < kMinSingularRatio) return std::nullopt;
    for (int c = 0; c < 4; ++c) x[c] = vt.at<double>(3, c);
  } catch (const cv::Exception& e) {
    log_warn("acquire", std::string("triangulate: OpenCV SVD failed: ") + e.what());
    return std::nullopt;
  }
  if (!(std::abs(x.w) >= kMinHomogeneousW)) return std::nullopt;
  const glm::dvec3 point = glm::dvec3(x) / x.w;

  Solution s;
  s.error_px.fill(-1.0);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!use[i] || !(obs[i].weight > 0.0)) continue;
    const glm::dvec4 xh(point, 1.0);
    const double depth = glm::dot(xh, row(obs[i].projection, 2));
    if (!(depth > kMinDepth)) return std::nullopt;
    const glm::dvec2 proj(glm::dot(xh, row(obs[i].projection, 0)) / depth,
                          glm::dot(xh, row(obs[i].projection, 1)) / depth);
    const double err = glm::length(proj - obs[i].pixel);
    s.error_px[i] = err;
    sum_sq += err * err;
  }
  s.result.point = point;
  s.result.views_used = views;
  s.result.rms_reprojection_px = std::sqrt(sum_sq / views);
  return s;
}

int count_used(std::span<const ViewObservation> obs, const std::array<bool, kMaxTriangulationViews>& use) {
  int n = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) n += (use[i] && obs[i].weight > 0.0) ? 1 : 0;
  return n;
}

}  // namespace

glm::dmat3x4 make_projection(double fx, double fy, double cx, double cy, const glm::dmat3& rotation,
                             glm::dvec3 translation) {
  // [R|t] row r = (R(r,0), R(r,1), R(r,2), t_r); glm indexes rotation[column][row].
  glm::dvec4 rt[3];
  for (int r = 0; r < 3; ++r)
    rt[r] = glm::dvec4(rotation[0][r], rotation[1][r], rotation[2][r], translation[r]);
  glm::dmat3x4 p;
  p[0] = fx * rt[0] + cx * rt[2];
  p[1] = fy * rt[1] + cy * rt[2];
  p[2] = rt[2];
  return p;
}

std::optional<glm::dvec2> project_point(const glm::dmat3x4& projection, glm::dvec3 world) {
  const glm::dvec3 h = glm::dvec4(world, 1.0) * projection;
  if (!(h.z > 0.0)) return std::nullopt;
  return glm::dvec2(h.x / h.z, h.y / h.z);
}

std::optional<Triangulated> triangulate_dlt(std::span<const ViewObservation> observations) {
  RHP_ASSERT(observations.size() <= static_cast<std::size_t>(kMaxTriangulationViews),
             "triangulate_dlt: more views than kMaxTriangulationViews");
  std::array<bool, kMaxTriangulationViews> use{};
  use.fill(true);
  auto s = solve(observations, use);
  if (!s) return std::nullopt;
  return s->result;
}

std::optional<Triangulated> triangulate_robust(std::span<const ViewObservation> observations,
                                               double threshold_px) {
  RHP_ASSERT(observations.size() <= static_cast<std::size_t>(kMaxTriangulationViews),
             "triangulate_robust: more views than kMaxTriangulationViews");
  std::array<bool, kMaxTriangulationViews> use{};
  use.fill(true);
  std::optional<Solution> s = solve(observations, use);

  // No solution with every view: one wild view may have pulled the point behind
  // a camera. Try leaving each view out once and keep the best fit.
  if (!s && count_used(observations, use) >= 3) {
    std::size_t best_drop = 0;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (!(observations[i].weight > 0.0)) continue;
      std::array<bool, kMaxTriangulationViews> trial = use;
      trial[i] = false;
      auto t = solve(observations, trial);
      if (t && (!s || t->result.rms_reprojection_px < s->result.rms_reprojection_px)) {
        s = t;
        best_drop = i;
      }
    }
    if (s) use[best_drop] = false;
  }
  if (!s) return std::nullopt;

  while (s->result.views_used >= 3) {
    std::size_t worst = 0;
    double worst_err = -1.0;
    for (std::size_t i = 0; i < observations.size(); ++i) {
      if (s->error_px[i] > worst_err) {
        worst_err = s->error_px[i];
        worst = i;
      }
    }
    if (!(worst_err > threshold_px)) break;
    use[worst] = false;
    auto t = solve(observations, use);
    if (!t) break;  // keep the last good solution rather than none
    s = t;
  }
  return s->result;
}

}  // namespace rhp::acquire
