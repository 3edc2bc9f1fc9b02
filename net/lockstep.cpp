#include "net/lockstep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "rhp/core/assert.h"
#include "rhp/core/log.h"

namespace rhp::net {

namespace {

constexpr std::size_t kStatesKept = 8;       // report-tick states kept for desync dumps
constexpr std::size_t kChecksumsKept = 256;  // report ticks the host can still compare (~4 min)
constexpr std::size_t kDelaySamples = 4096;
constexpr std::size_t kClockSamples = 16;
constexpr std::size_t kMarginWindow = 90;  // updates of bundle margin remembered
constexpr std::int64_t kPingIntervalUs = 250'000;
constexpr std::int64_t kSeatTakeoverUs = 3'000'000;  // 12 pings missed in a row
constexpr std::int64_t kLagStepUs = 500'000;         // the play-out lag moves one tick per this much time
// Ticks a site may have buffered ahead of what it ran (a lagging site catching up).
constexpr std::size_t kMaxBufferedTicks = 20'000;

std::string seat_list(const std::vector<std::uint8_t>& seats) {
  std::string s;
  for (auto seat : seats) s += (s.empty() ? "" : ",") + std::to_string(seat);
  return s;
}

template <typename Map>
void keep_last(Map& m, std::size_t n) {
  while (m.size() > n) m.erase(m.begin());
}

}  // namespace

Expected<std::string> dump_state(const std::string& dir, std::int32_t tick, const std::string& who,
                                 std::span<const std::uint8_t> state) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail("desync dump: cannot create " + dir + ": " + ec.message());
  const std::string path = dir + "/desync-tick" + std::to_string(tick) + "-" + who + ".state";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(state.data()), static_cast<std::streamsize>(state.size()));
  if (!out) return fail("desync dump: cannot write " + path);
  return path;
}

// ---------------------------------------------------------------- host

LockstepHost::LockstepHost(HostConfig config, Transport& transport, World& world, Clock clock)
    : config_(std::move(config)), transport_(transport), world_(world), clock_(std::move(clock)) {
  RHP_ASSERT(config_.setup.players >= 1 && config_.setup.players <= kMaxSeats, "LockstepHost: players");
  RHP_ASSERT(config_.min_input_delay >= 1 && config_.max_input_delay >= config_.min_input_delay,
             "LockstepHost: input delay range");
  seat_owner_.assign(config_.setup.players, -1);
  last_assigned_.assign(config_.setup.players, 0);
  input_delay_ = config_.min_input_delay;
  // A world restored from a save starts the game clock at its tick (a session resumed).
  closed_tick_ = world_.tick();
}

std::int64_t LockstepHost::game_time_us() const { return started_ ? clock_() - start_us_ : -1; }

void LockstepHost::send(PeerId peer, Channel channel, const Message& m) {
  scratch_.clear();
  encode(m, scratch_);
  transport_.send(peer, channel, scratch_);
}

void LockstepHost::broadcast(Channel channel, const Message& m) {
  scratch_.clear();
  encode(m, scratch_);
  for (const auto& [peer, site] : sites_)
    if (site.phase == Site::Phase::playing) transport_.send(peer, channel, scratch_);
}

void LockstepHost::update() {
  transport_.service(0);
  TransportEvent ev;
  while (transport_.poll(ev)) {
    switch (ev.kind) {
      case TransportEvent::Kind::connected:
        sites_[ev.peer] = Site{};
        sites_[ev.peer].last_heard_us = clock_();
        break;
      case TransportEvent::Kind::disconnected:
        release(ev.peer);
        break;
      case TransportEvent::Kind::message:
        if (sites_.contains(ev.peer)) on_message(ev.peer, ev.bytes);
        break;
    }
  }
  if (!started_) return;
  now_tick_ = static_cast<std::int32_t>(game_time_us() / kTickUs);
  adapt_input_delay();
  close_ticks();
  run_world();
  if (end_tick_ < 0 && (world_.finished() || world_.tick() >= config_.setup.end_tick)) {
    end_tick_ = world_.tick();
    end_us_ = clock_();
    broadcast(Channel::control, End{end_tick_});
    log_info("net", "host: the game ends after tick " + std::to_string(end_tick_));
  }
  if (end_tick_ >= 0 && !done_) {
    // Wait for every site still heard from (it pings until it finishes).
    // Leaving a fixed grace after the end stranded a site whose last bundles
    // were stuck behind a few lost retransmissions (seconds at 25 % loss each
    // way): with the host gone they never came, and the site waited out its
    // transport's timeout. A silent site has left, its final report lost.
    const std::int64_t now = clock_();
    bool all = true;
    for (const auto& [peer, site] : sites_)
      if (site.phase == Site::Phase::playing && !site.reported_final &&
          now - site.last_heard_us <= config_.end_grace_us)
        all = false;
    if (all || now - end_us_ > config_.end_wait_max_us) done_ = true;
  }
}

