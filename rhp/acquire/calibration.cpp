#include "rhp/acquire/calibration.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x3.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "rhp/acquire/opencv_bridge.h"

namespace rhp::acquire {

namespace {

// The last predefined dictionary of contrib 4.6 (DICT_APRILTAG_36h11).
constexpr int kMaxDictionary = 20;

std::string spec_error(const BoardSpec& b) {
  if (b.squares_x < 3 || b.squares_y < 3 || b.squares_x > kMaxBoardSquares || b.squares_y > kMaxBoardSquares)
    return "board of " + std::to_string(b.squares_x) + "x" + std::to_string(b.squares_y) +
           " squares: each side must be 3.." + std::to_string(kMaxBoardSquares);
  if (!(b.square_m > 0) || !std::isfinite(b.square_m)) return "board square size must be positive";
  if (b.kind == BoardSpec::Kind::chessboard && b.squares_x == b.squares_y)
    return "a square chessboard (" + std::to_string(b.squares_x) + "x" + std::to_string(b.squares_y) +
           ") looks the same turned by 90 degrees: use different side counts";
  if (b.kind == BoardSpec::Kind::charuco) {
    if (!(b.marker_m > 0) || !(b.marker_m < b.square_m))
      return "ChArUco marker size must be positive and smaller than the square";
    if (b.dictionary < 0 || b.dictionary > kMaxDictionary)
      return "ArUco dictionary " + std::to_string(b.dictionary) + " is not one of OpenCV's 0.." +
             std::to_string(kMaxDictionary);
  }
  return {};
}

cv::Ptr<cv::aruco::CharucoBoard> make_charuco(const BoardSpec& b) {
  const auto dict = cv::aruco::getPredefinedDictionary(b.dictionary);
  return cv::aruco::CharucoBoard::create(b.squares_x, b.squares_y, static_cast<float>(b.square_m),
                                         static_cast<float>(b.marker_m), dict);
}

// Rigid board → camera transform of a camera's extrinsics.
glm::dmat4 world_to_camera(const CameraModel& c) {
  glm::dmat4 m(c.rotation);
  m[3] = glm::dvec4(c.translation, 1.0);
  return m;
}

bool is_rigid(const glm::dmat4& m) {
  const glm::dmat3 r(m);
  const glm::dmat3 e = glm::transpose(r) * r;
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) worst = std::max(worst, std::abs(e[i][j] - (i == j ? 1.0 : 0.0)));
  return worst < 1e-6 && std::abs(glm::determinant(r) - 1.0) < 1e-6 && m[0][3] == 0 && m[1][3] == 0 &&
         m[2][3] == 0 && m[3][3] == 1;
}

Expected<cv::Mat> gray_of(const ImageView& im, std::string_view source) {
  const std::string src(source);
  if (im.width <= 0 || im.height <= 0 || im.width > kMaxImageSide || im.height > kMaxImageSide)
    return fail(src + ": image size " + std::to_string(im.width) + "x" + std::to_string(im.height) +
                " is not in 1.." + std::to_string(kMaxImageSide));
  if (im.channels != 1 && im.channels != 3)
    return fail(src + ": " + std::to_string(im.channels) + " channels, want 1 (gray) or 3 (BGR)");
  const std::size_t row = static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.channels);
  if (im.stride < row)
    return fail(src + ": stride " + std::to_string(im.stride) + " < row of " + std::to_string(row) +
                " bytes");
  const std::size_t need = (static_cast<std::size_t>(im.height) - 1) * im.stride + row;
  if (im.pixels.size() < need)
    return fail(src + ": " + std::to_string(im.pixels.size()) + " pixel bytes, the view needs " +
                std::to_string(need));
  // cv::Mat wants a mutable pointer; the header is only read.
  const cv::Mat view(im.height, im.width, CV_8UC(im.channels), const_cast<std::uint8_t*>(im.pixels.data()),
                     im.stride);
  cv::Mat gray;
  if (im.channels == 3)
    cv::cvtColor(view, gray, cv::COLOR_BGR2GRAY);
  else
    gray = view;
  return gray;
}

