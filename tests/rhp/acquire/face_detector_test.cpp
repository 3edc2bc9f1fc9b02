// The detector is tested for loading, refusal and the no-face case only: there
// are no real face images in the repository (nor licence-clear ones to add), so
// a positive detection is not exercised here.
#include "rhp/acquire/face_detector.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace rhp::acquire {
namespace {

using ::testing::HasSubstr;

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(FaceDetector, DebianCascadeIsInstalled) {
  EXPECT_TRUE(std::filesystem::is_regular_file(kDefaultFaceCascade));
}

TEST(FaceDetector, LoadsTheDebianCascade) {
  auto d = FaceDetector::load();
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(d->path(), kDefaultFaceCascade);
}

TEST(FaceDetector, RefusesAMissingFileNamingThePath) {
  auto d = FaceDetector::load("/nonexistent/dir/cascade.xml");
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error().message, HasSubstr("/nonexistent/dir/cascade.xml"));
  EXPECT_THAT(d.error().message, HasSubstr("no such file"));
}

TEST(FaceDetector, RefusesADirectory) {
  auto d = FaceDetector::load(::testing::TempDir());
  ASSERT_FALSE(d.ok());
  EXPECT_THAT(d.error().message, HasSubstr("no such file"));
}

TEST(FaceDetector, RefusesACorruptFileNamingThePath) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"not_xml.xml", "this is not a cascade at all\n"},
      {"empty.xml", ""},
      {"truncated.xml",
       "<?xml version=\"1.0\"?>\n<opencv_storage>\n<cascade type_id=\"opencv-cascade-classifier\">"},
      {"wrong_root.xml",
       "<?xml version=\"1.0\"?>\n<opencv_storage>\n<answer>42</answer>\n</opencv_storage>\n"},
  };
  for (const auto& [name, text] : files) {
    SCOPED_TRACE(name);
    const std::string path = write_temp(name, text);
    auto d = FaceDetector::load(path);
    ASSERT_FALSE(d.ok());
    EXPECT_THAT(d.error().message, HasSubstr(path));
    EXPECT_THAT(d.error().message, HasSubstr("cascade"));
  }
}

TEST(FaceDetector, FindsNothingInABlankImage) {
  auto d = FaceDetector::load();
  ASSERT_TRUE(d.ok()) << d.error().message;
  constexpr int kW = 320, kH = 240;
  const std::vector<std::uint8_t> gray(kW * kH, 0);
  EXPECT_FALSE(d->detect({kW, kH, 1, kW, gray}).has_value());
  const std::vector<std::uint8_t> bgr(kW * kH * 3, 128);
  EXPECT_FALSE(d->detect({kW, kH, 3, kW * 3, bgr}).has_value());
  // A padded stride (as a cropped or aligned camera buffer has) is read correctly.
  const std::vector<std::uint8_t> padded((kW + 16) * kH, 200);
  EXPECT_FALSE(d->detect({kW, kH, 1, kW + 16, padded}, PixelRect{40, 30, 200, 150}).has_value());
}

TEST(FaceDetector, SearchRegionOutsideTheImageFindsNothing) {
  auto d = FaceDetector::load();
  ASSERT_TRUE(d.ok()) << d.error().message;
  const std::vector<std::uint8_t> gray(64 * 48, 90);
  EXPECT_FALSE(d->detect({64, 48, 1, 64, gray}, PixelRect{100, 100, 50, 50}).has_value());
  EXPECT_FALSE(d->detect({64, 48, 1, 64, gray}, PixelRect{10, 10, 0, 20}).has_value());
}

TEST(FaceDetectorDeathTest, MalformedViewAsserts) {
  auto d = FaceDetector::load();
  ASSERT_TRUE(d.ok()) << d.error().message;
  const std::vector<std::uint8_t> few(10, 0);
  EXPECT_DEATH((void)d->detect({64, 48, 1, 64, few}), "fewer pixel bytes");
  EXPECT_DEATH((void)d->detect({64, 48, 4, 256, few}), "1 or 3 channels");
}

TEST(FaceBox, CentreIsTheMiddleOfTheRect) {
  const FaceBox b{{10, 20, 31, 40}, 5};
  EXPECT_DOUBLE_EQ(b.centre().x, 25.5);
  EXPECT_DOUBLE_EQ(b.centre().y, 40.0);
}

TEST(DistanceFromFaceWidth, IsSimilarTriangles) {
  EXPECT_DOUBLE_EQ(distance_from_face_width(90.0, 600.0), 1.0);  // 600 * 0.15 / 90
  EXPECT_DOUBLE_EQ(distance_from_face_width(45.0, 600.0), 2.0);
  EXPECT_DOUBLE_EQ(distance_from_face_width(100.0, 800.0, 0.2), 1.6);
}

TEST(BackProjectCamera, InvertsThePinhole) {
  constexpr double fx = 800, fy = 700, cx = 320, cy = 240;
  const glm::dvec3 p = back_project_camera(fx, fy, cx, cy, {cx + 80.0, cy - 35.0}, 2.0);
  EXPECT_DOUBLE_EQ(p.x, 0.2);   // 80 / 800 * 2
  EXPECT_DOUBLE_EQ(p.y, -0.1);  // −35 / 700 * 2
  EXPECT_DOUBLE_EQ(p.z, 2.0);
  const glm::dvec3 centre = back_project_camera(fx, fy, cx, cy, {cx, cy}, 1.5);
  EXPECT_EQ(centre, glm::dvec3(0.0, 0.0, 1.5));
  // Round trip through the projection.
  const glm::dvec3 q = back_project_camera(fx, fy, cx, cy, {101.25, 377.5}, 3.25);
  EXPECT_NEAR(fx * q.x / q.z + cx, 101.25, 1e-12);
  EXPECT_NEAR(fy * q.y / q.z + cy, 377.5, 1e-12);
}

TEST(OneCameraHead, FaceWidthAndCentreGiveTheHeadPosition) {
  // A face 120 px wide centred 60 px right of the principal point with fx = 600:
  // 0.75 m away, 0.075 m to the camera's right.
  constexpr double fx = 600, fy = 600, cx = 320, cy = 240;
  const FaceBox b{{320, 180, 120, 120}, 8};
  const double z = distance_from_face_width(b.rect.width, fx);
  const glm::dvec3 head = back_project_camera(fx, fy, cx, cy, b.centre(), z);
  EXPECT_DOUBLE_EQ(head.z, 0.75);
  EXPECT_DOUBLE_EQ(head.x, 0.075);
  EXPECT_DOUBLE_EQ(head.y, 0.0);
}

}  // namespace
}  // namespace rhp::acquire
