// `rhp play`: a local game. Headless (--headless, or when there is no
// display) bots take every seat and the transcript is printed, ending with the
// result; the same seed gives the same transcript. With a display the user
// plays one seat in a window (play_window.cpp).
#include <cstdio>
#include <cstdlib>

#include "game/app/body_input.h"
#include "game/app/capture_loop.h"
#include "game/app/commands.h"
#include "game/app/lockstep_game.h"
#include "game/app/play_session.h"
#include "game/app/site_assets.h"
#include "net/loopback.h"
#include "rhp/core/log.h"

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
  // A body input chain plays seat 0 (on the same virtual clock); bots the rest.
  const bool person = !o.inputs.empty();
  if (person) gc.person_seat = 0;
  auto rules = symbol::load_transfer_rules(asset_dir() + "/transfer_rules/default.json");
  if (!rules.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", rules.error().message.c_str());
    return 1;
  }
  const symbol::Situation* situation = rules.value().situation(o.situation);
  if (person && !situation) {
    std::fprintf(stderr, "rhp play: the transfer rules have no situation \"%s\"\n", o.situation.c_str());
    return 2;
  }
  BodyInput body = BodyInput::open(o.inputs, clock, situation, front_row_view(std::min(o.players, 9)));
  char header[256];
  std::snprintf(header, sizeof header, "rhp play: %s, %d participants (%s), seed %llu, bot errors %d/1000",
                hw.value()->session().sim().scenario_info().name.c_str(), o.players,
                person ? "P1 from the body input, bots the rest" : "all bots",
                static_cast<unsigned long long>(o.seed), o.bot_error_per_mille);
  gc.header = header;
  SiteGame game(gc, models);
  net::SiteConfig sc;
  sc.build = build_id();
  sc.name = "local";
  for (int i = 0; i < o.players; ++i) sc.seats.push_back(static_cast<std::int8_t>(i));
  net::LockstepSite site(sc, *site_end, game.opener(), clock);
  game.attach(site);
  std::vector<symbol::Symbol> symbols;
  while (site.phase() != net::LockstepSite::Phase::finished &&
         site.phase() != net::LockstepSite::Phase::refused &&
         site.phase() != net::LockstepSite::Phase::lost) {
    now_us += net::kTickUs;
    if (person && game.world() != nullptr) {
      symbols.clear();
      body.poll(symbols);
      for (const auto& s : symbols) game.submit(0, s);
    }
    host.update();
    site.update();
  }
  if (site.phase() != net::LockstepSite::Phase::finished) {
    std::fprintf(stderr, "rhp play: %s\n", site.reason().c_str());
    return 1;
  }
  game.print_result(stdout);
  const bool script_failed =
      game.world()->session().sim().result().rfind("stopped by a script error", 0) == 0;
  return script_failed ? 1 : 0;
}

namespace {

// A local game in a window: the host and this site over the loopback, on the real clock.
class LocalWindowGame final : public WindowGame {
 public:
  LocalWindowGame(const PlayOptions& o, const SiteModels& models, std::unique_ptr<SimWorld> host_world)
      : host_world_(std::move(host_world)),
        network_(),
        host_end_(network_.listen()),
        site_end_(network_.connect()) {
    net::HostConfig hc;
    hc.setup = game_setup(o);
    hc.fingerprint = host_world_->session().fingerprint();
    host_ = std::make_unique<net::LockstepHost>(hc, *host_end_, *host_world_, net::steady_clock_us);
    local_ = o.bots >= o.players ? -1 : 0;
    SiteGame::Config gc;
    gc.options = o;
    gc.person_seat = local_;
    gc.header = "rhp play: " + o.scenario + " in a window, " + std::to_string(o.players) + " participants (" +
                (local_ >= 0 ? "you are P1, bots play the rest" : "bots play every seat") + "), seed " +
                std::to_string(o.seed);
    game_ = std::make_unique<SiteGame>(gc, models);
    net::SiteConfig sc;
    sc.build = build_id();
    sc.name = "local";
    for (int i = 0; i < o.players; ++i) sc.seats.push_back(static_cast<std::int8_t>(i));
    // A window keeps its frames smooth: a stall is caught up over a few frames.
    sc.max_ticks_per_update = 4;
    site_ = std::make_unique<net::LockstepSite>(sc, *site_end_, game_->opener(), net::steady_clock_us);
    game_->attach(*site_);
  }
  void update() override {
    host_->update();
    site_->update();
  }
  SimWorld* world() override { return game_->world(); }
  int local_seat() const override { return local_; }
  void submit(const symbol::Symbol& s) override {
    if (local_ >= 0) game_->submit(local_, s);
  }
  bool over() const override {
    const auto p = site_->phase();
    return p == net::LockstepSite::Phase::finished || p == net::LockstepSite::Phase::refused ||
           p == net::LockstepSite::Phase::lost;
  }
  std::string failure() const override {
    return over() && site_->phase() != net::LockstepSite::Phase::finished ? site_->reason() : "";
  }
  const SiteGame& game() const { return *game_; }

 private:
  std::unique_ptr<SimWorld> host_world_;
  net::LoopbackNetwork network_;
  std::unique_ptr<net::Transport> host_end_;
  std::unique_ptr<net::Transport> site_end_;
  std::unique_ptr<net::LockstepHost> host_;
  std::unique_ptr<SiteGame> game_;
  std::unique_ptr<net::LockstepSite> site_;
  int local_ = 0;
};

int run_play_window(const PlayOptions& o, const SiteModels& models) {
  auto hw = host_world(o, models);
  if (!hw.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", hw.error().message.c_str());
    return 1;
  }
  LocalWindowGame game(o, models, std::move(hw).value());
  WindowSettings ws;
  ws.show_as = o.show_as;
  ws.screenshot = o.screenshot;
  ws.inputs = o.inputs;
  ws.situation = o.situation;
  const int rc = run_window(game, ws, models);
  if (rc == 2) return run_play_headless(o, models);
  game.game().print_result(stdout);
  return rc;
}

}  // namespace

int run_play(const PlayOptions& o) {
  // The host and the site of a local game are this process: their joins are not news.
  set_log_level(LogLevel::warn);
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