void LockstepHost::on_message(PeerId peer, std::span<const std::uint8_t> bytes) {
  Site& site = sites_[peer];
  site.last_heard_us = clock_();
  auto m = decode(bytes);
  if (!m.ok()) {
    ++counters_.malformed;
    log_warn("net", "host: site " + std::to_string(peer) + ": dropped: " + m.error().message);
    return;
  }
  Message& msg = m.value();
  if (auto* hello = std::get_if<Hello>(&msg); hello && site.phase == Site::Phase::hello)
    return on_hello(peer, site, *hello);
  if (auto* ready = std::get_if<Ready>(&msg); ready && site.phase == Site::Phase::welcomed)
    return on_ready(peer, site, *ready);
  if (auto* ping = std::get_if<Ping>(&msg)) {
    site.rtt_ms = ping->rtt_ms;
    site.jitter_ms = ping->jitter_ms;
    return send(peer, Channel::unreliable, Pong{ping->site_time_us, game_time_us()});
  }
  if (site.phase == Site::Phase::playing && started_) {
    if (auto* input = std::get_if<Input>(&msg)) return on_input(peer, site, *input);
    if (auto* report = std::get_if<ChecksumReport>(&msg)) return on_report(peer, site, *report);
  }
  if (auto* voice = std::get_if<Voice>(&msg)) return on_voice(peer, site, *voice);
  ++counters_.unexpected;
}

void LockstepHost::on_hello(PeerId peer, Site& site, const Hello& m) {
  if (m.build != config_.fingerprint.build)
    return refuse(peer,
                  "version gate: engine build: host " + config_.fingerprint.build + ", here " + m.build);
  if (m.seats.empty()) return refuse(peer, "asked for no seat");
  std::vector<std::uint8_t> granted;
  for (const std::int8_t want : m.seats) {
    int seat = want;
    if (seat < 0) {
      for (std::size_t s = 0; s < seat_owner_.size(); ++s) {
        if (seat_owner_[s] < 0 && std::find(granted.begin(), granted.end(), s) == granted.end()) {
          seat = static_cast<int>(s);
          break;
        }
      }
      if (seat < 0) return refuse(peer, "every seat of this game is taken");
    } else if (seat >= config_.setup.players) {
      return refuse(peer, "seat " + std::to_string(seat) + " is not in this game (seats 0-" +
                              std::to_string(config_.setup.players - 1) + ")");
    } else if (std::find(granted.begin(), granted.end(), seat) != granted.end()) {
      return refuse(peer, "seat " + std::to_string(seat) + " is asked for twice");
    } else if (const std::int64_t owner = seat_owner_[static_cast<std::size_t>(seat)]; owner >= 0) {
      // A site that went silent (killed, unplugged) gives its seat to the one
      // asking for it: its transport would notice only after its own timeout.
      const auto& holder = sites_[static_cast<PeerId>(owner)];
      if (clock_() - holder.last_heard_us < kSeatTakeoverUs)
        return refuse(peer, "seat " + std::to_string(seat) + " is taken");
      log_info("net", "host: seat " + std::to_string(seat) + " was silent for over " +
                          std::to_string(kSeatTakeoverUs / 1'000'000) +
                          " s; it goes to the site asking for it");
      const PeerId silent = static_cast<PeerId>(owner);
      release(silent);
      transport_.disconnect(silent);
    }
    granted.push_back(static_cast<std::uint8_t>(seat));
  }
  for (auto s : granted) seat_owner_[s] = peer;
  site.seats = granted;
  site.name = m.name;
  site.phase = Site::Phase::welcomed;
  send(peer, Channel::control, Welcome{granted, config_.setup, config_.fingerprint});
  log_info("net", "host: " + (m.name.empty() ? "site " + std::to_string(peer) : m.name) + " takes seat(s) " +
                      seat_list(granted));
}

