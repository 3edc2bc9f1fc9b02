// rhp::acquire — multi-view triangulation: where a joint is in the site frame,
// from its pixel in two or more calibrated cameras. Linear DLT over all views
// (not OpenCV's two-view triangulatePoints), plus a robust variant that drops a
// view whose 2-D detection is plainly wrong (a hand mistaken for a head).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat3x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <span>

namespace rhp::acquire {

// A camera rig has a handful of cameras; more views than this is a caller bug.
inline constexpr int kMaxTriangulationViews = 16;
// triangulate_robust's default: a view reprojecting further than this is an outlier.
inline constexpr double kDefaultOutlierThresholdPx = 4.0;

// Storage convention of `projection` (glm has no row-major 3x4): the three
// columns of the glm::dmat3x4 are the three ROWS of the 3x4 matrix P = K[R|t],
// so `glm::dvec4(world, 1.0) * projection` is P·X (homogeneous pixel).
// make_projection() builds one this way; K's last row must be (0, 0, 1), so the
// third homogeneous coordinate is the depth in front of the camera.
struct ViewObservation {
  glm::dmat3x4 projection{0.0};  // K[R|t] on undistorted (ideal pinhole) pixels
  glm::dvec2 pixel{0.0};         // undistorted pixel where the point is seen
  double weight = 1;             // detector confidence; <= 0 means "not seen", the view is ignored
};

struct Triangulated {
  glm::dvec3 point{0.0};           // world (site) frame, the rig's units (metres)
  double rms_reprojection_px = 0;  // over the views used, unweighted
  int views_used = 0;
};

// P = K[R|t] in the storage convention above; x_cam = rotation·x_world + translation
// (OpenCV convention: x right, y down, z forward).
glm::dmat3x4 make_projection(double fx, double fy, double cx, double cy, const glm::dmat3& rotation,
                             glm::dvec3 translation);

// P·(world, 1) divided through; nullopt when the point is not in front of the
// camera (depth <= 0).
std::optional<glm::dvec2> project_point(const glm::dmat3x4& projection, glm::dvec3 world);

// Linear DLT over every view with weight > 0. Each view gives two rows,
// x·P3 − P1 and y·P3 − P2; each row is scaled to unit length (row normalisation:
// it puts every view's equations on the same footing whatever its focal length
// and pixel coordinates, which is what Hartley's normalisation buys for a single
// point) and then multiplied by the view's weight. The 2N×4 system A is solved
// in double precision as the eigenvector of AᵀA's smallest eigenvalue (a 4×4
// symmetric Jacobi solve: the same least-squares answer as A's SVD, without
// allocation or OpenCV). nullopt for fewer than 2 usable views, a degenerate solution (w ≈ 0: a
// point at infinity, e.g. parallel rays), a point behind any used camera, or a
// used view with a non-finite weight, projection or pixel.
// Asserts observations.size() <= kMaxTriangulationViews.
std::optional<Triangulated> triangulate_dlt(std::span<const ViewObservation> observations);

// triangulate_dlt, then, while at least 3 views are in use and the worst view
// reprojects further than threshold_px, drops that view and solves again (so
// at least 2 views always remain). If the full set has no solution (a wild view
// put the point behind a camera), each single view is left out in turn and the
// best solution kept. `rms_reprojection_px` and `views_used` describe the kept views.
std::optional<Triangulated> triangulate_robust(std::span<const ViewObservation> observations,
                                               double threshold_px = kDefaultOutlierThresholdPx);

}  // namespace rhp::acquire
