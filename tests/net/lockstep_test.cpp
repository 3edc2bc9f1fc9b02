#include "net/lockstep.h"

#include <gtest/gtest.h>

#include <memory>

#include "net/loopback.h"
#include "rhp/core/binary.h"

namespace rhp::net {
namespace {

// A world whose state is a hash chain of every command it ran, so any
// difference in what ran, when, or in what order shows in its checksum.
class ChainWorld final : public World {
 public:
  std::int32_t tick() const override { return tick_; }
  void advance(std::int32_t tick, std::span<const TurnCommand> commands) override {
    EXPECT_EQ(tick, tick_ + 1);
    tick_ = tick;
    for (const auto& c : commands) {
      hash_ = hash_ * 1099511628211ULL + static_cast<std::uint64_t>(tick) * 31 + c.seat;
      for (auto b : c.bytes.span()) hash_ = hash_ * 1099511628211ULL + b;
      ran.push_back(c);
    }
  }
  Status save(std::vector<std::uint8_t>& out) const override {
    BinaryWriter w(out);
    w.i32(tick_);
    w.u64(hash_);
    return {};
  }
  Status load(std::span<const std::uint8_t> state) override {
    BinaryReader r(state, "chain world");
    const std::int32_t t = r.i32();
    const std::uint64_t h = r.u64();
    if (auto st = r.finish(); !st.ok()) return st;
    tick_ = t;
    hash_ = h;
    return {};
  }
  std::uint64_t checksum() const override { return hash_ ^ static_cast<std::uint64_t>(tick_); }
  bool finished() const override { return false; }

  void corrupt() { hash_ ^= 0x5a5a; }
  std::vector<TurnCommand> ran;

 private:
  std::int32_t tick_ = 0;
  std::uint64_t hash_ = 1469598103934665603ULL;
};

Fingerprint fingerprint() { return {"test-build", 1, 2, 3}; }

struct Room {
  explicit Room(int players, std::int32_t end_tick = 300) {
    HostConfig hc;
    hc.setup = {"chain", static_cast<std::uint8_t>(players), 7, end_tick, {}};
    hc.fingerprint = fingerprint();
    host_transport = network.listen();
    host = std::make_unique<LockstepHost>(hc, *host_transport, host_world, clock());
  }
  Clock clock() {
    return [this] { return now_us; };
  }
  // Adds a site asking for `seat`; it runs its own ChainWorld.
  LockstepSite& add_site(std::int8_t seat, Fingerprint fp = fingerprint()) {
    auto& s = sites.emplace_back(std::make_unique<SiteSlot>());
    s->transport = network.connect();
    SiteConfig sc;
    sc.build = fp.build;
    sc.seats = {seat};
    SiteSlot* slot = s.get();
    s->site = std::make_unique<LockstepSite>(
        sc, *s->transport,
        [slot, fp](const Welcome&) -> Expected<OpenedGame> {
          return OpenedGame{&slot->world, fp};
        },
        clock());
    return *s->site;
  }
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      now_us += kTickUs;
      host->update();
      for (auto& s : sites)
        if (s->site) s->site->update();
    }
  }

  struct SiteSlot {
    std::unique_ptr<Transport> transport;
    ChainWorld world;
    std::unique_ptr<LockstepSite> site;
  };
  std::int64_t now_us = 0;
  LoopbackNetwork network;
  std::unique_ptr<Transport> host_transport;
  ChainWorld host_world;
  std::unique_ptr<LockstepHost> host;
  std::vector<std::unique_ptr<SiteSlot>> sites;
};

const std::uint8_t kWave[] = {1, 2, 3};

