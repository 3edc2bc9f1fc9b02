#include "rhp/voice/voice_sender.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rhp::voice {
namespace {

using ::testing::HasSubstr;

// A frame of a 300 Hz tone at `amplitude` (0: silence).
std::vector<Sample> tone(double amplitude, std::size_t frame_index) {
  std::vector<Sample> f(kFrameSamples);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double t = static_cast<double>(frame_index * kFrameSamples + i) / kSampleRate;
    f[i] = static_cast<Sample>(std::lround(amplitude * std::sin(2.0 * M_PI * 300.0 * t)));
  }
  return f;
}

struct Sent {
  VoicePacket packet;
  std::size_t frame = 0;  // which push sent it
};

// Pushes `silent` quiet frames then `loud` loud ones, frame k spoken at tick 10 + k.
std::vector<Sent> run(VoiceSender& s, int silent, int loud) {
  std::vector<Sent> sent;
  SenderOutput out;
  for (int k = 0; k < silent + loud; ++k) {
    const auto f = tone(k < silent ? 30.0 : 12000.0, static_cast<std::size_t>(k));
    EXPECT_TRUE(s.push(f, 10.0 + k, out).ok());
    for (std::size_t i = 0; i < out.count; ++i) {
      Sent x;
      EXPECT_TRUE(decode_voice_packet(out.packet(i), x.packet).ok());
      x.frame = static_cast<std::size_t>(k);
      sent.push_back(x);
    }
  }
  return sent;
}

TEST(VoiceSender, SilenceCostsNothing) {
  auto s = VoiceSender::create();
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(run(s.value(), 100, 0).empty());
  EXPECT_EQ(s.value().stats().frames_in, 100u);
  EXPECT_EQ(s.value().stats().bytes_sent, 0u);
}

TEST(VoiceSender, SpeechIsSentWithItsPreRollAndTickTags) {
  auto s = VoiceSender::create();
  ASSERT_TRUE(s.ok());
  const auto sent = run(s.value(), 50, 20);
  const int pre_roll = s.value().activity().pre_roll_frames();
  ASSERT_GE(sent.size(), 15u);
  // The first packet starts the talkspurt and carries the oldest held frame.
  EXPECT_EQ(sent[0].packet.flags, kTalkspurtStart);
  for (std::size_t i = 1; i < sent.size(); ++i) EXPECT_EQ(sent[i].packet.flags, 0) << i;
  // Sequence numbers are consecutive and the ticks step one per frame.
  for (std::size_t i = 1; i < sent.size(); ++i) {
    EXPECT_EQ(sequence_delta(sent[i].packet.sequence, sent[i - 1].packet.sequence), 1);
    EXPECT_NEAR(sent[i].packet.spoken_at() - sent[i - 1].packet.spoken_at(), 1.0, 1.0 / 256);
  }
  // The onset push sent the pre-roll with it: frames spoken before the push that sent them.
  const double onset_tick = 10.0 + static_cast<double>(sent[0].frame);
  EXPECT_NEAR(sent[0].packet.spoken_at(), onset_tick - pre_roll, 1.0 / 256);
  EXPECT_EQ(s.value().stats().packets_sent, sent.size());
}

TEST(VoiceSender, PushToTalkSendsOnlyWhileTheKeyIsHeld) {
  auto s = VoiceSender::create();
  ASSERT_TRUE(s.ok());
  s.value().set_mode(TalkMode::push_to_talk);
  EXPECT_TRUE(run(s.value(), 10, 20).empty());
  s.value().set_talk_key(true);
  EXPECT_FALSE(run(s.value(), 0, 10).empty());
  s.value().set_mode(TalkMode::muted);
  EXPECT_TRUE(run(s.value(), 0, 10).empty());
}

TEST(VoiceSender, RefusesAFrameOfTheWrongSize) {
  auto s = VoiceSender::create();
  ASSERT_TRUE(s.ok());
  SenderOutput out;
  const std::vector<Sample> short_frame(100, 0);
  auto st = s.value().push(short_frame, 0.0, out);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.error().message, HasSubstr("a frame of 100 samples"));
  EXPECT_EQ(out.count, 0u);
}

}  // namespace
}  // namespace rhp::voice