void LockstepHost::on_ready(PeerId peer, Site& site, const Ready& m) {
  const std::string diff = fingerprint_difference(config_.fingerprint, m.site);
  if (!diff.empty()) return refuse(peer, "version gate: " + diff);
  site.phase = Site::Phase::playing;
  if (started_) {
    send_snapshot(peer, Snapshot::Reason::join, -1);
    if (end_tick_ >= 0) send(peer, Channel::control, End{end_tick_});
    return;
  }
  for (const auto owner : seat_owner_)
    if (owner < 0) return;
  for (const auto& [p, s] : sites_)
    if (s.phase != Site::Phase::playing) return;  // a taken seat still loading
  start();
}

void LockstepHost::start() {
  started_ = true;
  start_us_ = clock_() - std::int64_t{world_.tick()} * kTickUs;
  log_info("net", "host: every seat is taken; the game starts");
  for (const auto& [peer, site] : sites_)
    if (site.phase == Site::Phase::playing) send_snapshot(peer, Snapshot::Reason::join, -1);
}

void LockstepHost::send_snapshot(PeerId peer, Snapshot::Reason reason, std::int32_t desync_tick) {
  Snapshot s;
  s.reason = reason;
  s.desync_tick = desync_tick;
  s.tick = world_.tick();
  if (auto st = world_.save(s.state); !st.ok()) {
    log_error("net", "host: cannot snapshot the world: " + st.error().message);
    return;
  }
  ++counters_.snapshots_sent;
  send(peer, Channel::snapshot, s);
}

void LockstepHost::on_voice(PeerId peer, Site& site, const Voice& m) {
  const bool plays_seat = std::find(site.seats.begin(), site.seats.end(), m.seat) != site.seats.end();
  if (!started_ || site.phase != Site::Phase::playing || !plays_seat) {
    ++counters_.voice_refused;
    return;
  }
  const std::int64_t now = clock_();
  const double per_second = kMaxVoiceFramesPerSecond * static_cast<double>(site.seats.size());
  if (site.voice_refill_us == 0) site.voice_allowance = per_second / 2.0;
  site.voice_allowance =
      std::min(per_second / 2.0,
               site.voice_allowance + per_second * static_cast<double>(now - site.voice_refill_us) / 1e6);
  site.voice_refill_us = now;
  if (site.voice_allowance < 1.0) {
    ++counters_.voice_refused;
    return;
  }
  site.voice_allowance -= 1.0;
  ++counters_.voice_relayed;
  scratch_.clear();
  encode(m, scratch_);
  for (const auto& [other, s] : sites_)
    if (other != peer && s.phase == Site::Phase::playing) transport_.send(other, Channel::voice, scratch_);
}

void LockstepHost::refuse(PeerId peer, const std::string& reason) {
  ++counters_.refused;
  log_warn("net", "host: refused site " + std::to_string(peer) + ": " + reason);
  send(peer, Channel::control, Refuse{reason});
  release(peer);
  transport_.disconnect(peer);
}

void LockstepHost::release(PeerId peer) {
  auto it = sites_.find(peer);
  if (it == sites_.end()) return;
  for (auto& owner : seat_owner_)
    if (owner == static_cast<std::int64_t>(peer)) owner = -1;
  if (!it->second.seats.empty() && it->second.phase != Site::Phase::hello)
    log_info("net", "host: seat(s) " + seat_list(it->second.seats) + " left; free to rejoin");
  sites_.erase(it);
}

