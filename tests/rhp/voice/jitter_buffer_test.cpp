#include "rhp/voice/jitter_buffer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "rhp/core/random.h"
#include "rhp/voice/av_sync.h"
#include "rhp/voice/opus_codec.h"

namespace rhp::voice {
namespace {

using ::testing::HasSubstr;

constexpr double kTickMs = 1000.0 / 30.0;

// 50 frames of a speech-like signal (harmonic tone, syllabic envelope),
// encoded once; a talkspurt cycles through them.
const std::vector<std::vector<std::uint8_t>>& opus_frames() {
  static const auto frames = [] {
    std::vector<std::vector<std::uint8_t>> out;
    auto enc = VoiceEncoder::create();
    RHP_ASSERT(enc.ok(), "encoder");
    std::vector<Sample> pcm(kFrameSamples);
    double phase = 0;
    for (std::size_t k = 0; k < 50; ++k) {
      for (std::size_t i = 0; i < kFrameSamples; ++i) {
        const double t = static_cast<double>(k * kFrameSamples + i) / kSampleRate;
        phase += 2.0 * M_PI * 140.0 / kSampleRate;
        double v = 0;
        for (int h = 1; h <= 8; ++h) v += std::sin(h * phase) / h;
        pcm[i] = static_cast<Sample>(std::lround(4000.0 * (0.6 - 0.4 * std::cos(2.0 * M_PI * 4.0 * t)) * v));
      }
      std::vector<std::uint8_t> bytes;
      RHP_ASSERT(enc->encode(pcm, bytes).ok(), "encode");
      out.push_back(bytes);
    }
    return out;
  }();
  return frames;
}

VoicePacket packet_at(std::uint16_t sequence, double spoken_tick, bool start = false) {
  VoicePacket p;
  p.sequence = sequence;
  p.flags = start ? kTalkspurtStart : 0;
  p.tick = static_cast<std::int32_t>(std::floor(spoken_tick));
  p.tick_fraction = static_cast<std::uint8_t>(std::min(255.0, std::floor((spoken_tick - p.tick) * 256.0)));
  p.opus = opus_frames()[sequence % opus_frames().size()];
  return p;
}

// A virtual-clock run: one speaker, `talkspurts` of `frames` frames with
// `gap_frames` of silence between them (the sequence counts only frames sent).
// Frame k is spoken at virtual time 1000 + 20 k ms (sim tick = time / tick).
// The avatars are shown `motion_after_ms` after the sim (plus the MotionDelay
// when `adapt_motion`); a packet arrives `delay_ms` + U[0, jitter_ms) after
// it was spoken, or never with probability `loss`.
struct Scenario {
  int talkspurts = 1;
  int frames = 50;
  int gap_frames = 10;
  double motion_after_ms = 0;
  double delay_ms = 0;
  double jitter_ms = 0;
  double loss = 0;
  bool adapt_motion = false;
  std::uint64_t seed = 1;
};

struct Outcome {
  JitterStats stats;
  std::vector<double> offsets;  // the last window's played-frame offsets
  int lost = 0;                 // packets the network dropped
  int lost_inside = 0;          // ... not a talkspurt's first frame
  int lost_with_next = 0;       // ... inside a talkspurt, with the next frame of it delivered
  double motion_delay_ms = 0;
  double max_voice_delay_ms = 0;
};

Outcome run(const Scenario& sc, JitterConfig config = {}) {
  struct Arrival {
    double at_ms;
    VoicePacket packet;
  };
  Pcg32 rng(sc.seed);
  std::vector<Arrival> arrivals;
  std::vector<bool> delivered;
  std::uint16_t sequence = 0;
  double last_spoken_ms = 0;
  for (int t = 0; t < sc.talkspurts; ++t) {
    for (int k = 0; k < sc.frames; ++k) {
      const int slot = t * (sc.frames + sc.gap_frames) + k;
      const double spoken_ms = 1000.0 + 20.0 * slot;
      last_spoken_ms = spoken_ms;
      const bool lost = rng.below(1'000'000) < sc.loss * 1'000'000;
      const double jitter = sc.jitter_ms * rng.below(1'000'000) / 1'000'000.0;
      delivered.push_back(!lost);
      if (!lost) {
        arrivals.push_back(
            {spoken_ms + sc.delay_ms + jitter, packet_at(sequence, spoken_ms / kTickMs, k == 0)});
      }
      ++sequence;
    }
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const Arrival& a, const Arrival& b) { return a.at_ms < b.at_ms; });
  Outcome outcome;
  for (std::size_t i = 0; i < delivered.size(); ++i) {
    if (delivered[i]) continue;
    const auto k = static_cast<int>(i) % sc.frames;
    ++outcome.lost;
    if (k > 0) ++outcome.lost_inside;
    if (k > 0 && k + 1 < sc.frames && delivered[i + 1]) ++outcome.lost_with_next;
  }

