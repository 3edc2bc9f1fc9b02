#include "game/app/site_voice.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <thread>

#include "net/loopback.h"
#include "rhp/voice/opus_codec.h"
#include "rhp/voice/voice_packet.h"
#include "rhp/voice/wav_file.h"
#include "tests/rhp/voice/speech_fixture.h"

namespace rhp::app {
namespace {

using ::testing::HasSubstr;

// A world that only counts ticks: SiteVoice needs a site that plays, not a game.
class TickWorld final : public net::World {
 public:
  std::int32_t tick() const override { return tick_; }
  void advance(std::int32_t tick, std::span<const net::TurnCommand>) override { tick_ = tick; }
  Status save(std::vector<std::uint8_t>& out) const override {
    out.assign(4, 0);
    return {};
  }
  Status load(std::span<const std::uint8_t>) override { return {}; }
  std::uint64_t checksum() const override { return 0; }
  bool finished() const override { return false; }

 private:
  std::int32_t tick_ = 0;
};

net::Fingerprint fingerprint() { return {"test-build", 1, 2, 3}; }

// Two sites on a loopback network. Their clock is the steady clock (as a
// real site's, which SiteVoice's audio clock also reads) pushed ahead by the
// ticks stepped to get the game going.
struct Room {
  Room() {
    net::HostConfig hc;
    hc.setup = {"ticks", 2, 7, 100000, {}};
    hc.fingerprint = fingerprint();
    host_transport = network.listen();
    host = std::make_unique<net::LockstepHost>(hc, *host_transport, host_world, clock());
    for (std::int8_t seat = 0; seat < 2; ++seat) {
      auto& s = sites.emplace_back(std::make_unique<Slot>());
      s->transport = network.connect();
      net::SiteConfig sc;
      sc.build = "test-build";
      sc.seats = {seat};
      Slot* slot = s.get();
      s->site = std::make_unique<net::LockstepSite>(
          sc, *s->transport,
          [slot](const net::Welcome&) -> Expected<net::OpenedGame> {
            return net::OpenedGame{&slot->world, fingerprint()};
          },
          clock());
    }
    for (int i = 0; i < 60; ++i) {
      ahead_us += net::kTickUs;
      host->update();
      for (auto& s : sites) s->site->update();
    }
  }
  net::Clock clock() {
    return [this] { return net::steady_clock_us() + ahead_us; };
  }
  net::LockstepSite& site() { return *sites[0]->site; }

