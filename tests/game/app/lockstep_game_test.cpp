#include "game/app/lockstep_game.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "game/app/play_session.h"
#include "game/app/site_assets.h"

namespace rhp::app {
namespace {

// A voice frame the replay refuses (here an empty one; kMaxReplayVoiceFrames,
// 2^21 records, is the same refusal but too slow to reach in a test) stops
// only the voice: the commands are still recorded and the replay ends whole.
TEST(SimWorld, AVoiceFrameTheReplayRefusesStopsOnlyTheVoice) {
  auto models = load_site_models();
  ASSERT_TRUE(models.ok()) << models.error().message;
  PlayOptions o;
  o.headless = true;
  auto session = PlaySession::create(o, models.value(), -1);
  ASSERT_TRUE(session.ok()) << session.error().message;
  SimWorld world(std::move(session).value());
  const std::string path = std::filesystem::temp_directory_path().string() + "/rhp-sim-world-voice-" +
                           std::to_string(getpid()) + ".rhpreplay";
  auto writer = net::ReplayWriter::create(path, net::ReplayHeader{{"pointing", 4, 1, 600, {}}, {}, {}});
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  world.set_replay(std::move(writer).value());

  const std::vector<std::uint8_t> frame = {1, 2, 3};
  world.record_voice(0, frame);
  world.record_voice(0, {});     // refused
  world.record_voice(0, frame);  // voice is off for the rest of the game
  for (std::int32_t t = 1; t <= 10; ++t) world.advance(t, {});
  world.end_replay();

  auto replay = net::read_replay(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(replay.ok()) << replay.error().message;
  EXPECT_TRUE(replay->complete);
  EXPECT_EQ(replay->last_tick, 10);
  ASSERT_EQ(replay->voice.size(), 1u);
  EXPECT_EQ(replay->voice[0].frame, frame);
}

}  // namespace
}  // namespace rhp::app
