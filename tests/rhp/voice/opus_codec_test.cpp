#include "rhp/voice/opus_codec.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "rhp/core/random.h"
#include "rhp/voice/voice_packet.h"

namespace rhp::voice {
namespace {

using ::testing::HasSubstr;

// Speech-like test signal: a voiced harmonic tone (f0 ~140 Hz gliding, 12
// harmonics falling 6 dB/octave) under a 4 Hz syllabic envelope.
std::vector<Sample> speech_like(std::size_t frames) {
  std::vector<Sample> s(frames * kFrameSamples);
  double phase = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t = static_cast<double>(i) / kSampleRate;
    const double f0 = 140.0 + 20.0 * std::sin(2.0 * M_PI * 1.3 * t);
    phase += 2.0 * M_PI * f0 / kSampleRate;
    double v = 0;
    for (int k = 1; k <= 12; ++k) v += std::sin(k * phase) / k;
    const double envelope = 0.15 + 0.85 * (0.5 - 0.5 * std::cos(2.0 * M_PI * 4.0 * t));
    s[i] = static_cast<Sample>(std::lround(5000.0 * envelope * v));
  }
  return s;
}

std::span<const Sample> frame_of(const std::vector<Sample>& s, std::size_t k) {
  return std::span<const Sample>(s).subspan(k * kFrameSamples, kFrameSamples);
}

std::vector<std::vector<std::uint8_t>> encode_all(const std::vector<Sample>& pcm,
                                                  EncoderSettings settings = {}) {
  auto enc = VoiceEncoder::create(settings);
  EXPECT_TRUE(enc.ok());
  std::vector<std::vector<std::uint8_t>> packets;
  for (std::size_t k = 0; k < pcm.size() / kFrameSamples; ++k) {
    std::vector<std::uint8_t> out;
    EXPECT_TRUE(enc->encode(frame_of(pcm, k), out).ok());
    packets.push_back(out);
  }
  return packets;
}

// SNR (dB) of `decoded` against `original` at the codec delay that fits best,
// over [from, to) samples of the original.
double best_snr_db(const std::vector<Sample>& original, const std::vector<Sample>& decoded, std::size_t from,
                   std::size_t to, int* lag_out = nullptr) {
  double best = -1e9;
  for (int lag = 0; lag <= 400; ++lag) {
    double sig = 0, noise = 0;
    for (std::size_t i = from; i < to && i + static_cast<std::size_t>(lag) < decoded.size(); ++i) {
      const double x = original[i];
      const double e = x - decoded[i + static_cast<std::size_t>(lag)];
      sig += x * x;
      noise += e * e;
    }
    const double snr = 10.0 * std::log10(sig / std::max(noise, 1.0));
    if (snr > best) {
      best = snr;
      if (lag_out != nullptr) *lag_out = lag;
    }
  }
  return best;
}

TEST(VoiceEncoder, SixteenKbpsIsAboutFortyBytesPerFrame) {
  const auto pcm = speech_like(100);
  const auto packets = encode_all(pcm);
  std::size_t total = 0;
  for (std::size_t k = 10; k < packets.size(); ++k) {
    EXPECT_GE(packets[k].size(), 1u);
    EXPECT_LE(packets[k].size(), kMaxOpusBytes);
    total += packets[k].size();
  }
  const double mean = static_cast<double>(total) / static_cast<double>(packets.size() - 10);
  std::printf("[ measured ] 16 kbps: %.1f bytes per 20 ms frame\n", mean);
  EXPECT_GT(mean, 30.0);
  EXPECT_LT(mean, 50.0);
}

TEST(VoiceEncoder, RefusesAFrameOfTheWrongSize) {
  auto enc = VoiceEncoder::create();
  ASSERT_TRUE(enc.ok());
  const std::vector<Sample> short_frame(160, 0);
  std::vector<std::uint8_t> out;
  const Status st = enc->encode(short_frame, out);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("frame of 160 samples; voice frames are 320"));
}

TEST(VoiceEncoder, RefusesABadBitrate) {
  EncoderSettings s;
  s.bitrate_bps = -5;
  auto enc = VoiceEncoder::create(s);
  ASSERT_FALSE(enc.ok());
  EXPECT_THAT(enc.error().message, HasSubstr("refused the bitrate setting"));
}

