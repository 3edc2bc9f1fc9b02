// `rhp calibrate`: calibrates one camera of the rig from views of a printed
// board and writes the rig file. With --synthetic N it renders N views of a
// known virtual camera instead (a demo, and a check of the whole pipeline:
// the recovered camera is printed beside the truth).
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include "game/app/commands.h"
#include "rhp/acquire/calibration.h"
#include "rhp/acquire/camera_model.h"

namespace rhp::app {

namespace {

namespace acq = rhp::acquire;

// The world pose of the board in --world-pose-image: lying face up on the floor
// with its first inner corner at the world origin, its x side along world +X
// and its y side along world +Z. The board frame's z (into the face) is then
// world −Y, so board → world has columns (+X, +Z, −Y).
glm::dmat4 floor_board_to_world() {
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(1, 0, 0, 0);
  m[1] = glm::dvec4(0, 0, 1, 0);
  m[2] = glm::dvec4(0, -1, 0, 0);
  return m;
}

Expected<acq::BoardSpec> board_spec(const CalibrateOptions& o) {
  acq::BoardSpec b;
  if (o.board == "chessboard")
    b.kind = acq::BoardSpec::Kind::chessboard;
  else if (o.board == "charuco")
    b.kind = acq::BoardSpec::Kind::charuco;
  else
    return fail("--board " + o.board + ": want chessboard or charuco");
  int x = 0, y = 0;
  char sep = 0;
  if (std::sscanf(o.squares.c_str(), "%d%c%d", &x, &sep, &y) != 3 || (sep != 'x' && sep != 'X'))
    return fail("--squares " + o.squares + ": want WxH, e.g. 9x6");
  b.squares_x = x;
  b.squares_y = y;
  b.square_m = o.square_mm / 1000.0;
  b.marker_m = o.marker_mm / 1000.0;
  b.dictionary = o.dictionary;
  return b;
}

bool is_image_name(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff";
}

// The image files named by a directory or a glob pattern, sorted, at most
// kMaxViews of them.
Expected<std::vector<std::string>> image_files(const std::string& where) {
  std::vector<std::string> files;
  std::error_code ec;
  if (std::filesystem::is_directory(where, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(where, ec))
      if (e.is_regular_file(ec) && is_image_name(e.path())) files.push_back(e.path().string());
    if (ec) return fail("--images " + where + ": " + ec.message());
  } else {
    glob_t g{};
    if (::glob(where.c_str(), 0, nullptr, &g) == 0)
      for (std::size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
    ::globfree(&g);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return fail("--images " + where + ": no image files there");
  if (files.size() > acq::kMaxViews)
    return fail("--images " + where + ": " + std::to_string(files.size()) + " images, at most " +
                std::to_string(acq::kMaxViews));
  return files;
}

void print_result(const acq::CalibrationResult& r, const std::vector<acq::BoardView>& views) {
  for (std::size_t i = 0; i < views.size(); ++i)
    std::printf("view %2zu  %-40s %3zu corners  rms %.3f px\n", i, views[i].source.c_str(),
                views[i].image_points.size(), r.per_view_px[i]);
  const acq::CameraModel& c = r.camera;
  std::printf("intrinsics: fx %.3f fy %.3f cx %.3f cy %.3f  k1 %.5f k2 %.5f p1 %.5f p2 %.5f k3 %.5f\n", c.fx,
              c.fy, c.cx, c.cy, c.distortion[0], c.distortion[1], c.distortion[2], c.distortion[3],
              c.distortion[4]);
  std::printf("overall reprojection error: %.3f px over %zu views\n", r.rms_px, views.size());
}

int save(const CalibrateOptions& o, const acq::CameraModel& camera) {
  const Status s = acq::save_cameras(o.out, std::span<const acq::CameraModel>(&camera, 1));
  if (!s.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", s.error().message.c_str());
    return 1;
  }
  std::printf("wrote %s\n", o.out.c_str());
  return 0;
}

int run_synthetic(const CalibrateOptions& o, const acq::BoardSpec& board) {
  // A rig camera 640x480, fov 50°, 1.4 m up and 2 m back, looking at the
  // middle of the room: the truth the calibration must find again.
  const acq::CameraModel truth =
      acq::camera_from_look_at(o.name, 640, 480, 50.0, {0.8, 1.4, 2.0}, {0.0, 1.0, 0.0}, {0.0, 1.0, 0.0});
  const std::vector<glm::dmat4> poses = acq::synthetic_board_poses(board, truth, o.synthetic);
  std::vector<acq::BoardView> views;
  std::vector<glm::dmat4> found_poses;
  for (int i = 0; i < o.synthetic; ++i) {
    acq::RenderBoardOptions ro;
    ro.noise_sigma = 1.0;
    ro.noise_seed = o.seed + static_cast<std::uint64_t>(i);
    const std::vector<std::uint8_t> pixels =
        acq::render_board_view(board, truth, poses[static_cast<std::size_t>(i)], ro);
    const acq::ImageView image{truth.width, truth.height, 1, static_cast<std::size_t>(truth.width), pixels};
    if (!o.write_images.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "view_%03d.png", i);
      const std::string path = (std::filesystem::path(o.write_images) / name).string();
      std::error_code ec;
      std::filesystem::create_directories(o.write_images, ec);
      const Status w = acq::write_image(path, image);
      if (!w.ok()) {
        std::fprintf(stderr, "rhp calibrate: %s\n", w.error().message.c_str());
        return 1;
      }
    }
    auto v = acq::detect_board(board, image, "synthetic " + std::to_string(i));
    if (!v.ok()) {
      std::printf("skipped: %s\n", v.error().message.c_str());
      continue;
    }
    views.push_back(std::move(*v));
    found_poses.push_back(poses[static_cast<std::size_t>(i)]);
  }
  auto r = acq::calibrate_intrinsics(board, views, truth.width, truth.height);
  if (!r.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", r.error().message.c_str());
    return 1;
  }
  print_result(*r, views);
  std::printf("truth:      fx %.3f fy %.3f cx %.3f cy %.3f (no distortion)\n", truth.fx, truth.fy, truth.cx,
              truth.cy);
  acq::CameraModel camera = r->camera;
  camera.name = o.name;
  // The first view's board pose is known (it was rendered there): place the camera from it.
  auto located = acq::locate_camera(camera, board, views.front(), found_poses.front());
  if (!located.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", located.error().message.c_str());
    return 1;
  }
  const glm::dvec3 c = acq::camera_centre(*located), t = acq::camera_centre(truth);
  std::printf("camera centre: %.4f %.4f %.4f m (truth %.4f %.4f %.4f, off by %.2f mm)\n", c.x, c.y, c.z, t.x,
              t.y, t.z, 1000.0 * glm::length(c - t));
  located->reprojection_error_px = r->rms_px;
  return save(o, *located);
}

}  // namespace

int run_calibrate(const CalibrateOptions& o) {
  auto board = board_spec(o);
  if (!board.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", board.error().message.c_str());
    return 2;
  }
  if (o.synthetic < 0 || o.synthetic > static_cast<int>(acq::kMaxViews)) {
    std::fprintf(stderr, "rhp calibrate: --synthetic %d: want 0..%zu\n", o.synthetic, acq::kMaxViews);
    return 2;
  }
  if (o.synthetic > 0) return run_synthetic(o, *board);
  if (o.images.empty()) {
    std::fprintf(stderr, "rhp calibrate: give --images DIR_OR_GLOB or --synthetic N\n");
    return 2;
  }
  auto files = image_files(o.images);
  if (!files.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", files.error().message.c_str());
    return 1;
  }
  std::vector<acq::BoardView> views;
  int width = 0, height = 0;
  for (const std::string& f : *files) {
    auto v = acq::detect_board_in_file(*board, f);
    if (!v.ok()) {
      std::printf("skipped: %s\n", v.error().message.c_str());
      continue;
    }
    if (views.empty()) {
      width = v->image_width;
      height = v->image_height;
    }
    views.push_back(std::move(*v));
  }
  auto r = acq::calibrate_intrinsics(*board, views, width, height);
  if (!r.ok()) {
    std::fprintf(stderr, "rhp calibrate: %s\n", r.error().message.c_str());
    return 1;
  }
  print_result(*r, views);
  acq::CameraModel camera = r->camera;
  camera.name = o.name;
  if (!o.world_pose_image.empty()) {
    auto v = acq::detect_board_in_file(*board, o.world_pose_image);
    if (!v.ok()) {
      std::fprintf(stderr, "rhp calibrate: %s\n", v.error().message.c_str());
      return 1;
    }
    auto located = acq::locate_camera(camera, *board, *v, floor_board_to_world());
    if (!located.ok()) {
      std::fprintf(stderr, "rhp calibrate: %s\n", located.error().message.c_str());
      return 1;
    }
    const glm::dvec3 c = acq::camera_centre(*located);
    std::printf("camera centre in the world: %.4f %.4f %.4f m (board view rms %.3f px)\n", c.x, c.y, c.z,
                located->reprojection_error_px);
    camera = *located;
    camera.reprojection_error_px = r->rms_px;
  }
  return save(o, camera);
}

}  // namespace rhp::app
