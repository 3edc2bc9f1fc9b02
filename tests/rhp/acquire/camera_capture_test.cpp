// The live rig's capture thread over real video files (written with OpenCV's
// Motion-JPEG writer): a file that ends is a clean end with every frame
// delivered; a camera whose frames the rig cannot take stops the thread, is
// reported once by name with the frames before it kept, and then says it
// stopped — what BodyInput falls back on.
#include "rhp/acquire/camera_capture.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "rhp/acquire/camera_model.h"

namespace {

using rhp::acquire::CameraRig;
using rhp::acquire::ImageView;
using rhp::acquire::LiveCameraRig;
using rhp::acquire::VideoFrames;
using rhp::acquire::VideoRecorder;
using ::testing::HasSubstr;

constexpr int kWidth = 64, kHeight = 48;

std::string write_video(const std::string& name, int frames) {
  const std::string path = ::testing::TempDir() + "rhp_capture_" + name + ".avi";
  auto rec = VideoRecorder::open(path, kWidth, kHeight, 30.0);
  EXPECT_TRUE(rec.ok()) << rec.error().message;
  std::vector<std::uint8_t> bgr(static_cast<std::size_t>(kWidth * kHeight * 3));
  for (int k = 0; k < frames; ++k) {
    std::fill(bgr.begin(), bgr.end(), static_cast<std::uint8_t>(40 + k));
    EXPECT_TRUE(rec.value().write(ImageView{kWidth, kHeight, 3, kWidth * 3, bgr}).ok());
  }
  return path;
}

CameraRig rig_of(int width, int height) {
  auto rig = CameraRig::create(
      {rhp::acquire::camera_from_look_at("front", width, height, 50.0, {0, 1.5, 3}, {0, 1, 0}, {0, 1, 0})});
  EXPECT_TRUE(rig.ok()) << rig.error().message;
  return std::move(rig).value();
}

// Polls until the source ends or fails (10 s at most); returns the first error.
rhp::Status drain(LiveCameraRig& live, std::vector<rhp::body::BodyFrame>& frames) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < give_up) {
    const bool finished = live.finished();
    if (rhp::Status st = live.poll(frames); !st.ok()) return st;
    if (finished) return {};
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return rhp::fail("timed out");
}

TEST(LiveCameraRig, AVideoThatEndsIsACleanEndWithEveryFrame) {
  const std::string path = write_video("ends", 12);
  auto frames = VideoFrames::open({path}, kWidth, kHeight);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  std::atomic<std::int64_t> clock{0};
  auto live = LiveCameraRig::start(
      std::move(frames).value(), rig_of(kWidth, kHeight), [&clock] { return clock += 1000; }, false);
  ASSERT_TRUE(live.ok()) << live.error().message;
  std::vector<rhp::body::BodyFrame> got;
  const rhp::Status st = drain(*live.value(), got);
  ASSERT_TRUE(st.ok()) << st.error().message;
  EXPECT_TRUE(live.value()->finished());
  EXPECT_EQ(got.size() + live.value()->dropped(), 12u);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_GT(got[i].timestamp_us, got[i - 1].timestamp_us);
  EXPECT_THAT(live.value()->name(), HasSubstr(path));
}

TEST(LiveCameraRig, AFailingCameraIsReportedOnceByNameThenStaysStopped) {
  const std::string path = write_video("fails", 6);
  // The rig's camera is calibrated for another size: the thread's first frame fails.
  auto frames = VideoFrames::open({path});
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  auto live = LiveCameraRig::start(
      std::move(frames).value(), rig_of(kWidth / 2, kHeight / 2), [] { return std::int64_t{0}; }, false);
  ASSERT_TRUE(live.ok()) << live.error().message;
  std::vector<rhp::body::BodyFrame> got;
  const rhp::Status st = drain(*live.value(), got);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("camera rig (" + path + ")"));
  EXPECT_THAT(st.error().message, HasSubstr("front"));
  EXPECT_TRUE(got.empty());
  EXPECT_FALSE(live.value()->finished());
  const rhp::Status again = live.value()->poll(got);
  ASSERT_FALSE(again.ok());
  EXPECT_THAT(again.error().message, HasSubstr("stopped"));
}

TEST(VideoFrames, RefusesAMissingFileAndAWrongSizeByName) {
  auto missing = VideoFrames::open({::testing::TempDir() + "rhp_capture_nothing.avi"});
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.error().message, HasSubstr("cannot open video file"));
  EXPECT_THAT(missing.error().message, HasSubstr("rhp_capture_nothing.avi (no such file)"));

  const std::string path = write_video("size", 3);
  auto wrong = VideoFrames::open({path}, 640, 480);
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.error().message,
              HasSubstr("gives 64x48 frames, the rig's camera is calibrated for 640x480"));
}

}  // namespace