TEST(VoiceDecoder, RoundTripOfSpeechLikeSignalKeepsItsWaveform) {
  const auto pcm = speech_like(100);
  const auto packets = encode_all(pcm);
  auto dec = VoiceDecoder::create();
  ASSERT_TRUE(dec.ok());
  std::vector<Sample> decoded(pcm.size());
  for (std::size_t k = 0; k < packets.size(); ++k) {
    ASSERT_TRUE(
        dec->decode(packets[k], std::span<Sample>(decoded).subspan(k * kFrameSamples, kFrameSamples)).ok());
  }
  int lag = 0;
  const double snr = best_snr_db(pcm, decoded, 10 * kFrameSamples, 90 * kFrameSamples, &lag);
  std::printf("[ measured ] round-trip SNR %.2f dB at a codec delay of %d samples\n", snr, lag);
  // SILK at 16 kbps is a parametric coder: it keeps the spectrum better than
  // the waveform, so the waveform SNR is modest (measured 5.1 dB).
  EXPECT_GT(snr, 3.5);
  EXPECT_NEAR(lag, 102, 20);  // the codec's look-ahead and resampler delay (measured 102 samples)
  const auto middle = [](const std::vector<Sample>& v) {
    return std::span<const Sample>(v).subspan(10 * kFrameSamples, 80 * kFrameSamples);
  };
  EXPECT_NEAR(level_dbfs(middle(decoded)), level_dbfs(middle(pcm)), 1.5);
}

TEST(VoiceDecoder, RefusesCorruptTruncatedAndLongPackets) {
  struct Case {
    const char* name;
    std::vector<std::uint8_t> packet;
    const char* message;
  };
  const Case cases[] = {
      {"empty", {}, "corrupt Opus packet (empty)"},
      // Code 3 (arbitrary frame count) with a count of 0 frames.
      {"zero frames", {0x4B, 0x00, 0x11, 0x22}, "corrupt Opus packet (corrupted stream)"},
      // Code 1 (two equal frames) needs an even payload.
      {"odd pair", {0x41, 0x01, 0x02, 0x03}, "corrupt Opus packet (corrupted stream)"},
      // Code 2 (two frames, first length given): a 10 ms CELT pair whose first
      // frame says 200 bytes but only 3 follow, i.e. truncated.
      {"truncated pair", {0xEA, 200, 0x01, 0x02, 0x03}, "corrupt Opus packet (corrupted stream)"},
      // SILK wideband 40 ms (config 10), code 0.
      {"40 ms", {0x50, 0x0B, 0xE4, 0xC1, 0x36}, "Opus packet of 40 ms; voice frames are 20 ms"},
      // SILK wideband 10 ms (config 8).
      {"10 ms", {0x40, 0x0B, 0xE4}, "Opus packet of 10 ms; voice frames are 20 ms"},
      // CELT 2.5 ms (config 16).
      {"2.5 ms", {0x80, 0x0B, 0xE4}, "Opus packet of 2.5 ms; voice frames are 20 ms"},
  };
  auto dec = VoiceDecoder::create();
  ASSERT_TRUE(dec.ok());
  std::vector<Sample> out(kFrameSamples, 1234);
  for (const auto& c : cases) {
    const Status st = dec->decode(c.packet, out);
    ASSERT_FALSE(st.ok()) << c.name;
    EXPECT_THAT(st.error().message, HasSubstr(c.message)) << c.name;
  }
  // Still usable: a real packet decodes after the refusals.
  const auto pcm = speech_like(3);
  const auto packets = encode_all(pcm);
  EXPECT_TRUE(dec->decode(packets[1], out).ok());
}

TEST(VoiceDecoder, RandomBytesAreRefusedOrDecodeToAFrame) {
  // Opus has no checksum: random bytes whose TOC says "one 20 ms frame"
  // decode to noise. Everything else must be refused, never crash.
  Pcg32 rng(7);
  auto dec = VoiceDecoder::create();
  ASSERT_TRUE(dec.ok());
  std::vector<Sample> out(kFrameSamples);
  int refused = 0;
  for (int i = 0; i < 500; ++i) {
    std::vector<std::uint8_t> packet(1 + rng.below(60));
    for (auto& b : packet) b = static_cast<std::uint8_t>(rng.next());
    const Status st = dec->decode(packet, out);
    if (!st.ok()) {
      ++refused;
      EXPECT_THAT(st.error().message,
                  ::testing::AnyOf(HasSubstr("corrupt Opus packet ("), HasSubstr("voice frames are 20 ms")));
    }
  }
  // Most TOCs are not one 20 ms frame (only 4 of 32 configs with code 0 are).
  EXPECT_GT(refused, 300);
}

