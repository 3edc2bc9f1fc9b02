#include "rhp/acquire/camera_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>
#include <string>

namespace rhp::acquire {
namespace {

using ::testing::HasSubstr;

CameraModel simple_camera() {
  CameraModel c;
  c.name = "simple";
  c.width = 640;
  c.height = 480;
  c.fx = 500;
  c.fy = 510;
  c.cx = 320;
  c.cy = 240;
  return c;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rhp_camera_model_" + name)).string();
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// The game's look-at camera, re-derived here with glm (acquire may not link
// game): clip = perspective · lookAt · world, pixels with centres at +0.5.
std::optional<glm::dvec2> gl_to_pixels(glm::dvec3 eye, glm::dvec3 target, glm::dvec3 up, double fov_deg,
                                       int w, int h, glm::dvec3 world) {
  const glm::dmat4 view = glm::lookAt(eye, target, up);
  const glm::dmat4 proj = glm::perspective(glm::radians(fov_deg), double(w) / h, 0.1, 100.0);
  const glm::dvec4 clip = proj * view * glm::dvec4(world, 1.0);
  if (clip.w <= 1e-6) return std::nullopt;
  return glm::dvec2((clip.x / clip.w * 0.5 + 0.5) * w, (0.5 - clip.y / clip.w * 0.5) * h);
}

TEST(CameraModel, ProjectsLikeAHandComputedPinhole) {
  const CameraModel c = simple_camera();
  // x_cam = (0.2, -0.1, 2): u = 500 * 0.1 + 320, v = 510 * -0.05 + 240.
  const auto p = project(c, {0.2, -0.1, 2.0});
  ASSERT_TRUE(p.has_value());
  EXPECT_DOUBLE_EQ(p->x, 370.0);
  EXPECT_DOUBLE_EQ(p->y, 214.5);
}

TEST(CameraModel, ProjectAppliesExtrinsicsAndDistortion) {
  CameraModel c = simple_camera();
  c.translation = {0, 0, 1};  // the world origin is 1 m in front
  c.distortion = {0.1, 0, 0, 0, 0};
  // world (0.5, 0, 1) → cam (0.5, 0, 2): x' = 0.25, r² = 0.0625, radial 1.00625.
  const auto p = project(c, {0.5, 0, 1});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x, 500 * 0.25 * 1.00625 + 320, 1e-12);
  EXPECT_NEAR(p->y, 240.0, 1e-12);
}

TEST(CameraModel, ProjectRefusesPointsBehindTheCamera) {
  const CameraModel c = simple_camera();
  EXPECT_FALSE(project(c, {0, 0, -1}).has_value());
  EXPECT_FALSE(project(c, {1, 0, 0}).has_value());
}

TEST(CameraModel, CameraCentreIsMinusRTransposeT) {
  const CameraModel c = camera_from_look_at("c", 640, 480, 50, {1, 2, 3}, {0, 1, 0}, {0, 1, 0});
  const glm::dvec3 centre = camera_centre(c);
  EXPECT_NEAR(centre.x, 1, 1e-12);
  EXPECT_NEAR(centre.y, 2, 1e-12);
  EXPECT_NEAR(centre.z, 3, 1e-12);
}

TEST(CameraModel, ProjectionMatrixRowsGiveTheUndistortedPixel) {
  const CameraModel c = camera_from_look_at("c", 640, 480, 50, {1, 1.6, 4}, {0, 1, 0}, {0, 1, 0});
  const glm::dmat3x4 p = projection_matrix(c);
  const glm::dvec3 world(0.3, 1.2, -0.4);
  const glm::dvec3 h = glm::dvec4(world, 1.0) * p;
  const auto expected = project(c, world);
  ASSERT_TRUE(expected.has_value());
  EXPECT_NEAR(h.x / h.z, expected->x, 1e-9);
  EXPECT_NEAR(h.y / h.z, expected->y, 1e-9);
}

TEST(CameraModel, UndistortPixelInvertsProjectDistortion) {
  CameraModel c = simple_camera();
  c.distortion = {-0.2, 0.05, 0.001, -0.002, 0};
  const glm::dvec3 world(0.4, 0.3, 2.0);
  const auto distorted = project(c, world);
  ASSERT_TRUE(distorted.has_value());
  const glm::dvec2 ideal = undistort_pixel(c, *distorted);
  EXPECT_NEAR(ideal.x, 500 * 0.2 + 320, 1e-3);
  EXPECT_NEAR(ideal.y, 510 * 0.15 + 240, 1e-3);
  // No distortion: the pixel itself.
  const glm::dvec2 same = undistort_pixel(simple_camera(), {12.25, 400.5});
  EXPECT_EQ(same, glm::dvec2(12.25, 400.5));
}

TEST(CameraModel, LookAtCameraAgreesWithGlLookAtAndPerspective) {
  struct Case {
    glm::dvec3 eye, target;
    double fov;
    int w, h;
  };
  const Case cases[] = {{{0, 1.6, 5}, {0, 1, 0}, 50, 640, 480},
                        {{2.5, 2.0, 3.0}, {-0.5, 0.8, 0.2}, 60, 1280, 720},
                        {{-3, 1.2, -2}, {0, 1.4, 0}, 35, 320, 240}};
  const glm::dvec3 up(0, 1, 0);
  const glm::dvec3 points[] = {{0, 1, 0}, {0.4, 1.7, 0.3}, {-0.6, 0.2, -0.5}, {1.0, 2.0, 0.8}};
  for (const Case& k : cases) {
    const CameraModel c = camera_from_look_at("look", k.w, k.h, k.fov, k.eye, k.target, up);
    for (const glm::dvec3& pt : points) {
      const auto gl = gl_to_pixels(k.eye, k.target, up, k.fov, k.w, k.h, pt);
      const auto cv = project(c, pt);
      ASSERT_TRUE(gl.has_value());
      ASSERT_TRUE(cv.has_value());
      // OpenCV puts pixel centres at integers, to_pixels at +0.5.
      EXPECT_NEAR(cv->x + 0.5, gl->x, 1e-6);
      EXPECT_NEAR(cv->y + 0.5, gl->y, 1e-6);
    }
    // Behind the eye: both refuse.
    const glm::dvec3 behind = k.eye + (k.eye - k.target);
    EXPECT_FALSE(project(c, behind).has_value());
    EXPECT_FALSE(gl_to_pixels(k.eye, k.target, up, k.fov, k.w, k.h, behind).has_value());
  }
}

TEST(CameraRig, YamlRoundTripIsExact) {
  CameraModel a = camera_from_look_at("front", 640, 480, 50, {0.1, 1.6, 2.5}, {0, 1.1, 0}, {0, 1, 0});
  a.fx = 514.7126534128761;
  a.distortion = {-0.123456789012345, 0.0123, 1e-4, -3.3e-5, 0.000987654321};
  a.reprojection_error_px = 0.2137;
  CameraModel b = camera_from_look_at("left-side 2", 1280, 720, 62.5, {-2.2, 1.4, 0.7}, {0, 1, 0}, {0, 1, 0});
  const std::vector<CameraModel> rig{a, b};
  const std::string path = temp_path("roundtrip.yaml");
  ASSERT_TRUE(save_cameras(path, rig).ok());
  auto loaded = load_cameras(path);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  ASSERT_EQ(loaded->size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const CameraModel& x = rig[i];
    const CameraModel& y = (*loaded)[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.fx, y.fx);
    EXPECT_EQ(x.fy, y.fy);
    EXPECT_EQ(x.cx, y.cx);
    EXPECT_EQ(x.cy, y.cy);
    EXPECT_EQ(x.distortion, y.distortion);
    EXPECT_EQ(x.rotation, y.rotation);
    EXPECT_EQ(x.translation, y.translation);
    EXPECT_EQ(x.reprojection_error_px, y.reprojection_error_px);
  }
}

// One camera entry with the given overrides of the well-formed text.
std::string camera_yaml(const std::string& matrix = "[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]",
                        const std::string& rotation =
                            "rows: 3\n      cols: 3\n      dt: d\n      data: [ 1., 0., "
                            "0., 0., 1., 0., 0., 0., 1. ]",
                        bool with_translation = true) {
  std::string s =
      "  - name: \"cam\"\n"
      "    image_width: 640\n"
      "    image_height: 480\n"
      "    camera_matrix: !!opencv-matrix\n"
      "      rows: 3\n      cols: 3\n      dt: d\n      data: " +
      matrix +
      "\n"
      "    distortion_coefficients: !!opencv-matrix\n"
      "      rows: 1\n      cols: 5\n      dt: d\n      data: [ 0., 0., 0., 0., 0. ]\n"
      "    rotation: !!opencv-matrix\n      " +
      rotation + "\n";
  if (with_translation)
    s += "    translation: !!opencv-matrix\n      rows: 3\n      cols: 1\n      dt: d\n      data: [ 0., 0., "
         "1. ]\n";
  s += "    reprojection_error: 0.25\n";
  return s;
}

std::string rig_yaml(const std::string& cameras) { return "%YAML:1.0\n---\ncameras:\n" + cameras; }

TEST(CameraRig, LoadsAWellFormedHandWrittenFile) {
  const std::string path = write_file("good.yaml", rig_yaml(camera_yaml()));
  auto rig = load_cameras(path);
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  ASSERT_EQ(rig->size(), 1u);
  EXPECT_EQ((*rig)[0].name, "cam");
  EXPECT_EQ((*rig)[0].fx, 500.0);
  EXPECT_EQ((*rig)[0].translation, glm::dvec3(0, 0, 1));
}

TEST(CameraRig, AcceptsARodriguesRotation) {
  const std::string path =
      write_file("rodrigues.yaml",
                 rig_yaml(camera_yaml(
                     "[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]",
                     "rows: 3\n      cols: 1\n      dt: d\n      data: [ 0., 1.5707963267948966, 0. ]")));
  auto rig = load_cameras(path);
  ASSERT_TRUE(rig.ok()) << rig.error().message;
  // 90° about y: camera x axis = world -z... R maps world x to camera -z.
  EXPECT_NEAR((*rig)[0].rotation[0][2], -1.0, 1e-12);
}

TEST(CameraRig, RefusesAMissingKey) {
  const std::string path =
      write_file("missing.yaml", rig_yaml(camera_yaml("[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]",
                                                      "rows: 3\n      cols: 3\n      dt: d\n      data: [ "
                                                      "1., 0., 0., 0., 1., 0., 0., 0., 1. ]",
                                                      false)));
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("missing.yaml: camera 0: 'translation': missing key"));
}

TEST(CameraRig, RefusesAWrongSizedCameraMatrix) {
  std::string text = rig_yaml(camera_yaml("[ 500., 0., 320., 0., 500., 240. ]"));
  text.replace(text.find("rows: 3"), 7, "rows: 2");
  const std::string path = write_file("two_by_three.yaml", text);
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message,
              HasSubstr("two_by_three.yaml: camera 0: 'camera_matrix': is 2x3, want 3x3"));
}

