#include "rhp/acquire/camera_capture.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

#include "rhp/core/log.h"

namespace rhp::acquire {

namespace {

bool is_device(const std::string& s, int& index) {
  if (!s.empty() && s.find_first_not_of("0123456789") == std::string::npos && s.size() < 4) {
    index = std::atoi(s.c_str());
    return true;
  }
  constexpr std::string_view kDev = "/dev/video";
  if (s.rfind(kDev, 0) == 0 && s.size() > kDev.size() && s.size() < kDev.size() + 4 &&
      s.find_first_not_of("0123456789", kDev.size()) == std::string::npos) {
    index = std::atoi(s.c_str() + kDev.size());
    return true;
  }
  return false;
}

ImageView view_of(const cv::Mat& m) {
  return ImageView{m.cols, m.rows, m.channels(), m.step[0],
                   std::span<const std::uint8_t>(m.data, m.step[0] * static_cast<std::size_t>(m.rows))};
}

// OpenCV's own log is silenced while a file is opened: a missing file is
// probed by every backend in turn (GStreamer, image sequences), each printing
// its failure; ours is the one error that names the file.
class QuietOpenCv {
 public:
  QuietOpenCv() : previous_(cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT)) {}
  ~QuietOpenCv() { cv::utils::logging::setLogLevel(previous_); }
  QuietOpenCv(const QuietOpenCv&) = delete;
  QuietOpenCv& operator=(const QuietOpenCv&) = delete;

 private:
  cv::utils::logging::LogLevel previous_;
};

}  // namespace

struct VideoFrames::State {
  std::vector<std::string> sources;
  std::vector<cv::VideoCapture> captures;
  std::vector<cv::Mat> frames;
  int width = 0, height = 0;
  double fps = 0.0;
};

VideoFrames::VideoFrames(std::unique_ptr<State> s) : s_(std::move(s)) {}
VideoFrames::VideoFrames(VideoFrames&&) noexcept = default;
VideoFrames& VideoFrames::operator=(VideoFrames&&) noexcept = default;
VideoFrames::~VideoFrames() = default;

Expected<VideoFrames> VideoFrames::open(const std::vector<std::string>& sources, int width, int height) {
  if (sources.empty() || sources.size() > static_cast<std::size_t>(kMaxRigCameras)) {
    return fail("acquire: 1 to " + std::to_string(kMaxRigCameras) + " camera sources, not " +
                std::to_string(sources.size()));
  }
  auto s = std::make_unique<State>();
  s->sources = sources;
  try {
    for (const std::string& src : sources) {
      cv::VideoCapture cap;
      int index = 0;
      const bool device = is_device(src, index);
      // A file that is not there is said so without asking OpenCV, whose
      // backends would each probe for it (one, DC1394, enumerates USB
      // devices and leaks the list). Names with a '%' are image sequences.
      std::error_code ec;
      if (!device && src.find('%') == std::string::npos && !std::filesystem::exists(src, ec)) {
        return fail("acquire: cannot open video file " + src + " (no such file)");
      }
      bool opened = false;
      if (device) {
        opened = cap.open(index, cv::CAP_V4L2);
      } else {
        const QuietOpenCv quiet;
        opened = cap.open(src, cv::CAP_ANY);
      }
      if (!opened || !cap.isOpened()) {
        return fail("acquire: cannot open " + std::string(device ? "camera " : "video file ") + src +
                    (device ? " (is it plugged in, and may this user read /dev/video*?)"
                            : " (not a video OpenCV can read)"));
      }
      if (device && width > 0 && height > 0) {
        cap.set(cv::CAP_PROP_FRAME_WIDTH, width);
        cap.set(cv::CAP_PROP_FRAME_HEIGHT, height);
      }
      const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
      const int h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
      if (width > 0 && height > 0 && (w != width || h != height)) {
        return fail("acquire: " + src + " gives " + std::to_string(w) + "x" + std::to_string(h) +
                    " frames, the rig's camera is calibrated for " + std::to_string(width) + "x" +
                    std::to_string(height));
      }
      if (s->captures.empty()) {
        s->width = w;
        s->height = h;
        s->fps = cap.get(cv::CAP_PROP_FPS);
      }
      s->captures.push_back(std::move(cap));
    }
  } catch (const cv::Exception& e) {
    return fail(std::string("acquire: OpenCV failed to open the cameras: ") + e.what());
  }
  s->frames.resize(sources.size());
  return VideoFrames(std::move(s));
}

Expected<bool> VideoFrames::read(std::vector<ImageView>& views) {
  State& s = *s_;
  views.clear();
  try {
    // Grab all first so the frames are as close in time as the drivers allow.
    for (std::size_t i = 0; i < s.captures.size(); ++i) {
      if (!s.captures[i].grab()) {
        if (s.captures[i].get(cv::CAP_PROP_FRAME_COUNT) > 0) return false;  // a file has ended
        return fail("acquire: camera " + s.sources[i] + " gave no frame (unplugged?)");
      }
    }
    for (std::size_t i = 0; i < s.captures.size(); ++i) {
      if (!s.captures[i].retrieve(s.frames[i]) || s.frames[i].empty()) {
        return fail("acquire: cannot decode a frame of " + s.sources[i]);
      }
      if (s.frames[i].type() != CV_8UC3)
        return fail("acquire: " + s.sources[i] + " does not give BGR frames");
      views.push_back(view_of(s.frames[i]));
    }
  } catch (const cv::Exception& e) {
    return fail(std::string("acquire: OpenCV failed reading the cameras: ") + e.what());
  }
  return true;
}

