#include "rhp/voice/mouth.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/rhp/voice/speech_fixture.h"

namespace rhp::voice {
namespace {

const std::vector<Sample> kSilentFrame(kFrameSamples, 0);

std::vector<Sample> frame_at(double dbfs) { return testing::tone(0.02, dbfs, 500.0); }

TEST(MouthFromLoudness, SilenceKeepsItClosed) {
  MouthFromLoudness m;
  for (int i = 0; i < 20; ++i) EXPECT_EQ(m.update(kSilentFrame), 0.0F);
  EXPECT_EQ(m.at(0.01), 0.0F);
}

TEST(MouthFromLoudness, ALoudToneOpensItNearlyFullyInAFewFrames) {
  MouthFromLoudness m;
  const std::vector<Sample> loud = frame_at(-10.0);
  for (int i = 0; i < 4; ++i) m.update(loud);
  EXPECT_GT(m.openness(), 0.95F);
}

TEST(MouthFromLoudness, ClosingIsSlowerThanOpening) {
  MouthFromLoudness m;
  const std::vector<Sample> loud = frame_at(-10.0);
  int open_frames = 0;
  while (m.update(loud) < 0.9F) ++open_frames;
  int close_frames = 0;
  while (m.update(kSilentFrame) > 0.1F) ++close_frames;
  // 25 ms attack: ln(10) * 25 / 20 = 2.9 frames to 90 %; 90 ms release: 8.8 frames to 10 %.
  EXPECT_EQ(open_frames + 1, 3);
  EXPECT_EQ(close_frames + 1, 10);
}

TEST(MouthFromLoudness, LevelsMapLinearlyBetweenClosedAndOpen) {
  const MouthFromLoudness m;
  struct Case {
    double dbfs, openness;
  };
  for (const Case c : {Case{-120.0, 0.0}, Case{-45.0, 0.0}, Case{-40.0, 1.0 / 6.0}, Case{-30.0, 0.5},
                       Case{-20.0, 5.0 / 6.0}, Case{-15.0, 1.0}, Case{0.0, 1.0}})
    EXPECT_NEAR(m.target_of(c.dbfs), c.openness, 1e-9) << c.dbfs << " dBFS";
}

TEST(MouthFromLoudness, BetweenFramesItEasesTowardTheTarget) {
  MouthFromLoudness m;
  const float after_one = m.update(frame_at(-30.0));  // target 0.5
  EXPECT_NEAR(after_one, 0.5 * (1.0 - std::exp(-20.0 / 25.0)), 1e-3);
  EXPECT_EQ(m.at(0.0), after_one);
  EXPECT_GT(m.at(0.008), after_one);
  EXPECT_LT(m.at(0.008), m.at(0.016));
  EXPECT_LT(m.at(1.0), 0.5F + 1e-6F);
  EXPECT_NEAR(m.at(1.0), 0.5, 1e-3);
}

}  // namespace
}  // namespace rhp::voice