void LockstepHost::on_input(PeerId peer, Site& site, const Input& m) {
  (void)peer;
  if (m.sequence != site.next_sequence) {
    ++counters_.out_of_order;  // reliable channel: only a forged or replayed message gets here
    return;
  }
  ++site.next_sequence;
  for (const auto& e : m.commands) {
    if (std::find(site.seats.begin(), site.seats.end(), e.seat) == site.seats.end()) {
      ++counters_.foreign_seat;
      continue;
    }
    // The next open tick at or after now + delay, after this seat's previous command.
    std::int32_t tick = std::max({now_tick_ + input_delay_, closed_tick_ + 1, last_assigned_[e.seat]});
    for (;; ++tick) {
      const auto at = scheduled_.find(tick);
      if (at == scheduled_.end()) break;
      const auto n = std::count_if(at->second.begin(), at->second.end(),
                                   [&](const TurnCommand& c) { return c.seat == e.seat; });
      if (static_cast<std::size_t>(n) < kMaxCommandsPerSeatPerTick) break;
    }
    last_assigned_[e.seat] = tick;
    scheduled_[tick].push_back(TurnCommand{tick, e.seat, e.bytes});
  }
}

void LockstepHost::on_report(PeerId peer, Site& site, const ChecksumReport& m) {
  if (m.final) site.reported_final = true;
  auto it = checksums_.find(m.tick);
  if (it == checksums_.end()) return;                               // too old, or not a report tick of ours
  if (site.resync_from >= 0 && m.tick <= site.resync_from) return;  // sent before it reloaded
  if (it->second == m.checksum) {
    if (site.resync_from >= 0) {
      ++counters_.resyncs_confirmed;
      counters_.last_recovery_ticks = m.tick - site.desync_tick;
      log_info("net", "host: seat(s) " + seat_list(site.seats) + " back in step at tick " +
                          std::to_string(m.tick) + ", " + std::to_string(m.tick - site.desync_tick) +
                          " ticks after the desync");
      site.resync_from = -1;
    }
    return;
  }
  ++counters_.desyncs;
  char line[160];
  std::snprintf(line, sizeof line, "host: desync: seat(s) %s at tick %d: host %016llx, site %016llx",
                seat_list(site.seats).c_str(), m.tick, static_cast<unsigned long long>(it->second),
                static_cast<unsigned long long>(m.checksum));
  log_warn("net", line);
  if (!config_.dump_dir.empty()) {
    if (auto st = states_.find(m.tick); st != states_.end()) {
      auto path = dump_state(config_.dump_dir, m.tick, "host", st->second);
      log_warn("net", path.ok() ? "host: its state is in " + path.value() : path.error().message);
    }
  }
  site.desync_tick = m.tick;
  site.resync_from = world_.tick();
  send_snapshot(peer, Snapshot::Reason::resync, m.tick);
}

void LockstepHost::adapt_input_delay() {
  // Enough for the typical site's commands to reach the host and its bundles to
  // reach the sites: half a round trip plus twice the jitter, in ticks, over
  // the median site (a far site plays behind on its own, it does not slow the room).
  std::vector<int> needs;
  for (const auto& [peer, site] : sites_) {
    if (site.phase != Site::Phase::playing) continue;
    const double ms = site.rtt_ms / 2.0 + 2.0 * site.jitter_ms;
    needs.push_back(static_cast<int>(std::ceil(ms * kTicksPerSecond / 1000.0)) + 1);
  }
  if (needs.empty()) return;
  std::sort(needs.begin(), needs.end());
  const int target =
      std::clamp(needs[(needs.size() - 1) / 2], config_.min_input_delay, config_.max_input_delay);
  // A steady delay beats a varying one: move one tick at a time, at most twice a second.
  if (target != input_delay_ && now_tick_ - delay_changed_tick_ >= kTicksPerSecond / 2) {
    input_delay_ += target > input_delay_ ? 1 : -1;
    delay_changed_tick_ = now_tick_;
  }
}

