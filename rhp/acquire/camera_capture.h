// rhp::acquire — frames from cameras (V4L2) or video files through OpenCV's
// videoio, read in step (every source grabbed, then every one decoded), and
// the live rig: a capture thread that runs the CameraRig on them and hands
// BodyFrames over a bounded queue, so a slow or failing camera never stalls
// the game's loop. Also the video writer the camera simulation records with.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "rhp/acquire/body_source.h"
#include "rhp/acquire/camera_rig.h"
#include "rhp/acquire/image_view.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

// Opens every source: a device ("0", "/dev/video2") or a video file. A source
// that cannot be opened is refused by name; so is one whose frame size differs
// from `width` x `height` (0 x 0: take what it gives).
class VideoFrames {
 public:
  static Expected<VideoFrames> open(const std::vector<std::string>& sources, int width = 0, int height = 0);
  VideoFrames(VideoFrames&&) noexcept;
  VideoFrames& operator=(VideoFrames&&) noexcept;
  ~VideoFrames();

  // The next frame of every source into `views` (BGR; valid until the next
  // read). False when a file has ended. An error names the source that failed
  // (a camera unplugged mid-stream gives no frame).
  Expected<bool> read(std::vector<ImageView>& views);
  // The sources' frame rate as the files or drivers report it; 0 when unknown.
  double fps() const;
  int width() const;
  int height() const;
  const std::vector<std::string>& sources() const;

 private:
  struct State;
  explicit VideoFrames(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

// Writes BGR frames to a Motion-JPEG AVI (what every OpenCV build can read back).
class VideoRecorder {
 public:
  static Expected<VideoRecorder> open(const std::string& path, int width, int height, double fps);
  VideoRecorder(VideoRecorder&&) noexcept;
  VideoRecorder& operator=(VideoRecorder&&) noexcept;
  ~VideoRecorder();
  Status write(const ImageView& bgr);

 private:
  struct State;
  explicit VideoRecorder(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

inline constexpr std::size_t kMaxQueuedBodyFrames = 16;

// The camera rig as a BodySource: a thread reads the cameras and runs the rig;
// poll() drains what it produced. When a camera fails, the thread stops and the
// next poll() reports it (the frames before it are still delivered), so the
// game can fall back to the next input. A video file that ends is a clean end
// (finished()), not a failure.
class LiveCameraRig final : public BodySource {
 public:
  // `clock_us` stamps the frames (the game's clock); `realtime`: pace file
  // playback at the files' frame rate (live cameras pace themselves).
  static Expected<std::unique_ptr<LiveCameraRig>> start(VideoFrames frames, CameraRig rig,
                                                        std::function<std::int64_t()> clock_us,
                                                        bool realtime);
  ~LiveCameraRig() override;

  Status poll(std::vector<body::BodyFrame>& out) override;
  std::string name() const override;
  bool finished() const { return finished_.load(); }
  // Frames the queue dropped because the game did not poll in time.
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  LiveCameraRig(VideoFrames frames, CameraRig rig, std::function<std::int64_t()> clock_us, bool realtime);
  void run();

  VideoFrames frames_;
  CameraRig rig_;
  std::function<std::int64_t()> clock_us_;
  bool realtime_;
  std::string name_;
  std::mutex mutex_;
  std::deque<body::BodyFrame> queue_;
  std::string error_;
  bool error_reported_ = false;
  std::atomic<bool> stop_{false}, finished_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::thread thread_;
};

}  // namespace rhp::acquire
