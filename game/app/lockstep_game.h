// game::app — the sim inside the lockstep: SimWorld is a site's (or the
// host's) sim as net::World, and SiteGame is one site's side of a game — it
// opens the game the host names, its bots send their commands through the
// lockstep, and it prints the transcript. `rhp play` runs a host and one site
// in this process over the loopback; `rhp server`, `host` and `join` run the
// same pieces over ENet.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "game/app/play_session.h"
#include "net/lockstep.h"
#include "net/replay_log.h"

namespace rhp::app {

// The host's setup of a game from the options it was started with.
net::GameSetup game_setup(const PlayOptions& o);
// A site's options for the host's game: the host decides the game, the site its bots.
PlayOptions site_options(const net::GameSetup& setup, const PlayOptions& site);

// Encodes one symbol as command bytes, and back (errors name the seat and tick).
net::CommandBytes encode_command(const symbol::Symbol& s);

class SimWorld final : public net::World {
 public:
  explicit SimWorld(std::unique_ptr<PlaySession> session) : session_(std::move(session)) {}

  PlaySession& session() { return *session_; }
  const PlaySession& session() const { return *session_; }

  // Where each tick's transcript lines go (nullptr: nowhere). A tick is
  // printed once, even when a reload runs it again.
  void set_transcript(std::FILE* out, bool checksum_lines = false) {
    transcript_ = out;
    checksum_lines_ = checksum_lines;
  }
  // Every tick run and every state loaded go into this replay (nullptr: none).
  void set_replay(std::unique_ptr<net::ReplayWriter> replay) {
    replay_ = std::move(replay);
    record_voice_ = true;
  }
  // Closes the replay with the last tick and checksum.
  void end_replay();
  // A voice frame this site sent or heard goes into the replay too.
  void record_voice(int seat, std::span<const std::uint8_t> frame);
  // Called after every tick: the site's bots, then the window's presentation.
  std::function<void(std::int32_t tick)> after_tick;
  std::function<void(std::int32_t tick)> present;
  // Test hook: at `tick` this world alone runs one extra, unprinted command, so
  // it diverges from the others (the desync tests).
  void inject_desync_at(std::int32_t tick, int seat) {
    desync_tick_ = tick;
    desync_seat_ = seat;
  }

  std::int32_t tick() const override { return session_->sim().tick(); }
  void advance(std::int32_t tick, std::span<const net::TurnCommand> commands) override;
  Status save(std::vector<std::uint8_t>& out) const override { return session_->sim().save(out); }
  Status load(std::span<const std::uint8_t> state) override;
  std::uint64_t checksum() const override { return session_->sim().checksum(); }
  bool finished() const override { return session_->sim().finished(); }

 private:
  void record_problem(const Status& st);

  std::unique_ptr<PlaySession> session_;
  std::unique_ptr<net::ReplayWriter> replay_;
  bool record_voice_ = true;  // false once the replay refused a voice frame
  std::FILE* transcript_ = nullptr;
  bool checksum_lines_ = false;  // the sim checksum every second, in the transcript
  std::int32_t printed_ = 0;
  std::int32_t desync_tick_ = -1;
  int desync_seat_ = 0;
  std::vector<game::sim::Command> commands_;
  std::vector<game::sim::Command> bot_commands_;
};

// One site of a game: the options of its bots, the transcript, the world it
// opens when the host welcomes it.
class SiteGame {
 public:
  struct Config {
    PlayOptions options;             // bot behaviour (the game itself comes from the host)
    bool bots_play_my_seats = true;  // false: the site's person plays its first seat (a window)
    int person_seat = -1;            // with bots: except this seat, which a person plays
    std::FILE* transcript = stdout;
    std::string header;  // printed before the transcript ("rhp join: ...")
    std::int32_t inject_desync_at = -1;
  };
  SiteGame(Config config, SiteModels models) : config_(std::move(config)), models_(std::move(models)) {}

  // What the site hands the lockstep: it loads the game the Welcome names.
  net::OpenGame opener();
  // The lockstep site the bots send through (set once it exists).
  void attach(net::LockstepSite& site) { site_ = &site; }
  // Sends one of this site's symbols (the person's) for `seat`.
  void submit(int seat, const symbol::Symbol& s);
  // A bot's say: true when the site's voice speaks the word instead (the word
  // then comes back as a say symbol from the site's own keyword spotting).
  std::function<bool(int seat, const symbol::Symbol& say)> bot_says;
  // After every tick this site runs, with the commands it ran.
  std::function<void(std::int32_t tick, const std::vector<game::sim::Command>& ran)> ran;

  SimWorld* world() { return world_.get(); }
  // "result: …" and "ticks: N, checksum: X", as `rhp play` ends.
  void print_result(std::FILE* out) const;

 private:
  Config config_;
  SiteModels models_;
  std::unique_ptr<SimWorld> world_;
  net::LockstepSite* site_ = nullptr;
  std::vector<game::sim::Command> scratch_;
};

// The host's own world for a game: the sim without bots or transcript.
Expected<std::unique_ptr<SimWorld>> host_world(const PlayOptions& o, const SiteModels& models);

// `rhp replay`: plays a replay file's game again, printing its transcript.
int replay_headless(const net::Replay& replay, const SiteModels& models, bool checksums);
// The options of the game a replay recorded.
PlayOptions replay_options(const net::Replay& replay);

// What a window shows and plays: a game whose ticks run inside update() —
// a local game, a site of a game across sites, or a replay.
class WindowGame {
 public:
  virtual ~WindowGame() = default;
  virtual void update() = 0;
  // The sim being played; nullptr until the game is open.
  virtual SimWorld* world() = 0;
  // The seat the person plays (-1: watching) and the seat whose view is drawn.
  virtual int local_seat() const = 0;
  virtual int view_seat() const { return local_seat(); }
  virtual void submit(const symbol::Symbol& s) { (void)s; }
  // No more ticks will run; failure() says why when it ended early.
  virtual bool over() const = 0;
  virtual std::string failure() const { return ""; }
  // A line of network statistics for the HUD ("" for a local game).
  virtual std::string network() const { return ""; }
  // Voice, in a game across sites: the push-to-talk key, muting everyone but
  // oneself (a teacher quieting the class), each participant's mouth (0..1),
  // and how many ticks the avatars are held back so voice keeps up with them.
  virtual void set_talk_key(bool held) { (void)held; }
  virtual void toggle_mute_others() {}
  virtual float mouth(int seat) const {
    (void)seat;
    return 0.0f;
  }
  virtual double motion_delay_ticks() const { return 0.0; }
};

struct WindowSettings {
  std::string command = "rhp play";  // starts every message
  std::string show_as;
  std::string screenshot;
  std::vector<std::string> inputs;     // the person's body input chain (body_input.h)
  std::string situation = "standing";  // the transfer rules' situation it sends under
};
// Plays `game` in a window until it is over (then five more seconds) or the
// window closes. 2 when no window can be opened (the caller goes headless).
int run_window(WindowGame& game, const WindowSettings& settings, const SiteModels& models);

// One line of network statistics (stderr, --stats, the HUD).
std::string stats_line(const net::SiteStats& s, double seconds);
std::string stats_line(const net::HostStats& s, double seconds);

}  // namespace rhp::app
