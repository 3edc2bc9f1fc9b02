#include "rhp/voice/av_sync.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "rhp/core/random.h"

namespace rhp::voice {
namespace {

TEST(MotionDelay, StaysZeroWhileVoiceIsWithinItsOwnAllowance) {
  MotionDelay md;
  for (double lateness : {-100.0, 0.0, 25.0, 30.0}) EXPECT_EQ(md.update(lateness, 20.0), 0.0) << lateness;
}

TEST(MotionDelay, GrowsAtTheSlewTowardTheExcess) {
  struct Case {
    double lateness, dt, expected;
  };
  // Fresh MotionDelay each: default slew 100 ms/s, max_voice_behind 30.
  const Case cases[] = {
      {31.0, 20.0, 1.0},        // excess 1 ms < the 2 ms a 20 ms step may move
      {40.0, 20.0, 2.0},        // excess 10, slew-limited to 2
      {40.0, 1000.0, 10.0},     // a long step reaches the excess
      {1000.0, 5000.0, 250.0},  // clamped to max_motion_delay
      {40.0, -5.0, 0.0},        // a negative dt moves nothing
  };
  for (const auto& c : cases) {
    MotionDelay md;
    EXPECT_DOUBLE_EQ(md.update(c.lateness, c.dt), c.expected) << c.lateness << " " << c.dt;
  }
}

TEST(MotionDelay, ConvergesOnAWindowedP95WithoutOvershoot) {
  // What a jitter buffer reports: the p95 of the last 200 arrivals (50 a
  // second), each measured against the presentation delayed as it was then.
  // Raw lateness 100..150 ms, so the delay should settle near 150 - 30.
  MotionDelay md;
  Pcg32 rng(3);
  std::vector<double> window;
  double peak = 0;
  for (int i = 0; i < 2000; ++i) {  // 40 s
    const double raw = 100.0 + 50.0 * rng.below(1000) / 1000.0;
    if (window.size() == 200) window.erase(window.begin());
    window.push_back(raw - md.delay_ms());
    std::vector<double> sorted = window;
    std::sort(sorted.begin(), sorted.end());
    const double p95 =
        sorted[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(sorted.size()))) - 1];
    peak = std::max(peak, md.update(p95, 20.0));
  }
  EXPECT_GT(md.delay_ms(), 105.0);
  EXPECT_LT(md.delay_ms(), 120.0);
  EXPECT_LE(peak, 120.0);
}

TEST(MotionDelay, StaleLatenessDoesNotOvershoot) {
  // The p95 reflects the delay of 2 s ago (a lagging window).
  MotionDelay md;
  std::vector<double> history(100, 0.0);  // delay 2 s (100 updates) ago
  double peak = 0;
  for (int i = 0; i < 1500; ++i) {
    const double stale = history[static_cast<std::size_t>(i % 100)];
    const double d = md.update(125.0 - stale, 20.0);
    history[static_cast<std::size_t>(i % 100)] = d;
    peak = std::max(peak, d);
  }
  EXPECT_LE(peak, 100.0);
  EXPECT_NEAR(md.delay_ms(), 95.0, 3.0);
}

TEST(MotionDelay, ReleasesSlowlyBelowTheHysteresis) {
  MotionDelay md;
  md.update(130.0, 1000.0);  // +100 ms
  ASSERT_DOUBLE_EQ(md.delay_ms(), 100.0);
  // 25 ms of lateness: under 30 but not under 30 - 10: hold.
  EXPECT_DOUBLE_EQ(md.update(25.0, 20.0), 100.0);
  // Far under: released at a quarter of the slew (0.5 ms per 20 ms); the
  // history keeps 100 as the highest recent delay, so the release is judged
  // conservatively against it.
  AvSyncConfig c;
  c.history_ms = 0;  // no history: judge the lateness as it is
  MotionDelay fresh(c);
  fresh.update(130.0, 1000.0);
  EXPECT_DOUBLE_EQ(fresh.update(-50.0, 20.0), 99.5);
  // It moves toward where the lateness would reach max_voice_behind -
  // release_below (20 ms): 70 ms less, not all the way to 0.
  EXPECT_DOUBLE_EQ(fresh.update(-50.0, 4000.0), 29.5);
}

}  // namespace
}  // namespace rhp::voice