// OpenCV allocates a matrix's declared size before reading its data: a file
// declaring a huge one must be refused before that (the fuzzer's find).
TEST(CameraRig, RefusesAHugeMatrixBeforeAllocatingIt) {
  std::string text = rig_yaml(camera_yaml("[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]"));
  text.replace(text.find("rows: 3"), 7, "rows: 100000");
  text.replace(text.find("cols: 3"), 7, "cols: 100000");
  const std::string path = write_file("huge.yaml", text);
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(
      rig.error().message,
      HasSubstr("huge.yaml: camera 0: 'camera_matrix': a matrix needs integer rows and cols of 1..5"));
}

TEST(CameraRig, RefusesAMirrorAsRotation) {
  const std::string path = write_file(
      "mirror.yaml",
      rig_yaml(camera_yaml("[ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]",
                           "rows: 3\n      cols: 3\n      dt: d\n      data: [ -1., 0., 0., 0., 1., "
                           "0., 0., 0., 1. ]")));
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("mirror.yaml: camera 0: 'rotation': not a rotation (det -1"));
}

TEST(CameraRig, RefusesAZeroFocalLength) {
  const std::string path =
      write_file("focal0.yaml", rig_yaml(camera_yaml("[ 0., 0., 320., 0., 500., 240., 0., 0., 1. ]")));
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("focal0.yaml: camera 0: 'camera_matrix': focal length fx=0"));
}

