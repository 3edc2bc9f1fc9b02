#include "rhp/acquire/camera_model.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <iterator>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "rhp/acquire/opencv_bridge.h"

namespace rhp::acquire {

namespace {

// Rotations written by hand or by other tools carry rounding; 1e-6 lets through
// a matrix printed with ~7 significant digits and refuses anything that is
// visibly not a rotation (a scale, a shear, a mirror).
constexpr double kRotationTolerance = 1e-6;

// Names go into logs, the HUD and back into YAML: keep them to a short run of
// plain characters so every name survives a save and load unchanged.
constexpr std::size_t kMaxNameLength = 64;

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
           ch == '-' || ch == '.' || ch == ' ';
  });
}

std::string where(const std::string& path, std::size_t index, const char* key) {
  return path + ": camera " + std::to_string(index) + ": '" + key + "'";
}

// A matrix node (OpenCV's !!opencv-matrix: rows, cols, dt, data) as CV_64F,
// or an error naming the file, camera and key. The size is checked before
// anything is allocated: a rig's matrices are at most 3x3 (or 1x5 / 5x1).
Expected<cv::Mat> read_matrix(const YAML::Node& cam, const std::string& path, std::size_t index,
                              const char* key) {
  const YAML::Node node = cam[key];
  if (!node) return fail(where(path, index, key) + ": missing key");
  if (!node.IsMap()) return fail(where(path, index, key) + ": not an !!opencv-matrix");
  constexpr int kMaxMatrixSide = 5;
  int rows = 0, cols = 0;
  try {
    rows = node["rows"].as<int>();
    cols = node["cols"].as<int>();
  } catch (const YAML::Exception&) {
    rows = cols = 0;
  }
  if (rows < 1 || cols < 1 || rows > kMaxMatrixSide || cols > kMaxMatrixSide) {
    return fail(where(path, index, key) + ": a matrix needs integer rows and cols of 1.." +
                std::to_string(kMaxMatrixSide));
  }
  const YAML::Node data = node["data"];
  if (!data || !data.IsSequence() || data.size() != static_cast<std::size_t>(rows * cols)) {
    return fail(where(path, index, key) + ": 'data' must be a sequence of " + std::to_string(rows * cols) +
                " numbers");
  }
  cv::Mat d(rows, cols, CV_64F);
  for (int i = 0; i < rows * cols; ++i) {
    double v = 0.0;
    try {
      v = data[static_cast<std::size_t>(i)].as<double>();
    } catch (const YAML::Exception&) {
      return fail(where(path, index, key) + ": entry " + std::to_string(i) + " is not a number");
    }
    if (!std::isfinite(v)) return fail(where(path, index, key) + ": non-finite entry");
    d.at<double>(i / cols, i % cols) = v;
  }
  return d;
}

std::string size_text(const cv::Mat& m) { return std::to_string(m.rows) + "x" + std::to_string(m.cols); }

bool is_vector3(const cv::Mat& m) { return (m.rows == 3 && m.cols == 1) || (m.rows == 1 && m.cols == 3); }

Expected<int> read_int(const YAML::Node& cam, const std::string& path, std::size_t index, const char* key) {
  const YAML::Node node = cam[key];
  if (!node) return fail(where(path, index, key) + ": missing key");
  try {
    if (node.IsScalar()) return node.as<int>();
  } catch (const YAML::Exception&) {
  }
  return fail(where(path, index, key) + ": not an integer");
}