double mean_at(const cv::Mat& gray, cv::Point2f p) {
  cv::Mat patch;
  cv::getRectSubPix(gray, cv::Size(3, 3), p, patch, CV_32F);
  return cv::mean(patch)[0];
}

// findChessboardCorners may start at any end of the grid. Put the first corner
// where the board frame has it: image x then y axes right-handed as seen from
// the face, and the square outside the first corner black.
void order_chessboard(std::vector<cv::Point2f>& c, int cols, int rows, const cv::Mat& gray) {
  auto at = [&](int i, int j) -> cv::Point2f& { return c[static_cast<std::size_t>(j * cols + i)]; };
  {
    const cv::Point2f a = at(1, 0) - at(0, 0), b = at(0, 1) - at(0, 0);
    if (a.x * b.y - a.y * b.x < 0)
      for (int j = 0; j < rows; ++j) std::reverse(&at(0, j), &at(0, j) + cols);
  }
  const cv::Point2f a = at(1, 0) - at(0, 0), b = at(0, 1) - at(0, 0);
  const double outside = mean_at(gray, at(0, 0) - 0.5f * a - 0.5f * b);  // square (0, 0): black
  const double beside = mean_at(gray, at(0, 0) + 0.5f * a - 0.5f * b);   // square (1, 0): white
  if (outside > beside) std::reverse(c.begin(), c.end());
}

int subpix_half_window(const std::vector<cv::Point2f>& c, int cols) {
  double d = 1e9;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (static_cast<int>(i) % cols != 0) d = std::min(d, static_cast<double>(cv::norm(c[i] - c[i - 1])));
  return std::clamp(static_cast<int>(d * 0.4), 2, 11);
}

}  // namespace

std::vector<glm::dvec3> board_corners(const BoardSpec& b) {
  std::vector<glm::dvec3> out;
  for (int j = 0; j < b.squares_y - 1; ++j)
    for (int i = 0; i < b.squares_x - 1; ++i) out.emplace_back(i * b.square_m, j * b.square_m, 0.0);
  return out;
}

Expected<BoardView> detect_board(const BoardSpec& board, const ImageView& image, std::string_view source) {
  const std::string src(source);
  if (auto e = spec_error(board); !e.empty()) return fail(src + ": " + e);
  auto gray = gray_of(image, source);
  if (!gray) return gray.error();
  BoardView view;
  view.source = src;
  view.image_width = image.width;
  view.image_height = image.height;
  const std::vector<glm::dvec3> corners = board_corners(board);
  try {
    if (board.kind == BoardSpec::Kind::chessboard) {
      const int cols = board.squares_x - 1, rows = board.squares_y - 1;
      std::vector<cv::Point2f> found;
      const bool ok = cv::findChessboardCorners(*gray, cv::Size(cols, rows), found,
                                                cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (!ok || found.size() != corners.size())
        return fail(src + ": no chessboard of " + std::to_string(cols) + "x" + std::to_string(rows) +
                    " inner corners found (is the whole board in view, with a white border?)");
      const int w = subpix_half_window(found, cols);
      cv::cornerSubPix(*gray, found, cv::Size(w, w), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      order_chessboard(found, cols, rows, *gray);
      for (std::size_t i = 0; i < found.size(); ++i) {
        view.image_points.emplace_back(found[i].x, found[i].y);
        view.board_points.push_back(corners[i]);
        view.ids.push_back(static_cast<int>(i));
      }
    } else {
      const auto charuco = make_charuco(board);
      std::vector<std::vector<cv::Point2f>> marker_corners;
      std::vector<int> marker_ids;
      cv::aruco::detectMarkers(*gray, charuco->dictionary, marker_corners, marker_ids);
      if (marker_ids.empty())
        return fail(src + ": no ArUco markers of dictionary " + std::to_string(board.dictionary) + " found");
      std::vector<cv::Point2f> found;
      std::vector<int> ids;
      cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, *gray, charuco, found, ids);
      // interpolateCornersCharuco's own refinement left ~0.7 px of bias on
      // clean synthetic views; the corners are chessboard X-corners, so refine
      // them again as such, with a window scaled from the markers' image size.
      if (!found.empty()) {
        const double marker_px = cv::norm(marker_corners[0][0] - marker_corners[0][1]);
        const double square_px = marker_px * board.square_m / board.marker_m;
        // The window must stay inside the white gap between the corner and
        // the nearest marker, or the marker's edges pull the corner.
        const double gap_px = square_px * (board.square_m - board.marker_m) / (2 * board.square_m);
        const int w = std::clamp(static_cast<int>(gap_px * 0.9), 2, 11);
        cv::cornerSubPix(*gray, found, cv::Size(w, w), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-4));
      }
      if (found.size() < kMinCornersPerView)
        return fail(src + ": " + std::to_string(found.size()) + " ChArUco corners found (from " +
                    std::to_string(marker_ids.size()) + " markers), need at least " +
                    std::to_string(kMinCornersPerView));
      for (std::size_t i = 0; i < found.size(); ++i) {
        if (ids[i] < 0 || static_cast<std::size_t>(ids[i]) >= corners.size())
          return fail(src + ": ChArUco corner id " + std::to_string(ids[i]) + " outside the board");
        view.image_points.emplace_back(found[i].x, found[i].y);
        view.board_points.push_back(corners[static_cast<std::size_t>(ids[i])]);
        view.ids.push_back(ids[i]);
      }
    }
  } catch (const cv::Exception& e) {
    return fail(src + ": OpenCV failed while detecting the board: " + detail::cv_message(e));
  }
  return view;
}

