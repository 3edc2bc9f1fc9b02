#include "rhp/acquire/blob_tracker.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace rhp::acquire {

namespace {

// The whites of the eyes: bright and nearly colourless.
constexpr int kEyeWhiteMinValue = 150, kEyeWhiteMaxSaturation = 60;

constexpr std::array<std::string_view, kBlobClassCount> kClassNames = {"skin", "shirt", "trousers", "shoes"};

cv::Mat wrap(const ImageView& image) {
  const int type = image.channels == 4 ? CV_8UC4 : image.channels == 3 ? CV_8UC3 : CV_8UC1;
  // OpenCV takes a non-const pointer but only reads the input here.
  return cv::Mat(image.height, image.width, type, const_cast<std::uint8_t*>(image.pixels.data()),
                 image.stride);
}

// inRange with hue wrap-around: two ranges OR'ed when lo > hi.
void in_range(const cv::Mat& hsv, const HsvRange& r, cv::Mat& mask, cv::Mat& scratch) {
  if (r.h_lo <= r.h_hi) {
    cv::inRange(hsv, cv::Scalar(r.h_lo, r.s_lo, r.v_lo), cv::Scalar(r.h_hi, r.s_hi, r.v_hi), mask);
    return;
  }
  cv::inRange(hsv, cv::Scalar(r.h_lo, r.s_lo, r.v_lo), cv::Scalar(179, r.s_hi, r.v_hi), mask);
  cv::inRange(hsv, cv::Scalar(0, r.s_lo, r.v_lo), cv::Scalar(r.h_hi, r.s_hi, r.v_hi), scratch);
  cv::bitwise_or(mask, scratch, mask);
}

std::uint8_t clamp_u8(double v, double hi) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, static_cast<long>(hi)));
}

}  // namespace

std::string_view blob_class_name(BlobClass c) { return kClassNames[static_cast<int>(c)]; }

bool HsvRange::contains(std::uint8_t h, std::uint8_t s, std::uint8_t v) const {
  const bool hue = h_lo <= h_hi ? (h >= h_lo && h <= h_hi) : (h >= h_lo || h <= h_hi);
  return hue && s >= s_lo && s <= s_hi && v >= v_lo && v <= v_hi;
}

ColourModel ColourModel::defaults() {
  ColourModel m;
  // Skin: red-orange hues, moderate saturation, lit or in shade; brown leather
  // of the same hue is far more saturated.
  m[BlobClass::skin] = HsvRange{172, 25, 35, 150, 60, 255};
  // The human pack's clothes: a blue shirt, slate trousers, brown shoes.
  m[BlobClass::shirt] = HsvRange{95, 125, 130, 255, 40, 255};
  m[BlobClass::trousers] = HsvRange{95, 135, 40, 125, 15, 110};
  m[BlobClass::shoes] = HsvRange{0, 25, 130, 255, 15, 140};
  return m;
}

