// Face detection with OpenCV's CascadeClassifier; cv::Exception stops here.
#include "rhp/acquire/face_detector.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <system_error>
#include <vector>

#include "rhp/core/assert.h"
#include "rhp/core/log.h"

namespace rhp::acquire {
namespace {

// detectMultiScale settings: 10 % scale steps and 4 merged neighbours are the
// usual trade between misses and false faces for the default frontal cascade.
constexpr double kScaleFactor = 1.1;
constexpr int kMinNeighbours = 4;
// Smallest face looked for: the cascade's own window is 24 px; smaller boxes
// are mostly noise at webcam resolutions.
constexpr int kMinFacePx = 24;

void check_view(const ImageView& v) {
  RHP_ASSERT(v.channels == 1 || v.channels == 3, "FaceDetector::detect: image must have 1 or 3 channels");
  RHP_ASSERT(v.width > 0 && v.height > 0 && v.width <= kMaxImageDimension && v.height <= kMaxImageDimension,
             "FaceDetector::detect: image size out of range");
  RHP_ASSERT(v.stride >= static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.channels),
             "FaceDetector::detect: stride smaller than a row");
  RHP_ASSERT(v.pixels.size() >= static_cast<std::size_t>(v.height - 1) * v.stride +
                                    static_cast<std::size_t>(v.width) * static_cast<std::size_t>(v.channels),
             "FaceDetector::detect: fewer pixel bytes than width, height and stride need");
}

}  // namespace

struct FaceDetector::Impl {
  std::string path;
  cv::CascadeClassifier cascade;
  cv::Mat gray;       // reused each frame
  cv::Mat equalised;  // reused each frame
  std::vector<cv::Rect> faces;
  std::vector<int> neighbours;
};

FaceDetector::FaceDetector(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FaceDetector::FaceDetector(FaceDetector&&) noexcept = default;
FaceDetector& FaceDetector::operator=(FaceDetector&&) noexcept = default;
FaceDetector::~FaceDetector() = default;

const std::string& FaceDetector::path() const { return impl_->path; }

Expected<FaceDetector> FaceDetector::load(const std::string& cascade_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(cascade_path, ec)) {
    return fail("face cascade " + cascade_path +
                ": no such file (install Debian's opencv-data, or pass the path of a Haar cascade XML)");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = cascade_path;
  try {
    if (!impl->cascade.load(cascade_path) || impl->cascade.empty()) {
      return fail("face cascade " + cascade_path + ": not a readable OpenCV cascade classifier file");
    }
  } catch (const cv::Exception& e) {
    return fail("face cascade " + cascade_path + ": corrupt cascade file: " + e.what());
  }
  return FaceDetector(std::move(impl));
}

std::optional<FaceBox> FaceDetector::detect(const ImageView& image, std::optional<PixelRect> search_region) {
  RHP_ASSERT(impl_ != nullptr, "FaceDetector::detect on a moved-from detector");
  check_view(image);
  cv::Rect roi(0, 0, image.width, image.height);
  if (search_region) {
    roi &= cv::Rect(search_region->x, search_region->y, search_region->width, search_region->height);
    if (roi.width <= 0 || roi.height <= 0) return std::nullopt;
  }
  try {
    // cv::Mat over the caller's bytes: no copy; OpenCV only reads them.
    const cv::Mat whole(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                        const_cast<std::uint8_t*>(image.pixels.data()), image.stride);
    const cv::Mat region = whole(roi);
    if (image.channels == 3) {
      cv::cvtColor(region, impl_->gray, cv::COLOR_BGR2GRAY);
    } else {
      region.copyTo(impl_->gray);
    }
    cv::equalizeHist(impl_->gray, impl_->equalised);
    impl_->faces.clear();
    impl_->neighbours.clear();
    impl_->cascade.detectMultiScale(impl_->equalised, impl_->faces, impl_->neighbours, kScaleFactor,
                                    kMinNeighbours, 0, cv::Size(kMinFacePx, kMinFacePx));
  } catch (const cv::Exception& e) {
    log_warn("acquire", std::string("face detector ") + impl_->path + ": detection failed: " + e.what());
    return std::nullopt;
  }
  if (impl_->faces.empty()) return std::nullopt;
  std::size_t best = 0;
  for (std::size_t i = 1; i < impl_->faces.size(); ++i) {
    if (impl_->faces[i].area() > impl_->faces[best].area()) best = i;
  }
  const cv::Rect& f = impl_->faces[best];
  FaceBox box;
  box.rect = PixelRect{f.x + roi.x, f.y + roi.y, f.width, f.height};
  box.neighbours = best < impl_->neighbours.size() ? impl_->neighbours[best] : 0;
  return box;
}

double distance_from_face_width(double face_width_px, double fx, double face_width_m) {
  RHP_ASSERT(face_width_px > 0.0 && fx > 0.0,
             "distance_from_face_width: widths and focal length must be > 0");
  return fx * face_width_m / face_width_px;
}

glm::dvec3 back_project_camera(double fx, double fy, double cx, double cy, glm::dvec2 pixel, double depth_m) {
  RHP_ASSERT(fx > 0.0 && fy > 0.0, "back_project_camera: focal lengths must be > 0");
  return {(pixel.x - cx) / fx * depth_m, (pixel.y - cy) / fy * depth_m, depth_m};
}

}  // namespace rhp::acquire
