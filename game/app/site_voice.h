// game::app — a site's voice: its people's (or bots') speech captured, sent
// through the lockstep's voice channel tagged with the tick its gestures will
// run on, and spotted for the game's words (say symbols); the other sites'
// voices received, played aligned with their avatars, mixed to the speakers,
// and turned into mouth openness. Everything here is presentation: nothing
// goes into the sim except the say symbols this site's own speech makes, and
// those travel as ordinary commands.
#pragma once

#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "game/app/audio_device.h"
#include "game/app/commands.h"
#include "net/lockstep.h"
#include "net/replay_log.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"
#include "rhp/voice/av_sync.h"
#include "rhp/voice/jitter_buffer.h"
#include "rhp/voice/keyword_spotter.h"
#include "rhp/voice/mouth.h"
#include "rhp/voice/voice_sender.h"

namespace rhp::app {

class SiteVoice {
 public:
  // `words`: the scenario's tokens; `names`: the participants' names (for lesson
  // lines). `local_seats`: this site's seats; `person_seat` (or -1) speaks into
  // the input, bots speak from bot_voice. Device trouble is not an error: it is
  // said once on `log` and voice goes on without it.
  static Expected<std::unique_ptr<SiteVoice>> create(const VoiceOptions& options, net::LockstepSite& site,
                                                     std::vector<std::string> words,
                                                     std::vector<std::string> names,
                                                     std::vector<int> local_seats, int person_seat,
                                                     std::FILE* log);
  ~SiteVoice();

  // Runs every 20 ms frame that is due by now. Call as often as the loop runs.
  void update();
  // The fractional tick the avatars are shown at now (headless: the tick run
  // here). The site's loop provides it.
  std::function<double()> presented_tick;
  // A say symbol spotted in this site's own speech, for `seat`: send it.
  std::function<void(int seat, const symbol::Symbol&)> on_spoken;
  // Every voice frame sent or heard, for the replay.
  std::function<void(int seat, std::span<const std::uint8_t> frame)> record;

  // A bot at this site says word `token`: true when it is spoken (the bot then
  // sends no say command: the word is spotted like a person's), false when
  // bots do not speak here or the word has no recording.
  bool speak(int seat, std::uint16_t token);
  // The sim ran a say command (every site): what `listen` compares with.
  void said(int seat, std::uint16_t token, std::int32_t tick);
  void set_talk_key(bool held);
  void set_muted(int seat, bool muted);
  // 0..1 for each participant's mouth (remote voices as played, local as spoken).
  float mouth(int seat) const;
  // How far the avatars should be shown behind the sim so voice keeps up (ms).
  double motion_delay_ms() const { return motion_delay_.delay_ms(); }

  // Lines for stderr at the end: bitrate, offsets, concealment, words.
  std::string summary(double seconds) const;
  // Writes the output WAV, if one was asked for.
  Status finish();

 private:
  struct Speaker;   // a local seat
  struct Listener;  // a remote seat
  SiteVoice() = default;
  void capture_frame(std::int64_t now_us);
  void playback_frame(std::int64_t now_us);
  void receive();
  Listener* listener(int seat);

  VoiceOptions options_;
  net::LockstepSite* site_ = nullptr;
  std::vector<std::string> words_;
  std::vector<std::string> names_;
  std::FILE* log_ = nullptr;
  std::unique_ptr<AudioDevice> device_;
  bool mic_ = false;  // the person speaks into device_ (it was wanted and opened with input)
  std::vector<voice::Sample> input_wav_;
  std::size_t input_at_ = 0;
  std::vector<voice::Sample> output_wav_;
  std::map<std::uint16_t, std::vector<voice::Sample>> bot_clips_;  // by token
  std::vector<std::unique_ptr<Speaker>> speakers_;
  std::map<int, std::unique_ptr<Listener>> listeners_;
  std::vector<bool> muted_;            // not played here: by --mute, or by the mute key (set_muted)
  std::vector<bool> muted_by_option_;  // by --mute alone, which the mute key does not undo
  voice::MotionDelay motion_delay_;
  std::int64_t start_us_ = 0;
  std::int64_t next_frame_us_ = 0;
  std::uint64_t frames_skipped_ = 0;
  std::uint64_t frames_muted_ = 0;
  std::uint64_t frames_refused_ = 0;
  std::string refused_example_;
  struct Said {
    int seat;
    std::uint16_t token;
    double at_tick;
    bool matched;
  };
  std::vector<Said> said_;
  net::Voice incoming_;
  voice::VoicePacket packet_;
  voice::SenderOutput sent_;
  std::vector<voice::Sample> frame_, mix_;
  std::vector<voice::SpottedWord> spotted_;
  // Monotonic times (steady clock, shared by every process on a machine) of
  // talkspurts: when their first frame was captured here, and when a remote
  // one first reached the speakers — for the mouth-to-ear figure.
  static constexpr std::size_t kMaxOnsets = 1024;
  std::map<int, std::vector<std::int64_t>> onsets_sent_;
  std::map<int, std::vector<std::int64_t>> onsets_heard_;
};

// The voices of a replay, each frame decoded and placed at the tick it was
// spoken on (so words land with the gestures the transcript shows), mixed
// into one 16 kHz WAV. Frames that do not decode are skipped and counted in
// the error only when none does. The track starts at tick 0.
Expected<std::vector<voice::Sample>> render_replay_voice(const net::Replay& replay);
Status write_replay_voice(const net::Replay& replay, const std::string& path);

}  // namespace rhp::app
