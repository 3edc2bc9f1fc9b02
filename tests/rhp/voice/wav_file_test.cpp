#include "rhp/voice/wav_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sndfile.h>

#include <fstream>
#include <vector>

#include "tests/rhp/voice/speech_fixture.h"

namespace rhp::voice {
namespace {

using ::testing::HasSubstr;
using testing::temp_dir;

std::vector<std::uint8_t> file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// A WAV in another format, written by libsndfile itself.
std::string write_other(const std::string& name, int rate, int channels, int format, int frames) {
  const std::string path = temp_dir() + "/" + name;
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  EXPECT_NE(f, nullptr) << sf_strerror(nullptr);
  std::vector<float> samples(static_cast<std::size_t>(frames * channels), 0.25F);
  sf_writef_float(f, samples.data(), frames);
  sf_close(f);
  return path;
}

TEST(WavFile, WritesAndReadsBackExactly) {
  std::vector<Sample> samples(1000);
  for (std::size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<Sample>(i * 65 - 32768);
  const std::string path = temp_dir() + "/round.wav";
  ASSERT_TRUE(write_wav(path, samples).ok());
  auto back = read_wav(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value(), samples);
  auto from_bytes = read_wav_bytes(file_bytes(path), "round.wav");
  ASSERT_TRUE(from_bytes.ok()) << from_bytes.error().message;
  EXPECT_EQ(from_bytes.value(), samples);
}

TEST(WavFile, ReadsFloatAnd24BitAt16kHz) {
  auto f = read_wav(write_other("float.wav", 16000, 1, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 160));
  ASSERT_TRUE(f.ok()) << f.error().message;
  ASSERT_EQ(f.value().size(), 160U);
  EXPECT_NEAR(f.value()[0], 8192, 1);
  auto p24 = read_wav(write_other("pcm24.wav", 16000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_24, 80));
  ASSERT_TRUE(p24.ok()) << p24.error().message;
  EXPECT_EQ(p24.value().size(), 80U);
}

TEST(WavFile, RefusesAnotherRateWithTheConversion) {
  const std::string path = write_other("cd.wav", 44100, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 441);
  auto r = read_wav(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message,
              HasSubstr(path + ": 44100 Hz; RHP's voice is 16000 Hz mono — convert it, e.g. sox " + path +
                        " -r 16000 -c 1 y.wav"));
}

TEST(WavFile, RefusesStereo) {
  auto r = read_wav(write_other("stereo.wav", 16000, 2, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 100));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("stereo.wav: 2 channels; RHP's voice is 16000 Hz mono"));
}

TEST(WavFile, RefusesGarbageAndTruncatedHeadersNamingTheSource) {
  const std::vector<std::uint8_t> garbage(300, 0x5A);
  auto g = read_wav_bytes(garbage, "garbage.bin");
  ASSERT_FALSE(g.ok());
  EXPECT_THAT(g.error().message, HasSubstr("garbage.bin: "));
  EXPECT_THAT(g.error().message, HasSubstr("garbage.bin: Format not recognised"));  // libsndfile's own words
  const std::string path = temp_dir() + "/short.wav";
  ASSERT_TRUE(write_wav(path, std::vector<Sample>(100, 1)).ok());
  std::vector<std::uint8_t> bytes = file_bytes(path);
  bytes.resize(20);
  auto t = read_wav_bytes(bytes, "short.wav");
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.error().message, HasSubstr("short.wav: "));
}

TEST(WavFile, RefusesAMissingFileAndAnUnwritablePath) {
  auto r = read_wav("/nonexistent/x.wav");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("/nonexistent/x.wav: "));
  const Status w = write_wav("/nonexistent/y.wav", std::vector<Sample>(10, 0));
  ASSERT_FALSE(w.ok());
  EXPECT_THAT(w.error().message, HasSubstr("/nonexistent/y.wav: cannot write"));
}

TEST(WavFile, RefusesLongerThanTheLimit) {
  // 601 s of 8-bit audio is only 9.6 MB, written sparse-free and quickly.
  const std::string path = write_other("long.wav", 16000, 1, SF_FORMAT_WAV | SF_FORMAT_PCM_U8, 16000 * 601);
  auto r = read_wav(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error().message, HasSubstr("long.wav: 601.000000 s long; at most 600 s"));
}

}  // namespace
}  // namespace rhp::voice