Expected<CameraModel> read_camera(const YAML::Node& cam, const std::string& path, std::size_t index) {
  if (!cam.IsMap()) return fail(path + ": camera " + std::to_string(index) + ": not a map");
  CameraModel c;
  const YAML::Node name = cam["name"];
  if (!name) return fail(where(path, index, "name") + ": missing key");
  if (!name.IsScalar()) return fail(where(path, index, "name") + ": not a string");
  c.name = name.Scalar();
  if (!valid_name(c.name) || c.name.front() == ' ' || c.name.back() == ' ')
    return fail(where(path, index, "name") + ": want 1.." + std::to_string(kMaxNameLength) +
                " of A-Z a-z 0-9 _ - . and inner spaces");

  auto width = read_int(cam, path, index, "image_width");
  if (!width) return width.error();
  auto height = read_int(cam, path, index, "image_height");
  if (!height) return height.error();
  if (*width <= 0 || *height <= 0)
    return fail(where(path, index, "image_width") + ": image size " + std::to_string(*width) + "x" +
                std::to_string(*height) + " is not positive");
  c.width = *width;
  c.height = *height;

  auto k = read_matrix(cam, path, index, "camera_matrix");
  if (!k) return k.error();
  if (k->rows != 3 || k->cols != 3)
    return fail(where(path, index, "camera_matrix") + ": is " + size_text(*k) + ", want 3x3");
  c.fx = k->at<double>(0, 0);
  c.fy = k->at<double>(1, 1);
  c.cx = k->at<double>(0, 2);
  c.cy = k->at<double>(1, 2);
  if (!(c.fx > 0) || !(c.fy > 0))
    return fail(where(path, index, "camera_matrix") + ": focal length fx=" + std::to_string(c.fx) +
                " fy=" + std::to_string(c.fy) + " is not positive");

  auto d = read_matrix(cam, path, index, "distortion_coefficients");
  if (!d) return d.error();
  const int n = static_cast<int>(d->total());
  if ((d->rows != 1 && d->cols != 1) || (n != 4 && n != 5))
    return fail(where(path, index, "distortion_coefficients") + ": is " + size_text(*d) +
                ", want 1x5 or 5x1 (k1 k2 p1 p2 k3) or 4 terms");
  for (int i = 0; i < n; ++i) c.distortion[static_cast<std::size_t>(i)] = d->ptr<double>(0)[i];

  auto r = read_matrix(cam, path, index, "rotation");
  if (!r) return r.error();
  cv::Mat rot;
  if (r->rows == 3 && r->cols == 3) {
    rot = *r;
  } else if (is_vector3(*r)) {
    cv::Rodrigues(*r, rot);
  } else {
    return fail(where(path, index, "rotation") + ": is " + size_text(*r) +
                ", want 3x3 or a 3x1 / 1x3 Rodrigues vector");
  }
  const cv::Mat err = rot.t() * rot - cv::Mat::eye(3, 3, CV_64F);
  const double det = cv::determinant(rot);
  if (cv::norm(err, cv::NORM_INF) > kRotationTolerance || std::abs(det - 1.0) > kRotationTolerance)
    return fail(where(path, index, "rotation") + ": not a rotation (det " + std::to_string(det) +
                ", |RᵀR − I| " + std::to_string(cv::norm(err, cv::NORM_INF)) + ")");
  c.rotation = detail::to_glm3(rot);

  auto t = read_matrix(cam, path, index, "translation");
  if (!t) return t.error();
  if (!is_vector3(*t))
    return fail(where(path, index, "translation") + ": is " + size_text(*t) + ", want 3x1");
  c.translation = detail::to_glm_vec3(*t);

  const YAML::Node rms = cam["reprojection_error"];
  if (!rms) return fail(where(path, index, "reprojection_error") + ": missing key");
  try {
    c.reprojection_error_px = rms.as<double>();
  } catch (const YAML::Exception&) {
    return fail(where(path, index, "reprojection_error") + ": not a number");
  }
  return c;
}

}  // namespace

std::optional<glm::dvec2> project(const CameraModel& c, glm::dvec3 world) {
  const glm::dvec3 p = c.rotation * world + c.translation;
  if (p.z <= 1e-9) return std::nullopt;
  const double x = p.x / p.z, y = p.y / p.z;
  const double r2 = x * x + y * y;
  const auto& d = c.distortion;  // k1 k2 p1 p2 k3, as cv::projectPoints applies them
  const double radial = 1 + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const double xd = x * radial + 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double yd = y * radial + d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return glm::dvec2(c.fx * xd + c.cx, c.fy * yd + c.cy);
}

glm::dvec3 camera_centre(const CameraModel& c) { return -(glm::transpose(c.rotation) * c.translation); }

glm::dmat3x4 projection_matrix(const CameraModel& c) {
  const glm::dmat3 k(c.fx, 0, 0, 0, c.fy, 0, c.cx, c.cy, 1);  // column-major
  const glm::dmat3 kr = k * c.rotation;
  const glm::dvec3 kt = k * c.translation;
  glm::dmat3x4 p(0.0);
  for (int row = 0; row < 3; ++row) p[row] = glm::dvec4(kr[0][row], kr[1][row], kr[2][row], kt[row]);
  return p;
}

glm::dvec2 undistort_pixel(const CameraModel& c, glm::dvec2 pixel) {
  const bool distorted =
      std::any_of(c.distortion.begin(), c.distortion.end(), [](double v) { return v != 0; });
  if (!distorted) return pixel;
  const cv::Mat k = detail::camera_matrix(c);
  cv::Mat src(1, 1, CV_64FC2), dst;
  src.at<cv::Vec2d>(0, 0) = cv::Vec2d(pixel.x, pixel.y);
  cv::undistortPoints(src, dst, k, detail::distortion(c), cv::noArray(), k);
  const cv::Vec2d out = dst.at<cv::Vec2d>(0, 0);
  return {out[0], out[1]};
}