double VideoFrames::fps() const { return s_->fps; }
int VideoFrames::width() const { return s_->width; }
int VideoFrames::height() const { return s_->height; }
const std::vector<std::string>& VideoFrames::sources() const { return s_->sources; }

struct VideoRecorder::State {
  cv::VideoWriter writer;
  std::string path;
  int width = 0, height = 0;
};

VideoRecorder::VideoRecorder(std::unique_ptr<State> s) : s_(std::move(s)) {}
VideoRecorder::VideoRecorder(VideoRecorder&&) noexcept = default;
VideoRecorder& VideoRecorder::operator=(VideoRecorder&&) noexcept = default;
VideoRecorder::~VideoRecorder() = default;

Expected<VideoRecorder> VideoRecorder::open(const std::string& path, int width, int height, double fps) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->width = width;
  s->height = height;
  try {
    if (!s->writer.open(path, cv::CAP_ANY, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), fps,
                        cv::Size(width, height))) {
      return fail("acquire: cannot write the video " + path + " (Motion-JPEG AVI)");
    }
  } catch (const cv::Exception& e) {
    return fail("acquire: cannot write the video " + path + ": " + e.what());
  }
  return VideoRecorder(std::move(s));
}

Status VideoRecorder::write(const ImageView& bgr) {
  if (bgr.channels != 3 || bgr.width != s_->width || bgr.height != s_->height) {
    return fail("acquire: " + s_->path + ": a frame of the wrong size or format");
  }
  try {
    s_->writer.write(
        cv::Mat(bgr.height, bgr.width, CV_8UC3, const_cast<std::uint8_t*>(bgr.pixels.data()), bgr.stride));
  } catch (const cv::Exception& e) {
    return fail("acquire: " + s_->path + ": " + e.what());
  }
  return {};
}

LiveCameraRig::LiveCameraRig(VideoFrames frames, CameraRig rig, std::function<std::int64_t()> clock_us,
                             bool realtime)
    : frames_(std::move(frames)), rig_(std::move(rig)), clock_us_(std::move(clock_us)), realtime_(realtime) {
  name_ = "camera rig (";
  for (std::size_t i = 0; i < frames_.sources().size(); ++i) name_ += (i ? ", " : "") + frames_.sources()[i];
  name_ += ")";
}

Expected<std::unique_ptr<LiveCameraRig>> LiveCameraRig::start(VideoFrames frames, CameraRig rig,
                                                              std::function<std::int64_t()> clock_us,
                                                              bool realtime) {
  if (frames.sources().size() != rig.cameras().size()) {
    return fail("acquire: " + std::to_string(frames.sources().size()) + " camera sources for a rig of " +
                std::to_string(rig.cameras().size()) + " calibrated cameras");
  }
  std::unique_ptr<LiveCameraRig> live(
      new LiveCameraRig(std::move(frames), std::move(rig), std::move(clock_us), realtime));
  live->thread_ = std::thread([p = live.get()] { p->run(); });
  return live;
}

LiveCameraRig::~LiveCameraRig() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::string LiveCameraRig::name() const { return name_; }

void LiveCameraRig::run() {
  std::vector<ImageView> views;
  body::BodyFrame frame;
  const double period_s = frames_.fps() > 0.0 ? 1.0 / frames_.fps() : 1.0 / 30.0;
  auto next = std::chrono::steady_clock::now();
  while (!stop_) {
    auto got = frames_.read(views);
    std::string error;
    if (!got.ok()) {
      error = got.error().message;
    } else if (!got.value()) {
      finished_ = true;
      return;
    } else if (Status st = rig_.process(views, clock_us_(), frame); !st.ok()) {
      error = st.error().message;
    }
    if (!error.empty()) {
      const std::lock_guard lock(mutex_);
      error_ = error;
      return;
    }
    {
      const std::lock_guard lock(mutex_);
      if (queue_.size() >= kMaxQueuedBodyFrames) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(frame);
    }
    if (realtime_) {
      next += std::chrono::microseconds(static_cast<std::int64_t>(period_s * 1e6));
      std::this_thread::sleep_until(next);
    }
  }
}

Status LiveCameraRig::poll(std::vector<body::BodyFrame>& out) {
  const std::lock_guard lock(mutex_);
  while (!queue_.empty()) {
    out.push_back(queue_.front());
    queue_.pop_front();
  }
  if (!error_.empty() && !error_reported_) {
    error_reported_ = true;
    return fail(name_ + ": " + error_);
  }
  if (!error_.empty()) return fail(name_ + ": stopped: " + error_);
  return {};
}

}  // namespace rhp::acquire
