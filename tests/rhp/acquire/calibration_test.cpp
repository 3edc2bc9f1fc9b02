#include "rhp/acquire/calibration.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>
#include <vector>

namespace rhp::acquire {
namespace {

using ::testing::HasSubstr;

constexpr int kWidth = 640, kHeight = 480;

// The virtual camera of the tests: 640×480, fov_y 50°, fx = fy ≈ 514.7, at the
// world origin looking down +Z (OpenCV frame = world frame).
CameraModel virtual_camera() {
  return camera_from_look_at("virtual", kWidth, kHeight, 50.0, {0, 0, 0}, {0, 0, 1}, {0, -1, 0});
}

BoardSpec chessboard() {
  BoardSpec b;
  b.kind = BoardSpec::Kind::chessboard;
  b.squares_x = 9;
  b.squares_y = 6;
  b.square_m = 0.04;
  return b;
}

BoardSpec charuco() {
  BoardSpec b;
  b.kind = BoardSpec::Kind::charuco;
  b.squares_x = 7;
  b.squares_y = 5;
  b.square_m = 0.05;
  b.marker_m = 0.037;
  b.dictionary = 0;  // DICT_4X4_50
  return b;
}

ImageView view_of(const std::vector<std::uint8_t>& pixels) {
  return ImageView{kWidth, kHeight, 1, static_cast<std::size_t>(kWidth), pixels};
}

std::vector<BoardView> detect_all(const BoardSpec& board, const CameraModel& cam, int count) {
  std::vector<BoardView> views;
  int n = 0;
  for (const glm::dmat4& pose : synthetic_board_poses(board, cam, count)) {
    RenderBoardOptions o;
    o.noise_sigma = 1.0;
    o.noise_seed = static_cast<std::uint64_t>(n + 1);
    const auto pixels = render_board_view(board, cam, pose, o);
    auto v = detect_board(board, view_of(pixels), "synthetic " + std::to_string(n++));
    EXPECT_TRUE(v.ok()) << v.error().message;
    if (v.ok()) views.push_back(std::move(*v));
  }
  return views;
}

TEST(DetectBoard, FindsEveryChessboardCornerWhereTheCameraPutsIt) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = chessboard();
  const glm::dmat4 pose = synthetic_board_poses(board, cam, 1)[0];
  const auto pixels = render_board_view(board, cam, pose);
  auto v = detect_board(board, view_of(pixels), "front");
  ASSERT_TRUE(v.ok()) << v.error().message;
  ASSERT_EQ(v->image_points.size(), 8u * 5u);
  double worst = 0;
  for (std::size_t i = 0; i < v->image_points.size(); ++i) {
    const auto truth = project(cam, glm::dvec3(pose * glm::dvec4(v->board_points[i], 1.0)));
    ASSERT_TRUE(truth.has_value());
    worst = std::max(worst, glm::length(*truth - v->image_points[i]));
  }
  // Right order (corner i is board corner i) and sub-pixel accurate.
  EXPECT_LT(worst, 0.15);
}

TEST(DetectBoard, OrdersAChessboardSeenUpsideDown) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = chessboard();
  // The board turned 180° about the optical axis: findChessboardCorners may
  // start at the other end; detect_board must still report corner 0 first.
  const glm::dvec3 middle(3.5 * board.square_m, 2 * board.square_m, 0);
  const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0, 1.0)) *
                          glm::rotate(glm::dmat4(1.0), glm::radians(180.0), glm::dvec3(0, 0, 1)) *
                          glm::translate(glm::dmat4(1.0), -middle);
  const auto pixels = render_board_view(board, cam, pose);
  auto v = detect_board(board, view_of(pixels), "upside down");
  ASSERT_TRUE(v.ok()) << v.error().message;
  const auto truth = project(cam, glm::dvec3(pose * glm::dvec4(0, 0, 0, 1)));
  EXPECT_LT(glm::length(*truth - v->image_points[0]), 0.2);
}

