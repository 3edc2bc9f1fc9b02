// Multi-view DLT triangulation; see triangulate.h for the conventions.
#include "rhp/acquire/triangulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec4.hpp>

#include "rhp/core/assert.h"

namespace rhp::acquire {
namespace {

// A used camera must see the point at least this far in front of it (metres):
// a point on or behind the image plane is a wrong association, not a joint.
constexpr double kMinDepth = 1e-6;
// The solution is a unit 4-vector (X, Y, Z, W); |W| below this means the point
// is some 1e8 units away — parallel rays, i.e. a point at infinity.
constexpr double kMinHomogeneousW = 1e-8;
// Second-smallest over largest eigenvalue of AᵀA below this (a singular-value
// ratio of 1e-6, as AᵀA squares them; rounding leaves a true zero near 1e-16):
// the null space is two dimensional (all views share one centre, or one view is
// repeated) and the point slides along a ray, so there is no answer to give.
constexpr double kMinEigenRatio = 1e-12;
// Cyclic Jacobi converges quadratically; a 4×4 needs 5–6 sweeps, this is a cap.
constexpr int kMaxJacobiSweeps = 32;

using Sym4 = std::array<std::array<double, 4>, 4>;

// Eigen-decomposition of a symmetric 4×4 by cyclic Jacobi rotations: `a` ends
// diagonal (its eigenvalues), column j of `v` is the eigenvector of a[j][j].
// Chosen over an SVD of the 2N×4 system because it is exact enough here (the
// tests recover points to 1e-9 m), needs no allocation per call, and cannot throw.
void jacobi_eigen(Sym4& a, Sym4& v) {
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) v[i][j] = i == j ? 1.0 : 0.0;
  for (int sweep = 0; sweep < kMaxJacobiSweeps; ++sweep) {
    double off = 0.0, diag = 0.0;
    for (int p = 0; p < 4; ++p) {
      diag += a[p][p] * a[p][p];
      for (int q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
    }
    if (off <= 1e-36 * diag || off == 0.0) return;
    for (int p = 0; p < 3; ++p) {
      for (int q = p + 1; q < 4; ++q) {
        if (a[p][q] == 0.0) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 4; ++k) {  // a ← a·J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 4; ++k) {  // a ← Jᵀ·a
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 4; ++k) {  // v ← v·J
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
}

glm::dvec4 row(const glm::dmat3x4& p, int r) { return p[r]; }

struct Solution {
  Triangulated result;
  std::array<double, kMaxTriangulationViews> error_px{};  // per observation index, -1 when unused
};

std::optional<Solution> solve(std::span<const ViewObservation> obs,
                              const std::array<bool, kMaxTriangulationViews>& use) {
  // The normal matrix AᵀA of the 2N×4 system, accumulated row by row: the
  // system itself is never stored, and AᵀA has the same null vector.
  Sym4 ata{};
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
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) ata[r][c] += n[r] * n[c];
      ++rows;
    }
  }
  const int views = rows / 2;
  if (views < 2) return std::nullopt;
  for (const auto& r : ata)
    for (double e : r)
      if (!std::isfinite(e)) return std::nullopt;  // overflow from huge weights

  Sym4 vecs{};
  jacobi_eigen(ata, vecs);
  std::array<int, 4> order = {0, 1, 2, 3};  // eigenvalues ascending
  std::sort(order.begin(), order.end(), [&](int l, int r) { return ata[l][l] < ata[r][r]; });
  const double largest = ata[order[3]][order[3]], second_smallest = ata[order[1]][order[1]];
  if (!(largest > 0.0) || !(second_smallest / largest >= kMinEigenRatio)) return std::nullopt;
  const glm::dvec4 x(vecs[0][order[0]], vecs[1][order[0]], vecs[2][order[0]], vecs[3][order[0]]);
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