// The host's end of the network with one site's reliable traffic held back
// while `holding` is set, in order, then let through: what ENet does to a
// reliable channel whose next message is lost again and again (head-of-line
// blocking). Unreliable traffic (pongs) still flows, so the site is heard from.
class HoldingTransport final : public Transport {
 public:
  HoldingTransport(std::unique_ptr<Transport> inner, PeerId held) : inner_(std::move(inner)), held_(held) {}
  bool send(PeerId peer, Channel channel, std::span<const std::uint8_t> bytes) override {
    if (peer == held_ && is_reliable(channel) && (holding || !held_back_.empty())) {
      held_back_.push_back({channel, {bytes.begin(), bytes.end()}});
      return true;
    }
    return inner_->send(peer, channel, bytes);
  }
  void service(int timeout_ms) override {
    if (!holding) {
      for (const auto& [channel, bytes] : held_back_) inner_->send(held_, channel, bytes);
      held_back_.clear();
    }
    inner_->service(timeout_ms);
  }
  bool poll(TransportEvent& out) override { return inner_->poll(out); }
  void disconnect(PeerId peer) override { inner_->disconnect(peer); }
  LinkStats link(PeerId peer) const override { return inner_->link(peer); }
  TransportCounters counters() const override { return inner_->counters(); }

  bool holding = false;

 private:
  std::unique_ptr<Transport> inner_;
  PeerId held_;
  std::vector<std::pair<Channel, std::vector<std::uint8_t>>> held_back_;
};

// A room of two whose host holds back site 1's reliable traffic on demand.
struct HeldRoom : Room {
  HeldRoom() : Room(2) {
    auto holding = std::make_unique<HoldingTransport>(std::move(host_transport), 2);  // site 1 is peer 2
    held = holding.get();
    host_transport = std::move(holding);
    HostConfig hc;
    hc.setup = {"chain", 2, 7, 300, {}};
    hc.fingerprint = fingerprint();
    host = std::make_unique<LockstepHost>(hc, *host_transport, host_world, clock());
    add_site(0);
    add_site(1);
  }
  // Steps until the host ends the game; false if it did not within `max_steps`.
  bool step_to_end(int max_steps = 400) {
    for (int i = 0; i < max_steps && host->end_tick() < 0; ++i) step();
    return host->end_tick() >= 0;
  }
  HoldingTransport* held = nullptr;
};

TEST(Lockstep, EverySiteRunsTheSameCommandsOnTheSameTicks) {
  Room room(3);
  for (int s = 0; s < 3; ++s) room.add_site(static_cast<std::int8_t>(s));
  room.step(5);
  ASSERT_TRUE(room.host->started());
  for (int t = 0; t < 200; ++t) {
    if (t % 7 == 0)
      room.sites[static_cast<std::size_t>(t % 3)]->site->submit(static_cast<std::uint8_t>(t % 3), kWave);
    room.step();
  }
  room.step(150);
  ASSERT_TRUE(room.host->done());
  EXPECT_EQ(room.host_world.tick(), 300);
  EXPECT_EQ(room.host_world.ran.size(), 29u);
  for (auto& s : room.sites) {
    EXPECT_EQ(s->site->phase(), LockstepSite::Phase::finished);
    EXPECT_EQ(s->world.tick(), 300);
    EXPECT_EQ(s->world.checksum(), room.host_world.checksum());
    EXPECT_EQ(s->world.ran, room.host_world.ran);
  }
  EXPECT_EQ(room.host->stats().desyncs, 0u);
}

TEST(Lockstep, ACommandRunsInputDelayTicksAfterTheHostGetsIt) {
  Room room(1);
  auto& site = room.add_site(0);
  room.step(10);
  ASSERT_EQ(site.phase(), LockstepSite::Phase::playing);
  site.submit(0, kWave);
  const std::int32_t host_now = room.host->stats().now_tick;
  room.step(5);
  ASSERT_EQ(room.host_world.ran.size(), 1u);
  // Sent at the site's update of the next step, taken in by the host one step later.
  EXPECT_EQ(room.host_world.ran[0].tick, host_now + 2 + room.host->stats().input_delay);
}

TEST(Lockstep, ASiteCannotSendForAnotherSeat) {
  Room room(2);
  auto& a = room.add_site(0);
  room.add_site(1);
  room.step(5);
  a.submit(1, kWave);  // seat 1 is not a's
  a.submit(0, kWave);
  room.step(10);
  EXPECT_EQ(room.host->stats().foreign_seat, 1u);
  ASSERT_EQ(room.host_world.ran.size(), 1u);
  EXPECT_EQ(room.host_world.ran[0].seat, 0);
}