Expected<HsvRange> learn_range(std::span<const HsvSample> samples, std::string_view what) {
  if (samples.size() < kMinLearnSamples) {
    return fail("acquire: cannot learn the colour of " + std::string(what) + ": " +
                std::to_string(samples.size()) + " samples, need at least " +
                std::to_string(kMinLearnSamples) +
                " (is the person standing in the calibration pose where the cameras see them?)");
  }
  // Hue lives on a circle of 180: centre the samples on their circular mean
  // so a red cluster (170..10) is one interval.
  double sx = 0.0, sy = 0.0;
  for (const HsvSample& p : samples) {
    const double a = p.h * (2.0 * std::numbers::pi / 180.0);
    sx += std::cos(a);
    sy += std::sin(a);
  }
  double mean_h = std::atan2(sy, sx) * (180.0 / (2.0 * std::numbers::pi));
  if (mean_h < 0) mean_h += 180.0;
  std::vector<double> dh, s, v;
  dh.reserve(samples.size());
  s.reserve(samples.size());
  v.reserve(samples.size());
  for (const HsvSample& p : samples) {
    double d = p.h - mean_h;
    if (d > 90.0) d -= 180.0;
    if (d < -90.0) d += 180.0;
    dh.push_back(d);
    s.push_back(p.s);
    v.push_back(p.v);
  }
  auto percentile = [](std::vector<double>& xs, double q) {
    const auto k = static_cast<std::size_t>(q * static_cast<double>(xs.size() - 1));
    std::nth_element(xs.begin(), xs.begin() + static_cast<std::ptrdiff_t>(k), xs.end());
    return xs[k];
  };
  constexpr double kHueMargin = 4.0, kMargin = 25.0;
  const double h_lo = percentile(dh, 0.05) - kHueMargin, h_hi = percentile(dh, 0.95) + kHueMargin;
  HsvRange r;
  if (h_hi - h_lo >= 179.0) {
    r.h_lo = 0;
    r.h_hi = 179;
  } else {
    auto wrap_hue = [](double h) {
      h = std::fmod(h, 180.0);
      if (h < 0) h += 180.0;
      return static_cast<std::uint8_t>(std::min(179.0, std::floor(h)));
    };
    r.h_lo = wrap_hue(mean_h + h_lo);
    r.h_hi = wrap_hue(mean_h + h_hi);
  }
  r.s_lo = clamp_u8(percentile(s, 0.05) - kMargin, 255);
  r.s_hi = clamp_u8(percentile(s, 0.95) + kMargin, 255);
  r.v_lo = clamp_u8(percentile(v, 0.05) - kMargin, 255);
  r.v_hi = clamp_u8(percentile(v, 0.95) + kMargin, 255);
  return r;
}

void sample_hsv(const ImageView& image, glm::vec2 centre, int half, std::vector<HsvSample>& out) {
  if (image.channels != 3 && image.channels != 4) return;
  const int cx = static_cast<int>(std::lround(centre.x)), cy = static_cast<int>(std::lround(centre.y));
  const cv::Rect window =
      cv::Rect(cx - half, cy - half, 2 * half + 1, 2 * half + 1) & cv::Rect(0, 0, image.width, image.height);
  if (window.empty()) return;
  cv::Mat bgr;
  if (image.channels == 4) {
    cv::cvtColor(wrap(image)(window), bgr, cv::COLOR_RGBA2BGR);
  } else {
    bgr = wrap(image)(window);
  }
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  for (int y = 0; y < hsv.rows; ++y) {
    const auto* row = hsv.ptr<cv::Vec3b>(y);
    for (int x = 0; x < hsv.cols; ++x) out.push_back(HsvSample{row[x][0], row[x][1], row[x][2]});
  }
}

struct BlobTracker::Scratch {
  ColourModel colours;
  BlobTrackerOptions options;
  cv::Mat bgr, hsv, mask, tmp, kernel, dist;
  std::array<cv::Mat, kBlobClassCount> masks;
  std::vector<std::vector<cv::Point>> contours;
  std::vector<std::pair<float, int>> order;  // (area, contour index)
  std::array<int, CameraBlobs::kMaxBlobsPerClass> skin_contour{};
  std::vector<std::vector<cv::Point>> skin_contours;
  cv::Mat filled;
};

BlobTracker::BlobTracker(ColourModel colours, BlobTrackerOptions options) : s_(std::make_unique<Scratch>()) {
  s_->colours = colours;
  s_->options = options;
  s_->kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
}
BlobTracker::BlobTracker(BlobTracker&&) noexcept = default;
BlobTracker& BlobTracker::operator=(BlobTracker&&) noexcept = default;
BlobTracker::~BlobTracker() = default;

const ColourModel& BlobTracker::colours() const { return s_->colours; }
void BlobTracker::set_colours(const ColourModel& colours) { s_->colours = colours; }