void LockstepHost::close_ticks() {
  const std::int32_t target = now_tick_ + input_delay_;
  if (target <= closed_tick_) return;
  const auto next = scheduled_.upper_bound(closed_tick_);
  const bool commands_due = next != scheduled_.end() && next->first <= target;
  // Batching idle ticks must not outrun the delay, or sites would wait for bundles.
  const bool idle_due = target - closed_tick_ >= std::min(config_.idle_bundle_ticks, input_delay_);
  const bool end_due =
      end_tick_ < 0 && world_.tick() < config_.setup.end_tick && target >= config_.setup.end_tick;
  if (!commands_due && !idle_due && !end_due) return;
  TurnBundle b;
  b.first_tick = closed_tick_ + 1;
  b.last_tick = std::min(target, b.first_tick + kMaxBundleTicks - 1);
  b.input_delay = static_cast<std::uint8_t>(input_delay_);
  for (auto it = scheduled_.upper_bound(closed_tick_); it != scheduled_.end() && it->first <= b.last_tick;
       ++it)
    for (const auto& c : it->second) {
      if (b.commands.size() == kMaxBundleEntries) break;
      b.commands.push_back(c);
    }
  // Commands beyond one bundle's capacity would be lost: close fewer ticks instead.
  if (b.commands.size() == kMaxBundleEntries) b.last_tick = b.commands.back().tick - 1;
  if (b.last_tick < b.first_tick) return;  // one tick over capacity: cannot happen (64 seats x 4 < 2048)
  while (!b.commands.empty() && b.commands.back().tick > b.last_tick) b.commands.pop_back();
  closed_tick_ = b.last_tick;
  broadcast(Channel::control, b);
}

void LockstepHost::run_world() {
  while (world_.tick() < closed_tick_ && (end_tick_ < 0 || world_.tick() < end_tick_) && !world_.finished() &&
         world_.tick() < config_.setup.end_tick) {
    const std::int32_t next = world_.tick() + 1;
    auto it = scheduled_.find(next);
    tick_commands_.clear();
    if (it != scheduled_.end()) tick_commands_ = it->second;
    std::stable_sort(tick_commands_.begin(), tick_commands_.end(),
                     [](const TurnCommand& a, const TurnCommand& b) { return a.seat < b.seat; });
    world_.advance(next, tick_commands_);
    if (it != scheduled_.end()) scheduled_.erase(it);
    if (next % kChecksumInterval == 0) {
      std::vector<std::uint8_t> state;
      if (world_.save(state).ok()) {
        checksums_[next] = world_.checksum();
        states_[next] = std::move(state);
        keep_last(checksums_, kChecksumsKept);
        keep_last(states_, kStatesKept);
      }
    }
  }
}

HostStats LockstepHost::stats() const {
  HostStats s = counters_;
  s.input_delay = input_delay_;
  s.now_tick = now_tick_;
  s.closed_tick = closed_tick_;
  for (const auto& [peer, site] : sites_) {
    ++s.sites;
    const LinkStats l = transport_.link(peer);
    s.bytes_sent += l.bytes_sent;
    s.bytes_received += l.bytes_received;
  }
  for (const auto owner : seat_owner_)
    if (owner >= 0) ++s.seats_taken;
  return s;
}

// ---------------------------------------------------------------- site

LockstepSite::LockstepSite(SiteConfig config, Transport& transport, OpenGame open_game, Clock clock)
    : config_(std::move(config)),
      transport_(transport),
      open_game_(std::move(open_game)),
      clock_(std::move(clock)) {
  RHP_ASSERT(!config_.seats.empty() && config_.seats.size() <= kMaxSeats, "LockstepSite: seats");
}

void LockstepSite::send(Channel channel, const Message& m) {
  scratch_.clear();
  encode(m, scratch_);
  transport_.send(0, channel, scratch_);
}

void LockstepSite::submit(std::uint8_t seat, std::span<const std::uint8_t> bytes) {
  RHP_ASSERT(bytes.size() <= kMaxCommandBytes, "LockstepSite::submit: command over kMaxCommandBytes");
  if (phase_ != Phase::playing) return;
  if (pending_input_.commands.size() == kMaxInputCommands) flush_input();
  pending_input_.commands.push_back({seat, CommandBytes::of(bytes)});
  auto& q = submitted_us_[seat];
  q.push_back(clock_());
  if (q.size() > kDelaySamples) q.pop_front();
}

