// `rhp server`, `rhp host` and `rhp join`: a game across sites over ENet. The
// server is the lockstep host and runs the authoritative sim; a site runs its
// own sim from the host's turn bundles and prints the same transcript as
// every other site (network statistics go to stderr). `rhp host` is a server
// and a site in one process, the site connecting to it over loopback UDP.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <thread>

#include "game/app/commands.h"
#include "game/app/lockstep_game.h"
#include "game/app/presented_tick.h"
#include "game/app/site_voice.h"
#include "net/enet_transport.h"
#include "rhp/core/log.h"

namespace rhp::app {

namespace {

std::string transport_line(const net::TransportCounters& c) {
  return "transport: " + std::to_string(c.datagrams_dropped) +
         " datagrams dropped before ENet or at the seal, " + std::to_string(c.handshakes_refused) +
         " handshakes refused, wire out " + std::to_string(c.wire_bytes_sent) + " B, in " +
         std::to_string(c.wire_bytes_received) + " B";
}

double seconds_since(std::int64_t start_us) {
  return static_cast<double>(net::steady_clock_us() - start_us) / 1e6;
}

Expected<net::RoomKey> room_key(const NetOptions& o) {
  if (o.room.empty()) return fail("--room CODE is required: every site of the game types the same code");
  return net::derive_room_key(o.room);
}

// The host side of a game: its sim, its ENet listener, its lockstep.
struct HostSide {
  std::unique_ptr<SimWorld> world;
  std::unique_ptr<net::EnetTransport> transport;
  std::unique_ptr<net::LockstepHost> host;
  std::int64_t last_site_us = 0;

  static Expected<HostSide> open(const NetOptions& o, const SiteModels& models, const net::RoomKey& key) {
    HostSide h;
    auto world = host_world(o.play, models);
    if (!world.ok()) return world.error();
    h.world = std::move(world).value();
    auto transport = net::EnetTransport::listen({o.port, key, static_cast<std::size_t>(o.play.players) + 16});
    if (!transport.ok()) return transport.error();
    h.transport = std::move(transport).value();
    net::HostConfig hc;
    hc.setup = game_setup(o.play);
    hc.fingerprint = h.world->session().fingerprint();
    hc.dump_dir = o.dump_dir;
    h.host = std::make_unique<net::LockstepHost>(hc, *h.transport, *h.world, net::steady_clock_us);
    h.last_site_us = net::steady_clock_us();
    return h;
  }
  // False once the game is over, or when every site has been gone for a while.
  bool running() {
    if (host->done()) return false;
    if (host->stats().sites > 0) last_site_us = net::steady_clock_us();
    if (host->started() && net::steady_clock_us() - last_site_us > 10'000'000) {
      std::fprintf(stderr, "rhp: every site left the game; the host stops\n");
      return false;
    }
    return true;
  }
};

// One site: its ENet connection, its game, its lockstep.
struct SiteSide {
  std::unique_ptr<net::EnetTransport> transport;
  std::unique_ptr<SiteGame> game;
  std::unique_ptr<net::LockstepSite> site;