  struct Slot {
    std::unique_ptr<net::Transport> transport;
    TickWorld world;
    std::unique_ptr<net::LockstepSite> site;
  };
  std::int64_t ahead_us = 0;
  net::LoopbackNetwork network;
  std::unique_ptr<net::Transport> host_transport;
  TickWorld host_world;
  std::unique_ptr<net::LockstepHost> host;
  std::vector<std::unique_ptr<Slot>> sites;
};

const std::vector<std::string> kWords = {"A", "B", "C"};
const std::vector<std::string> kNames = {"P1", "P2"};

std::string temp_path(const std::string& name) {
  return voice::testing::temp_dir() + "/site-voice-" + std::to_string(getpid()) + "-" + name;
}

TEST(SiteVoice, FramesCaughtUpLateCarryTheTickTheyWereSpokenOn) {
  Room room;
  ASSERT_EQ(room.site().phase(), net::LockstepSite::Phase::playing);
  // Speech from the first sample, so the sender speaks within the catch-up.
  std::vector<voice::Sample> speech = voice::testing::speak("hello hello hello");
  ASSERT_FALSE(speech.empty());
  std::size_t first = 0;
  while (first < speech.size() && std::abs(speech[first]) < 1000) ++first;
  speech.erase(speech.begin(), speech.begin() + static_cast<std::ptrdiff_t>(first));
  // Three quiet frames first: the sender's noise floor starts at the first frame's level.
  std::vector<voice::Sample> audio = voice::testing::noise(0.06, -60.0);
  voice::testing::append(audio, speech);
  const std::string input = temp_path("input.wav");
  ASSERT_TRUE(voice::write_wav(input, audio).ok());

  VoiceOptions o;
  o.input = input;
  o.output = "none";
  auto created = SiteVoice::create(o, room.site(), kWords, kNames, {0}, 0, stderr);
  ASSERT_TRUE(created.ok()) << created.error().message;
  SiteVoice& v = *created.value();
  std::vector<voice::VoicePacket> sent;
  v.record = [&](int seat, std::span<const std::uint8_t> frame) {
    voice::VoicePacket p;
    if (seat == 0 && voice::decode_voice_packet(frame, p).ok()) sent.push_back(p);
  };
  // A loop hitch: the ~7 frames due meanwhile are all captured by one update
  // (under the 200 ms after which SiteVoice skips instead of catching up).
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  v.update();
  std::filesystem::remove(input);

  ASSERT_GE(sent.size(), 3u);
  const double frame_ticks = voice::kFrameMs * net::kTicksPerSecond / 1000.0;  // 0.6
  for (std::size_t i = 1; i < sent.size(); ++i) {
    ASSERT_EQ(voice::sequence_delta(sent[i].sequence, sent[i - 1].sequence), 1);
    EXPECT_NEAR(sent[i].spoken_at() - sent[i - 1].spoken_at(), frame_ticks, 0.02) << "frame " << i;
  }
}

TEST(SiteVoice, RefusesAnEmptyBotClipNamingIt) {
  Room room;
  const std::string dir = temp_path("bots");
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(voice::write_wav(dir + "/A.wav", voice::testing::tone(0.2, -12.0)).ok());
  ASSERT_TRUE(voice::write_wav(dir + "/B.wav", {}).ok());
  VoiceOptions o;
  o.input = "none";
  o.output = "none";
  o.bot_voice = dir;
  auto created = SiteVoice::create(o, room.site(), kWords, kNames, {0}, -1, stderr);
  std::filesystem::remove_all(dir);
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.error().message, "--bot-voice: " + dir + "/B.wav has no samples");
}

TEST(SiteVoice, TheMuteKeyDoesNotUnmuteASeatMutedByTheOption) {
  Room room;
  VoiceOptions o;
  o.input = "none";
  o.output = "none";
  o.mute = {1};
  auto created = SiteVoice::create(o, room.site(), kWords, kNames, {0}, 0, stderr);
  ASSERT_TRUE(created.ok()) << created.error().message;
  SiteVoice& v = *created.value();
  v.set_muted(1, true);   // the mute key: others muted ...
  v.set_muted(1, false);  // ... and back
  // Seat 1 speaks one frame; the host relays it to site 0.
  std::vector<voice::Sample> pcm(voice::kFrameSamples, 0);
  auto encoder = voice::VoiceEncoder::create();
  ASSERT_TRUE(encoder.ok());
  voice::VoicePacket p;
  p.tick = 60;
  ASSERT_TRUE(encoder.value().encode(pcm, p.opus).ok());
  std::vector<std::uint8_t> bytes;
  voice::encode_voice_packet(p, bytes);
  ASSERT_TRUE(room.sites[1]->site->send_voice(1, bytes));
  for (int i = 0; i < 3; ++i) {
    room.ahead_us += net::kTickUs;
    room.host->update();
    for (auto& s : room.sites) s->site->update();
  }
  v.update();
  EXPECT_THAT(v.summary(1.0), HasSubstr("voice: 1 frames of muted seats not played"));
}

// Opus decodes each frame from the state the one before left, so a seat's
// frames must be decoded in the order spoken, whatever order they were recorded in.
TEST(RenderReplayVoice, DecodesEachSeatsFramesInTheOrderSpoken) {
  auto encoder = voice::VoiceEncoder::create();
  ASSERT_TRUE(encoder.ok());
  const std::vector<voice::Sample> speech = voice::testing::tone(0.4, -12.0, 300.0);
  net::Replay in_order;
  for (std::size_t f = 0; f * voice::kFrameSamples < speech.size(); ++f) {
    voice::VoicePacket p;
    p.sequence = static_cast<std::uint16_t>(f);
    p.tick = static_cast<std::int32_t>(f * 6 / 10);  // 0.6 ticks a frame
    p.tick_fraction = static_cast<std::uint8_t>((f * 6 % 10) * 256 / 10);
    ASSERT_TRUE(encoder.value()
                    .encode(std::span<const voice::Sample>(speech).subspan(f * voice::kFrameSamples,
                                                                           voice::kFrameSamples),
                            p.opus)
                    .ok());
    net::Replay::VoiceFrame vf;
    vf.seat = 1;
    voice::encode_voice_packet(p, vf.frame);
    in_order.voice.push_back(vf);
  }
  net::Replay shuffled = in_order;
  std::swap(shuffled.voice[3], shuffled.voice[4]);  // one frame overtook another on the network
  std::swap(shuffled.voice[10], shuffled.voice[12]);
  auto a = render_replay_voice(in_order);
  auto b = render_replay_voice(shuffled);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(a.value(), b.value());
}

}  // namespace
}  // namespace rhp::app