TEST(DetectBoard, BlankImageIsAClearFailure) {
  const std::vector<std::uint8_t> blank(kWidth * kHeight, 128);
  auto v = detect_board(chessboard(), view_of(blank), "blank.png");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.error().message, HasSubstr("blank.png: no chessboard of 8x5 inner corners found"));
  auto c = detect_board(charuco(), view_of(blank), "blank.png");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error().message, HasSubstr("blank.png: no ArUco markers of dictionary 0 found"));
}

TEST(DetectBoard, RefusesABadImageViewAndBoardSpec) {
  const std::vector<std::uint8_t> small(100, 0);
  auto v = detect_board(chessboard(), view_of(small), "cam0");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.error().message, HasSubstr("cam0: 100 pixel bytes, the view needs 307200"));
  BoardSpec square = chessboard();
  square.squares_y = 9;
  auto s = detect_board(square, view_of(small), "cam0");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("cam0: a square chessboard (9x9)"));
  const std::vector<std::uint8_t> two(kWidth * kHeight * 2, 0);
  auto c = detect_board(chessboard(), ImageView{kWidth, kHeight, 2, kWidth * 2u, two}, "cam1");
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.error().message, HasSubstr("cam1: 2 channels, want 1 (gray) or 3 (BGR)"));
}

TEST(DetectBoard, RefusesAFileThatIsNotAnImage) {
  auto v = detect_board_in_file(chessboard(), "/nonexistent/view.png");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(v.error().message, HasSubstr("/nonexistent/view.png: missing, unreadable or not an image"));
}

TEST(DetectBoard, FindsTheBoardInAWrittenPngFile) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = chessboard();
  const auto pixels = render_board_view(board, cam, synthetic_board_poses(board, cam, 3)[2]);
  const std::string path = ::testing::TempDir() + "rhp_calibration_view.png";
  ASSERT_TRUE(write_image(path, view_of(pixels)).ok());
  auto v = detect_board_in_file(board, path);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->source, path);
  EXPECT_EQ(v->image_width, kWidth);
  EXPECT_EQ(v->image_points.size(), 40u);
}

TEST(DetectBoard, FindsChArUcoCornersWithTheirIds) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = charuco();
  const glm::dmat4 pose = synthetic_board_poses(board, cam, 2)[1];
  const auto pixels = render_board_view(board, cam, pose);
  auto v = detect_board(board, view_of(pixels), "charuco");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_GE(v->image_points.size(), 20u);  // of 6 × 4 = 24
  double worst = 0;
  for (std::size_t i = 0; i < v->image_points.size(); ++i) {
    const auto truth = project(cam, glm::dvec3(pose * glm::dvec4(v->board_points[i], 1.0)));
    worst = std::max(worst, glm::length(*truth - v->image_points[i]));
  }
  EXPECT_LT(worst, 0.3);
}

TEST(CalibrateIntrinsics, RecoversTheVirtualCameraFromChessboardViews) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = chessboard();
  const std::vector<BoardView> views = detect_all(board, cam, 12);
  ASSERT_EQ(views.size(), 12u);
  auto r = calibrate_intrinsics(board, views, kWidth, kHeight);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->camera.fx / cam.fx, 1.0, 0.005);
  EXPECT_NEAR(r->camera.fy / cam.fy, 1.0, 0.005);
  EXPECT_NEAR(r->camera.cx, cam.cx, 2.0);
  EXPECT_NEAR(r->camera.cy, cam.cy, 2.0);
  EXPECT_LT(r->rms_px, 0.3);
  ASSERT_EQ(r->per_view_px.size(), 12u);
  for (double e : r->per_view_px) EXPECT_LT(e, 0.5);
}

TEST(CalibrateIntrinsics, RecoversTheVirtualCameraFromChArUcoViews) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = charuco();
  const std::vector<BoardView> views = detect_all(board, cam, 9);
  ASSERT_EQ(views.size(), 9u);
  auto r = calibrate_intrinsics(board, views, kWidth, kHeight);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_NEAR(r->camera.fx / cam.fx, 1.0, 0.005);
  EXPECT_NEAR(r->camera.fy / cam.fy, 1.0, 0.005);
  EXPECT_NEAR(r->camera.cx, cam.cx, 2.0);
  EXPECT_NEAR(r->camera.cy, cam.cy, 2.0);
  EXPECT_LT(r->rms_px, 0.3);
}

