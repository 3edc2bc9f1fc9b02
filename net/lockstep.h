// rhp::net — host-scheduled deterministic lockstep. The host is the turn
// authority: it stamps each site's commands with the next open tick at or
// after `now + input delay`, closes ticks as its clock passes and broadcasts
// them as turn bundles; every site runs the same commands on the same ticks.
// Nobody waits for the slowest: a lagging site delays only itself and catches
// up. Sites report checksums; a site that diverged gets the host's snapshot,
// and so does a site that joins late or comes back. The world (the sim) is
// behind the World interface: net never knows what a command means.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "net/transport.h"
#include "net/wire.h"
#include "rhp/core/expected.h"

namespace rhp::net {

// Sites report the checksum of every tick that is a multiple of this.
inline constexpr std::int32_t kChecksumInterval = 30;
inline constexpr int kTicksPerSecond = 30;
inline constexpr std::int64_t kTickUs = 1'000'000 / kTicksPerSecond;

// What the lockstep runs; the app implements it over game::sim.
class World {
 public:
  virtual ~World() = default;
  virtual std::int32_t tick() const = 0;
  // Runs `tick` (== tick() + 1) with its commands, ordered by seat and arrival.
  virtual void advance(std::int32_t tick, std::span<const TurnCommand> commands) = 0;
  virtual Status save(std::vector<std::uint8_t>& out) const = 0;
  virtual Status load(std::span<const std::uint8_t> state) = 0;
  virtual std::uint64_t checksum() const = 0;
  virtual bool finished() const = 0;
};

// Median and 95th percentile of a bounded window of samples.
struct Percentiles {
  double median = 0.0;
  double p95 = 0.0;
  std::size_t samples = 0;
};

struct HostConfig {
  GameSetup setup;
  Fingerprint fingerprint;
  int min_input_delay = 1;  // ticks
  int max_input_delay = 20;
  int idle_bundle_ticks = 3;              // with nothing to send, one bundle per this many ticks
  std::string dump_dir;                   // desync state dumps go here ("": not written)
  std::int64_t end_grace_us = 5'000'000;  // after the end, how long a silent site's last report is waited for
  // After the end, how long a site still heard from (its last bundles may be
  // seconds late on a lossy link) is waited for.
  std::int64_t end_wait_max_us = 30'000'000;
};

struct HostStats {
  int sites = 0;
  int seats_taken = 0;
  int input_delay = 0;
  std::int32_t now_tick = 0;
  std::int32_t closed_tick = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t malformed = 0;     // messages that did not decode
  std::uint64_t foreign_seat = 0;  // commands for a seat the sender does not play
  std::uint64_t out_of_order = 0;  // replayed or skipped input sequence numbers
  std::uint64_t unexpected = 0;    // well-formed but not valid at that point
  std::uint64_t refused = 0;       // joins refused (seats, version gate)
  std::uint64_t desyncs = 0;
  std::uint64_t resyncs_confirmed = 0;
  std::int32_t last_recovery_ticks = -1;  // desync tick → first matching report after the reload
  std::uint64_t snapshots_sent = 0;
  std::uint64_t voice_relayed = 0;  // voice frames taken in and forwarded to the other sites
  std::uint64_t voice_refused = 0;  // for a seat the sender does not play, before the game, or over the rate
};

// A seat speaks one voice frame per 20 ms; the host forwards at most this many
// per second per seat (with a burst of half a second), so a site cannot turn
// the host into an amplifier.
inline constexpr double kMaxVoiceFramesPerSecond = 60.0;
// Voice frames a site holds for the app before it drops the oldest.
inline constexpr std::size_t kMaxQueuedVoice = 512;

class LockstepHost {
 public:
  // `transport`, `world` and `clock` must outlive the host. The game's clock
  // starts at the world's tick (0 for a new game, later for a resumed one).
  LockstepHost(HostConfig config, Transport& transport, World& world, Clock clock);

  // One step of the host loop: take in messages, answer joins, schedule
  // commands, advance the host's world over the closed ticks, broadcast.
  void update();

