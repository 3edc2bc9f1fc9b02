// Fuzz target for rhp::acquire's geometry (triangulate.h, two_bone_ik.h,
// one_euro.h). The bytes are read as doubles and integers: projections, pixels
// and weights for up to kMaxTriangulationViews views, limb points and lengths,
// and a stream of timestamped samples. Nothing may crash, and every answer
// given must be finite and respect the documented bounds; a violation aborts.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <glm/geometric.hpp>
#include <span>
#include <vector>

#include "rhp/acquire/one_euro.h"
#include "rhp/acquire/triangulate.h"
#include "rhp/acquire/two_bone_ik.h"

namespace {

[[noreturn]] void violation(const char* what) {
  std::fprintf(stderr, "acquire_geometry_fuzz: %s\n", what);
  std::abort();
}

// Reads the input front to back; past the end it gives zeros.
struct Reader {
  std::span<const std::uint8_t> bytes;
  std::size_t at = 0;
  template <typename T>
  T next() {
    T v{};
    if (at + sizeof(T) <= bytes.size()) std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // A finite double in [-limit, limit] (NaN and infinities become 0).
  double bounded(double limit) {
    const double v = next<double>();
    return std::isfinite(v) ? std::clamp(v, -limit, limit) : 0.0;
  }
};

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_triangulation(Reader& r) {
  const int n = r.next<std::uint8_t>() % (rhp::acquire::kMaxTriangulationViews + 1);
  std::vector<rhp::acquire::ViewObservation> obs(static_cast<std::size_t>(n));
  for (auto& o : obs) {
    // Raw doubles, NaN and infinities included: a corrupt calibration is possible.
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 4; ++k) o.projection[c][k] = r.next<double>();
    o.pixel = {r.next<double>(), r.next<double>()};
    o.weight = r.next<double>();
  }
  int usable = 0;
  for (const auto& o : obs) usable += o.weight > 0.0 ? 1 : 0;
  for (const bool robust : {false, true}) {
    const auto t = robust ? rhp::acquire::triangulate_robust(obs) : rhp::acquire::triangulate_dlt(obs);
    if (!t) continue;
    if (!finite(t->point)) violation("triangulation gave a non-finite point");
    if (!(t->rms_reprojection_px >= 0.0) || std::isnan(t->rms_reprojection_px))
      violation("triangulation gave a bad reprojection error");
    if (t->views_used < 2 || t->views_used > usable)
      violation("triangulation used an impossible number of views");
  }
}

void check_ik(Reader& r) {
  const glm::dvec3 root(r.bounded(100), r.bounded(100), r.bounded(100));
  const glm::dvec3 end(r.bounded(100), r.bounded(100), r.bounded(100));
  const glm::dvec3 hint(r.bounded(100), r.bounded(100), r.bounded(100));
  const double upper = 1e-3 + std::abs(r.bounded(10));
  const double lower = 1e-3 + std::abs(r.bounded(10));
  const glm::dvec3 mid = rhp::acquire::solve_middle_joint(root, end, upper, lower, hint);
  if (!finite(mid)) violation("IK gave a non-finite joint");
  const double scale = 1.0 + glm::length(root) + upper;
  if (std::abs(glm::length(mid - root) - upper) > 1e-9 * scale)
    violation("IK changed the upper bone's length");
}

void check_one_euro(Reader& r) {
  rhp::acquire::OneEuroFilter::Params p;
  p.min_cutoff_hz = 1e-3 + std::abs(r.bounded(100));
  p.beta = std::abs(r.bounded(100));
  p.d_cutoff_hz = 1e-3 + std::abs(r.bounded(100));
  rhp::acquire::OneEuroFilter f(p);
  const int samples = r.next<std::uint8_t>();
  for (int i = 0; i < samples; ++i) {
    const glm::dvec3 x(r.bounded(1e3), r.bounded(1e3), r.bounded(1e3));
    const auto t = r.next<std::int64_t>();
    if (!finite(f.filter(x, t))) violation("1€ filter gave a non-finite output");
    if (r.next<std::uint8_t>() == 0xff) f.reset();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader r{std::span<const std::uint8_t>(data, size)};
  check_triangulation(r);
  check_ik(r);
  check_one_euro(r);
  return 0;
}