TEST(Lockstep, VoiceGoesToEveryOtherSiteOnlyFromTheSeatsOwner) {
  Room room(3);
  auto& a = room.add_site(0);
  auto& b = room.add_site(1);
  auto& c = room.add_site(2);
  const std::vector<std::uint8_t> frame = {9, 8, 7};
  EXPECT_FALSE(a.send_voice(0, frame));  // not playing yet
  room.step(5);
  ASSERT_EQ(a.phase(), LockstepSite::Phase::playing);
  EXPECT_TRUE(a.send_voice(0, frame));
  EXPECT_FALSE(a.send_voice(1, frame));  // seat 1 is b's: not even sent
  EXPECT_FALSE(a.send_voice(0, {}));
  room.step(2);
  Voice v;
  for (LockstepSite* s : {&b, &c}) {
    ASSERT_TRUE(s->poll_voice(v));
    EXPECT_EQ(v.seat, 0);
    EXPECT_EQ(v.frame, frame);
    EXPECT_FALSE(s->poll_voice(v));
  }
  EXPECT_FALSE(a.poll_voice(v));  // nobody hears themselves
  EXPECT_EQ(room.host->stats().voice_relayed, 1u);
  EXPECT_EQ(a.stats().voice_sent, 1u);
  EXPECT_EQ(b.stats().voice_received, 1u);
}

// The app polls one frame every 20 ms into the same Voice: its frame keeps its
// buffer (a move from the queue would swap in the queue's and free the old one).
TEST(Lockstep, PollingVoiceKeepsTheCallersFrameBuffer) {
  Room room(2);
  auto& a = room.add_site(0);
  auto& b = room.add_site(1);
  room.step(5);
  ASSERT_EQ(a.phase(), LockstepSite::Phase::playing);
  Voice v;
  v.frame.reserve(kMaxVoiceBytes);
  const std::uint8_t* const buffer = v.frame.data();
  for (std::uint8_t i = 1; i <= 3; ++i) {
    const std::vector<std::uint8_t> frame(i, i);
    ASSERT_TRUE(a.send_voice(0, frame));
    room.step(2);
    ASSERT_TRUE(b.poll_voice(v));
    EXPECT_EQ(v.seat, 0);
    EXPECT_EQ(v.frame, frame);
    EXPECT_EQ(v.frame.data(), buffer);
  }
}

TEST(Lockstep, TheHostRefusesVoiceForAForeignSeatAndOverTheRate) {
  Room room(2);
  room.add_site(0);
  auto& b = room.add_site(1);
  room.step(5);
  // A forged message for seat 1 straight onto a's transport.
  std::vector<std::uint8_t> bytes;
  encode(Voice{1, {1, 2}}, bytes);
  room.sites[0]->transport->send(0, Channel::voice, bytes);
  room.step(2);
  Voice v;
  EXPECT_FALSE(b.poll_voice(v));
  EXPECT_EQ(room.host->stats().voice_refused, 1u);
  // One seat sending 200 frames at once: the burst allowance (half a second) gets through.
  bytes.clear();
  encode(Voice{0, {1, 2}}, bytes);
  for (int i = 0; i < 200; ++i) room.sites[0]->transport->send(0, Channel::voice, bytes);
  room.step(1);
  const auto st = room.host->stats();
  EXPECT_EQ(st.voice_relayed, static_cast<std::uint64_t>(kMaxVoiceFramesPerSecond / 2));
  EXPECT_EQ(st.voice_refused, 1u + 200u - st.voice_relayed);
}

TEST(Lockstep, ExpectedCommandTickIsTheStampACommandGets) {
  Room room(1);
  auto& site = room.add_site(0);
  room.step(40);  // pings have given the site the host's clock
  ASSERT_EQ(site.phase(), LockstepSite::Phase::playing);
  const double expected = site.expected_command_tick();
  site.submit(0, kWave);
  room.step(10);
  ASSERT_EQ(room.host_world.ran.size(), 1u);
  // On the loopback a round trip is two steps of one tick; the stamp is within a tick of the estimate.
  EXPECT_NEAR(static_cast<double>(room.host_world.ran[0].tick), expected, 1.5);
}

