// `rhp bench net`: what a game across sites costs, measured on a real one in
// this process — a LockstepHost on ENet and N sites, each on its own ENet
// connection to 127.0.0.1 (through a UdpConditioner when an RTT is asked
// for), bots in every seat. One thread services everything in turn, so each
// ENet host stays on the thread that made it. It reports the wire bytes per
// participant with the bots acting and then with them silent, the delay from
// a command's submission to its execution at its own site, and the host's CPU
// per tick; at the end seat 0's site leaves and a new one takes its seat, the
// host's real late-join path. `--late-join-after-seconds N` does the same on a
// host resumed N seconds in (its world fast-forwarded with the bots' commands;
// LockstepHost starts its clock at the world's tick): every seat joins, then
// seat 0's site leaves and rejoins several times, each join timed from the
// connect to playing and to caught up; the old estimate from the parts (save,
// transfer, load) is printed first.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "game/app/commands.h"
#include "game/app/lockstep_game.h"
#include "game/app/play_session.h"
#include "game/app/site_assets.h"
#include "net/enet_transport.h"
#include "net/udp_conditioner.h"
#include "net/wire.h"

namespace rhp::app {

namespace {

constexpr const char* kRoomCode = "rhp-bench-net";
// Before measuring: the input delay adapts and the sites' clocks settle.
constexpr std::int64_t kWarmupUs = 2'000'000;
// Between the play and idle windows: commands already sent still land.
constexpr std::int64_t kDrainUs = 1'000'000;
constexpr std::int64_t kJoinTimeoutUs = 30'000'000;

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

struct Spread {
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  std::size_t samples = 0;
};

Spread spread(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.samples = v.size();
  s.median = v[v.size() / 2];
  s.p95 = v[std::min(v.size() - 1, v.size() * 95 / 100)];
  s.max = v.back();
  return s;
}

// The host's world with the thread CPU of its ticks counted, so the host's
// cost per tick splits into the sim and the lockstep + transport around it.
class TimedWorld final : public net::World {
 public:
  explicit TimedWorld(net::World& inner) : inner_(inner) {}
  std::int32_t tick() const override { return inner_.tick(); }
  void advance(std::int32_t tick, std::span<const net::TurnCommand> commands) override {
    const double t0 = thread_cpu_us();
    inner_.advance(tick, commands);
    cpu_us += thread_cpu_us() - t0;
  }
  Status save(std::vector<std::uint8_t>& out) const override { return inner_.save(out); }
  Status load(std::span<const std::uint8_t> state) override { return inner_.load(state); }
  std::uint64_t checksum() const override { return inner_.checksum(); }
  bool finished() const override { return inner_.finished(); }

  double cpu_us = 0.0;