bool LockstepSite::send_voice(std::uint8_t seat, std::span<const std::uint8_t> frame) {
  if (phase_ != Phase::playing || frame.empty() || frame.size() > kMaxVoiceBytes) return false;
  if (std::find(seats_.begin(), seats_.end(), seat) == seats_.end()) return false;
  // Encoded from the span into the site's scratch buffer, whose capacity stays: no allocation per frame.
  scratch_.clear();
  encode_voice(seat, frame, scratch_);
  transport_.send(0, Channel::voice, scratch_);
  ++counters_.voice_sent;
  return true;
}

bool LockstepSite::poll_voice(Voice& out) {
  if (voice_in_.empty()) return false;
  // Copied, not moved, so out.frame keeps its capacity from one frame to the next
  // (a move would hand over the queue's buffer and free out's every frame).
  const Voice& in = voice_in_.front();
  out.seat = in.seat;
  out.frame.assign(in.frame.begin(), in.frame.end());
  voice_in_.pop_front();
  return true;
}

double LockstepSite::expected_command_tick() const {
  if (!clock_known_) return (world_ != nullptr ? world_->tick() : 0) + input_delay_;
  const double host_us = static_cast<double>(clock_() + clock_offset_us_) + rtt_ms_ * 500.0;
  return host_us / static_cast<double>(kTickUs) + input_delay_;
}

void LockstepSite::flush_input() {
  if (pending_input_.commands.empty()) return;
  pending_input_.sequence = next_sequence_++;
  pending_input_.made_tick = world_ != nullptr ? world_->tick() : 0;
  send(Channel::control, pending_input_);
  pending_input_.commands.clear();
}

void LockstepSite::update() {
  transport_.service(0);
  TransportEvent ev;
  while (transport_.poll(ev)) {
    switch (ev.kind) {
      case TransportEvent::Kind::connected: {
        phase_ = Phase::joining;
        send(Channel::control, Hello{config_.build, config_.seats, config_.name});
        break;
      }
      case TransportEvent::Kind::disconnected:
        if (phase_ != Phase::refused && phase_ != Phase::finished) {
          if (reason_.empty())
            reason_ = phase_ == Phase::connecting
                          ? "no session with the host (wrong room code, or no host at that address)"
                          : "the connection to the host was lost";
          phase_ = Phase::lost;
        }
        break;
      case TransportEvent::Kind::message:
        on_message(ev.bytes);
        break;
    }
  }
  const std::int64_t now = clock_();
  if ((phase_ == Phase::waiting || phase_ == Phase::playing) && now - last_ping_us_ >= kPingIntervalUs) {
    last_ping_us_ = now;
    send(Channel::unreliable, Ping{now, static_cast<std::uint16_t>(std::min(rtt_ms_, 65535.0)),
                                   static_cast<std::uint16_t>(std::min(jitter_ms_, 65535.0))});
  }
  if (phase_ == Phase::playing) run_ticks();
  flush_input();
}

void LockstepSite::on_message(std::span<const std::uint8_t> bytes) {
  auto decoded = decode(bytes);
  if (!decoded.ok()) {
    ++counters_.malformed;
    log_warn("net", "site: dropped a message from the host: " + decoded.error().message);
    return;
  }
  Message& m = decoded.value();
  if (phase_ == Phase::finished) return;  // the host's last bundles and pongs: nothing left to run
  if (auto* w = std::get_if<Welcome>(&m); w && phase_ == Phase::joining) {
    auto opened = open_game_(*w);
    if (!opened.ok()) {
      phase_ = Phase::refused;
      reason_ = "cannot open the host's game: " + opened.error().message;
      transport_.disconnect(0);
      return;
    }
    world_ = opened.value().world;
    seats_ = w->seats;
    phase_ = Phase::waiting;
    send(Channel::control, Ready{opened.value().fingerprint});
    return;
  }
  if (auto* r = std::get_if<Refuse>(&m)) {
    phase_ = Phase::refused;
    reason_ = "the host refused: " + r->reason;
    return;
  }
  if (auto* p = std::get_if<Pong>(&m)) return on_pong(*p);
  if (auto* v = std::get_if<Voice>(&m); v && phase_ == Phase::playing) {
    ++counters_.voice_received;
    if (voice_in_.size() == kMaxQueuedVoice) {
      voice_in_.pop_front();
      ++counters_.voice_dropped;
    }
    voice_in_.push_back(std::move(*v));
    return;
  }
  if (phase_ == Phase::waiting || phase_ == Phase::playing) {
    if (auto* s = std::get_if<Snapshot>(&m)) return on_snapshot(*s);
    if (auto* b = std::get_if<TurnBundle>(&m)) return on_bundle(*b);
    if (auto* e = std::get_if<End>(&m)) {
      end_tick_ = e->last_tick;
      return;
    }
  }
  ++counters_.unexpected;
}