TEST(Lockstep, ATakenSeatIsRefusedWithAMessage) {
  Room room(2);
  room.add_site(0);
  auto& b = room.add_site(0);
  room.step(4);
  EXPECT_EQ(b.phase(), LockstepSite::Phase::refused);
  EXPECT_EQ(b.reason(), "the host refused: seat 0 is taken");
  auto& c = room.add_site(5);
  room.step(4);
  EXPECT_EQ(c.reason(), "the host refused: seat 5 is not in this game (seats 0-1)");
}

TEST(Lockstep, TheVersionGateSaysWhatDiffers) {
  Room room(2);
  Fingerprint other = fingerprint();
  other.behavior = 0xab;
  auto& s = room.add_site(0, other);
  room.step(4);
  EXPECT_EQ(s.phase(), LockstepSite::Phase::refused);
  EXPECT_EQ(s.reason(),
            "the host refused: version gate: behavior model: host 0000000000000002, here 00000000000000ab");
  Fingerprint build = fingerprint();
  build.build = "other-build";
  auto& t = room.add_site(1, build);
  room.step(4);
  EXPECT_EQ(t.reason(), "the host refused: version gate: engine build: host test-build, here other-build");
  EXPECT_FALSE(room.host->started());
}

TEST(Lockstep, ALateSiteGetsASnapshotAndMatches) {
  Room room(2, 900);
  room.add_site(0);
  room.add_site(1);
  room.step(5);
  for (int t = 0; t < 300; ++t) {
    if (t % 5 == 0) room.sites[0]->site->submit(0, kWave);
    room.step();
  }
  // Seat 1 leaves and comes back with a fresh world.
  room.sites[1]->site.reset();
  room.sites[1]->transport.reset();
  room.step(3);
  EXPECT_EQ(room.host->stats().seats_taken, 1);
  auto& back = room.add_site(1);
  room.step(200);
  EXPECT_EQ(back.phase(), LockstepSite::Phase::playing);
  room.step(500);
  EXPECT_EQ(room.sites.back()->world.checksum(), room.host_world.checksum());
  EXPECT_EQ(room.sites[0]->world.checksum(), room.host_world.checksum());
  EXPECT_GE(room.host->stats().snapshots_sent, 3u);
}

TEST(Lockstep, AHostResumedLateStartsItsClockAtItsWorldsTick) {
  ChainWorld resumed;
  std::vector<TurnCommand> none;
  for (std::int32_t t = 1; t <= 3000; ++t) resumed.advance(t, none);
  Room room(1, 4000);
  ASSERT_TRUE(room.host_world
                  .load([&] {
                    std::vector<std::uint8_t> s;
                    EXPECT_TRUE(resumed.save(s).ok());
                    return s;
                  }())
                  .ok());
  // A host made after the load sees tick 3000 as its start.
  HostConfig hc;
  hc.setup = {"chain", 1, 7, 4000, {}};
  hc.fingerprint = fingerprint();
  LoopbackNetwork network;
  auto host_end = network.listen();
  LockstepHost host(hc, *host_end, room.host_world, room.clock());
  auto site_end = network.connect();
  ChainWorld site_world;
  SiteConfig sc;
  sc.build = "test-build";
  sc.seats = {0};
  LockstepSite site(
      sc, *site_end,
      [&](const Welcome&) -> Expected<OpenedGame> {
        return OpenedGame{&site_world, fingerprint()};
      },
      room.clock());
  for (int i = 0; i < 60; ++i) {
    room.now_us += kTickUs;
    host.update();
    site.update();
  }
  EXPECT_GE(site_world.tick(), 3040);
  EXPECT_LE(site_world.tick(), 3062);
  // It started from the host's tick-3000 state: the same chain, no command since.
  EXPECT_EQ(site_world.checksum() ^ static_cast<std::uint64_t>(site_world.tick()),
            resumed.checksum() ^ std::uint64_t{3000});
}