  bool started() const { return started_; }
  // The game ended and every site confirmed its last tick (or the grace ran out).
  bool done() const { return done_; }
  std::int32_t end_tick() const { return end_tick_; }
  HostStats stats() const;

 private:
  struct Site {
    enum class Phase : std::uint8_t { hello, welcomed, playing };
    Phase phase = Phase::hello;
    std::vector<std::uint8_t> seats;
    std::string name;
    std::uint32_t next_sequence = 1;
    int rtt_ms = 0;
    int jitter_ms = 0;
    bool reported_final = false;
    std::int32_t resync_from = -1;  // waiting for a matching report after this tick
    std::int32_t desync_tick = -1;
    std::int64_t last_heard_us = 0;
    double voice_allowance = 0.0;  // frames it may still send (refilled at kMaxVoiceFramesPerSecond per seat)
    std::int64_t voice_refill_us = 0;
  };

  void on_message(PeerId peer, std::span<const std::uint8_t> bytes);
  void on_hello(PeerId peer, Site& site, const Hello& m);
  void on_ready(PeerId peer, Site& site, const Ready& m);
  void on_input(PeerId peer, Site& site, const Input& m);
  void on_report(PeerId peer, Site& site, const ChecksumReport& m);
  void on_voice(PeerId peer, Site& site, const Voice& m);
  void refuse(PeerId peer, const std::string& reason);
  void release(PeerId peer);
  void start();
  void send_snapshot(PeerId peer, Snapshot::Reason reason, std::int32_t desync_tick);
  void close_ticks();
  void run_world();
  void adapt_input_delay();
  void send(PeerId peer, Channel channel, const Message& m);
  void broadcast(Channel channel, const Message& m);
  std::int64_t game_time_us() const;

  HostConfig config_;
  Transport& transport_;
  World& world_;
  Clock clock_;

  std::map<PeerId, Site> sites_;
  std::vector<std::int64_t> seat_owner_;  // PeerId, or -1
  bool started_ = false;
  bool done_ = false;
  std::int64_t start_us_ = 0;
  std::int32_t now_tick_ = 0;
  std::int32_t closed_tick_ = 0;
  std::int32_t end_tick_ = -1;
  std::int64_t end_us_ = 0;
  int input_delay_ = 1;
  std::int32_t delay_changed_tick_ = 0;
  // Commands not yet run by the host's world, by tick (open ticks are > closed_tick_).
  std::map<std::int32_t, std::vector<TurnCommand>> scheduled_;
  std::vector<std::int32_t> last_assigned_;  // per seat: keeps each seat's order
  // Checksums (and states, for dumps) of recent report ticks.
  std::map<std::int32_t, std::uint64_t> checksums_;
  std::map<std::int32_t, std::vector<std::uint8_t>> states_;
  HostStats counters_;
  std::vector<std::uint8_t> scratch_;
  std::vector<TurnCommand>
      tick_commands_;  // one tick's commands in seat order; kept so a tick does not allocate
};

struct SiteConfig {
  std::string build;
  std::vector<std::int8_t> seats;  // seats asked for (-1: any)
  std::string name;
  std::string dump_dir;                // desync state dumps ("": not written)
  int max_ticks_per_update = 1 << 20;  // catch-up pacing (a window keeps frames smooth)
};

// What the site learned from the host's Welcome: the app opens the game it
// names and hands back the world to run and what it hashes to.
struct OpenedGame {
  World* world = nullptr;
  Fingerprint fingerprint;
};
using OpenGame = std::function<Expected<OpenedGame>(const Welcome&)>;

struct SiteStats {
  int rtt_ms = 0;
  int jitter_ms = 0;
  int input_delay = 0;
  int playout_lag = 0;   // ticks played behind the host's clock to ride out late bundles
  int ticks_behind = 0;  // the host's clock minus the tick this site ran
  std::int32_t executed = 0;
  std::int32_t confirmed = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t malformed = 0;
  std::uint64_t unexpected = 0;
  std::uint64_t resyncs = 0;
  Percentiles command_delay_ms;  // own command: submitted → executed here
  std::uint64_t voice_sent = 0;
  std::uint64_t voice_received = 0;
  std::uint64_t voice_dropped = 0;  // over kMaxQueuedVoice before the app took them
};

class LockstepSite {
 public:
  enum class Phase : std::uint8_t { connecting, joining, waiting, playing, finished, refused, lost };