Expected<BoardView> detect_board_in_file(const BoardSpec& board, const std::string& path) {
  cv::Mat gray;
  try {
    gray = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return fail(path + ": cannot read the image: " + detail::cv_message(e));
  }
  if (gray.empty()) return fail(path + ": missing, unreadable or not an image");
  if (!gray.isContinuous()) gray = gray.clone();
  const ImageView view{gray.cols, gray.rows, 1, static_cast<std::size_t>(gray.cols),
                       std::span<const std::uint8_t>(gray.data, gray.total())};
  return detect_board(board, view, path);
}

Status write_image(const std::string& path, const ImageView& image) {
  auto gray = gray_of(image, path);  // validates the view; BGR is written as it is
  if (!gray) return gray.error();
  try {
    const cv::Mat view(image.height, image.width, CV_8UC(image.channels),
                       const_cast<std::uint8_t*>(image.pixels.data()), image.stride);
    if (!cv::imwrite(path, view))
      return fail(path + ": cv::imwrite failed (unknown extension or unwritable)");
  } catch (const cv::Exception& e) {
    return fail(path + ": cannot write the image: " + detail::cv_message(e));
  }
  return {};
}

Expected<CalibrationResult> calibrate_intrinsics(const BoardSpec& board, std::span<const BoardView> views,
                                                 int width, int height) {
  if (auto e = spec_error(board); !e.empty()) return fail("calibration: " + e);
  if (views.size() < static_cast<std::size_t>(kMinViews))
    return fail("calibration: " + std::to_string(views.size()) + " views of the board, need at least " +
                std::to_string(kMinViews));
  if (views.size() > kMaxViews)
    return fail("calibration: " + std::to_string(views.size()) + " views, at most " +
                std::to_string(kMaxViews));
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide)
    return fail("calibration: image size " + std::to_string(width) + "x" + std::to_string(height) +
                " is not valid");
  std::vector<std::vector<cv::Point3f>> object(views.size());
  std::vector<std::vector<cv::Point2f>> image(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) {
    const BoardView& view = views[v];
    if (view.image_width != width || view.image_height != height)
      return fail("calibration: view " + std::to_string(v) + " (" + view.source + ") is " +
                  std::to_string(view.image_width) + "x" + std::to_string(view.image_height) +
                  ", the camera " + std::to_string(width) + "x" + std::to_string(height));
    if (view.image_points.size() != view.board_points.size() || view.image_points.size() < kMinCornersPerView)
      return fail("calibration: view " + std::to_string(v) + " (" + view.source + ") has " +
                  std::to_string(view.image_points.size()) + " corners, need at least " +
                  std::to_string(kMinCornersPerView));
    for (std::size_t i = 0; i < view.image_points.size(); ++i) {
      const glm::dvec3 b = view.board_points[i];
      object[v].emplace_back(static_cast<float>(b.x), static_cast<float>(b.y), static_cast<float>(b.z));
      image[v].emplace_back(static_cast<float>(view.image_points[i].x),
                            static_cast<float>(view.image_points[i].y));
    }
  }
  CalibrationResult result;
  try {
    cv::Mat k, d, std_intr, std_extr, per_view;
    std::vector<cv::Mat> rvecs, tvecs;
    result.rms_px = cv::calibrateCamera(
        object, image, cv::Size(width, height), k, d, rvecs, tvecs, std_intr, std_extr, per_view, 0,
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    CameraModel& c = result.camera;
    c.width = width;
    c.height = height;
    c.fx = k.at<double>(0, 0);
    c.fy = k.at<double>(1, 1);
    c.cx = k.at<double>(0, 2);
    c.cy = k.at<double>(1, 2);
    for (int i = 0; i < 5 && i < static_cast<int>(d.total()); ++i)
      c.distortion[static_cast<std::size_t>(i)] = d.ptr<double>(0)[i];
    c.reprojection_error_px = result.rms_px;
    for (std::size_t v = 0; v < views.size(); ++v) {
      result.per_view_px.push_back(per_view.at<double>(static_cast<int>(v), 0));
      cv::Mat r;
      cv::Rodrigues(rvecs[v], r);
      glm::dmat4 m(detail::to_glm3(r));
      m[3] = glm::dvec4(detail::to_glm_vec3(tvecs[v]), 1.0);
      result.board_to_camera.push_back(m);
    }
  } catch (const cv::Exception& e) {
    return fail("calibration: cv::calibrateCamera failed: " + detail::cv_message(e));
  }
  if (!(result.camera.fx > 0) || !(result.camera.fy > 0) || !std::isfinite(result.rms_px))
    return fail("calibration: the fit diverged (non-positive focal length); take views at more varied tilts");
  return result;
}