 private:
  net::World& inner_;
};

// One site: its conditioner (optional), its ENet end, its game and lockstep,
// and the submission times of its own commands. Destroyed in reverse order:
// the lockstep before the transport, the transport before the proxy.
struct BenchSite {
  std::unique_ptr<net::UdpConditioner> conditioner;
  std::unique_ptr<net::EnetTransport> transport;
  std::unique_ptr<SiteGame> game;
  std::unique_ptr<net::LockstepSite> site;
  // The same FIFO per seat LockstepSite keeps, but unbounded and ours: the
  // samples of every site are pooled, which its stats (percentiles only) cannot give.
  std::map<int, std::deque<std::int64_t>> submitted_us;
  std::vector<double> delays_ms;
  bool record = false;  // delays go into delays_ms (the play window)
  std::vector<game::sim::Command> scratch;
  std::int64_t connect_us = 0;  // when EnetTransport::connect was called
};

// Replaces the tick hook SiteGame's world gets: the same bot submissions (when
// `bots_on`), plus the submission → execution times of this site's commands.
// Execution is timed after the tick ran, as LockstepSite times it at the update.
net::OpenGame bench_opener(BenchSite& s, const bool& bots_on) {
  net::OpenGame inner = s.game->opener();
  return [inner, &s, &bots_on](const net::Welcome& w) -> Expected<net::OpenedGame> {
    auto opened = inner(w);
    if (!opened.ok()) return opened;
    SimWorld* world = s.game->world();
    world->after_tick = [&s, &bots_on, world](std::int32_t) {
      const std::int64_t now = net::steady_clock_us();
      for (const auto& c : world->session().last_commands()) {
        auto q = s.submitted_us.find(c.who);
        if (q == s.submitted_us.end() || q->second.empty()) continue;
        if (s.record) s.delays_ms.push_back(static_cast<double>(now - q->second.front()) / 1000.0);
        q->second.pop_front();
      }
      if (!bots_on || s.site->phase() != net::LockstepSite::Phase::playing) return;
      s.scratch.clear();
      world->session().bot_commands(s.scratch);
      for (const auto& c : s.scratch) {
        s.site->submit(static_cast<std::uint8_t>(c.who), encode_command(c.symbol).span());
        s.submitted_us[c.who].push_back(now);
      }
    };
    return opened;
  };
}

// Counters at one moment, to take differences over a window.
struct Sample {
  std::int64_t at_us = 0;
  net::TransportCounters host_wire;
  net::HostStats host;
  std::vector<net::TransportCounters> site_wire;
  std::vector<net::LinkStats> site_link;
  double host_cpu_us = 0.0;
  double host_sim_cpu_us = 0.0;
  std::uint64_t host_updates = 0;
};

struct Window {
  std::string phase;
  double seconds = 0.0;
  int participants = 0;
  // Bytes per participant per second; the host's side is its total / participants.
  // Wire bytes are counted where they are received: EnetTransport's
  // wire_bytes_sent counts only the handshake datagrams it sends itself, not
  // ENet's, while wire_bytes_received counts every datagram (the intercept hook
  // sees them all). On a lossless loopback what one end received the other sent.
  double host_wire_out = 0.0;  // the sum of what the sites received
  double host_wire_in = 0.0;   // = the mean site's upload
  double host_app_out = 0.0, host_app_in = 0.0;
  double site_wire_down = 0.0, site_wire_down_max = 0.0;
  double site_app_up = 0.0, site_app_down = 0.0;
  std::int32_t ticks = 0;
  double host_us_per_tick = 0.0;
  double host_sim_us_per_tick = 0.0;
  double host_updates_per_tick = 0.0;
  // Per tick depends on how often the loop polls (a busy machine polls less);
  // per update is the steadier figure of the two.
  double host_us_per_update = 0.0;
};

Window window(const std::string& phase, const Sample& a, const Sample& b, int n) {
  Window w;
  w.phase = phase;
  w.participants = n;
  w.seconds = static_cast<double>(b.at_us - a.at_us) / 1e6;
  const double per = 1.0 / (w.seconds * n);
  w.host_wire_in =
      static_cast<double>(b.host_wire.wire_bytes_received - a.host_wire.wire_bytes_received) * per;
  w.host_app_out = static_cast<double>(b.host.bytes_sent - a.host.bytes_sent) * per;
  w.host_app_in = static_cast<double>(b.host.bytes_received - a.host.bytes_received) * per;
  for (std::size_t i = 0; i < b.site_wire.size(); ++i) {
    const double down =
        static_cast<double>(b.site_wire[i].wire_bytes_received - a.site_wire[i].wire_bytes_received) /
        w.seconds;
    w.site_wire_down += down / n;
    w.site_wire_down_max = std::max(w.site_wire_down_max, down);
    w.site_app_up +=
        static_cast<double>(b.site_link[i].bytes_sent - a.site_link[i].bytes_sent) / w.seconds / n;
    w.site_app_down +=
        static_cast<double>(b.site_link[i].bytes_received - a.site_link[i].bytes_received) / w.seconds / n;
  }
  w.host_wire_out = w.site_wire_down;
  w.ticks = b.host.closed_tick - a.host.closed_tick;
  if (w.ticks > 0) {
    w.host_us_per_tick = (b.host_cpu_us - a.host_cpu_us) / w.ticks;
    w.host_sim_us_per_tick = (b.host_sim_cpu_us - a.host_sim_cpu_us) / w.ticks;
    w.host_updates_per_tick = static_cast<double>(b.host_updates - a.host_updates) / w.ticks;
    if (b.host_updates > a.host_updates)
      w.host_us_per_update =
          (b.host_cpu_us - a.host_cpu_us) / static_cast<double>(b.host_updates - a.host_updates);
  }
  return w;
}

// The old estimate of the same catch-up, from its parts: the host's save, the
// Snapshot over ENet on Channel::snapshot (loopback, or the conditioner's
// RTT), its decode, and the joiner's load, each timed on `host_world_after`
// (already fast-forwarded). Kept beside the real join as its breakdown.
int estimate_late_join(const NetBenchOptions& o, const PlayOptions& play, const SiteModels& models,
                       const net::RoomKey& key, const SimWorld& host_world_after, double ff_s) {
  constexpr int kRuns = 5;
  std::vector<double> save_ms, transfer_ms, load_ms, connect_ms;
  std::size_t state_bytes = 0, message_bytes = 0;
  std::uint64_t wire_bytes = 0;
  for (int run = 0; run < kRuns; ++run) {
    net::Snapshot snap;
    snap.tick = host_world_after.tick();
    auto t0 = std::chrono::steady_clock::now();
    if (auto st = host_world_after.save(snap.state); !st.ok()) {
      std::fprintf(stderr, "rhp bench net: save: %s\n", st.error().message.c_str());
      return 1;
    }
    state_bytes = snap.state.size();
    std::vector<std::uint8_t> message;
    net::encode(net::Message{std::move(snap)}, message);
    save_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    message_bytes = message.size();
    if (message.size() > net::kMaxMessageBytes) {
      std::fprintf(stderr, "rhp bench net: the snapshot (%zu bytes) is over kMaxMessageBytes (%zu)\n",
                   message.size(), net::kMaxMessageBytes);
      return 1;
    }

    // A fresh connection per run, so ENet's window starts cold as a joiner's does.
    auto lt = net::EnetTransport::listen({0, key, 4});
    if (!lt.ok()) {
      std::fprintf(stderr, "rhp bench net: %s\n", lt.error().message.c_str());
      return 1;
    }
    std::unique_ptr<net::UdpConditioner> conditioner;
    std::uint16_t port = lt.value()->port();
    if (o.rtt_ms > 0 || o.jitter_ms > 0) {
      net::UdpConditionerConfig cc;
      cc.target_host = "127.0.0.1";
      cc.target_port = port;
      cc.up.latency_ms = o.rtt_ms / 2;
      cc.down.latency_ms = o.rtt_ms - o.rtt_ms / 2;
      cc.up.jitter_ms = o.jitter_ms;
      cc.down.jitter_ms = o.jitter_ms;
      auto c = net::UdpConditioner::start(cc);
      if (!c.ok()) {
        std::fprintf(stderr, "rhp bench net: %s\n", c.error().message.c_str());
        return 1;
      }
      conditioner = std::move(c).value();
      port = conditioner->port();
    }
    auto ct = net::EnetTransport::connect({"127.0.0.1", port, key, 10'000});
    if (!ct.ok()) {
      std::fprintf(stderr, "rhp bench net: %s\n", ct.error().message.c_str());
      return 1;
    }
    net::EnetTransport& host_end = *lt.value();
    net::EnetTransport& site_end = *ct.value();
    t0 = std::chrono::steady_clock::now();
    std::int64_t peer = -1;
    bool site_connected = false;
    net::TransportEvent ev;
    while (peer < 0 || !site_connected) {
      host_end.service(1);
      site_end.service(1);
      while (host_end.poll(ev))
        if (ev.kind == net::TransportEvent::Kind::connected) peer = ev.peer;
      while (site_end.poll(ev)) {
        if (ev.kind == net::TransportEvent::Kind::connected) site_connected = true;
        if (ev.kind == net::TransportEvent::Kind::disconnected) {
          std::fprintf(stderr, "rhp bench net: the joiner's connection failed\n");
          return 1;
        }
      }
    }
    connect_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    // Counted as received (see Window): the snapshot's datagrams and their acks.
    const std::uint64_t wire0 =
        host_end.counters().wire_bytes_received + site_end.counters().wire_bytes_received;

    t0 = std::chrono::steady_clock::now();
    host_end.send(static_cast<net::PeerId>(peer), net::Channel::snapshot, message);
    std::vector<std::uint8_t> received;
    const auto deadline = t0 + std::chrono::seconds(30);
    while (received.empty()) {
      if (std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "rhp bench net: the snapshot did not arrive within 30 s\n");
        return 1;
      }
      host_end.service(0);
      site_end.service(1);
      while (site_end.poll(ev))
        if (ev.kind == net::TransportEvent::Kind::message && ev.channel == net::Channel::snapshot)
          received = std::move(ev.bytes);
      while (host_end.poll(ev)) {
      }
    }
    auto decoded = net::decode(received);
    transfer_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    wire_bytes = host_end.counters().wire_bytes_received + site_end.counters().wire_bytes_received - wire0;
    const auto* got = decoded.ok() ? std::get_if<net::Snapshot>(&decoded.value()) : nullptr;
    if (got == nullptr) {
      std::fprintf(stderr, "rhp bench net: the received snapshot did not decode\n");
      return 1;
    }

    // The joiner's side: a world of the same game, loaded from the snapshot.
    auto joiner = host_world(play, models);
    if (!joiner.ok()) {
      std::fprintf(stderr, "rhp bench net: %s\n", joiner.error().message.c_str());
      return 1;
    }
    t0 = std::chrono::steady_clock::now();
    if (auto st = joiner.value()->load(got->state); !st.ok()) {
      std::fprintf(stderr, "rhp bench net: load: %s\n", st.error().message.c_str());
      return 1;
    }
    load_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (joiner.value()->checksum() != host_world_after.checksum()) {
      std::fprintf(stderr, "rhp bench net: the loaded world's checksum differs from the host's\n");
      return 1;
    }
  }
  const Spread save = spread(save_ms), transfer = spread(transfer_ms), load = spread(load_ms),
               connect = spread(connect_ms);
  const double total = save.median + transfer.median + load.median;
  if (o.json) {
    std::printf(
        "{\"benchmark\":\"net\",\"phase\":\"late_join_estimate\",\"scenario\":\"%s\",\"participants\":%d,"
        "\"after_seconds\":%d,\"tick\":%d,\"rtt_ms\":%d,\"jitter_ms\":%d,\"fast_forward_seconds\":%.2f,"
        "\"state_bytes\":%zu,\"snapshot_message_bytes\":%zu,\"transfer_wire_bytes\":%llu,\"runs\":%d,"
        "\"save_encode_ms\":%.3f,\"transfer_decode_ms\":%.3f,\"transfer_decode_ms_max\":%.3f,\"load_ms\":%."
        "3f,"
        "\"catch_up_ms\":%.3f,\"connect_handshake_ms\":%.3f}\n",
        o.scenario.c_str(), o.participants, o.late_join_after_seconds, host_world_after.tick(), o.rtt_ms,
        o.jitter_ms, ff_s, state_bytes, message_bytes, static_cast<unsigned long long>(wire_bytes), kRuns,
        save.median, transfer.median, transfer.max, load.median, total, connect.median);
    return 0;
  }
  std::printf(
      "late join estimate: %s, %d participants, %d s in (tick %d; fast-forwarded in %.1f s), RTT %d ms\n",
      o.scenario.c_str(), o.participants, o.late_join_after_seconds, host_world_after.tick(), ff_s, o.rtt_ms);
  std::printf("  snapshot: %zu bytes of state, %zu bytes as a Snapshot message, %llu bytes on the wire\n",
              state_bytes, message_bytes, static_cast<unsigned long long>(wire_bytes));
  std::printf("  median of %d runs:\n", kRuns);
  std::printf("    host save + encode            %9.3f ms\n", save.median);
  std::printf("    ENet transfer + decode        %9.3f ms (max %.3f)\n", transfer.median, transfer.max);
  std::printf("    joiner load                   %9.3f ms\n", load.median);
  std::printf("    catch-up estimate (sum)       %9.3f ms\n", total);
  std::printf("  not in the sum: connect + room handshake %.1f ms; the ticks played meanwhile\n",
              connect.median);
  return 0;
}

struct Rejoin {
  std::int32_t tick = 0;        // the host's world when the joiner connected
  std::size_t state_bytes = 0;  // its save then: what the join snapshot carries
  double playing_ms = -1.0;     // connect → snapshot loaded (handshake, Hello/Welcome/Ready, transfer)
  double caught_up_ms = -1.0;   // connect → executed as far as another site
  // With --late-join-after-seconds: connect → its world's tick >= the host's
  // world's tick at that moment (-1: not within kHostTickWindowUs after caught up,
  // as with an RTT, where every site plays some ticks behind the host's clock).
  double host_tick_ms = -1.0;
  std::int32_t lag_ticks = 0;        // the host's tick minus the joiner's when caught up
  std::int32_t other_lag_ticks = 0;  // the same for the settled site it was compared with
};

// After catching up to a settled site, how long to wait for the joiner to
// reach the host's own tick.
constexpr std::int64_t kHostTickWindowUs = 2'000'000;
// Late joins measured with --late-join-after-seconds (the median is reported).
constexpr int kLateJoins = 5;

double median_of(std::vector<double> v) { return spread(std::move(v)).median; }

int run_game_bench(const NetBenchOptions& o, const SiteModels& models, const net::RoomKey& key) {
  const int n = o.participants;
  const int idle_seconds = o.idle_seconds < 0 ? o.seconds : o.idle_seconds;
  PlayOptions play;
  play.scenario = o.scenario;
  play.players = n;
  play.seed = o.seed;
  // Long enough that the game never ends inside the bench.
  play.max_seconds = o.late_join_after_seconds + o.seconds + idle_seconds + 120;
  const bool late = o.late_join_after_seconds > 0;

  auto hw = host_world(play, models);
  if (!hw.ok()) {
    std::fprintf(stderr, "rhp bench net: %s\n", hw.error().message.c_str());
    return 1;
  }
  // --late-join-after-seconds: the host's world is fast-forwarded that far
  // with the bots' commands and no real time, then hosted from there
  // (LockstepHost starts its clock at the world's tick).
  double ff_s = 0.0;
  if (late) {
    SimWorld& w = *hw.value();
    const std::int32_t target = o.late_join_after_seconds * net::kTicksPerSecond;
    const auto ff_start = std::chrono::steady_clock::now();
    while (w.tick() < target && !w.finished()) w.session().step();
    ff_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ff_start).count();
    if (w.tick() < target) {
      std::fprintf(stderr, "rhp bench net: the game ended at tick %d, before %d\n", w.tick(), target);
      return 1;
    }
    if (int rc = estimate_late_join(o, play, models, key, w, ff_s); rc != 0) return rc;
    if (n < 2) {
      std::fprintf(stderr, "rhp bench net: a real late join needs at least 2 participants\n");
      return 1;
    }
  }
  TimedWorld timed(*hw.value());
  auto ht = net::EnetTransport::listen({0, key, static_cast<std::size_t>(n) + 16});
  if (!ht.ok()) {
    std::fprintf(stderr, "rhp bench net: %s\n", ht.error().message.c_str());
    return 1;
  }
  net::EnetTransport& host_transport = *ht.value();
  net::HostConfig hc;
  hc.setup = game_setup(play);
  hc.fingerprint = hw.value()->session().fingerprint();
  net::LockstepHost host(hc, host_transport, timed, net::steady_clock_us);

  bool bots_on = true;
  // Site `seat`: its own proxy (when an RTT is asked for), ENet end, game and lockstep.
  auto make_site = [&](int seat) -> Expected<std::unique_ptr<BenchSite>> {
    auto s = std::make_unique<BenchSite>();
    std::uint16_t port = host_transport.port();
    if (o.rtt_ms > 0 || o.jitter_ms > 0) {
      net::UdpConditionerConfig cc;
      cc.target_host = "127.0.0.1";
      cc.target_port = host_transport.port();
      cc.up.latency_ms = o.rtt_ms / 2;
      cc.down.latency_ms = o.rtt_ms - o.rtt_ms / 2;
      cc.up.jitter_ms = o.jitter_ms;
      cc.down.jitter_ms = o.jitter_ms;
      cc.seed = o.seed + static_cast<std::uint64_t>(seat);
      auto c = net::UdpConditioner::start(cc);
      if (!c.ok()) return c.error();
      s->conditioner = std::move(c).value();
      port = s->conditioner->port();
    }
    s->connect_us = net::steady_clock_us();
    auto t = net::EnetTransport::connect({"127.0.0.1", port, key, 10'000});
    if (!t.ok()) return t.error();
    s->transport = std::move(t).value();
    SiteGame::Config gc;
    gc.options = play;
    gc.transcript = nullptr;
    s->game = std::make_unique<SiteGame>(gc, models);
    net::SiteConfig sc;
    sc.build = build_id();
    sc.name = "bench-" + std::to_string(seat);
    sc.seats = {static_cast<std::int8_t>(seat)};
    s->site = std::make_unique<net::LockstepSite>(sc, *s->transport, bench_opener(*s, bots_on),
                                                  net::steady_clock_us);
    s->game->attach(*s->site);
    return s;
  };
  std::vector<std::unique_ptr<BenchSite>> sites;
  for (int i = 0; i < n; ++i) {
    auto s = make_site(i);
    if (!s.ok()) {
      std::fprintf(stderr, "rhp bench net: site %d: %s\n", i, s.error().message.c_str());
      return 1;
    }
    sites.push_back(std::move(s).value());
  }

  double host_cpu_us = 0.0;
  std::uint64_t host_updates = 0;
  // One round: the host, then every site. The host's share is timed alone.
  auto step = [&] {
    const double t0 = thread_cpu_us();
    host_transport.service(0);
    host.update();
    host_cpu_us += thread_cpu_us() - t0;
    ++host_updates;
    for (auto& s : sites) {
      s->transport->service(0);
      s->site->update();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  };
  auto all_playing = [&] {
    for (const auto& s : sites)
      if (s->site->phase() != net::LockstepSite::Phase::playing) return false;
    return host.started();
  };
  auto failed_site = [&]() -> const BenchSite* {
    for (const auto& s : sites) {
      const auto p = s->site->phase();
      if (p == net::LockstepSite::Phase::refused || p == net::LockstepSite::Phase::lost ||
          p == net::LockstepSite::Phase::finished)
        return s.get();
    }
    return nullptr;
  };
  auto sample = [&] {
    Sample x;
    x.at_us = net::steady_clock_us();
    x.host_wire = host_transport.counters();
    x.host = host.stats();
    for (const auto& s : sites) {
      x.site_wire.push_back(s->transport->counters());
      x.site_link.push_back(s->transport->link(0));
    }
    x.host_cpu_us = host_cpu_us;
    x.host_sim_cpu_us = timed.cpu_us;
    x.host_updates = host_updates;
    return x;
  };
  // Runs the loop until `until_us`; false when a site dropped out.
  auto run_until = [&](std::int64_t until_us) {
    while (net::steady_clock_us() < until_us) {
      step();
      if (const BenchSite* f = failed_site()) {
        std::fprintf(stderr, "rhp bench net: a site stopped: %s (%s)\n", net::phase_name(f->site->phase()),
                     f->site->reason().c_str());
        return false;
      }
    }
    return true;
  };

  const std::int64_t join_start = net::steady_clock_us();
  while (!all_playing()) {
    if (net::steady_clock_us() - join_start > kJoinTimeoutUs) {
      std::fprintf(stderr, "rhp bench net: the %d sites did not all join within %lld s\n", n,
                   static_cast<long long>(kJoinTimeoutUs / 1'000'000));
      return 1;
    }
    step();
  }
  const double join_seconds = static_cast<double>(net::steady_clock_us() - join_start) / 1e6;
  if (!run_until(net::steady_clock_us() + kWarmupUs)) return 1;

  // A real late join through LockstepHost's own path: seat 0's site leaves
  // (an ENet disconnect, so the host frees the seat at once) and a new site
  // asks for it; the host sends it the snapshot of its world as it is now.
  auto late_join = [&](Rejoin& rejoin) -> bool {
    std::unique_ptr<BenchSite> leaving = std::move(sites.front());
    sites.erase(sites.begin());
    leaving->transport->disconnect(0);
    const std::int64_t leave_deadline = net::steady_clock_us() + 5'000'000;
    while (host.stats().sites == n && net::steady_clock_us() < leave_deadline) {
      leaving->transport->service(0);
      step();
    }
    leaving.reset();
    std::vector<std::uint8_t> state;
    if (timed.save(state).ok()) rejoin.state_bytes = state.size();
    rejoin.tick = timed.tick();
    auto joiner = make_site(0);
    if (!joiner.ok()) {
      std::fprintf(stderr, "rhp bench net: the late joiner: %s\n", joiner.error().message.c_str());
      return false;
    }
    BenchSite& j = *joiner.value();
    const std::int64_t t0 = j.connect_us;  // timed from the joiner's EnetTransport::connect
    sites.insert(sites.begin(), std::move(joiner).value());
    BenchSite& other = *sites.back();
    auto world_tick = [](BenchSite& s) { return s.game->world() ? s.game->world()->tick() : -1; };
    std::int64_t caught_up_at = 0;
    while (net::steady_clock_us() - t0 < kJoinTimeoutUs) {
      step();
      const std::int64_t now = net::steady_clock_us();
      const bool playing = j.site->phase() == net::LockstepSite::Phase::playing;
      if (rejoin.playing_ms < 0 && playing) rejoin.playing_ms = static_cast<double>(now - t0) / 1000.0;
      if (rejoin.playing_ms >= 0 && rejoin.caught_up_ms < 0 &&
          j.site->stats().executed >= other.site->stats().executed) {
        rejoin.caught_up_ms = static_cast<double>(now - t0) / 1000.0;
        rejoin.lag_ticks = timed.tick() - world_tick(j);
        rejoin.other_lag_ticks = timed.tick() - world_tick(other);
        caught_up_at = now;
        if (!late) break;
      }
      if (playing && rejoin.host_tick_ms < 0 && world_tick(j) >= timed.tick())
        rejoin.host_tick_ms = static_cast<double>(now - t0) / 1000.0;
      if (rejoin.caught_up_ms >= 0 && (rejoin.host_tick_ms >= 0 || now - caught_up_at > kHostTickWindowUs))
        break;
      if (failed_site() != nullptr) break;
    }
    if (rejoin.caught_up_ms < 0) {
      std::fprintf(stderr, "rhp bench net: the late joiner did not catch up: %s (%s)\n",
                   net::phase_name(j.site->phase()), j.site->reason().c_str());
      return false;
    }
    return true;
  };

  if (late) {
    std::vector<Rejoin> joins;
    for (int k = 0; k < kLateJoins; ++k) {
      // Every site settled (and the previous joiner caught up) before the next one.
      if (!run_until(net::steady_clock_us() + 1'000'000)) return 1;
      Rejoin r;
      if (!late_join(r)) return 1;
      joins.push_back(r);
    }
    std::vector<double> playing, caught_up, host_tick;
    std::vector<double> lag, other_lag;
    int host_tick_reached = 0;
    for (const auto& r : joins) {
      playing.push_back(r.playing_ms);
      caught_up.push_back(r.caught_up_ms);
      lag.push_back(r.lag_ticks);
      other_lag.push_back(r.other_lag_ticks);
      if (r.host_tick_ms >= 0) {
        host_tick.push_back(r.host_tick_ms);
        ++host_tick_reached;
      }
    }
    const net::HostStats hs = host.stats();
    if (o.json) {
      for (const auto& r : joins)
        std::printf(
            "{\"benchmark\":\"net\",\"phase\":\"late_join_run\",\"participants\":%d,\"rtt_ms\":%d,"
            "\"after_seconds\":%d,\"tick\":%d,\"state_bytes\":%zu,\"connect_to_playing_ms\":%.2f,"
            "\"connect_to_caught_up_ms\":%.2f,\"connect_to_host_tick_ms\":%.2f,\"lag_ticks\":%d,"
            "\"other_lag_ticks\":%d}\n",
            n, o.rtt_ms, o.late_join_after_seconds, r.tick, r.state_bytes, r.playing_ms, r.caught_up_ms,
            r.host_tick_ms, r.lag_ticks, r.other_lag_ticks);
      std::printf(
          "{\"benchmark\":\"net\",\"phase\":\"late_join\",\"scenario\":\"%s\",\"participants\":%d,"
          "\"after_seconds\":%d,\"rtt_ms\":%d,\"jitter_ms\":%d,\"fast_forward_seconds\":%.2f,"
          "\"joins\":%zu,\"state_bytes\":%zu,\"connect_to_playing_ms_median\":%.2f,"
          "\"connect_to_caught_up_ms_median\":%.2f,\"connect_to_caught_up_ms_max\":%.2f,"
          "\"host_tick_reached\":%d,\"connect_to_host_tick_ms_median\":%.2f,\"desyncs\":%llu}\n",
          o.scenario.c_str(), n, o.late_join_after_seconds, o.rtt_ms, o.jitter_ms, ff_s, joins.size(),
          joins.back().state_bytes, median_of(playing), median_of(caught_up), spread(caught_up).max,
          host_tick_reached, host_tick.empty() ? -1.0 : median_of(host_tick),
          static_cast<unsigned long long>(hs.desyncs));
      return 0;
    }
    std::printf(
        "late join (real): %s, %d participants, a LockstepHost resumed at tick %d, RTT %d ms %s, all "
        "%d sites joined in %.0f ms\n",
        o.scenario.c_str(), n, o.late_join_after_seconds * net::kTicksPerSecond, o.rtt_ms,
        o.rtt_ms > 0 || o.jitter_ms > 0 ? "(a UdpConditioner per site)" : "(loopback)", n,
        join_seconds * 1000.0);
    std::printf("  seat 0's site leaves and a new one takes it, %zu times (each after 1 s of play):\n",
                joins.size());
    for (const auto& r : joins) {
      std::printf("    tick %6d, state %zu bytes: connect -> playing %7.1f ms, -> caught up %7.1f ms", r.tick,
                  r.state_bytes, r.playing_ms, r.caught_up_ms);
      if (r.host_tick_ms >= 0)
        std::printf(", -> at the host's tick %7.1f ms\n", r.host_tick_ms);
      else
        std::printf(" (%d ticks behind the host then, a settled site %d)\n", r.lag_ticks, r.other_lag_ticks);
    }
    std::printf("  median: connect -> playing %.1f ms, connect -> caught up %.1f ms (max %.1f)\n",
                median_of(playing), median_of(caught_up), spread(caught_up).max);
    if (host_tick_reached > 0)
      std::printf("  reached the host's own tick in %d of %zu joins, median %.1f ms after connect\n",
                  host_tick_reached, joins.size(), median_of(host_tick));
    else
      std::printf(
          "  never at the host's own tick within %.0f s: every site plays behind the host's clock (one-way "
          "latency + playout lag; a settled site ran a median %.0f ticks behind)\n",
          static_cast<double>(kHostTickWindowUs) / 1e6, median_of(other_lag));
    std::printf(
        "  caught up = executed as far as a settled site (seat %d); playing = snapshot loaded\n"
        "  desyncs %llu, snapshots sent %llu\n",
        n - 1, static_cast<unsigned long long>(hs.desyncs),
        static_cast<unsigned long long>(hs.snapshots_sent));
    return 0;
  }

  Rejoin rejoin;

  const Sample a = sample();
  for (auto& s : sites) s->record = true;
  if (!run_until(a.at_us + static_cast<std::int64_t>(o.seconds) * 1'000'000)) return 1;
  const Sample b = sample();
  for (auto& s : sites) s->record = false;
  std::vector<net::SiteStats> site_stats;
  for (const auto& s : sites) site_stats.push_back(s->site->stats());
  std::vector<Window> windows{window("play", a, b, n)};

  if (idle_seconds > 0) {
    bots_on = false;
    if (!run_until(net::steady_clock_us() + kDrainUs)) return 1;
    const Sample c = sample();
    if (!run_until(c.at_us + static_cast<std::int64_t>(idle_seconds) * 1'000'000)) return 1;
    windows.push_back(window("idle", c, sample(), n));
  }

  std::vector<double> pooled;
  for (const auto& s : sites) pooled.insert(pooled.end(), s->delays_ms.begin(), s->delays_ms.end());
  const Spread delay = spread(pooled);
  std::vector<double> rtts, site_medians, site_p95s;
  for (const auto& st : site_stats) {
    rtts.push_back(st.rtt_ms);
    if (st.command_delay_ms.samples > 0) {
      site_medians.push_back(st.command_delay_ms.median);
      site_p95s.push_back(st.command_delay_ms.p95);
    }
  }
  const Spread rtt = spread(rtts);
  const Spread lockstep_median = spread(site_medians);
  const Spread lockstep_p95 = spread(site_p95s);
  const net::HostStats hs = host.stats();

  if (n >= 2 && !late_join(rejoin)) return 1;

  if (o.json) {
    for (const auto& w : windows) {
      std::printf(
          "{\"benchmark\":\"net\",\"phase\":\"%s\",\"scenario\":\"%s\",\"participants\":%d,\"rtt_ms\":%d,"
          "\"jitter_ms\":%d,\"seconds\":%.2f,\"ticks\":%d,"
          "\"host_wire_out_bps_per_participant\":%.1f,\"host_wire_in_bps_per_participant\":%.1f,"
          "\"host_app_out_bps_per_participant\":%.1f,\"host_app_in_bps_per_participant\":%.1f,"
          "\"site_wire_up_bps\":%.1f,\"site_wire_down_bps\":%.1f,\"site_wire_down_bps_max\":%.1f,"
          "\"site_app_up_bps\":%.1f,\"site_app_down_bps\":%.1f,"
          "\"host_cpu_us_per_tick\":%.2f,\"host_sim_cpu_us_per_tick\":%.2f,\"host_updates_per_tick\":%.1f,"
          "\"host_cpu_us_per_update\":%.2f",
          w.phase.c_str(), o.scenario.c_str(), n, o.rtt_ms, o.jitter_ms, w.seconds, w.ticks, w.host_wire_out,
          w.host_wire_in, w.host_app_out, w.host_app_in, w.host_wire_in, w.site_wire_down,
          w.site_wire_down_max, w.site_app_up, w.site_app_down, w.host_us_per_tick, w.host_sim_us_per_tick,
          w.host_updates_per_tick, w.host_us_per_update);
      if (w.phase == "play")
        std::printf(
            ",\"command_delay_ms_median\":%.2f,\"command_delay_ms_p95\":%.2f,\"command_delay_ms_max\":%.2f,"
            "\"command_delay_samples\":%zu,\"measured_rtt_ms_median\":%.0f,\"input_delay_ticks\":%d,"
            "\"join_seconds\":%.2f,\"desyncs\":%llu",
            delay.median, delay.p95, delay.max, delay.samples, rtt.median, hs.input_delay, join_seconds,
            static_cast<unsigned long long>(hs.desyncs));
      std::printf("}\n");
    }
    if (rejoin.caught_up_ms >= 0)
      std::printf(
          "{\"benchmark\":\"net\",\"phase\":\"rejoin\",\"participants\":%d,\"rtt_ms\":%d,\"jitter_ms\":%d,"
          "\"tick\":%d,\"state_bytes\":%zu,\"connect_to_playing_ms\":%.2f,\"connect_to_caught_up_ms\":%.2f}"
          "\n",
          n, o.rtt_ms, o.jitter_ms, rejoin.tick, rejoin.state_bytes, rejoin.playing_ms, rejoin.caught_up_ms);
    return 0;
  }
  std::printf("net: %s, %d participants (one site each, bots), RTT %d ms (jitter %d) %s, joined in %.1f s\n",
              o.scenario.c_str(), n, o.rtt_ms, o.jitter_ms,
              o.rtt_ms > 0 || o.jitter_ms > 0 ? "through a UdpConditioner per site" : "direct on loopback",
              join_seconds);
  std::printf("  bytes per participant per second   %12s %12s\n", "play", idle_seconds > 0 ? "idle" : "");
  auto row = [&](const char* label, double Window::*field) {
    std::printf("  %-34s %12.0f", label, windows[0].*field);
    if (windows.size() > 1) std::printf(" %12.0f", windows[1].*field);
    std::printf("\n");
  };
  row("host wire out / participant (a)", &Window::host_wire_out);
  row("host wire in / participant (b)", &Window::host_wire_in);
  row("host app out / participant", &Window::host_app_out);
  row("host app in / participant", &Window::host_app_in);
  row("site wire down (mean)", &Window::site_wire_down);
  row("site wire down (max)", &Window::site_wire_down_max);
  row("site app up (mean)", &Window::site_app_up);
  row("site app down (mean)", &Window::site_app_down);
  row("host CPU us per tick (c)", &Window::host_us_per_tick);
  row("  of which the host's sim", &Window::host_sim_us_per_tick);
  row("host updates per tick", &Window::host_updates_per_tick);
  row("host CPU us per update (c)", &Window::host_us_per_update);
  std::printf(
      "  (a) counted as received at the sites; (b) = the mean site's upload; wire = every UDP datagram, "
      "ENet\n"
      "      headers, acks and pings included; app = sealed lockstep messages (LinkStats)\n"
      "  (c) thread CPU in the host's transport service + LockstepHost::update, the host's sim included\n");
  std::printf("  command delay, submitted -> executed at its site, pooled over %zu commands of %d sites:\n",
              delay.samples, n);
  std::printf(
      "    median %.1f ms, p95 %.1f ms, max %.1f ms (measured RTT median %.0f ms, input delay %d ticks)\n",
      delay.median, delay.p95, delay.max, rtt.median, hs.input_delay);
  std::printf("    LockstepSite's own stats: per-site median %.1f..%.1f ms, per-site p95 %.1f..%.1f ms\n",
              site_medians.empty() ? 0.0 : *std::min_element(site_medians.begin(), site_medians.end()),
              lockstep_median.max,
              site_p95s.empty() ? 0.0 : *std::min_element(site_p95s.begin(), site_p95s.end()),
              lockstep_p95.max);
  if (rejoin.caught_up_ms >= 0)
    std::printf(
        "  late join at tick %d (seat 0 left, a new site took it; a %zu-byte state): connect -> playing %.1f "
        "ms, "
        "-> caught up %.1f ms\n",
        rejoin.tick, rejoin.state_bytes, rejoin.playing_ms, rejoin.caught_up_ms);
  std::printf("  desyncs %llu, snapshots sent %llu\n", static_cast<unsigned long long>(hs.desyncs),
              static_cast<unsigned long long>(hs.snapshots_sent));
  return 0;
}

}  // namespace

int run_net_bench(const NetBenchOptions& o) {
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp bench net: %s\n", models.error().message.c_str());
    return 1;
  }
  auto key = net::derive_room_key(kRoomCode);
  if (!key.ok()) {
    std::fprintf(stderr, "rhp bench net: %s\n", key.error().message.c_str());
    return 1;
  }
  return run_game_bench(o, models.value(), key.value());
}

}  // namespace rhp::app
