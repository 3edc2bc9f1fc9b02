// `rhp play`: a local game. Headless (--headless, or when there is no
// display) bots take every seat and the transcript is printed, ending with the
// result; the same seed gives the same transcript. With a display the user
// plays one seat in a window (play_window.cpp).
#include <cstdio>
#include <cstdlib>

#include "game/app/commands.h"
#include "game/app/play_session.h"
#include "game/app/site_assets.h"

namespace rhp::app {

int run_play_headless(const PlayOptions& o, const SiteModels& models) {
  auto session = PlaySession::create(o, models, -1);
  if (!session.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", session.error().message.c_str());
    return 1;
  }
  PlaySession& s = *session.value();
  const auto& info = s.sim().scenario_info();
  std::printf("rhp play: %s, %d participants (all bots), seed %llu, bot errors %d/1000\n", info.name.c_str(),
              o.players, static_cast<unsigned long long>(o.seed), o.bot_error_per_mille);
  s.print_tick(stdout);
  const std::int32_t last = o.max_seconds * game::sim::kTicksPerSecond;
  while (!s.sim().finished() && s.sim().tick() < last) {
    s.step();
    s.print_tick(stdout);
    if (o.checksums && s.sim().tick() % game::sim::kTicksPerSecond == 0)
      std::printf("tick %5d  checksum  %016llx\n", s.sim().tick(),
                  static_cast<unsigned long long>(s.sim().checksum()));
  }
  const bool script_failed = s.sim().result().rfind("stopped by a script error", 0) == 0;
  if (!s.sim().finished())
    std::printf("result: not finished after %d s\n", o.max_seconds);
  else
    std::printf("result: %s\n", s.sim().result().c_str());
  std::printf("ticks: %d, checksum: %016llx\n", s.sim().tick(),
              static_cast<unsigned long long>(s.sim().checksum()));
  return script_failed ? 1 : 0;
}

int run_play(const PlayOptions& o) {
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", models.error().message.c_str());
    return 1;
  }
  if (o.headless) return run_play_headless(o, models.value());
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') {
    std::fprintf(stderr, "rhp play: no display; playing headless with bots in every seat (--headless)\n");
    return run_play_headless(o, models.value());
  }
  return run_play_window(o, models.value());
}

}  // namespace rhp::app