double frame_snr_db(std::span<const Sample> ref, std::span<const Sample> got) {
  double sig = 0, noise = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double x = ref[i];
    sig += x * x;
    const double e = x - got[i];
    noise += e * e;
  }
  return 10.0 * std::log10(sig / std::max(noise, 1.0));
}

struct ConcealScore {
  double plc_db = 0, fec_db = 0;
};

// Loses frames 20, 25, ... 55 one at a time and scores PLC and FEC of the lost
// frame against the lossless decode (mean SNR in dB).
ConcealScore conceal_lost_frames(const EncoderSettings& settings) {
  const auto pcm = speech_like(60);
  const auto packets = encode_all(pcm, settings);
  // Reference: what the decoder gives with no loss.
  auto ref_dec = VoiceDecoder::create();
  EXPECT_TRUE(ref_dec.ok());
  std::vector<Sample> reference(pcm.size());
  for (std::size_t k = 0; k < packets.size(); ++k) {
    EXPECT_TRUE(
        ref_dec->decode(packets[k], std::span<Sample>(reference).subspan(k * kFrameSamples, kFrameSamples))
            .ok());
  }
  double plc_total = 0, fec_total = 0;
  int trials = 0;
  for (std::size_t lost = 20; lost < 56; lost += 5) {
    auto plc = VoiceDecoder::create();
    auto fec = VoiceDecoder::create();
    EXPECT_TRUE(plc.ok() && fec.ok());
    std::vector<Sample> a(kFrameSamples), b(kFrameSamples);
    for (std::size_t k = 0; k < lost; ++k) {
      EXPECT_TRUE(plc->decode(packets[k], a).ok());
      EXPECT_TRUE(fec->decode(packets[k], b).ok());
    }
    EXPECT_FALSE(plc->conceal(a));
    EXPECT_TRUE(fec->conceal(b, packets[lost + 1]));
    EXPECT_GT(level_dbfs(a), -50.0) << "PLC of frame " << lost << " is silence";
    EXPECT_GT(level_dbfs(b), -50.0) << "FEC of frame " << lost << " is silence";
    const auto want = std::span<const Sample>(reference).subspan(lost * kFrameSamples, kFrameSamples);
    plc_total += frame_snr_db(want, a);
    fec_total += frame_snr_db(want, b);
    ++trials;
    // The next packet still decodes normally after it gave its FEC.
    EXPECT_TRUE(fec->decode(packets[lost + 1], b).ok());
  }
  return {plc_total / trials, fec_total / trials};
}

TEST(VoiceDecoder, ConcealmentIsNotSilenceAndFecBeatsPlc) {
  EncoderSettings settings;
  settings.bitrate_bps = 20000;
  const ConcealScore score = conceal_lost_frames(settings);
  std::printf("[ measured ] 20 kbps, lost frame vs lossless decode: PLC %.2f dB, FEC %.2f dB\n", score.plc_db,
              score.fec_db);
  EXPECT_GT(score.fec_db, score.plc_db + 3.0);
}

TEST(VoiceDecoder, AtSixteenKbpsLibopusSendsNoFec) {
  // libopus 1.3.1 turns SILK's LBRR (in-band FEC) on only above a rate
  // threshold (about 18.4 kbps for wideband at 10 % loss), so at the default
  // 16 kbps "FEC" decoding of the next packet is plain PLC. This pins that
  // finding: when it fails, libopus changed and the default can be revisited.
  const ConcealScore score = conceal_lost_frames(EncoderSettings{});
  std::printf("[ measured ] 16 kbps, lost frame vs lossless decode: PLC %.2f dB, FEC %.2f dB\n", score.plc_db,
              score.fec_db);
  EXPECT_NEAR(score.fec_db, score.plc_db, 0.01);
}

}  // namespace
}  // namespace rhp::voice