  static Expected<SiteSide> open(const NetOptions& o, const SiteModels& models, const net::RoomKey& key,
                                 const std::string& host, std::uint16_t port) {
    SiteSide s;
    // 30 s to connect: at 25 % loss each way a handshake was measured taking 9 s.
    auto transport = net::EnetTransport::connect({host, port, key, 30'000});
    if (!transport.ok()) return transport.error();
    s.transport = std::move(transport).value();
    SiteGame::Config gc;
    gc.options = o.play;
    gc.bots_play_my_seats = o.bot;
    gc.inject_desync_at = o.inject_desync_at;
    s.game = std::make_unique<SiteGame>(gc, models);
    net::SiteConfig sc;
    sc.build = build_id();
    sc.name = o.name;
    sc.dump_dir = o.dump_dir;
    for (const int seat : o.seats) sc.seats.push_back(static_cast<std::int8_t>(seat));
    if (sc.seats.empty()) sc.seats.push_back(-1);
    s.site = std::make_unique<net::LockstepSite>(sc, *s.transport, s.game->opener(), net::steady_clock_us);
    s.game->attach(*s.site);
    return s;
  }
  bool over() const {
    const auto p = site->phase();
    return p == net::LockstepSite::Phase::finished || p == net::LockstepSite::Phase::refused ||
           p == net::LockstepSite::Phase::lost;
  }
};

// A site's voice, started once its game is open and playing (the words and the
// participants' names come from the game), with its hooks into the site.
class VoiceHookup {
 public:
  VoiceHookup(const NetOptions& o, SiteSide& s, bool person) : o_(o), s_(s), person_(person) {}
  ~VoiceHookup() {
    if (opening_.joinable()) opening_.join();
    s_.game->bot_says = nullptr;
    s_.game->ran = nullptr;
  }
  VoiceHookup(const VoiceHookup&) = delete;
  VoiceHookup& operator=(const VoiceHookup&) = delete;

  void update() {
    const auto phase = s_.site->phase();
    if (!tried_ && s_.game->world() != nullptr &&
        (phase == net::LockstepSite::Phase::waiting || phase == net::LockstepSite::Phase::playing))
      open();
    if (opening_.joinable() && opened_.load()) {
      opening_.join();
      install(std::move(result_));
    }
    if (voice_ != nullptr) voice_->update();
  }
  SiteVoice* voice() { return voice_.get(); }
  const SiteVoice* voice() const { return voice_.get(); }
  // The tick the avatars are shown at: the last tick run plus the time since,
  // held back by the motion delay the voice asks for.
  double presented_tick() const {
    const double delay = voice_ != nullptr ? voice_->motion_delay_ms() * net::kTicksPerSecond / 1000.0 : 0.0;
    return app::presented_tick(ran_tick_, net::steady_clock_us() - ran_at_us_, delay);
  }
  // Lines for stderr at the end (and the output WAV written).
  void finish(double seconds) {
    if (voice_ != nullptr) std::fputs(voice_->summary(seconds).c_str(), stderr);
    // The process's CPU, for the voice's cost per participant (against a game with --voice off).
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                       static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
    std::fprintf(stderr, "cpu: this site used %.2f s of CPU in %.1f s (%.1f %% of one core)\n", cpu, seconds,
                 seconds > 0 ? 100.0 * cpu / seconds : 0.0);
    if (voice_ == nullptr) return;
    if (auto st = voice_->finish(); !st.ok())
      std::fprintf(stderr, "rhp: voice: %s\n", st.error().message.c_str());
  }

 private:
  void open() {
    tried_ = true;
    if (o_.voice.mode == "off") return;
    SimWorld* world = s_.game->world();
    const auto& sim = world->session().sim();
    std::vector<std::string> names;
    for (const auto& p : sim.participants()) names.push_back(p.name);
    std::vector<int> seats(s_.site->seats().begin(), s_.site->seats().end());
    const int person_seat = person_ && !seats.empty() ? seats.front() : -1;
    // Loading a recogniser per participant takes a second or more: on a thread
    // of its own, so the site keeps running ticks meanwhile (a bot's word said
    // before it is ready goes as a plain command).
    opening_ = std::thread([this, o = o_.voice, site = s_.site.get(), words = sim.scenario_info().words,
                            names, seats, person_seat] {
      // The last line of defence: an exception leaving a std::thread's body
      // calls std::terminate, and voice is not worth the game.
      try {
        result_ = SiteVoice::create(o, *site, words, names, seats, person_seat, stderr);
      } catch (const std::exception& e) {
        result_ = fail(std::string("opening voice threw: ") + e.what());
      }
      opened_ = true;
    });
  }

  void install(Expected<std::unique_ptr<SiteVoice>> v) {
    SimWorld* world = s_.game->world();
    if (!v.ok()) {
      std::fprintf(stderr, "rhp: voice: %s; the game goes on without voice\n", v.error().message.c_str());
      return;
    }
    voice_ = std::move(v).value();
    ran_tick_ = world->tick();
    ran_at_us_ = net::steady_clock_us();
    SiteVoice* voice = voice_.get();
    voice->presented_tick = [this] { return presented_tick(); };
    voice->on_spoken = [this](int seat, const symbol::Symbol& sym) { s_.game->submit(seat, sym); };
    voice->record = [this](int seat, std::span<const std::uint8_t> frame) {
      if (SimWorld* w = s_.game->world()) w->record_voice(seat, frame);
    };
    if (!o_.voice.bot_voice.empty())
      s_.game->bot_says = [voice](int seat, const symbol::Symbol& say) {
        return voice->speak(seat, static_cast<std::uint16_t>(say.param[0]));
      };
    s_.game->ran = [this, voice](std::int32_t tick, const std::vector<game::sim::Command>& ran) {
      ran_tick_ = tick;
      ran_at_us_ = net::steady_clock_us();
      for (const auto& c : ran)
        if (c.symbol.label == symbol::Label::say && c.symbol.edge == symbol::Edge::start)
          voice->said(c.who, static_cast<std::uint16_t>(c.symbol.param[0]), tick);
    };
  }

  const NetOptions& o_;
  SiteSide& s_;
  bool person_;
  bool tried_ = false;
  // The voice being opened on its own thread; result_ is the worker's until opened_.
  std::thread opening_;
  std::atomic<bool> opened_ = false;
  Expected<std::unique_ptr<SiteVoice>> result_ = fail("not opened");
  std::unique_ptr<SiteVoice> voice_;
  std::int32_t ran_tick_ = 0;
  std::int64_t ran_at_us_ = 0;
};

bool seat_taken(const std::string& reason) { return reason.find(" is taken") != std::string::npos; }

bool have_display() {
  const char* display = std::getenv("DISPLAY");
  return display != nullptr && display[0] != '\0';
}

// A site of a game across sites in a window (and, for `rhp host`, the host too).
class NetWindowGame final : public WindowGame {
 public:
  NetWindowGame(const NetOptions& o, SiteSide& site, HostSide* host, std::int64_t start_us)
      : site_(site), host_(host), start_us_(start_us), voice_(o, site, true) {}
  void update() override {
    if (host_ != nullptr) {
      host_->transport->service(0);
      host_->host->update();
    }
    site_.transport->service(0);
    site_.site->update();
    voice_.update();
  }
  void set_talk_key(bool held) override {
    if (SiteVoice* v = voice_.voice()) v->set_talk_key(held);
  }
  void toggle_mute_others() override {
    SiteVoice* v = voice_.voice();
    if (v == nullptr || world() == nullptr) return;
    muted_others_ = !muted_others_;
    const int n = static_cast<int>(world()->session().sim().participants().size());
    for (int seat = 0; seat < n; ++seat)
      if (seat != local_seat()) v->set_muted(seat, muted_others_);
  }
  float mouth(int seat) const override {
    const SiteVoice* v = voice_.voice();
    return v != nullptr ? v->mouth(seat) : 0.0f;
  }
  double motion_delay_ticks() const override {
    const SiteVoice* v = voice_.voice();
    return v != nullptr ? v->motion_delay_ms() * net::kTicksPerSecond / 1000.0 : 0.0;
  }
  void finish(double seconds) { voice_.finish(seconds); }
  SimWorld* world() override { return site_.game->world(); }
  int local_seat() const override { return site_.site->seats().empty() ? -1 : site_.site->seats().front(); }
  void submit(const symbol::Symbol& s) override {
    if (local_seat() >= 0) site_.game->submit(local_seat(), s);
  }
  bool over() const override { return site_.over(); }
  std::string failure() const override {
    return over() && site_.site->phase() != net::LockstepSite::Phase::finished ? site_.site->reason() : "";
  }
  std::string network() const override {
    const net::SiteStats st = site_.site->stats();
    const double t = std::max(seconds_since(start_us_), 1.0);
    char line[200];
    std::snprintf(line, sizeof line,
                  "rtt %d ms, delay %d ticks, behind %d, up %.0f B/s, down %.0f B/s, dropped %llu", st.rtt_ms,
                  st.input_delay, st.ticks_behind, static_cast<double>(st.bytes_sent) / t,
                  static_cast<double>(st.bytes_received) / t,
                  static_cast<unsigned long long>(st.malformed + st.unexpected));
    return line;
  }

 private:
  SiteSide& site_;
  HostSide* host_;
  std::int64_t start_us_;
  VoiceHookup voice_;
  bool muted_others_ = false;
};

// A replay in a window, at the game's own pace, from one participant's seat.
class ReplayWindowGame final : public WindowGame {
 public:
  ReplayWindowGame(const net::Replay& replay, std::unique_ptr<SimWorld> world, int view)
      : replay_(replay), world_(std::move(world)), view_(view) {
    // The recorded voices, as one track from tick 0, played in step with the ticks.
    if (replay_.voice.empty()) return;
    auto track = render_replay_voice(replay_);
    auto audio =
        track.ok() ? AudioDevice::open(false, true) : Expected<std::unique_ptr<AudioDevice>>(track.error());
    if (!audio.ok()) {
      std::fprintf(stderr, "rhp replay: the recorded voices are not played: %s\n",
                   audio.error().message.c_str());
      return;
    }
    voice_track_ = std::move(track).value();
    audio_ = std::move(audio).value();
  }
  void update() override {
    // The clock starts at the first update, not at construction: opening the
    // audio device can take a second, which would otherwise be played at once.
    const std::int64_t now_us = net::steady_clock_us();
    if (start_us_ < 0) start_us_ = now_us;
    const std::int64_t elapsed_us = now_us - start_us_;
    const auto due = static_cast<std::int32_t>(elapsed_us / net::kTickUs);
    while (!over() && played_ < due) step();
    if (audio_ != nullptr && !over()) write_voice(elapsed_us);
  }
  SimWorld* world() override { return world_.get(); }
  int local_seat() const override { return -1; }
  int view_seat() const override { return view_; }
  bool over() const override { return segment_ >= replay_.segments.size() || !failure_.empty(); }
  std::string failure() const override { return failure_; }

 private:
  // One tick of the replay: a segment's state first, then its commands tick by tick.
  void step() {
    ++played_;
    const auto& seg = replay_.segments[segment_];
    if (next_ == 0 && !loaded_ && !seg.state.empty()) {
      loaded_ = true;
      if (auto st = world_->load(seg.state); !st.ok()) failure_ = st.error().message;
      return;
    }
    const std::int32_t until = segment_ + 1 < replay_.segments.size()
                                   ? replay_.segments[segment_ + 1].start_tick
                                   : replay_.last_tick;
    if (world_->tick() >= until) {
      ++segment_;
      next_ = 0;
      loaded_ = false;
      return;
    }
    const std::int32_t t = world_->tick() + 1;
    tick_.clear();
    while (next_ < seg.commands.size() && seg.commands[next_].tick == t)
      tick_.push_back(seg.commands[next_++]);
    world_->advance(t, tick_);
  }

  // The voice track follows the tick shown (a replay may start from a state
  // at tick S, and its ticks jump at every state), not the wall clock since
  // tick 0: the device is kept kVoiceLeadUs ahead of the shown tick's sample,
  // seeking when the tick jumps, and never given more than its ring holds.
  void write_voice(std::int64_t elapsed_us) {
    const double into_tick = std::clamp(
        static_cast<double>(elapsed_us - static_cast<std::int64_t>(played_) * net::kTickUs) / net::kTickUs,
        0.0, 1.0);
    const double shown = static_cast<double>(world_->tick()) + into_tick;
    const auto tick_to_sample = [](double tick) {
      return static_cast<std::int64_t>(std::llround(tick * voice::kSampleRate / net::kTicksPerSecond));
    };
    const std::int64_t at = tick_to_sample(shown);
    const std::int64_t lead = kVoiceLeadUs * voice::kSampleRate / 1'000'000;
    const auto written = static_cast<std::int64_t>(voice_at_);
    if (written < at || written > at + kMaxVoiceAheadSamples)
      voice_at_ = static_cast<std::size_t>(std::max<std::int64_t>(0, at));  // a jump: seek
    const auto until =
        std::min({voice_track_.size(), static_cast<std::size_t>(std::max<std::int64_t>(0, at + lead)),
                  voice_at_ + static_cast<std::size_t>(kMaxVoiceAheadSamples)});
    if (until > voice_at_) {
      audio_->write(std::span<const voice::Sample>(voice_track_).subspan(voice_at_, until - voice_at_));
      voice_at_ = until;
    }
  }

  const net::Replay& replay_;
  std::unique_ptr<SimWorld> world_;
  int view_;
  std::int64_t start_us_ = -1;  // at the first update
  std::int32_t played_ = 0;
  std::size_t segment_ = 0;
  std::size_t next_ = 0;
  bool loaded_ = false;
  std::vector<net::TurnCommand> tick_;
  std::string failure_;
  static constexpr std::int64_t kVoiceLeadUs = 60'000;
  // Under the device's half-second ring, with room for what it still holds.
  static constexpr std::int64_t kMaxVoiceAheadSamples = voice::kSampleRate / 4;
  std::vector<voice::Sample> voice_track_;
  std::unique_ptr<AudioDevice> audio_;
  std::size_t voice_at_ = 0;
};

}  // namespace

// The site's models, the room key and the host side of a game, or the error printed.
struct Hosting {
  SiteModels models;
  net::RoomKey key;
  HostSide host;
};
Expected<Hosting> open_hosting(const NetOptions& o, const char* command, std::FILE* banner) {
  auto models = load_site_models();
  if (!models.ok()) return models.error();
  auto key = room_key(o);
  if (!key.ok()) return key.error();
  auto side = HostSide::open(o, models.value(), key.value());
  if (!side.ok()) return side.error();
  HostSide& h = side.value();
  std::fprintf(banner, "%s: %s, %d seats, UDP port %u; the game starts when every seat is taken\n", command,
               h.world->session().sim().scenario_info().name.c_str(), o.play.players, h.transport->port());
  std::fflush(banner);
  return Hosting{std::move(models).value(), key.value(), std::move(side).value()};
}

int run_server(const NetOptions& o) {
  auto hosting = open_hosting(o, "rhp server", stdout);
  if (!hosting.ok()) {
    std::fprintf(stderr, "rhp server: %s\n", hosting.error().message.c_str());
    return 1;
  }
  HostSide& h = hosting.value().host;
  const std::int64_t start = net::steady_clock_us();
  std::int64_t next_stats = start + 1'000'000;
  while (h.running()) {
    h.transport->service(2);
    h.host->update();
    if (o.stats && net::steady_clock_us() >= next_stats) {
      next_stats += 1'000'000;
      std::fprintf(stderr, "%s\n", stats_line(h.host->stats(), seconds_since(start)).c_str());
    }
  }
  // Let the last messages (End, acknowledgements) leave before the socket closes.
  for (int i = 0; i < 50; ++i) h.transport->service(2);
  const auto& sim = h.world->session().sim();
  std::printf("rhp server: the game ended after tick %d, checksum %016llx\n", sim.tick(),
              static_cast<unsigned long long>(sim.checksum()));
  std::fprintf(stderr, "%s\n%s\n", stats_line(h.host->stats(), seconds_since(start)).c_str(),
               transport_line(h.transport->counters()).c_str());
  return 0;
}

int run_join(const NetOptions& o) {
  auto models = load_site_models();
  auto key = room_key(o);
  auto address = net::parse_host_port(o.address);
  if (!models.ok() || !key.ok() || !address.ok()) {
    const auto& e = !models.ok() ? models.error() : !key.ok() ? key.error() : address.error();
    std::fprintf(stderr, "rhp join: %s\n", e.message.c_str());
    return 1;
  }
  const std::int64_t start = net::steady_clock_us();
  for (;;) {
    auto side = SiteSide::open(o, models.value(), key.value(), address.value().first, address.value().second);
    if (!side.ok()) {
      std::fprintf(stderr, "rhp join: %s\n", side.error().message.c_str());
      return 1;
    }
    SiteSide& s = side.value();
    if (!o.bot && !o.play.headless && have_display()) {
      NetWindowGame game(o, s, nullptr, start);
      WindowSettings ws;
      ws.command = "rhp join";
      ws.show_as = o.play.show_as;
      ws.screenshot = o.play.screenshot;
      ws.inputs = o.play.inputs;
      ws.situation = o.play.situation;
      const int rc = run_window(game, ws, models.value());
      game.finish(seconds_since(start));
      if (rc != 2) {
        if (s.site->phase() == net::LockstepSite::Phase::finished) s.game->print_result(stdout);
        return rc;
      }
    }
    std::int64_t next_stats = net::steady_clock_us() + 1'000'000;
    VoiceHookup voice(o, s, !o.bot);
    while (!s.over()) {
      s.transport->service(2);
      s.site->update();
      voice.update();
      if (o.stats && net::steady_clock_us() >= next_stats) {
        next_stats += 1'000'000;
        std::fprintf(stderr, "%s (%s); %s\n", stats_line(s.site->stats(), seconds_since(start)).c_str(),
                     net::phase_name(s.site->phase()), transport_line(s.transport->counters()).c_str());
      }
      std::fflush(stdout);
    }
    if (s.site->phase() == net::LockstepSite::Phase::finished) {
      for (int i = 0; i < 50; ++i) {  // the last checksum report and acknowledgements
        s.transport->service(2);
        s.site->update();
      }
      s.game->print_result(stdout);
      std::fprintf(stderr, "%s\n", stats_line(s.site->stats(), seconds_since(start)).c_str());
      voice.finish(seconds_since(start));
      return 0;
    }
    // A restarted site asks for its seat before the host has noticed it gone: ask again.
    if (seat_taken(s.site->reason()) && seconds_since(start) < o.retry_seconds) {
      std::fprintf(stderr, "rhp join: %s; asking again\n", s.site->reason().c_str());
      std::this_thread::sleep_for(std::chrono::seconds(1));
      continue;
    }
    std::fprintf(stderr, "rhp join: %s\n", s.site->reason().c_str());
    return 1;
  }
}

int run_host(const NetOptions& o) {
  auto hosting = open_hosting(o, "rhp host", stderr);
  if (!hosting.ok()) {
    std::fprintf(stderr, "rhp host: %s\n", hosting.error().message.c_str());
    return 1;
  }
  HostSide& h = hosting.value().host;
  const SiteModels& models = hosting.value().models;
  const net::RoomKey& key = hosting.value().key;
  NetOptions local = o;
  if (local.seats.empty()) local.seats = {0};
  auto site_side = SiteSide::open(local, models, key, "127.0.0.1", h.transport->port());
  if (!site_side.ok()) {
    std::fprintf(stderr, "rhp host: %s\n", site_side.error().message.c_str());
    return 1;
  }
  SiteSide& s = site_side.value();
  const std::int64_t start = net::steady_clock_us();
  std::int64_t next_stats = start + 1'000'000;
  if (!o.bot && !o.play.headless && have_display()) {
    NetWindowGame game(o, s, &h, start);
    WindowSettings ws;
    ws.command = "rhp host";
    ws.show_as = o.play.show_as;
    ws.screenshot = o.play.screenshot;
    run_window(game, ws, models);
    game.finish(seconds_since(start));
  }
  VoiceHookup voice(o, s, !o.bot);
  while (h.running() && !s.over()) {
    h.transport->service(1);
    h.host->update();
    s.transport->service(1);
    s.site->update();
    voice.update();
    if (o.stats && net::steady_clock_us() >= next_stats) {
      next_stats += 1'000'000;
      std::fprintf(stderr, "%s\n%s\n", stats_line(h.host->stats(), seconds_since(start)).c_str(),
                   stats_line(s.site->stats(), seconds_since(start)).c_str());
    }
    std::fflush(stdout);
  }
  // The host keeps serving the other sites until the game is over for them too.
  while (h.running()) {
    h.transport->service(2);
    h.host->update();
  }
  for (int i = 0; i < 50; ++i) h.transport->service(2);
  if (s.site->phase() != net::LockstepSite::Phase::finished) {
    std::fprintf(stderr, "rhp host: %s\n", s.site->reason().c_str());
    return 1;
  }
  s.game->print_result(stdout);
  std::fprintf(stderr, "%s\n", stats_line(h.host->stats(), seconds_since(start)).c_str());
  voice.finish(seconds_since(start));
  return 0;
}

int run_replay(const ReplayOptions& o) {
  auto replay = net::read_replay(o.path);
  auto models = load_site_models();
  if (!replay.ok() || !models.ok()) {
    std::fprintf(stderr, "rhp replay: %s\n",
                 (!replay.ok() ? replay.error() : models.error()).message.c_str());
    return 1;
  }
  if (!o.voice_output.empty()) {
    if (auto st = write_replay_voice(replay.value(), o.voice_output); !st.ok()) {
      std::fprintf(stderr, "rhp replay: %s\n", st.error().message.c_str());
      return 1;
    }
  }
  if (o.headless || !have_display()) return replay_headless(replay.value(), models.value(), o.checksums);
  auto world = host_world(replay_options(replay.value()), models.value());
  if (!world.ok()) {
    std::fprintf(stderr, "rhp replay: %s\n", world.error().message.c_str());
    return 1;
  }
  ReplayWindowGame game(replay.value(), std::move(world).value(), o.view);
  WindowSettings ws;
  ws.command = "rhp replay";
  ws.screenshot = o.screenshot;
  const int rc = run_window(game, ws, models.value());
  if (rc == 2) return replay_headless(replay.value(), models.value(), o.checksums);
  const auto& sim = game.world()->session().sim();
  std::printf("ticks: %d, checksum: %016llx\n", sim.tick(), static_cast<unsigned long long>(sim.checksum()));
  return rc;
}

}  // namespace rhp::app