void LockstepSite::on_snapshot(const Snapshot& m) {
  if (m.reason == Snapshot::Reason::resync) {
    ++counters_.resyncs;
    log_warn("net", "site: the host says this site diverged at tick " + std::to_string(m.desync_tick) +
                        "; reloading its state of tick " + std::to_string(m.tick));
    if (!config_.dump_dir.empty()) {
      if (auto it = states_.find(m.desync_tick); it != states_.end()) {
        std::string who = "seat" + seat_list(seats_);
        std::replace(who.begin(), who.end(), ',', '-');
        auto path = dump_state(config_.dump_dir, m.desync_tick, who, it->second);
        log_warn("net", path.ok() ? "site: its state is in " + path.value() : path.error().message);
      }
    }
  }
  if (auto st = world_->load(m.state); !st.ok()) {
    phase_ = Phase::lost;
    reason_ = "the host's snapshot does not load: " + st.error().message;
    transport_.disconnect(0);
    return;
  }
  commands_.erase(commands_.begin(), commands_.upper_bound(m.tick));
  confirmed_ = std::max(confirmed_, m.tick);
  have_snapshot_ = true;
  phase_ = Phase::playing;
}

void LockstepSite::on_bundle(const TurnBundle& m) {
  if (confirmed_ >= 0 && m.first_tick != confirmed_ + 1 && m.last_tick > confirmed_) {
    ++counters_.unexpected;  // a gap on a reliable channel: keep what is new
  }
  input_delay_ = m.input_delay;
  const std::int32_t ran = have_snapshot_ ? world_->tick() : -1;
  for (const auto& c : m.commands)
    if (c.tick > ran) commands_[c.tick].push_back(c);
  confirmed_ = std::max(confirmed_, m.last_tick);
  if (commands_.size() > kMaxBufferedTicks) {
    phase_ = Phase::lost;
    reason_ = "over " + std::to_string(kMaxBufferedTicks) + " ticks buffered: this site cannot keep up";
    transport_.disconnect(0);
  }
}

void LockstepSite::on_pong(const Pong& m) {
  const std::int64_t now = clock_();
  const std::int64_t rtt = now - m.site_time_us;
  if (rtt < 0 || m.host_time_us < 0) return;
  const double rtt_ms = static_cast<double>(rtt) / 1000.0;
  // Smoothed as TCP does (RFC 6298): mean and mean deviation.
  if (rtt_ms_ == 0.0 && jitter_ms_ == 0.0) {
    rtt_ms_ = rtt_ms;
    jitter_ms_ = rtt_ms / 2.0;
  } else {
    jitter_ms_ = 0.75 * jitter_ms_ + 0.25 * std::abs(rtt_ms - rtt_ms_);
    rtt_ms_ = 0.875 * rtt_ms_ + 0.125 * rtt_ms;
  }
  // The host's clock read at the middle of the round trip; trust the fastest recent sample.
  clock_samples_.emplace_back(static_cast<int>(rtt), m.host_time_us + rtt / 2 - now);
  if (clock_samples_.size() > kClockSamples) clock_samples_.pop_front();
  const auto best = std::min_element(clock_samples_.begin(), clock_samples_.end());
  clock_offset_us_ = best->second;
  clock_known_ = true;
}

