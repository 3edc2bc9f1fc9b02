// BodyInput's fallback chain: when the source in use fails mid-game (a camera
// unplugged), the symbols it held are released, the failure is said once on
// the log, and the next source drives the person; with none left the keyboard
// and gamepad do. The sources here play the scripted performer's own joints
// (no GL) — the layer below, a real camera rig, is the closed loop's test.
#include "game/app/body_input.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "game/app/capture_loop.h"

namespace rhp::app {
namespace {

using ::testing::HasSubstr;

// Frames [from, to) of the shared performer, a few per poll; then, if
// `failure` is set, the error a real source gives when its device goes.
class PerformerSource final : public acquire::BodySource {
 public:
  PerformerSource(ScriptedPerformer& performer, int from, int to, std::string name, std::string failure)
      : performer_(performer), next_(from), to_(to), name_(std::move(name)), failure_(std::move(failure)) {}

  Status poll(std::vector<body::BodyFrame>& out) override {
    for (int n = 0; n < 3 && next_ < to_; ++n, ++next_) {
      body::BodyFrame f;
      performer_.pose(next_, f);
      out.push_back(f);
    }
    if (next_ >= to_ && !failure_.empty()) return fail(name_ + ": " + failure_);
    return {};
  }
  std::string name() const override { return name_; }

 private:
  ScriptedPerformer& performer_;
  int next_, to_;
  std::string name_, failure_;
};

struct Log {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* file = open_memstream(&data, &size);
  ~Log() {
    if (file) std::fclose(file);
    std::free(data);
  }
  std::string text() {
    std::fflush(file);
    return std::string(data, size);
  }
};

bool has(const std::vector<symbol::Symbol>& v, const symbol::Symbol& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(BodyInput, AFailingSourceReleasesWhatItHeldAndTheNextTakesOver) {
  auto session = scripted_session(30.0);
  ASSERT_TRUE(session.ok()) << session.error().message;
  ScriptedPerformer& performer = *session.value().performer;
  // The camera goes at 2.5 s, in the middle of the first pointing (1.5-3.0 s at
  // P1); the tracker after it plays on to 6 s (hands up at 4.0-5.5 s) and then
  // its socket closes too.
  std::vector<std::unique_ptr<acquire::BodySource>> sources;
  sources.push_back(std::make_unique<PerformerSource>(performer, 0, 75, "camera: 0+1",
                                                      "acquire: camera 0 gave no frame (unplugged?)"));
  sources.push_back(std::make_unique<PerformerSource>(performer, 75, 180, "vmc: udp 39539", "socket closed"));
  Log log;
  ASSERT_NE(log.file, nullptr);
  BodyInput input = BodyInput::over(std::move(sources), nullptr, performer.view_targets(), log.file);
  EXPECT_EQ(input.source(), "camera: 0+1");

  std::vector<symbol::Symbol> from_camera, at_failure, from_tracker, after;
  while (input.source() == "camera: 0+1") {
    std::vector<symbol::Symbol> got;
    input.poll(got);
    if (input.source() == "camera: 0+1") {
      from_camera.insert(from_camera.end(), got.begin(), got.end());
    } else {
      at_failure = got;  // the poll that found the failure
    }
  }
  // Pointing at P1 was under way when the camera went: it is let go with it.
  EXPECT_TRUE(has(from_camera, symbol::Symbol::pointing_at(1)));
  EXPECT_TRUE(has(at_failure, symbol::Symbol::pointing_at(1).released()));
  EXPECT_EQ(input.failures(), 1);
  EXPECT_THAT(log.text(), HasSubstr("input: camera: 0+1: acquire: camera 0 gave no frame (unplugged?); "
                                    "falling back to vmc: udp 39539"));

  while (input.active()) {
    std::vector<symbol::Symbol> got;
    input.poll(got);
    from_tracker.insert(from_tracker.end(), got.begin(), got.end());
  }
  EXPECT_TRUE(has(from_tracker, symbol::Symbol::hands_up()));
  EXPECT_EQ(input.failures(), 2);
  EXPECT_EQ(input.source(), "none");
  EXPECT_THAT(log.text(), HasSubstr("input: vmc: udp 39539: socket closed; falling back to the keyboard and "
                                    "gamepad"));
  // An exhausted chain keeps answering, with nothing.
  input.poll(after);
  EXPECT_TRUE(after.empty());
}

TEST(BodyInput, ASpecThatCannotOpenIsLeftOutAndTheRestStillOpen) {
  Log log;
  ASSERT_NE(log.file, nullptr);
  BodyInput input = BodyInput::open(
      {"camera:missing.avi@nowhere.yaml", "bogus:1"}, [] { return std::int64_t{0}; }, nullptr, {}, log.file);
  EXPECT_FALSE(input.active());
  EXPECT_EQ(input.failures(), 2);
  const std::string text = log.text();
  EXPECT_THAT(text, HasSubstr("nowhere.yaml"));
  EXPECT_THAT(text, HasSubstr("bogus:1"));
  EXPECT_THAT(text, HasSubstr("left out"));
}

}  // namespace
}  // namespace rhp::app
