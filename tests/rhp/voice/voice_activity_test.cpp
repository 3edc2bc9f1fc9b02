#include "rhp/voice/voice_activity.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/rhp/voice/speech_fixture.h"

namespace rhp::voice {
namespace {

using testing::append;
using testing::noise;
using testing::silence;
using testing::speak;

// Runs `audio` frame by frame; the per-frame decisions.
std::vector<bool> run(VoiceActivity& vad, const std::vector<Sample>& audio) {
  std::vector<bool> on;
  for (std::size_t at = 0; at + kFrameSamples <= audio.size(); at += kFrameSamples)
    on.push_back(vad.update({audio.data() + at, kFrameSamples}));
  return on;
}

int count_on(const std::vector<bool>& on, std::size_t from = 0, std::size_t to = SIZE_MAX) {
  int n = 0;
  for (std::size_t i = from; i < on.size() && i < to; ++i) n += on[i] ? 1 : 0;
  return n;
}

TEST(VoiceActivity, SilenceAndLowNoiseNeverTurnOn) {
  VoiceActivity vad;
  std::vector<Sample> audio = silence(1.0);
  append(audio, noise(2.0, -60.0, 1));
  append(audio, silence(0.5));
  append(audio, noise(1.0, -55.0, 2));
  EXPECT_EQ(count_on(run(vad, audio)), 0);
}

TEST(VoiceActivity, SpeechIsOnForItsWordsAndOffAfterTheHangover) {
  VoiceActivity vad;
  std::vector<Sample> audio = silence(0.5);  // 25 frames
  const std::vector<Sample> words = speak("hello yes");
  append(audio, words);
  const std::size_t speech_end_frame = (kSampleRate / 2 + testing::speech_end(words)) / kFrameSamples;
  append(audio, silence(1.0));
  const std::vector<bool> on = run(vad, audio);
  EXPECT_EQ(count_on(on, 0, 25), 0);
  EXPECT_GT(count_on(on, 25, speech_end_frame), static_cast<int>(speech_end_frame - 25) * 3 / 4);
  // On through the hangover (15 frames after the last loud one), then off for good.
  EXPECT_TRUE(on[speech_end_frame + 10]);
  EXPECT_EQ(count_on(on, speech_end_frame + 17), 0);
  EXPECT_FALSE(vad.speaking());
}

TEST(VoiceActivity, ABurstAfterTwoSecondsOfNoiseIsDetected) {
  VoiceActivity vad;
  std::vector<Sample> audio = noise(2.0, -45.0, 7);  // 100 frames
  std::vector<Sample> burst = speak("yes");
  // Speech in the noisy room: the noise goes on under it.
  const std::vector<Sample> under = noise(static_cast<double>(burst.size()) / kSampleRate, -45.0, 8);
  for (std::size_t i = 0; i < burst.size(); ++i)
    burst[i] = static_cast<Sample>(std::clamp(burst[i] + under[i], -32768, 32767));
  append(audio, burst);
  const std::vector<bool> on = run(vad, audio);
  EXPECT_LE(count_on(on, 0, 100), 0);
  EXPECT_GT(count_on(on, 100), 5);
  EXPECT_NEAR(vad.noise_floor_dbfs(), -45.0, 3.0);
}

TEST(VoiceActivity, OnsetNeedsTwoLoudFramesAndReportsJustStarted) {
  VoiceActivity vad;
  const std::vector<Sample> quiet(kFrameSamples, 0);
  const std::vector<Sample> loud = testing::tone(0.02, -20.0);
  EXPECT_FALSE(vad.update(quiet));
  EXPECT_FALSE(vad.update(loud));  // one frame is a click
  EXPECT_FALSE(vad.just_started());
  EXPECT_TRUE(vad.update(loud));
  EXPECT_TRUE(vad.just_started());
  EXPECT_TRUE(vad.update(loud));
  EXPECT_FALSE(vad.just_started());
}

TEST(VoiceActivity, PreRollCountIsTheConfigured) {
  EXPECT_EQ(VoiceActivity().pre_roll_frames(), 3);
  VadConfig c;
  c.pre_roll_frames = 7;
  EXPECT_EQ(VoiceActivity(c).pre_roll_frames(), 7);
}

TEST(VoiceActivityDeathTest, AnotherFrameSizeIsAProgrammerError) {
  VoiceActivity vad;
  const std::vector<Sample> half(kFrameSamples / 2, 0);
  EXPECT_DEATH(vad.update(half), "one 20 ms frame");
}

}  // namespace
}  // namespace rhp::voice