TEST(CameraRig, RefusesMoreThanEightCameras) {
  std::string cams;
  for (int i = 0; i < 9; ++i) cams += camera_yaml();
  const std::string path = write_file("nine.yaml", rig_yaml(cams));
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("nine.yaml: 'cameras' has 9 entries, at most 8"));
  // Saving nine is refused too.
  const std::vector<CameraModel> nine(9, simple_camera());
  const Status saved = save_cameras(temp_path("nine_out.yaml"), nine);
  ASSERT_FALSE(saved.ok());
  EXPECT_THAT(saved.error().message, HasSubstr("9 cameras, at most 8"));
}

TEST(CameraRig, RefusesAFileThatIsNotYaml) {
  const std::string path = write_file("garbage.yaml", "\x01\x02 {{{ [[[ this : is : not : yaml\n\t- ]\n");
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("garbage.yaml: cannot open as YAML: yaml-cpp: error at line 1"));
}

TEST(CameraRig, RefusesYamlWithoutCameras) {
  const std::string path = write_file("nocams.yaml", "%YAML:1.0\n---\nsomething: 3\n");
  auto rig = load_cameras(path);
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("nocams.yaml: missing key 'cameras'"));
}

TEST(CameraRig, RefusesANameThatWouldNotSurviveARoundTrip) {
  std::string text = rig_yaml(camera_yaml());
  text.replace(text.find("\"cam\""), 5, "\"a:\\tb\"");
  auto rig = load_cameras(write_file("badname.yaml", text));
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("badname.yaml: camera 0: 'name': want 1..64 of"));
  CameraModel c = simple_camera();
  c.name = "line\nbreak";
  const std::vector<CameraModel> one{c};
  const Status saved = save_cameras(temp_path("badname_out.yaml"), one);
  ASSERT_FALSE(saved.ok());
  EXPECT_THAT(saved.error().message, HasSubstr("camera 0: name 'line"));
}

TEST(CameraRig, RefusesAMissingFile) {
  auto rig = load_cameras("/nonexistent/rig.yaml");
  ASSERT_FALSE(rig.ok());
  EXPECT_THAT(rig.error().message, HasSubstr("/nonexistent/rig.yaml: no such file"));
}

}  // namespace
}  // namespace rhp::acquire