void LockstepSite::run_ticks() {
  const std::int64_t now = clock_();
  // Where the host's clock is; before the first pong, run what is confirmed.
  const std::int32_t host_tick =
      clock_known_ ? static_cast<std::int32_t>((now + clock_offset_us_) / kTickUs) : confirmed_;
  // The play-out lag rides out late bundles: when bundles were recently short
  // of the host's clock, play that far behind it; shrink slowly when they are early.
  margins_.push_back(confirmed_ - host_tick);
  if (margins_.size() > kMarginWindow) margins_.pop_front();
  const int worst = *std::min_element(margins_.begin(), margins_.end());
  const int want = std::max(0, -worst);
  if (want != playout_lag_ && now - lag_changed_us_ >= kLagStepUs) {
    playout_lag_ += want > playout_lag_ ? 1 : -1;
    lag_changed_us_ = now;
  }
  std::int32_t limit = std::min(confirmed_, host_tick - playout_lag_);
  if (end_tick_ >= 0) limit = std::min(limit, end_tick_);
  int budget = config_.max_ticks_per_update;
  while (world_->tick() < limit && budget-- > 0) {
    const std::int32_t next = world_->tick() + 1;
    tick_commands_.clear();
    if (auto it = commands_.find(next); it != commands_.end()) {
      tick_commands_ = std::move(it->second);
      commands_.erase(it);
    }
    std::stable_sort(tick_commands_.begin(), tick_commands_.end(),
                     [](const TurnCommand& a, const TurnCommand& b) { return a.seat < b.seat; });
    for (const auto& c : tick_commands_) {
      auto q = submitted_us_.find(c.seat);
      if (q == submitted_us_.end() || q->second.empty()) continue;
      delays_ms_.push_back(static_cast<double>(now - q->second.front()) / 1000.0);
      q->second.pop_front();
      if (delays_ms_.size() > kDelaySamples) delays_ms_.pop_front();
    }
    world_->advance(next, tick_commands_);
    const bool last = next == end_tick_ || world_->finished();
    if (next % kChecksumInterval == 0 || last) {
      std::vector<std::uint8_t> state;
      if (world_->save(state).ok()) {
        send(Channel::control, ChecksumReport{next, world_->checksum(), last});
        states_[next] = std::move(state);
        keep_last(states_, kStatesKept);
      }
    }
    if (last) {
      phase_ = Phase::finished;
      break;
    }
  }
}

SiteStats LockstepSite::stats() const {
  SiteStats s = counters_;
  s.rtt_ms = static_cast<int>(std::lround(rtt_ms_));
  s.jitter_ms = static_cast<int>(std::lround(jitter_ms_));
  s.input_delay = input_delay_;
  s.playout_lag = playout_lag_;
  s.executed = world_ != nullptr ? world_->tick() : 0;
  s.confirmed = confirmed_;
  if (clock_known_) s.ticks_behind = static_cast<int>((clock_() + clock_offset_us_) / kTickUs) - s.executed;
  const LinkStats l = transport_.link(0);
  s.bytes_sent = l.bytes_sent;
  s.bytes_received = l.bytes_received;
  if (!delays_ms_.empty()) {
    std::vector<double> d(delays_ms_.begin(), delays_ms_.end());
    std::sort(d.begin(), d.end());
    s.command_delay_ms.samples = d.size();
    s.command_delay_ms.median = d[d.size() / 2];
    s.command_delay_ms.p95 = d[std::min(d.size() - 1, d.size() * 95 / 100)];
  }
  return s;
}

const char* phase_name(LockstepSite::Phase phase) {
  switch (phase) {
    case LockstepSite::Phase::connecting:
      return "connecting";
    case LockstepSite::Phase::joining:
      return "joining";
    case LockstepSite::Phase::waiting:
      return "waiting for the other seats";
    case LockstepSite::Phase::playing:
      return "playing";
    case LockstepSite::Phase::finished:
      return "finished";
    case LockstepSite::Phase::refused:
      return "refused";
    case LockstepSite::Phase::lost:
      return "lost";
  }
  return "?";
}

}  // namespace rhp::net
