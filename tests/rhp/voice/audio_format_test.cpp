#include "rhp/voice/audio_format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rhp::voice {
namespace {

TEST(LevelDbfs, SilenceAndEmptyAreTheFloor) {
  EXPECT_EQ(level_dbfs({}), kSilenceDb);
  const std::vector<Sample> zeros(kFrameSamples, 0);
  EXPECT_EQ(level_dbfs(zeros), kSilenceDb);
}

TEST(LevelDbfs, FullScaleSquareIsZeroAndHalfIsMinusSix) {
  std::vector<Sample> square(kFrameSamples);
  for (std::size_t i = 0; i < square.size(); ++i) square[i] = (i % 2) ? -32768 : 32767;
  EXPECT_NEAR(level_dbfs(square), 0.0, 0.01);
  for (auto& s : square) s = static_cast<Sample>(s / 2);
  EXPECT_NEAR(level_dbfs(square), -6.02, 0.01);
}

TEST(LevelDbfs, SineIsThreeDbUnderItsPeak) {
  std::vector<Sample> sine(kFrameSamples);
  for (std::size_t i = 0; i < sine.size(); ++i)
    sine[i] = static_cast<Sample>(
        std::lround(16384.0 * std::sin(2.0 * M_PI * 500.0 * static_cast<double>(i) / kSampleRate)));
  EXPECT_NEAR(level_dbfs(sine), -6.02 - 3.01, 0.05);
}

TEST(MixInto, AddsSampleBySample) {
  std::vector<Sample> into = {0, 100, -100, 1000, -32768};
  const std::vector<Sample> add = {0, 23, -23, -3000, 32767};
  mix_into(into, add);
  EXPECT_EQ(into, (std::vector<Sample>{0, 123, -123, -2000, -1}));
  EXPECT_EQ(add, (std::vector<Sample>{0, 23, -23, -3000, 32767}));  // read only
}

TEST(MixInto, ClampsAtBothEndsInsteadOfWrapping) {
  std::vector<Sample> into = {32000, 32767, -32000, -32768, 32767};
  const std::vector<Sample> add = {1000, 32767, -1000, -32768, 0};
  mix_into(into, add);
  EXPECT_EQ(into, (std::vector<Sample>{32767, 32767, -32768, -32768, 32767}));
}

TEST(MixIntoDeathTest, SpansOfDifferentSizesAreAProgrammerError) {
  std::vector<Sample> into(kFrameSamples, 0);
  const std::vector<Sample> add(kFrameSamples - 1, 0);
  EXPECT_DEATH(mix_into(into, add), "voice::mix_into: the spans differ in size");
}

}  // namespace
}  // namespace rhp::voice
