// Test helper (header-only): real speech for rhp::voice tests, synthesised at
// test time by espeak-ng (which writes 22050 Hz) and resampled to RHP's 16 kHz
// with a windowed-sinc filter, plus silence and noise to put around it.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "rhp/voice/audio_format.h"

namespace rhp::voice::testing {

// A directory of its own under /tmp for this test process (removed at exit).
inline const std::string& temp_dir() {
  static const std::string dir = [] {
    char tmpl[] = "/tmp/rhp_voice_test_XXXXXX";
    const char* made = mkdtemp(tmpl);
    std::string d = made ? made : "/tmp";
    static std::string to_remove = made ? d : "";
    std::atexit([] {
      if (!to_remove.empty()) (void)std::system(("rm -rf '" + to_remove + "'").c_str());
    });
    return d;
  }();
  return dir;
}

struct PcmWav {
  int rate = 0;
  int channels = 0;
  std::vector<std::int16_t> samples;
};

// The RIFF chunks of a 16-bit PCM WAV (what espeak-ng -w writes); empty on anything else.
inline PcmWav parse_pcm16_wav(const std::vector<std::uint8_t>& b) {
  PcmWav w;
  auto u32 = [&](std::size_t at) {
    return static_cast<std::uint32_t>(b[at] | b[at + 1] << 8 | b[at + 2] << 16 | b[at + 3] << 24);
  };
  auto u16 = [&](std::size_t at) { return static_cast<std::uint16_t>(b[at] | b[at + 1] << 8); };
  if (b.size() < 12 || std::memcmp(b.data(), "RIFF", 4) != 0 || std::memcmp(b.data() + 8, "WAVE", 4) != 0)
    return w;
  std::size_t at = 12;
  int bits = 0;
  while (at + 8 <= b.size()) {
    const std::uint32_t size = u32(at + 4);
    const std::size_t body = at + 8;
    if (std::memcmp(b.data() + at, "fmt ", 4) == 0 && body + 16 <= b.size()) {
      w.channels = u16(body + 2);
      w.rate = static_cast<int>(u32(body + 4));
      bits = u16(body + 14);
    } else if (std::memcmp(b.data() + at, "data", 4) == 0 && bits == 16) {
      // espeak-ng --stdout leaves the size at 0x7ffff000: take what is there.
      const std::size_t n = std::min<std::size_t>(size, b.size() - body) / 2;
      w.samples.resize(n);
      for (std::size_t i = 0; i < n; ++i) w.samples[i] = static_cast<std::int16_t>(u16(body + 2 * i));
      return w;
    }
    at = body + size + (size & 1);
  }
  return w;
}

// Band-limited resampling (Hann-windowed sinc, 24 taps a side, cut off just
// below the output's Nyquist rate): good enough for a recogniser's front end.
inline std::vector<Sample> resample(const std::vector<std::int16_t>& in, int in_rate, int out_rate) {
  if (in_rate == out_rate) return {in.begin(), in.end()};
  constexpr int kHalf = 24;
  const double ratio = static_cast<double>(in_rate) / out_rate;
  const double fc = 0.94 * std::min(1.0, 1.0 / ratio);  // of the input's Nyquist
  const auto n_out = static_cast<std::size_t>(static_cast<double>(in.size()) / ratio);
  std::vector<Sample> out(n_out);
  for (std::size_t n = 0; n < n_out; ++n) {
    const double t = static_cast<double>(n) * ratio;
    const auto centre = static_cast<long>(std::floor(t));
    double acc = 0.0;
    for (long k = centre - kHalf + 1; k <= centre + kHalf; ++k) {
      if (k < 0 || k >= static_cast<long>(in.size())) continue;
      const double x = t - static_cast<double>(k);
      const double arg = std::numbers::pi * fc * x;
      const double sinc = std::abs(x) < 1e-9 ? 1.0 : std::sin(arg) / arg;
      const double window = 0.5 + 0.5 * std::cos(std::numbers::pi * x / kHalf);
      acc += static_cast<double>(in[static_cast<std::size_t>(k)]) * fc * sinc * window;
    }
    out[n] = static_cast<Sample>(std::lround(std::clamp(acc, -32768.0, 32767.0)));
  }
  return out;
}

// `text` spoken by espeak-ng with `voice` at `speed` words a minute, at 16 kHz.
// Empty if espeak-ng failed (the test then fails on the empty audio).
inline std::vector<Sample> speak(const std::string& text, const std::string& voice = "en-us",
                                 int speed = 150) {
  static int counter = 0;
  const std::string path = temp_dir() + "/speech_" + std::to_string(counter++) + ".wav";
  std::string quoted;
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  const std::string cmd = "espeak-ng -v '" + voice + "' -s " + std::to_string(speed) + " -w '" + path +
                          "' '" + quoted + "' >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) return {};
  std::ifstream f(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)),
                                        std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  const PcmWav w = parse_pcm16_wav(bytes);
  if (w.channels != 1 || w.rate <= 0) return {};
  return resample(w.samples, w.rate, kSampleRate);
}

// Samples up to the end of the last 20 ms frame above -50 dBFS (espeak-ng
// leaves a tail of silence after the words).
inline std::size_t speech_end(const std::vector<Sample>& s) {
  std::size_t end = 0;
  for (std::size_t at = 0; at + kFrameSamples <= s.size(); at += kFrameSamples)
    if (level_dbfs({s.data() + at, kFrameSamples}) > -50.0) end = at + kFrameSamples;
  return end;
}

inline std::vector<Sample> silence(double seconds) {
  return std::vector<Sample>(static_cast<std::size_t>(seconds * kSampleRate), 0);
}

// White noise of RMS level `dbfs`, reproducible from `seed`.
inline std::vector<Sample> noise(double seconds, double dbfs, std::uint32_t seed = 1) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> dist(0.0, 32768.0 * std::pow(10.0, dbfs / 20.0));
  std::vector<Sample> out(static_cast<std::size_t>(seconds * kSampleRate));
  for (Sample& s : out) s = static_cast<Sample>(std::clamp(std::lround(dist(gen)), -32768L, 32767L));
  return out;
}

inline void append(std::vector<Sample>& to, const std::vector<Sample>& more) {
  to.insert(to.end(), more.begin(), more.end());
}

// A sine of `dbfs` RMS at `hz`.
inline std::vector<Sample> tone(double seconds, double dbfs, double hz = 440.0) {
  const double amp = 32768.0 * std::pow(10.0, dbfs / 20.0) * std::numbers::sqrt2;
  std::vector<Sample> out(static_cast<std::size_t>(seconds * kSampleRate));
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = static_cast<Sample>(std::clamp(
        std::lround(amp * std::sin(2.0 * std::numbers::pi * hz * static_cast<double>(i) / kSampleRate)),
        -32768L, 32767L));
  return out;
}

}  // namespace rhp::voice::testing