Status BlobTracker::detect(const ImageView& image, std::string_view source, CameraBlobs& out,
                           std::optional<PixelRect> region) {
  out = CameraBlobs{};
  if ((image.channels != 3 && image.channels != 4) || image.width <= 0 || image.height <= 0 ||
      image.stride < static_cast<std::size_t>(image.width * image.channels) ||
      image.pixels.size() < image.stride * static_cast<std::size_t>(image.height - 1) +
                                static_cast<std::size_t>(image.width * image.channels)) {
    return fail("acquire: " + std::string(source) + ": not a " + std::to_string(image.width) + "x" +
                std::to_string(image.height) + " BGR or RGBA image (" + std::to_string(image.channels) +
                " channels, stride " + std::to_string(image.stride) + ", " +
                std::to_string(image.pixels.size()) + " bytes)");
  }
  Scratch& s = *s_;
  // Everything below works in the region's coordinates; the results are moved
  // back to the image's at the end.
  cv::Rect window(0, 0, image.width, image.height);
  if (region) window &= cv::Rect(region->x, region->y, region->width, region->height);
  if (window.width <= 0 || window.height <= 0) return {};
  try {
    const cv::Mat src = wrap(image)(window);
    if (image.channels == 4) {
      cv::cvtColor(src, s.bgr, cv::COLOR_RGBA2BGR);
      cv::cvtColor(s.bgr, s.hsv, cv::COLOR_BGR2HSV);
    } else {
      cv::cvtColor(src, s.hsv, cv::COLOR_BGR2HSV);
    }
    for (int c = 0; c < kBlobClassCount; ++c) {
      cv::Mat& mask = s.masks[static_cast<std::size_t>(c)];
      in_range(s.hsv, s.colours.ranges[static_cast<std::size_t>(c)], mask, s.tmp);
      if (s.options.open) cv::morphologyEx(mask, mask, cv::MORPH_OPEN, s.kernel);
      // OpenCV 4 no longer modifies findContours' input, so the mask is kept as is
      // for the distance transform and the face features below.
      cv::findContours(mask, s.contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      s.order.clear();
      for (std::size_t i = 0; i < s.contours.size(); ++i) {
        const double area = cv::contourArea(s.contours[i]);
        if (area >= s.options.min_area) s.order.emplace_back(static_cast<float>(area), static_cast<int>(i));
      }
      std::sort(s.order.begin(), s.order.end(),
                [](const auto& a, const auto& b) { return a.first > b.first; });
      CameraBlobs::ClassBlobs& cls = out.classes[static_cast<std::size_t>(c)];
      const auto keep = std::min<std::size_t>(s.order.size(), CameraBlobs::kMaxBlobsPerClass);
      if (c == static_cast<int>(BlobClass::skin)) s.skin_contours.resize(keep);
      for (std::size_t k = 0; k < keep; ++k) {
        const auto& contour = s.contours[static_cast<std::size_t>(s.order[k].second)];
        const cv::Moments m = cv::moments(contour);
        if (m.m00 <= 0.0) continue;
        Blob& b = cls.blobs[static_cast<std::size_t>(cls.count)];
        b.centroid = glm::vec2(static_cast<float>(m.m10 / m.m00), static_cast<float>(m.m01 / m.m00));
        b.area = static_cast<float>(m.m00);
        const cv::Rect r = cv::boundingRect(contour);
        b.box = PixelRect{r.x, r.y, r.width, r.height};
        if (c == static_cast<int>(BlobClass::skin))
          s.skin_contours[static_cast<std::size_t>(cls.count)] = contour;
        ++cls.count;
      }
      // The thickest point of the largest shirt / trousers blob.
      if ((c == static_cast<int>(BlobClass::shirt) || c == static_cast<int>(BlobClass::trousers)) &&
          cls.count > 0) {
        const PixelRect& pr = cls.blobs[0].box;
        const cv::Rect roi(pr.x, pr.y, pr.width, pr.height);
        cv::distanceTransform(mask(roi), s.dist, cv::DIST_L2, 3);
        cv::Point at;
        cv::minMaxLoc(s.dist, nullptr, nullptr, nullptr, &at);
        const glm::vec2 core(static_cast<float>(at.x + roi.x), static_cast<float>(at.y + roi.y));
        if (c == static_cast<int>(BlobClass::shirt)) {
          out.has_torso_core = true;
          out.torso_core = core;
        } else {
          out.has_hips_core = true;
          out.hips_core = core;
        }
      }
    }
    // Face features: what is inside a skin blob's outline but is not skin.
    const CameraBlobs::ClassBlobs& skin = out[BlobClass::skin];
    const cv::Mat& skin_mask = s.masks[static_cast<int>(BlobClass::skin)];
    for (int k = 0; k < skin.count; ++k) {
      const PixelRect& pr = skin.blobs[static_cast<std::size_t>(k)].box;
      const cv::Rect roi(pr.x, pr.y, pr.width, pr.height);
      s.filled.create(roi.size(), CV_8UC1);
      s.filled.setTo(0);
      cv::drawContours(s.filled, s.skin_contours, k, cv::Scalar(255), cv::FILLED, cv::LINE_8, cv::noArray(),
                       0, cv::Point(-roi.x, -roi.y));
      cv::bitwise_not(skin_mask(roi), s.tmp);
      cv::bitwise_and(s.filled, s.tmp, s.filled);
      // Only the whites of the eyes: shadows under the chin and nose are holes
      // in the skin too, and would pull the face toward a camera below it.
      cv::inRange(s.hsv(roi), cv::Scalar(0, 0, kEyeWhiteMinValue),
                  cv::Scalar(179, kEyeWhiteMaxSaturation, 255), s.tmp);
      cv::bitwise_and(s.filled, s.tmp, s.filled);
      const cv::Moments m = cv::moments(s.filled, true);
      if (m.m00 > 0.0) {
        out.face_features[static_cast<std::size_t>(k)] =
            glm::vec2(static_cast<float>(m.m10 / m.m00 + roi.x), static_cast<float>(m.m01 / m.m00 + roi.y));
        out.face_feature_area[static_cast<std::size_t>(k)] = static_cast<float>(m.m00);
      }
    }
  } catch (const cv::Exception& e) {
    return fail("acquire: " + std::string(source) + ": OpenCV failed on the frame: " + e.what());
  }
  if (window.x != 0 || window.y != 0) {
    const glm::vec2 d(static_cast<float>(window.x), static_cast<float>(window.y));
    for (auto& cls : out.classes) {
      for (int i = 0; i < cls.count; ++i) {
        Blob& b = cls.blobs[static_cast<std::size_t>(i)];
        b.centroid += d;
        b.box.x += window.x;
        b.box.y += window.y;
      }
    }
    out.torso_core += d;
    out.hips_core += d;
    for (std::size_t k = 0; k < out.face_features.size(); ++k)
      if (out.face_feature_area[k] > 0.0f) out.face_features[k] += d;
  }
  return {};
}

void set_vision_threads(int threads) { cv::setNumThreads(threads); }

int baseline_blob_front_end(const ImageView& bgr) {
  static thread_local cv::Mat hsv, mask;
  static thread_local std::vector<std::vector<cv::Point>> contours;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::cvtColor(wrap(bgr), hsv, cv::COLOR_BGR2HSV);
  int found = 0;
  for (int c = 0; c < 5; ++c) {
    const auto lo = static_cast<double>(c * 30);
    cv::inRange(hsv, cv::Scalar(lo, 60, 60), cv::Scalar(lo + 25, 255, 255), mask);
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    for (const auto& contour : contours) found += cv::moments(contour).m00 > 0.0 ? 1 : 0;
  }
  return found;
}

}  // namespace rhp::acquire
