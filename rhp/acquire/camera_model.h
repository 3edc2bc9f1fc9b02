// rhp::acquire — a calibrated pinhole camera (OpenCV's model: K, five distortion
// terms, world → camera extrinsics) and the rig file that holds several of them.
// Callers use glm only; OpenCV stays inside the .cpp files.
#pragma once

#include <array>
#include <glm/mat3x3.hpp>
#include <glm/mat3x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"

namespace rhp::acquire {

// A rig file naming more cameras than this is refused: the capture loop sizes
// its per-camera buffers by it.
inline constexpr std::size_t kMaxCameras = 8;
// A rig file of 8 cameras is ~8 KiB; anything far larger is not one.
inline constexpr std::size_t kMaxRigFileBytes = 1 << 20;

// OpenCV conventions throughout, so numbers move to and from cv:: calls as they
// are: pixel centres at integer coordinates (the top-left pixel's centre is
// (0, 0)), camera frame x right, y down, z forward (out of the lens).
struct CameraModel {
  std::string name;
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  std::array<double, 5> distortion{};  // k1 k2 p1 p2 k3, OpenCV's order
  // World → camera: x_cam = rotation · x_world + translation. The world is the
  // rig's shared origin (the site frame: metres, +Y up).
  glm::dmat3 rotation{1.0};
  glm::dvec3 translation{0.0};
  // RMS reprojection error (pixels) of the fit that last set this model: the
  // intrinsic calibration, or the board pose of locate_camera(). 0: unknown.
  double reprojection_error_px = 0;
};

// The distorted pixel where `world` lands, or nullopt when it is not in front of
// the camera (z_cam <= 1e-9 m). Points off the image still get coordinates.
std::optional<glm::dvec2> project(const CameraModel& camera, glm::dvec3 world);

// Where the camera's centre of projection is in the world: −Rᵀt.
glm::dvec3 camera_centre(const CameraModel& camera);

// P = K[R|t] for DLT triangulation on undistorted pixels. glm has no row-major
// 3x4, so the three columns of the returned dmat3x4 are the three ROWS of P:
// `glm::dvec4(world, 1.0) * P` is the homogeneous pixel (the convention of
// triangulate.h's ViewObservation).
glm::dmat3x4 projection_matrix(const CameraModel& camera);

// The ideal pinhole pixel (same K, no distortion) of a distorted image pixel,
// via cv::undistortPoints with P = K. With zero distortion it returns `pixel`.
glm::dvec2 undistort_pixel(const CameraModel& camera, glm::dvec2 pixel);

// The pinhole camera equal to game::render::Camera's look-at camera with
// glm::lookAt(eye, target, up) and glm::perspective(fov_y, width / height):
// square pixels, fx = fy = (height / 2) / tan(fov_y / 2), cx = width / 2 − 0.5,
// cy = height / 2 − 0.5 (to_pixels() puts pixel centres at +0.5, OpenCV at 0),
// R_cv = diag(1, −1, −1) · R_gl (GL looks down −Z with y up), no distortion.
CameraModel camera_from_look_at(std::string name, int width, int height, double fov_y_degrees, glm::dvec3 eye,
                                glm::dvec3 target, glm::dvec3 up);

// The rig file, OpenCV FileStorage YAML:
//   cameras:
//     - name: "front"
//       image_width: 640
//       image_height: 480
//       camera_matrix: !!opencv-matrix 3x3 (rows: fx 0 cx / 0 fy cy / 0 0 1)
//       distortion_coefficients: !!opencv-matrix 1x5 or 5x1 (k1 k2 p1 p2 k3; 4 also accepted)
//       rotation: !!opencv-matrix 3x3 world → camera, or 3x1 / 1x3 Rodrigues vector
//       translation: !!opencv-matrix 3x1 or 1x3, metres
//       reprojection_error: 0.21
// save_cameras writes 3x3 rotations, doubles at full precision (a round trip is
// exact). Errors name the file and the camera index / key.
Status save_cameras(const std::string& path, std::span<const CameraModel> cameras);

// Refuses: an unreadable or non-YAML file, no `cameras` sequence, more than
// kMaxCameras, a missing key, a matrix of the wrong size, a non-positive focal
// length or image size, a rotation that is not one (orthonormal to 1e-6, det +1).
Expected<std::vector<CameraModel>> load_cameras(const std::string& path);

// load_cameras on the file's text already in memory; `path` names it in errors.
Expected<std::vector<CameraModel>> parse_cameras(std::string_view text, const std::string& path);

}  // namespace rhp::acquire
