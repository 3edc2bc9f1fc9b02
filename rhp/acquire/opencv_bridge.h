// rhp::acquire internal — conversions between the glm-only public types and
// OpenCV's. Included by acquire's .cpp files only, never by a public header, so
// callers of the module need no OpenCV.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "rhp/acquire/camera_model.h"

namespace rhp::acquire::detail {

// cv::Exception's text without its trailing newline, for an error message.
inline std::string cv_message(const cv::Exception& e) {
  std::string m = e.msg;
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  return m;
}

inline cv::Mat camera_matrix(const CameraModel& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

inline cv::Mat distortion(const CameraModel& c) {
  cv::Mat d(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) d.at<double>(0, i) = c.distortion[static_cast<std::size_t>(i)];
  return d;
}

// glm is column-major: m[col][row]; cv::Mat is row-major.
inline cv::Mat to_cv(const glm::dmat3& m) {
  cv::Mat out(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out.at<double>(r, c) = m[c][r];
  return out;
}

inline glm::dmat3 to_glm3(const cv::Mat& m) {
  glm::dmat3 out(1.0);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[c][r] = m.at<double>(r, c);
  return out;
}

inline cv::Mat to_cv(glm::dvec3 v) { return (cv::Mat_<double>(3, 1) << v.x, v.y, v.z); }

// A 3-vector stored as 3x1 or 1x3, any depth OpenCV converts to double.
inline glm::dvec3 to_glm_vec3(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  const double* p = d.ptr<double>(0);
  if (d.rows == 3) return {d.at<double>(0, 0), d.at<double>(1, 0), d.at<double>(2, 0)};
  return {p[0], p[1], p[2]};
}

}  // namespace rhp::acquire::detail