  LockstepSite(SiteConfig config, Transport& transport, OpenGame open_game, Clock clock);

  // One step: take in messages, run every tick that is confirmed and due, send input.
  void update();
  // Queues a command of one of this site's seats for the next input message.
  void submit(std::uint8_t seat, std::span<const std::uint8_t> bytes);
  // Sends one voice frame of one of this site's seats on the voice channel,
  // now. False (nothing sent) before the game plays, for a seat this site does
  // not play, or for a frame empty or over kMaxVoiceBytes.
  bool send_voice(std::uint8_t seat, std::span<const std::uint8_t> frame);
  // The next voice frame the host forwarded from another site, if any.
  bool poll_voice(Voice& out);
  // The tick a command submitted now is expected to run on: the host's clock
  // half a round trip from now, plus the input delay (fractional). Voice is
  // tagged with it, so each site can play a word with the gesture made as it
  // was spoken. Before the clock is known: the tick run here plus the delay.
  double expected_command_tick() const;

  Phase phase() const { return phase_; }
  // Why the site is refused or lost, or what failed when opening the game.
  const std::string& reason() const { return reason_; }
  const std::vector<std::uint8_t>& seats() const { return seats_; }
  std::int32_t end_tick() const { return end_tick_; }
  SiteStats stats() const;

 private:
  void on_message(std::span<const std::uint8_t> bytes);
  void on_snapshot(const Snapshot& m);
  void on_bundle(const TurnBundle& m);
  void on_pong(const Pong& m);
  void run_ticks();
  void send(Channel channel, const Message& m);
  void flush_input();

  SiteConfig config_;
  Transport& transport_;
  OpenGame open_game_;
  Clock clock_;
  World* world_ = nullptr;

  Phase phase_ = Phase::connecting;
  std::string reason_;
  std::vector<std::uint8_t> seats_;
  bool have_snapshot_ = false;
  std::int32_t confirmed_ = -1;
  std::int32_t end_tick_ = -1;
  int input_delay_ = 0;
  std::map<std::int32_t, std::vector<TurnCommand>> commands_;  // by tick, for ticks not yet run
  std::vector<TurnCommand> tick_commands_;

  // Clock: the host's game time is site time + offset (from the fastest recent ping).
  std::int64_t last_ping_us_ = -1'000'000'000;
  std::deque<std::pair<int, std::int64_t>> clock_samples_;  // (rtt us, offset us)
  std::int64_t clock_offset_us_ = 0;
  bool clock_known_ = false;
  double rtt_ms_ = 0.0;
  double jitter_ms_ = 0.0;
  std::deque<int> margins_;  // confirmed - host clock, per update, recent window
  int playout_lag_ = 0;
  std::int64_t lag_changed_us_ = 0;

  Input pending_input_;
  std::uint32_t next_sequence_ = 1;
  std::map<std::uint8_t, std::deque<std::int64_t>> submitted_us_;  // per seat, in order
  std::deque<double> delays_ms_;
  std::map<std::int32_t, std::vector<std::uint8_t>> states_;  // recent report ticks, for dumps
  std::deque<Voice> voice_in_;
  SiteStats counters_;
  std::vector<std::uint8_t> scratch_;
};

const char* phase_name(LockstepSite::Phase phase);

// Writes `state` to `<dir>/desync-tick<tick>-<who>.state`; the path, or an error.
Expected<std::string> dump_state(const std::string& dir, std::int32_t tick, const std::string& who,
                                 std::span<const std::uint8_t> state);

}  // namespace rhp::net