Expected<CameraModel> locate_camera(const CameraModel& intrinsics, const BoardSpec& board,
                                    const BoardView& view, const glm::dmat4& board_to_world) {
  const std::string src = "locate " + intrinsics.name + " from " + view.source;
  if (auto e = spec_error(board); !e.empty()) return fail(src + ": " + e);
  if (!(intrinsics.fx > 0) || !(intrinsics.fy > 0)) return fail(src + ": the camera has no intrinsics");
  if (view.image_points.size() != view.board_points.size() || view.image_points.size() < kMinCornersPerView)
    return fail(src + ": " + std::to_string(view.image_points.size()) + " corners, need at least " +
                std::to_string(kMinCornersPerView));
  if (!is_rigid(board_to_world)) return fail(src + ": board_to_world is not a rigid transform");
  if (board.kind == BoardSpec::Kind::chessboard && (board.squares_x + board.squares_y) % 2 == 0)
    return fail(src + ": a " + std::to_string(board.squares_x) + "x" + std::to_string(board.squares_y) +
                " chessboard looks the same turned by 180 degrees, so its pose is ambiguous: use an odd "
                "sum of side counts (9x6) or a ChArUco board");
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t i = 0; i < view.image_points.size(); ++i) {
    object.emplace_back(view.board_points[i].x, view.board_points[i].y, view.board_points[i].z);
    image.emplace_back(view.image_points[i].x, view.image_points[i].y);
  }
  CameraModel out = intrinsics;
  try {
    const cv::Mat k = detail::camera_matrix(intrinsics), d = detail::distortion(intrinsics);
    cv::Mat rvec, tvec;
    // IPPE is the closed form for a plane; LM then polishes it on all points.
    if (!cv::solvePnP(object, image, k, d, rvec, tvec, false, cv::SOLVEPNP_IPPE))
      return fail(src + ": solvePnP found no pose");
    cv::solvePnPRefineLM(object, image, k, d, rvec, tvec);
    std::vector<cv::Point2d> back;
    cv::projectPoints(object, rvec, tvec, k, d, back);
    double sum = 0;
    for (std::size_t i = 0; i < back.size(); ++i) {
      const cv::Point2d e = back[i] - image[i];
      sum += e.dot(e);
    }
    out.reprojection_error_px = std::sqrt(sum / static_cast<double>(back.size()));
    cv::Mat r;
    cv::Rodrigues(rvec, r);
    glm::dmat4 board_to_camera(detail::to_glm3(r));
    board_to_camera[3] = glm::dvec4(detail::to_glm_vec3(tvec), 1.0);
    const glm::dmat4 world_to_cam = board_to_camera * glm::inverse(board_to_world);
    out.rotation = glm::dmat3(world_to_cam);
    out.translation = glm::dvec3(world_to_cam[3]);
  } catch (const cv::Exception& e) {
    return fail(src + ": OpenCV failed: " + detail::cv_message(e));
  }
  return out;
}

