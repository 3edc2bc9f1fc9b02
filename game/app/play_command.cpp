// `rhp play`: a local game. Headless (--headless, or when there is no
// display) bots take every seat and the transcript is printed, ending with the
// result; the same seed gives the same transcript. With a display the user
// plays one seat in a window (play_window.cpp).
#include <cstdio>
#include <cstdlib>

#include "game/app/commands.h"
#include "game/app/play_session.h"
#include "game/app/site_assets.h"
#include "game/app/lockstep_game.h"
#include "net/loopback.h"

namespace rhp::app {

int run_play_headless(const PlayOptions& o, const SiteModels& models) {
  // The host and the one site of a local game, in this process over the
  // loopback: the same lockstep path as a game across sites. Headless it runs
  // on a virtual clock, one tick per step, as fast as the machine goes.
  auto hw = host_world(o, models);
  if (!hw.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", hw.error().message.c_str());
    return 1;
  }
  std::int64_t now_us = 0;
  const net::Clock clock = [&now_us] { return now_us; };
  net::LoopbackNetwork network;
  auto host_end = network.listen();
  auto site_end = network.connect();
  net::HostConfig hc;
  hc.setup = game_setup(o);
  hc.fingerprint = hw.value()->session().fingerprint();
  net::LockstepHost host(hc, *host_end, *hw.value(), clock);

  SiteGame::Config gc;
  gc.options = o;
  char header[256];
  std::snprintf(header, sizeof header, "rhp play: %s, %d participants (all bots), seed %llu, bot errors %d/1000",
                hw.value()->session().sim().scenario_info().name.c_str(), o.players,
                static_cast<unsigned long long>(o.seed), o.bot_error_per_mille);
  gc.header = header;
  SiteGame game(gc, models);
  net::SiteConfig sc;
  sc.build = build_id();
  sc.name = "local";
  for (int i = 0; i < o.players; ++i) sc.seats.push_back(static_cast<std::int8_t>(i));
  net::LockstepSite site(sc, *site_end, game.opener(), clock);
  game.attach(site);
  while (site.phase() != net::LockstepSite::Phase::finished && site.phase() != net::LockstepSite::Phase::refused &&
         site.phase() != net::LockstepSite::Phase::lost) {
    now_us += net::kTickUs;
    host.update();
    site.update();
  }
  if (site.phase() != net::LockstepSite::Phase::finished) {
    std::fprintf(stderr, "rhp play: %s\n", site.reason().c_str());
    return 1;
  }
  game.print_result(stdout);
  const bool script_failed = game.world()->session().sim().result().rfind("stopped by a script error", 0) == 0;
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
