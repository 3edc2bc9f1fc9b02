// rhp::acquire — calibrating the rig's cameras from views of a printed board:
// detect the board's corners, fit each camera's intrinsics, then place each
// camera in the rig's shared world frame from one view of a board laid there.
#pragma once

#include <cstdint>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/acquire/camera_model.h"
#include "rhp/acquire/image_view.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

// Bounds on what a board spec, a view and a calibration may hold.
inline constexpr int kMaxBoardSquares = 64;    // per side
inline constexpr std::size_t kMaxViews = 200;  // per calibrate_intrinsics() call
inline constexpr int kMinViews = 3;            // below this the fit is not determined
inline constexpr std::size_t kMinCornersPerView = 6;
inline constexpr int kMaxImageSide = 8192;

// A printed board. squares_x × squares_y counts SQUARES (a chessboard of 9x6
// squares has 8x5 inner corners). square_m / marker_m are printed sizes.
//
// Board frame (the frame of BoardView::board_points and of board_to_world):
// metres, origin at the first inner corner (the corner shared by the top-left
// square and its neighbours, the top-left square being black), x along the
// squares_x side, y along the squares_y side, z = x × y. With the board as
// printed and seen from its face (x to the right, y down the page), z points
// INTO the face: a camera that sees the board has z < 0 in the board frame (this
// is OpenCV's convention for findChessboardCorners object points).
//
// A chessboard is only unambiguous when squares_x + squares_y is odd (9x6, 8x5):
// otherwise it looks the same turned by 180° and corner order cannot be told.
// detect_board orders chessboard corners by the colour of the corner square;
// ChArUco corners are identified by their markers and need no such care.
struct BoardSpec {
  enum class Kind { chessboard, charuco };
  Kind kind = Kind::chessboard;
  int squares_x = 9, squares_y = 6;
  double square_m = 0.03;
  double marker_m = 0.022;  // charuco only: the ArUco marker's side
  int dictionary = 0;       // charuco only: cv::aruco::PREDEFINED_DICTIONARY_NAME (0: DICT_4X4_50)
};

// The board seen in one image: matching image pixels (distorted, as in the
// image) and board-frame points, plus the ChArUco corner ids (chessboard: the
// corner index, row-major from the first inner corner).
struct BoardView {
  std::string source;  // image file name or "synthetic 3", for messages
  int image_width = 0, image_height = 0;
  std::vector<glm::dvec2> image_points;
  std::vector<glm::dvec3> board_points;
  std::vector<int> ids;
};

// Finds the board in an 8-bit gray or BGR image. Chessboard: all inner corners
// (cv::findChessboardCorners, then cv::cornerSubPix). ChArUco: the corners
// between two detected markers (detectMarkers + interpolateCornersCharuco), at
// least kMinCornersPerView of them. Errors name `source`: bad spec or image,
// board not found.
Expected<BoardView> detect_board(const BoardSpec& board, const ImageView& image, std::string_view source);

// detect_board on an image file (PNG, JPEG, ... anything cv::imread reads),
// loaded as gray. Errors name the file: unreadable, not an image, no board.
Expected<BoardView> detect_board_in_file(const BoardSpec& board, const std::string& path);

// Writes an 8-bit gray or BGR image (format from the extension, e.g. .png) with
// cv::imwrite: how `rhp calibrate --synthetic --write-images` leaves its views.
Status write_image(const std::string& path, const ImageView& image);

struct CalibrationResult {
  CameraModel camera;                       // intrinsics and distortion; rotation/translation identity
  double rms_px = 0;                        // overall RMS reprojection error
  std::vector<double> per_view_px;          // RMS per view, in the order given
  std::vector<glm::dmat4> board_to_camera;  // the fitted pose of the board in each view
};

// Fits K and k1 k2 p1 p2 k3 with cv::calibrateCamera to the views (all of one
// width × height camera). Refuses fewer than kMinViews or more than kMaxViews
// views, views with fewer than kMinCornersPerView corners or another image size.
Expected<CalibrationResult> calibrate_intrinsics(const BoardSpec& board, std::span<const BoardView> views,
                                                 int width, int height);

// Places a camera with known intrinsics in the world from one view of a board at
// a known pose (board frame → world; the rig's shared origin): solvePnP gives
// board → camera, composed with the inverse of board_to_world. The returned
// model is `intrinsics` with rotation, translation and reprojection_error_px
// (RMS of this view) set. Refuses a chessboard with squares_x + squares_y even
// (its pose is ambiguous by 180°).
Expected<CameraModel> locate_camera(const CameraModel& intrinsics, const BoardSpec& board,
                                    const BoardView& view, const glm::dmat4& board_to_world);

struct RenderBoardOptions {
  int supersample = 3;            // rendered at N× per side then averaged (INTER_AREA)
  int pixels_per_square = 64;     // resolution of the board texture
  std::uint8_t background = 128;  // grey where the board is not
  double noise_sigma = 0;         // Gaussian pixel noise (grey levels), 0: none
  std::uint64_t noise_seed = 1;
};

// A synthetic gray (1 channel, stride = width) image of `camera` seeing the
// board at board_to_world, for tests and `rhp calibrate --synthetic`. The board
// (with a white quiet margin of one square around it) is drawn at high
// resolution — the chessboard by hand, ChArUco with CharucoBoard::draw — and
// put into the image by cv::warpPerspective with the board-plane homography
// K[r1 r2 t]. It is a projective warp of the plane: the camera's distortion is
// NOT applied (use a camera with zero distortion for ground truth), and there is
// no blur or lighting beyond the optional noise. The camera must see the board's
// face (asserts on a bad spec or camera).
std::vector<std::uint8_t> render_board_view(const BoardSpec& board, const CameraModel& camera,
                                            const glm::dmat4& board_to_world,
                                            const RenderBoardOptions& options = {});

// The board's corner points in its own frame (what detect_board reports for a
// full view), row-major from the first inner corner.
std::vector<glm::dvec3> board_corners(const BoardSpec& board);

// `count` deterministic board poses (board → world) that `camera` sees whole,
// spread over the image, at tilts up to about 35° and at distances where the
// board fills about half the image height: the views of `rhp calibrate
// --synthetic` and of the tests.
std::vector<glm::dmat4> synthetic_board_poses(const BoardSpec& board, const CameraModel& camera, int count);

}  // namespace rhp::acquire