std::vector<std::uint8_t> render_board_view(const BoardSpec& board, const CameraModel& camera,
                                            const glm::dmat4& board_to_world, const RenderBoardOptions& o) {
  RHP_ASSERT(spec_error(board).empty(), "render_board_view: " + spec_error(board));
  RHP_ASSERT(camera.width > 0 && camera.height > 0 && camera.fx > 0 && camera.fy > 0,
             "render_board_view: the camera needs a size and intrinsics");
  RHP_ASSERT(
      o.supersample >= 1 && o.supersample <= 8 && o.pixels_per_square >= 8 && o.pixels_per_square <= 256,
      "render_board_view: supersample 1..8, pixels_per_square 8..256");
  const int p = o.pixels_per_square;
  const double s = board.square_m;
  // The texture: the board plus a white quiet margin of one square all round.
  cv::Mat texture((board.squares_y + 2) * p, (board.squares_x + 2) * p, CV_8UC1, cv::Scalar(255));
  if (board.kind == BoardSpec::Kind::chessboard) {
    for (int j = 0; j < board.squares_y; ++j)
      for (int i = 0; i < board.squares_x; ++i)
        if ((i + j) % 2 == 0) texture(cv::Rect((i + 1) * p, (j + 1) * p, p, p)).setTo(cv::Scalar(0));
  } else {
    cv::Mat drawn;
    // Contrib 4.6 draws the board with its origin at the top-left, y down, one
    // square = p pixels when the size is squares × p and the margin 0.
    make_charuco(board)->draw(cv::Size(board.squares_x * p, board.squares_y * p), drawn, 0, 1);
    drawn.copyTo(texture(cv::Rect(p, p, board.squares_x * p, board.squares_y * p)));
  }
  // Texture pixel centre u (OpenCV: centres at integers) ↔ board frame
  // x = (u + 0.5)·s/p − 2s: one square of margin, one to the first inner corner.
  const double sp = s / p;
  const cv::Matx33d texture_to_board(sp, 0, 0.5 * sp - 2 * s, 0, sp, 0.5 * sp - 2 * s, 0, 0, 1);
  const glm::dmat4 board_to_cam = world_to_camera(camera) * board_to_world;
  for (double bx : {-2 * s, board.squares_x * s})
    for (double by : {-2 * s, board.squares_y * s})
      RHP_ASSERT((board_to_cam * glm::dvec4(bx, by, 0, 1)).z > 1e-3,
                 "render_board_view: the board must be in front of the camera");
  const cv::Matx33d plane(board_to_cam[0][0], board_to_cam[1][0], board_to_cam[3][0],  //
                          board_to_cam[0][1], board_to_cam[1][1], board_to_cam[3][1],  //
                          board_to_cam[0][2], board_to_cam[1][2], board_to_cam[3][2]);
  const cv::Matx33d k(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  // Camera pixel x ↔ supersampled pixel S·(x + 0.5) − 0.5, so INTER_AREA's S×S
  // blocks average back onto the camera's pixel centres.
  const double ss = o.supersample;
  const cv::Matx33d up(ss, 0, (ss - 1) / 2, 0, ss, (ss - 1) / 2, 0, 0, 1);
  const cv::Matx33d h = up * k * plane * texture_to_board;
  cv::Mat big, out;
  cv::warpPerspective(texture, big, cv::Mat(h),
                      cv::Size(camera.width * o.supersample, camera.height * o.supersample), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(o.background));
  cv::resize(big, out, cv::Size(camera.width, camera.height), 0, 0, cv::INTER_AREA);
  if (o.noise_sigma > 0) {
    cv::RNG rng(o.noise_seed);
    cv::Mat noise(out.size(), CV_32F), f;
    rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sigma);
    out.convertTo(f, CV_32F);
    f += noise;
    f.convertTo(out, CV_8U);  // saturating
  }
  RHP_ASSERT(out.isContinuous(), "render_board_view: resize gave a strided image");
  return std::vector<std::uint8_t>(out.data, out.data + out.total());
}