  auto jb = JitterBuffer::create(config);
  RHP_ASSERT(jb.ok(), "jitter buffer");
  MotionDelay motion;
  double motion_delay = 0;
  auto presented = [&](double now_ms) { return (now_ms - sc.motion_after_ms - motion_delay) / kTickMs; };
  std::vector<Sample> out(kFrameSamples);
  std::size_t next = 0;
  const double end_ms = last_spoken_ms + sc.delay_ms + sc.jitter_ms + 1000.0;
  for (double now = 7.0; now < end_ms; now += 20.0) {
    for (; next < arrivals.size() && arrivals[next].at_ms <= now; ++next) {
      jb->push(arrivals[next].packet, presented(arrivals[next].at_ms));
    }
    (void)jb->pull(presented(now), out);
    outcome.max_voice_delay_ms = std::max(outcome.max_voice_delay_ms, jb->voice_delay_ms());
    if (sc.adapt_motion) motion_delay = motion.update(jb->lateness_p95_ms(), 20.0);
  }
  outcome.stats = jb->stats();
  jb->played_offsets(outcome.offsets);
  outcome.motion_delay_ms = motion_delay;
  return outcome;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

TEST(JitterBuffer, NoJitterAndVoiceEarlyPlaysEveryFrameAligned) {
  Scenario sc;
  sc.talkspurts = 3;
  sc.motion_after_ms = 100;  // avatars shown 100 ms after speaking
  sc.delay_ms = 10;          // voice there after 10 ms
  const Outcome o = run(sc);
  EXPECT_EQ(o.stats.received, 150u);
  EXPECT_EQ(o.stats.played, 150u);
  // Nothing lost; the only concealment is the conceal_frames (3) of fade-out
  // after each talkspurt, which the receiver cannot tell from a loss.
  EXPECT_EQ(o.stats.concealed, 9u);
  EXPECT_EQ(o.stats.fec_recovered, 0u);
  EXPECT_EQ(o.stats.late, 0u);
  EXPECT_EQ(o.stats.skipped, 0u);
  EXPECT_EQ(o.stats.voice_delay_ms, 0.0);  // voice early: it waits for its motion, no extra delay
  EXPECT_NEAR(o.stats.lateness_p95_ms, -90.0, 0.2);
  ASSERT_EQ(o.offsets.size(), 150u);
  for (double off : o.offsets) {
    EXPECT_LE(std::abs(off), 10.0 + 0.2);  // half a frame, plus the 1/256-tick rounding of spoken_at
  }
}

TEST(JitterBuffer, HundredMsJitterStaysInsideTheIs191Window) {
  Scenario sc;
  sc.talkspurts = 12;
  sc.motion_after_ms = 150;
  sc.delay_ms = 80;
  sc.jitter_ms = 100;
  sc.seed = 42;
  JitterConfig config;
  config.window = 1000;  // every played frame of the 12 talkspurts, the first one included
  const Outcome o = run(sc, config);
  const double p05 = percentile(o.offsets, 0.05);
  const double p95 = percentile(o.offsets, 0.95);
  std::printf(
      "[ measured ] 100 ms jitter: offset median %.1f, p95 %.1f, p05 %.1f, min %.1f, max %.1f ms over %zu "
      "frames; "
      "voice delay %.1f ms, lateness p95 %.1f ms; played %llu, concealed %llu, late %llu\n",
      o.stats.offset_median_ms, p95, p05, o.stats.offset_min_ms, o.stats.offset_max_ms,
      o.stats.offset_samples, o.stats.voice_delay_ms, o.stats.lateness_p95_ms,
      static_cast<unsigned long long>(o.stats.played), static_cast<unsigned long long>(o.stats.concealed),
      static_cast<unsigned long long>(o.stats.late));
  EXPECT_EQ(o.stats.offset_samples, o.stats.played);
  EXPECT_DOUBLE_EQ(o.stats.offset_p95_ms, p95);
  EXPECT_LE(p95, 45.0);
  EXPECT_GE(p05, -15.0);
  EXPECT_LE(o.stats.voice_delay_ms, 30.0);
  EXPECT_GE(o.stats.played, 12u * 50u * 9 / 10);  // at most 10 % concealed or dropped
}

TEST(JitterBuffer, LateVoiceCapsItsDelayAndMotionDelayBringsItIntoTheWindow) {
  Scenario sc;
  sc.talkspurts = 20;
  sc.motion_after_ms = 20;
  sc.delay_ms = 50;  // 100 +- 50 ms
  sc.jitter_ms = 100;
  sc.adapt_motion = true;
  sc.seed = 9;
  const Outcome o = run(sc);
  const double p05 = percentile(o.offsets, 0.05);
  const double p95 = percentile(o.offsets, 0.95);
  std::printf(
      "[ measured ] late voice: motion delay %.1f ms, voice delay %.1f ms (max %.1f), lateness p95 %.1f ms, "
      "offset median %.1f, p95 %.1f, p05 %.1f ms\n",
      o.motion_delay_ms, o.stats.voice_delay_ms, o.max_voice_delay_ms, o.stats.lateness_p95_ms,
      o.stats.offset_median_ms, p95, p05);
  EXPECT_EQ(o.max_voice_delay_ms, 30.0);  // capped at max_voice_behind_ms
  // 100 +- 50 ms after speaking against motion 20 ms after: p95 lateness ~125,
  // so the motion must be held back by about 125 - 30 = 95 ms.
  EXPECT_GT(o.motion_delay_ms, 80.0);
  EXPECT_LT(o.motion_delay_ms, 140.0);
  EXPECT_LE(p95, 45.0);
  EXPECT_GE(p05, -15.0);
}

TEST(JitterBuffer, FivePercentLossIsConcealedAndRecoveredFromTheNextPacket) {
  Scenario sc;
  sc.talkspurts = 10;
  sc.motion_after_ms = 100;
  sc.delay_ms = 20;
  sc.loss = 0.05;
  sc.seed = 5;
  const Outcome o = run(sc);
  ASSERT_GT(o.lost, 10);
  std::printf("[ measured ] 5 %% loss: %d lost (%d inside talkspurts), concealed %llu, FEC-concealed %llu\n",
              o.lost, o.lost_inside, static_cast<unsigned long long>(o.stats.concealed),
              static_cast<unsigned long long>(o.stats.fec_recovered));
  EXPECT_EQ(o.stats.played, 500u - static_cast<std::uint64_t>(o.lost));
  // Every frame lost inside a talkspurt is concealed, plus the 3 frames of
  // fade-out after each of the 10 talkspurts (a lost last frame is part of
  // its fade-out, so that can be fewer).
  EXPECT_LE(o.stats.concealed, static_cast<std::uint64_t>(o.lost_inside) + 30u);
  EXPECT_GE(o.stats.concealed, static_cast<std::uint64_t>(o.lost_inside) + 30u - 10u);
  // Voice is 80 ms early, so the next frame is there for every loss inside a talkspurt.
  EXPECT_EQ(o.stats.fec_recovered, static_cast<std::uint64_t>(o.lost_with_next));
  EXPECT_EQ(o.stats.late, 0u);
}

JitterBuffer make_buffer(JitterConfig c = {}) {
  auto jb = JitterBuffer::create(c);
  RHP_ASSERT(jb.ok(), "jitter buffer");
  return std::move(jb).value();
}

TEST(JitterBuffer, DuplicatesAndReorderingAreHandled) {
  JitterBuffer jb = make_buffer();
  const double frame = 20.0 / kTickMs;
  // Frames 0..9 spoken at tick 100 + 0.6 k, delivered in swapped pairs while
  // the avatars are at tick 90 (early), each one twice.
  const int order[] = {1, 0, 3, 2, 5, 4, 7, 6, 9, 8};
  for (int k : order) {
    const VoicePacket p = packet_at(static_cast<std::uint16_t>(k), 100.0 + k * frame, k == 0);
    jb.push(p, 90.0);
    jb.push(p, 90.0);
  }
  std::vector<Sample> out(kFrameSamples);
  int voice = 0;
  for (int i = 0; i < 40; ++i) {
    if (jb.pull(90.0 + i * frame, out) == FrameKind::voice) ++voice;
  }
  const JitterStats st = jb.stats();
  EXPECT_EQ(voice, 10);
  EXPECT_EQ(st.received, 20u);
  EXPECT_EQ(st.duplicate, 10u);
  EXPECT_EQ(st.played, 10u);
  EXPECT_EQ(st.late, 0u);
  EXPECT_EQ(st.skipped, 0u);
  // A frame whose turn is over is late, not played again.
  jb.push(packet_at(4, 100.0 + 4 * frame), 120.0);
  EXPECT_EQ(jb.stats().late, 1u);
}

TEST(JitterBuffer, PlaysConsecutiveFramesInSequenceOrder) {
  // Different payload bytes per frame make the order observable through the
  // decoded samples: decode the expected order on a second decoder.
  JitterBuffer jb = make_buffer();
  auto reference = VoiceDecoder::create();
  ASSERT_TRUE(reference.ok());
  const double frame = 20.0 / kTickMs;
  for (int k : {2, 0, 1, 4, 3})
    jb.push(packet_at(static_cast<std::uint16_t>(k), 50.0 + k * frame, k == 0), 40.0);
  std::vector<Sample> out(kFrameSamples), want(kFrameSamples);
  int k = 0;
  for (int i = 0; i < 30 && k < 5; ++i) {
    if (jb.pull(40.0 + i * frame, out) != FrameKind::voice) continue;
    ASSERT_TRUE(reference->decode(opus_frames()[static_cast<std::size_t>(k)], want).ok());
    EXPECT_EQ(out, want) << "frame " << k;
    ++k;
  }
  EXPECT_EQ(k, 5);
}

TEST(JitterBuffer, OverflowDropsTheOldestAndCountsIt) {
  JitterConfig c;
  c.capacity = 8;
  JitterBuffer jb = make_buffer(c);
  const double frame = 20.0 / kTickMs;
  // Frames arrive as they are spoken but nobody pulls (a stalled output).
  for (int k = 0; k < 20; ++k) {
    jb.push(packet_at(static_cast<std::uint16_t>(k), 100.0 + k * frame, k == 0), 100.0 + k * frame);
  }
  EXPECT_EQ(jb.stats().dropped_full, 12u);
  // A frame older than all those held is the one dropped.
  jb.push(packet_at(3, 100.0 + 3 * frame), 100.0 + 20 * frame);
  EXPECT_EQ(jb.stats().dropped_full, 13u);
  // The 8 newest (12..19) are what plays once the output runs again.
  std::vector<Sample> out(kFrameSamples);
  int voice = 0;
  for (int i = 0; i < 30; ++i) {
    if (jb.pull(100.0 + 12 * frame + i * frame, out) == FrameKind::voice) ++voice;
  }
  EXPECT_EQ(voice, 8);
}

TEST(JitterBuffer, CorruptPayloadIsRefusedAndConcealed) {
  JitterBuffer jb = make_buffer();
  const double frame = 20.0 / kTickMs;
  for (int k = 0; k < 6; ++k) {
    VoicePacket p = packet_at(static_cast<std::uint16_t>(k), 10.0 + k * frame, k == 0);
    if (k == 3) p.opus = {0x4B, 0x00, 0x01};  // code 3 with zero frames
    jb.push(p, 0.0);
  }
  std::vector<Sample> out(kFrameSamples);
  std::vector<FrameKind> kinds;
  double concealed_level = kSilenceDb;
  for (int i = 0; i < 12; ++i) {
    const FrameKind kind = jb.pull(10.0 + (i - 2) * frame, out);
    if (kind != FrameKind::silence || !kinds.empty()) kinds.push_back(kind);
    if (kinds.size() == 4) concealed_level = level_dbfs(out);
  }
  ASSERT_GE(kinds.size(), 6u);
  const std::vector<FrameKind> expected = {FrameKind::voice,     FrameKind::voice, FrameKind::voice,
                                           FrameKind::concealed, FrameKind::voice, FrameKind::voice};
  EXPECT_EQ(std::vector<FrameKind>(kinds.begin(), kinds.begin() + 6), expected);
  EXPECT_GT(concealed_level, -60.0);  // the refused frame is concealed, not silenced
  const JitterStats st = jb.stats();
  EXPECT_EQ(st.refused, 1u);
  EXPECT_EQ(st.played, 5u);
}

TEST(JitterBuffer, TalkspurtEndsAfterConcealFramesAndTheNextStartsAligned) {
  JitterBuffer jb = make_buffer();
  const double frame = 20.0 / kTickMs;
  // Talkspurt A: 0..4 at tick 10; talkspurt B: 5..9 spoken 10 frames later.
  for (int k = 0; k < 5; ++k)
    jb.push(packet_at(static_cast<std::uint16_t>(k), 10.0 + k * frame, k == 0), 0.0);
  std::vector<Sample> out(kFrameSamples);
  std::vector<FrameKind> kinds;
  for (int i = 0; i < 10; ++i) kinds.push_back(jb.pull(10.0 + i * frame, out));
  const std::vector<FrameKind> a = {FrameKind::voice,     FrameKind::voice,     FrameKind::voice,
                                    FrameKind::voice,     FrameKind::voice,     FrameKind::concealed,
                                    FrameKind::concealed, FrameKind::concealed, FrameKind::silence,
                                    FrameKind::silence};
  EXPECT_EQ(kinds, a);
  // B's numbers (5, 6, 7) are the slots just concealed; its start flag makes it a new talkspurt.
  for (int k = 5; k < 10; ++k) {
    jb.push(packet_at(static_cast<std::uint16_t>(k), 10.0 + (k + 10) * frame, k == 5), 10.0 + 10 * frame);
  }
  EXPECT_EQ(jb.stats().late, 0u);
  int voice = 0;
  for (int i = 10; i < 25; ++i) {
    if (jb.pull(10.0 + i * frame, out) == FrameKind::voice) ++voice;
  }
  EXPECT_EQ(voice, 5);
  std::vector<double> offsets;
  jb.played_offsets(offsets);
  ASSERT_EQ(offsets.size(), 10u);
  for (double off : offsets) EXPECT_NEAR(off, jb.voice_delay_ms(), 10.2);
}

TEST(JitterBuffer, VoiceFallingBehindIsReAlignedBySkipping) {
  JitterBuffer jb = make_buffer();
  const double frame = 20.0 / kTickMs;
  for (int k = 0; k < 20; ++k)
    jb.push(packet_at(static_cast<std::uint16_t>(k), 10.0 + k * frame, k == 0), 0.0);
  std::vector<Sample> out(kFrameSamples);
  const double delay = jb.voice_delay_ms() / kTickMs;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(jb.pull(10.0 + delay + i * frame, out), FrameKind::voice);
  // The motion jumps 100 ms ahead (its delay was released): 5 frames skipped.
  EXPECT_EQ(jb.pull(10.0 + delay + 10 * frame, out), FrameKind::voice);
  EXPECT_EQ(jb.stats().skipped, 5u);
  std::vector<double> offsets;
  jb.played_offsets(offsets);
  EXPECT_NEAR(offsets.back(), jb.voice_delay_ms(), 10.2);
}

TEST(JitterBuffer, SequenceWrapsInsideATalkspurt) {
  JitterBuffer jb = make_buffer();
  const double frame = 20.0 / kTickMs;
  for (int k = 0; k < 12; ++k) {
    jb.push(packet_at(static_cast<std::uint16_t>(65530 + k), 10.0 + k * frame, k == 0), 0.0);
  }
  std::vector<Sample> out(kFrameSamples);
  int voice = 0;
  for (int i = 0; i < 20; ++i) {
    if (jb.pull(10.0 + i * frame, out) == FrameKind::voice) ++voice;
  }
  EXPECT_EQ(voice, 12);
  EXPECT_EQ(jb.stats().concealed, 3u);  // only the fade-out after the last
  EXPECT_EQ(jb.stats().skipped, 0u);
}

TEST(JitterBuffer, RefusesFramesSpokenFurtherAheadThanItSpans) {
  JitterBuffer jb = make_buffer();  // 64 frames = 38.4 ticks
  jb.push(packet_at(1, 1000.0, true), 10.0);
  jb.push(packet_at(2, 40.0, true), 10.0);
  const JitterStats st = jb.stats();
  EXPECT_EQ(st.refused, 1u);
  EXPECT_EQ(st.received, 2u);
}

TEST(JitterBuffer, DropsATalkspurtStartFarBehindItsMotion) {
  JitterBuffer jb = make_buffer();
  // Spoken at tick 10, arriving when the avatars are at tick 100 (3 s later).
  jb.push(packet_at(1, 10.0, true), 100.0);
  std::vector<Sample> out(kFrameSamples);
  EXPECT_EQ(jb.pull(100.0, out), FrameKind::silence);
  EXPECT_EQ(jb.stats().late, 1u);
  EXPECT_EQ(jb.stats().played, 0u);
}

TEST(JitterBuffer, CreateRefusesBadConfigs) {
  struct Case {
    JitterConfig config;
    const char* message;
  };
  JitterConfig zero_capacity, huge_window, bad_tick, bad_conceal;
  zero_capacity.capacity = 0;
  huge_window.window = kMaxJitterWindow + 1;
  bad_tick.tick_ms = 0;
  bad_conceal.conceal_frames = -1;
  const Case cases[] = {{zero_capacity, "capacity 0 outside 1..1024"},
                        {huge_window, "window 4097 outside 1..4096"},
                        {bad_tick, "tick_ms must be positive"},
                        {bad_conceal, "conceal_frames -1 outside 0..50"}};
  for (const auto& c : cases) {
    auto jb = JitterBuffer::create(c.config);
    ASSERT_FALSE(jb.ok()) << c.message;
    EXPECT_THAT(jb.error().message, HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace rhp::voice