CameraModel camera_from_look_at(std::string name, int width, int height, double fov_y_degrees, glm::dvec3 eye,
                                glm::dvec3 target, glm::dvec3 up) {
  RHP_ASSERT(width > 0 && height > 0, "camera_from_look_at: image size must be positive");
  RHP_ASSERT(fov_y_degrees > 0 && fov_y_degrees < 180, "camera_from_look_at: fov_y must be in (0, 180)");
  RHP_ASSERT(glm::length(glm::cross(target - eye, up)) > 1e-12,
             "camera_from_look_at: eye == target, or up parallel to the view direction");
  CameraModel c;
  c.name = std::move(name);
  c.width = width;
  c.height = height;
  // glm::perspective scales y by 1 / tan(fov / 2) onto NDC [-1, 1] = height / 2
  // pixels; x gets the same factor divided by the aspect, so pixels are square.
  c.fy = (height / 2.0) / std::tan(glm::radians(fov_y_degrees) / 2.0);
  c.fx = c.fy;
  c.cx = width / 2.0 - 0.5;
  c.cy = height / 2.0 - 0.5;
  const glm::dmat4 view = glm::lookAt(eye, target, up);
  const glm::dmat3 flip(1, 0, 0, 0, -1, 0, 0, 0, -1);
  c.rotation = flip * glm::dmat3(view);
  c.translation = flip * glm::dvec3(view[3]);
  return c;
}

Status save_cameras(const std::string& path, std::span<const CameraModel> cameras) {
  if (cameras.size() > kMaxCameras)
    return fail(path + ": " + std::to_string(cameras.size()) + " cameras, at most " +
                std::to_string(kMaxCameras) + " in a rig");
  for (std::size_t i = 0; i < cameras.size(); ++i)
    if (!valid_name(cameras[i].name) || cameras[i].name.front() == ' ' || cameras[i].name.back() == ' ')
      return fail(path + ": camera " + std::to_string(i) + ": name '" + cameras[i].name + "' must be 1.." +
                  std::to_string(kMaxNameLength) + " of A-Z a-z 0-9 _ - . and inner spaces");
  try {
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) return fail(path + ": cannot open for writing");
    fs << "cameras"
       << "[";
    for (const CameraModel& c : cameras) {
      fs << "{";
      fs << "name" << c.name;
      fs << "image_width" << c.width << "image_height" << c.height;
      fs << "camera_matrix" << detail::camera_matrix(c);
      fs << "distortion_coefficients" << detail::distortion(c);
      fs << "rotation" << detail::to_cv(c.rotation);
      fs << "translation" << detail::to_cv(c.translation);
      fs << "reprojection_error" << c.reprojection_error_px;
      fs << "}";
    }
    fs << "]";
    fs.release();
  } catch (const cv::Exception& e) {
    return fail(path + ": writing the rig failed: " + detail::cv_message(e));
  }
  return {};
}

Expected<std::vector<CameraModel>> parse_cameras(std::string_view text, const std::string& path) {
  if (text.size() > kMaxRigFileBytes)
    return fail(path + ": " + std::to_string(text.size()) + " bytes, a rig file is at most " +
                std::to_string(kMaxRigFileBytes));
  // Rig files are written by OpenCV's FileStorage (so OpenCV reads them too)
  // but read here with yaml-cpp: OpenCV's own YAML reader aborts the process on
  // some malformed documents (found by the camera_rig fuzz target), and a rig
  // file is outside data. OpenCV's "%YAML:1.0" first line is not a standard
  // directive, so it is skipped.
  std::string_view body = text;
  if (body.rfind("%YAML:", 0) == 0) {
    const std::size_t eol = body.find('\n');
    body = eol == std::string_view::npos ? std::string_view() : body.substr(eol + 1);
  }
  std::vector<CameraModel> out;
  try {
    const YAML::Node doc = YAML::Load(std::string(body));
    if (!doc.IsMap()) return fail(path + ": cannot open as YAML (not a map of keys)");
    const YAML::Node cams = doc["cameras"];
    if (!cams) return fail(path + ": missing key 'cameras' (a sequence of cameras)");
    if (!cams.IsSequence()) return fail(path + ": 'cameras' is not a sequence");
    if (cams.size() > kMaxCameras)
      return fail(path + ": 'cameras' has " + std::to_string(cams.size()) + " entries, at most " +
                  std::to_string(kMaxCameras) + " in a rig");
    if (cams.size() == 0) return fail(path + ": 'cameras' is empty");
    for (std::size_t i = 0; i < cams.size(); ++i) {
      auto c = read_camera(cams[i], path, i);
      if (!c) return c.error();
      out.push_back(std::move(*c));
    }
  } catch (const YAML::Exception& e) {
    return fail(path + ": cannot open as YAML: " + e.what());
  } catch (const cv::Exception& e) {
    return fail(path + ": not a rig file: " + detail::cv_message(e));
  }
  return out;
}

Expected<std::vector<CameraModel>> load_cameras(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail(path + ": no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return fail(path + ": cannot read: " + ec.message());
  if (size > kMaxRigFileBytes)
    return fail(path + ": " + std::to_string(size) + " bytes, a rig file is at most " +
                std::to_string(kMaxRigFileBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path + ": cannot open for reading");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_cameras(text, path);
}

}  // namespace rhp::acquire