std::vector<glm::dmat4> synthetic_board_poses(const BoardSpec& board, const CameraModel& camera, int count) {
  RHP_ASSERT(spec_error(board).empty(), "synthetic_board_poses: " + spec_error(board));
  RHP_ASSERT(count >= 0 && count <= static_cast<int>(kMaxViews), "synthetic_board_poses: count out of range");
  const double s = board.square_m;
  const glm::dvec3 centre_on_board((board.squares_x - 2) * s / 2, (board.squares_y - 2) * s / 2, 0);
  const glm::dmat4 cam_to_world = glm::inverse(world_to_camera(camera));
  // The board fronto-parallel fills ~half the image height at this distance.
  const double base_distance = camera.fy * (board.squares_y + 2) * s / (0.55 * camera.height);
  std::vector<glm::dmat4> out;
  for (int n = 0; n < count; ++n) {
    const double k = n;
    const double ax = glm::radians(35.0 * std::sin(k * 2.4 + 0.3));
    const double ay = glm::radians(35.0 * std::cos(k * 1.7 + 0.5));
    const double az = glm::radians(12.0 * std::sin(k * 0.9));
    glm::dmat4 rot = glm::rotate(glm::dmat4(1.0), ax, glm::dvec3(1, 0, 0));
    rot = glm::rotate(rot, ay, glm::dvec3(0, 1, 0));
    rot = glm::rotate(rot, az, glm::dvec3(0, 0, 1));
    // Offsets over a 3x3 grid of the image, as far out as the board still fits.
    double ox = 0.45 * (n % 3 - 1), oy = 0.45 * ((n / 3) % 3 - 1);
    double distance = base_distance * (0.95 + 0.2 * std::sin(k * 1.3));
    glm::dmat4 board_to_cam(1.0);
    for (int attempt = 0; attempt < 60; ++attempt) {
      const glm::dvec3 centre(ox * distance * camera.width / (2 * camera.fx),
                              oy * distance * camera.height / (2 * camera.fy), distance);
      board_to_cam =
          glm::translate(glm::dmat4(1.0), centre) * rot * glm::translate(glm::dmat4(1.0), -centre_on_board);
      bool inside = true;
      for (double bx : {-2 * s, board.squares_x * s})
        for (double by : {-2 * s, board.squares_y * s}) {
          const glm::dvec4 pc = board_to_cam * glm::dvec4(bx, by, 0, 1);
          const double u = camera.fx * pc.x / pc.z + camera.cx, v = camera.fy * pc.y / pc.z + camera.cy;
          inside = inside && pc.z > 0.05 && u > 2 && v > 2 && u < camera.width - 3 && v < camera.height - 3;
        }
      if (inside) break;
      ox *= 0.85;
      oy *= 0.85;
      if (attempt % 10 == 9) distance *= 1.1;
    }
    out.push_back(cam_to_world * board_to_cam);
  }
  return out;
}

}  // namespace rhp::acquire