TEST(Lockstep, ADivergedSiteIsDetectedReloadedAndBackInStep) {
  Room room(3, 600);
  for (int s = 0; s < 3; ++s) room.add_site(static_cast<std::int8_t>(s));
  room.step(100);
  room.sites[2]->world.corrupt();
  room.step(100);
  const HostStats hs = room.host->stats();
  EXPECT_EQ(hs.desyncs, 1u);
  EXPECT_EQ(hs.resyncs_confirmed, 1u);
  EXPECT_GT(hs.last_recovery_ticks, 0);
  EXPECT_LE(hs.last_recovery_ticks, 2 * kChecksumInterval);
  EXPECT_EQ(room.sites[2]->site->stats().resyncs, 1u);
  room.step(450);
  ASSERT_TRUE(room.host->done());
  for (auto& s : room.sites) EXPECT_EQ(s->world.checksum(), room.host_world.checksum());
}

// The CI failure of e2e.net_matrix_b: at 25 % loss each way a site's last
// bundles can be seconds late; the host left 5 s after the end and the site,
// still playing, never got them.
TEST(Lockstep, TheHostWaitsForALateSiteThatIsStillHeardFrom) {
  HeldRoom room;
  room.step(200);
  ASSERT_EQ(room.sites[1]->site->phase(), LockstepSite::Phase::playing);
  room.held->holding = true;
  ASSERT_TRUE(room.step_to_end());
  room.step(10 * kTicksPerSecond);  // twice the old grace
  EXPECT_FALSE(room.host->done());
  EXPECT_EQ(room.sites[0]->site->phase(), LockstepSite::Phase::finished);
  EXPECT_EQ(room.sites[1]->site->phase(), LockstepSite::Phase::playing);
  EXPECT_LT(room.sites[1]->world.tick(), room.host->end_tick());

  room.held->holding = false;
  room.step(kTicksPerSecond);
  EXPECT_EQ(room.sites[1]->site->phase(), LockstepSite::Phase::finished);
  EXPECT_EQ(room.sites[1]->world.tick(), room.host->end_tick());
  EXPECT_EQ(room.sites[1]->world.checksum(), room.host_world.checksum());
  EXPECT_TRUE(room.host->done());
}

TEST(Lockstep, ASiteThatLeftWithoutItsFinalReportIsNotWaitedFor) {
  HeldRoom room;
  room.step(200);
  ASSERT_TRUE(room.step_to_end());
  // Site 1 quits at the end before its final report got out: silence, no
  // disconnect. It is waited for HostConfig::end_grace_us (5 s) after its last ping.
  room.sites[1]->site.reset();
  room.step(2 * kTicksPerSecond);
  EXPECT_FALSE(room.host->done());
  room.step(4 * kTicksPerSecond);
  EXPECT_TRUE(room.host->done());
}

TEST(Lockstep, ASiteHeardFromThatNeverFinishesIsWaitedForOnlyUpToTheGrace) {
  HeldRoom room;
  room.step(200);
  room.held->holding = true;
  ASSERT_TRUE(room.step_to_end());
  room.step(29 * kTicksPerSecond);
  EXPECT_FALSE(room.host->done());
  room.step(2 * kTicksPerSecond);  // HostConfig::end_wait_max_us is 30 s
  EXPECT_TRUE(room.host->done());
  EXPECT_EQ(room.sites[1]->site->phase(), LockstepSite::Phase::playing);
}

TEST(Lockstep, GarbageFromASiteIsCountedAndTheGameGoesOn) {
  Room room(1);
  room.add_site(0);
  room.step(5);
  const std::uint8_t garbage[] = {kWireVersion, 200, 1, 2};
  room.sites[0]->transport->send(0, Channel::control, garbage);
  const std::uint8_t old_version[] = {0, 2};
  room.sites[0]->transport->send(0, Channel::control, old_version);
  room.step(400);
  EXPECT_EQ(room.host->stats().malformed, 2u);
  EXPECT_TRUE(room.host->done());
}

}  // namespace
}  // namespace rhp::net