TEST(CalibrateIntrinsics, RefusesFewerThanThreeViews) {
  const CameraModel cam = virtual_camera();
  const BoardSpec board = chessboard();
  const std::vector<BoardView> views = detect_all(board, cam, 2);
  auto r = calibrate_intrinsics(board, views, kWidth, kHeight);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("calibration: 2 views of the board, need at least 3"));
}

TEST(CalibrateIntrinsics, RefusesAViewOfAnotherImageSize) {
  std::vector<BoardView> views(3);
  for (auto& v : views) {
    v.source = "img.png";
    v.image_width = 800;
    v.image_height = 600;
  }
  auto r = calibrate_intrinsics(chessboard(), views, kWidth, kHeight);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("view 0 (img.png) is 800x600, the camera 640x480"));
}

TEST(LocateCamera, RecoversAKnownPoseFromOneBoardView) {
  // A camera of the rig, 2 m from the world origin, seeing a board that lies
  // at a known pose in the world (standing up, 1 m high, turned 20°).
  const CameraModel truth =
      camera_from_look_at("side", kWidth, kHeight, 50.0, {1.2, 1.5, 1.6}, {0, 1.0, 0}, {0, 1, 0});
  BoardSpec board = chessboard();
  board.square_m = 0.06;
  // Board x along world +X, y down (−Y), so z = x × y points along −Z: the
  // printed face looks towards +Z, where the camera is.
  glm::dmat4 board_to_world(1.0);
  board_to_world[1] = glm::dvec4(0, -1, 0, 0);
  board_to_world[2] = glm::dvec4(0, 0, -1, 0);
  board_to_world[3] = glm::dvec4(-0.2, 1.2, 0.0, 1);
  board_to_world = glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(0, 1, 0)) * board_to_world;
  const auto pixels = render_board_view(board, truth, board_to_world);
  auto v = detect_board(board, view_of(pixels), "world pose");
  ASSERT_TRUE(v.ok()) << v.error().message;
  CameraModel intrinsics = truth;
  intrinsics.rotation = glm::dmat3(1.0);
  intrinsics.translation = glm::dvec3(0.0);
  auto located = locate_camera(intrinsics, board, *v, board_to_world);
  ASSERT_TRUE(located.ok()) << located.error().message;
  const double centre_error = glm::length(camera_centre(*located) - camera_centre(truth));
  EXPECT_LT(centre_error, 0.005);
  const glm::dmat3 diff = located->rotation * glm::transpose(truth.rotation);
  const double angle = std::acos(std::clamp((diff[0][0] + diff[1][1] + diff[2][2] - 1) / 2, -1.0, 1.0));
  EXPECT_LT(glm::degrees(angle), 0.2);
  EXPECT_LT(located->reprojection_error_px, 0.3);
}

TEST(LocateCamera, RefusesANonRigidBoardPose) {
  BoardView v;
  v.source = "x.png";
  v.image_points.assign(8, glm::dvec2(1, 1));
  v.board_points.assign(8, glm::dvec3(0));
  auto r = locate_camera(virtual_camera(), chessboard(), v, glm::scale(glm::dmat4(1.0), glm::dvec3(2.0)));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message,
              HasSubstr("locate virtual from x.png: board_to_world is not a rigid transform"));
}

TEST(LocateCamera, RefusesASymmetricChessboard) {
  BoardView v;
  v.source = "floor.png";
  v.image_points.assign(8, glm::dvec2(1, 1));
  v.board_points.assign(8, glm::dvec3(0));
  BoardSpec board = chessboard();
  board.squares_x = 8;  // 8 + 6 even: the same board turned 180°
  auto r = locate_camera(virtual_camera(), board, v, glm::dmat4(1.0));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("a 8x6 chessboard looks the same turned by 180 degrees"));
}

}  // namespace
}  // namespace rhp::acquire
