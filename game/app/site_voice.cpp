#include "game/app/site_voice.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <tuple>

#include "rhp/core/log.h"
#include "rhp/voice/wav_file.h"

namespace rhp::app {

namespace {

constexpr std::int64_t kFrameUs = voice::kFrameMs * 1000;
// A loop stalled longer than this skips the audio it missed instead of catching up.
constexpr std::int64_t kMaxCatchUpUs = 200'000;
constexpr double kTickMs = 1000.0 / net::kTicksPerSecond;
constexpr double kMatchTicks = 3.0 * net::kTicksPerSecond;  // a heard word matches a say this close
constexpr std::size_t kMaxSaidKept = 4096;
// A recogniser is fed this much silence before any voice, as `rhp symbolize`
// does: its noise floor and normalisation settle first (measured: a game's
// first "A", 0.25 s after its spotter started, was heard as "B" without it).
constexpr double kSpotterLeadInSeconds = 0.5;
constexpr std::size_t kMaxOutputSamples =
    static_cast<std::size_t>(voice::kMaxWavSeconds) * voice::kSampleRate;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

// Runs `spotter` over `frame`; false when it failed. A failing spotter fails
// every frame after, so only its first error is said (on the log, `whose`
// naming the stream); the rest are counted for the summary.
bool spot(voice::KeywordSpotter& spotter, std::span<const voice::Sample> frame,
          std::vector<voice::SpottedWord>& out, std::uint64_t& errors, const char* whose, int seat) {
  const Status st = spotter.process(frame, out);
  if (st.ok()) return true;
  if (errors++ == 0)
    log_warn("voice", std::string("spotting seat ") + std::to_string(seat) + "'s " + whose +
                          " failed (its words are not spotted while it does): " + st.error().message);
  return false;
}

}  // namespace

struct SiteVoice::Speaker {
  Speaker(int s, bool p, voice::VoiceSender v) : seat(s), person(p), sender(std::move(v)) {}
  int seat = 0;
  bool person = false;
  voice::VoiceSender sender;
  std::optional<voice::KeywordSpotter> spotter;
  voice::MouthFromLoudness mouth{voice::MouthConfig{}};
  const std::vector<voice::Sample>* clip = nullptr;  // a bot's word being spoken
  std::size_t clip_at = 0;
  std::uint64_t spot_errors = 0;
};

struct SiteVoice::Listener {
  Listener(int s, voice::JitterBuffer b) : seat(s), buffer(std::move(b)) {}
  int seat = 0;
  voice::JitterBuffer buffer;
  voice::MouthFromLoudness mouth{voice::MouthConfig{}};
  std::optional<voice::KeywordSpotter> spotter;
  struct Heard {
    std::uint16_t token;
    double at_tick;
  };
  std::vector<Heard> heard;
  std::uint64_t frames = 0;
  bool was_voice = false;
  std::uint64_t spot_errors = 0;
};

namespace {
Expected<voice::KeywordSpotter> settled_spotter(const std::vector<std::string>& words,
                                                const std::vector<std::string>& names) {
  auto spotter = voice::KeywordSpotter::create(words, names);
  if (!spotter.ok()) return spotter.error();
  const std::vector<voice::Sample> lead_in(
      static_cast<std::size_t>(kSpotterLeadInSeconds * voice::kSampleRate), 0);
  std::vector<voice::SpottedWord> none;
  if (auto st = spotter.value().process(lead_in, none); !st.ok()) return st.error();
  return spotter;
}
}  // namespace

Expected<std::unique_ptr<SiteVoice>> SiteVoice::create(const VoiceOptions& options, net::LockstepSite& site,
                                                       std::vector<std::string> words,
                                                       std::vector<std::string> names,
                                                       std::vector<int> local_seats, int person_seat,
                                                       std::FILE* log) {
  std::unique_ptr<SiteVoice> v(new SiteVoice());
  v->options_ = options;
  v->site_ = &site;
  v->words_ = std::move(words);
  const int participants = static_cast<int>(names.size());
  // Names only matter to lines that say one ("Excuse me, {B}."); the pointing
  // game's "P1" is not a word the recogniser knows, and need not be.
  if (std::any_of(v->words_.begin(), v->words_.end(),
                  [](const std::string& w) { return w.find('{') != std::string::npos; }))
    v->names_ = std::move(names);
  v->log_ = log;
  v->muted_by_option_.assign(net::kMaxSeats, false);
  for (const int seat : options.mute)
    if (seat >= 0 && seat < static_cast<int>(net::kMaxSeats))
      v->muted_by_option_[static_cast<std::size_t>(seat)] = true;
  v->muted_ = v->muted_by_option_;
  const bool off = options.mode == "off";
  if (!off && options.mode != "open-mic" && options.mode != "push-to-talk")
    return fail("--voice " + options.mode + ": the modes are open-mic, push-to-talk and off");

  // Bots' words, recorded: DIR/<word>.wav (or DIR/<token>.wav for a lesson's long lines).
  if (!options.bot_voice.empty() && !off) {
    for (std::size_t t = 0; t < v->words_.size(); ++t) {
      for (const std::string& name : {v->words_[t], std::to_string(t)}) {
        const std::string path = options.bot_voice + "/" + name + ".wav";
        std::error_code ec;
        // The error_code overload: this runs on the voice-opening thread, where a throw would end the game.
        const bool exists = std::filesystem::exists(path, ec);
        if (ec) return fail("--bot-voice: cannot look for " + path + ": " + ec.message());
        if (!exists) continue;
        auto clip = voice::read_wav(path);
        if (!clip.ok()) return fail("--bot-voice: " + clip.error().message);
        // An empty clip would make speak() succeed saying nothing: the word
        // would then go neither by voice nor as a command.
        if (clip.value().empty()) return fail("--bot-voice: " + path + " has no samples");
        v->bot_clips_[static_cast<std::uint16_t>(t)] = std::move(clip).value();
        break;
      }
    }
    if (v->bot_clips_.empty())
      return fail("--bot-voice " + options.bot_voice + ": no <word>.wav for any of the game's words");
  }

  const bool person = person_seat >= 0 && !off;
  if (person && options.input != "device" && options.input != "none") {
    auto wav = voice::read_wav(options.input);
    if (!wav.ok()) return fail("--voice-input: " + wav.error().message);
    v->input_wav_ = std::move(wav).value();
  }
  const bool want_mic = person && options.input == "device";
  const bool want_speakers = options.output == "device";
  if (want_mic || want_speakers) {
    auto device = AudioDevice::open(want_mic, want_speakers);
    if (device.ok()) {
      v->device_ = std::move(device).value();
      v->mic_ = want_mic;
    } else {
      std::fprintf(log, "rhp: voice: %s; the game goes on without it%s\n", device.error().message.c_str(),
                   want_mic ? " (this site is not heard)" : " (voices are received but not heard here)");
    }
  }

  voice::SenderConfig sc;
  // libopus 1.3.1 puts no in-band FEC into 16 kbps packets; at 20 kbps it does,
  // and a lost frame is then rebuilt from the next one (~50 bytes a frame).
  sc.encoder.bitrate_bps = 20'000;
  for (const int seat : local_seats) {
    const bool is_person = seat == person_seat;
    if (off || (!is_person && v->bot_clips_.empty())) continue;
    auto sender = voice::VoiceSender::create(sc);
    if (!sender.ok()) return sender.error();
    auto sp = std::make_unique<Speaker>(seat, is_person, std::move(sender).value());
    sp->sender.set_mode(options.mode == "push-to-talk" && is_person ? voice::TalkMode::push_to_talk
                                                                    : voice::TalkMode::open_mic);
    auto spotter = settled_spotter(v->words_, v->names_);
    if (!spotter.ok()) return fail("voice: the game's words cannot be spotted: " + spotter.error().message);
    sp->spotter.emplace(std::move(spotter).value());
    v->speakers_.push_back(std::move(sp));
  }
  // Every other participant's stream now, not when it first speaks: a
  // recogniser takes a moment to load, and the first word should not wait for it.
  if (!off)
    for (int seat = 0; seat < participants; ++seat)
      if (std::find(local_seats.begin(), local_seats.end(), seat) == local_seats.end() &&
          !v->muted_[static_cast<std::size_t>(seat)])
        (void)v->listener(seat);
  v->frame_.resize(voice::kFrameSamples);
  v->mix_.resize(voice::kFrameSamples);
  v->start_us_ = net::steady_clock_us();
  v->next_frame_us_ = v->start_us_;
  return v;
}

SiteVoice::~SiteVoice() = default;

bool SiteVoice::speak(int seat, std::uint16_t token) {
  const auto clip = bot_clips_.find(token);
  if (clip == bot_clips_.end()) return false;
  for (auto& sp : speakers_) {
    if (sp->seat != seat || sp->person) continue;
    sp->clip = &clip->second;
    sp->clip_at = 0;
    return true;
  }
  return false;
}

void SiteVoice::said(int seat, std::uint16_t token, std::int32_t tick) {
  const bool remote =
      std::none_of(speakers_.begin(), speakers_.end(), [&](const auto& s) { return s->seat == seat; });
  if (!remote || !options_.listen || seat < 0 || muted_[static_cast<std::size_t>(seat)]) return;
  if (said_.size() < kMaxSaidKept) said_.push_back({seat, token, static_cast<double>(tick), false});
}

void SiteVoice::set_talk_key(bool held) {
  for (auto& sp : speakers_) sp->sender.set_talk_key(held);
}

void SiteVoice::set_muted(int seat, bool muted) {
  if (seat < 0 || seat >= static_cast<int>(muted_.size())) return;
  // A seat --mute muted stays muted whatever the key does.
  const auto s = static_cast<std::size_t>(seat);
  muted_[s] = muted || muted_by_option_[s];
}

float SiteVoice::mouth(int seat) const {
  for (const auto& sp : speakers_)
    if (sp->seat == seat) return sp->mouth.openness();
  const auto it = listeners_.find(seat);
  return it == listeners_.end() ? 0.0f : it->second->mouth.openness();
}

SiteVoice::Listener* SiteVoice::listener(int seat) {
  auto it = listeners_.find(seat);
  if (it != listeners_.end()) return it->second.get();
  voice::JitterConfig jc;
  // A long history, so the offsets reported at the end cover most of a game's
  // speech (the adaptive delay then follows a 40 s p95 rather than a 4 s one).
  jc.window = 2000;
  // Aim at the middle of the IS-191 window (+15 ms of its -15..+45), and keep
  // each talkspurt within 25 ms of that aim: the presentation clock itself
  // moves in ticks of 33 ms, so tighter would chop words.
  jc.min_voice_delay_ms = 15.0;
  jc.realign_ms = 25.0;
  jc.tick_ms = kTickMs;  // the lockstep's tick, not the buffer's own default
  auto buffer = voice::JitterBuffer::create(jc);
  if (!buffer.ok()) return nullptr;
  auto l = std::make_unique<Listener>(seat, std::move(buffer).value());
  if (options_.listen) {
    auto spotter = settled_spotter(words_, names_);
    if (spotter.ok()) l->spotter.emplace(std::move(spotter).value());
  }
  return listeners_.emplace(seat, std::move(l)).first->second.get();
}

void SiteVoice::receive() {
  while (site_->poll_voice(incoming_)) {
    if (record) record(incoming_.seat, incoming_.frame);
    if (muted_[incoming_.seat]) {
      ++frames_muted_;
      continue;
    }
    if (auto st = voice::decode_voice_packet(incoming_.frame, packet_); !st.ok()) {
      if (frames_refused_++ == 0)
        refused_example_ = "seat " + std::to_string(incoming_.seat) + ": " + st.error().message;
      continue;
    }
    if (Listener* l = listener(incoming_.seat))
      l->buffer.push(packet_, presented_tick ? presented_tick() : 0.0);
  }
}

void SiteVoice::capture_frame(std::int64_t now_us) {
  // A frame caught up after a loop hitch was spoken when it was due, not now:
  // its tick goes back by its lateness (as playback_frame's `late_ms`), so the
  // frames of one catch-up do not all leave with the same tick.
  const double late_ms = static_cast<double>(net::steady_clock_us() - now_us) / 1000.0;
  const double spoken_at = std::max(0.0, site_->expected_command_tick() - late_ms / kTickMs);
  for (auto& sp : speakers_) {
    std::fill(frame_.begin(), frame_.end(), voice::Sample{0});
    if (sp->person) {
      // The device may be open for the speakers only (--voice-input FILE with
      // the default --voice-output device): then the person speaks the file.
      if (mic_) {
        device_->read(frame_);
      } else if (input_at_ < input_wav_.size()) {
        const std::size_t n = std::min(frame_.size(), input_wav_.size() - input_at_);
        std::copy_n(input_wav_.begin() + static_cast<std::ptrdiff_t>(input_at_), n, frame_.begin());
        input_at_ += n;
      }
    } else if (sp->clip != nullptr) {
      const std::size_t n = std::min(frame_.size(), sp->clip->size() - sp->clip_at);
      std::copy_n(sp->clip->begin() + static_cast<std::ptrdiff_t>(sp->clip_at), n, frame_.begin());
      sp->clip_at += n;
      if (sp->clip_at >= sp->clip->size()) sp->clip = nullptr;
    }
    sp->mouth.update(frame_);
    if (sp->sender.push(frame_, spoken_at, sent_).ok())
      for (std::size_t i = 0; i < sent_.count; ++i) {
        // The first packet of a talkspurt carries the oldest pre-roll frame, captured count - 1 frames ago.
        auto& onsets = onsets_sent_[sp->seat];
        if (i == 0 && onsets.size() < kMaxOnsets && (sent_.packet(0)[1] & voice::kTalkspurtStart) != 0)
          onsets.push_back(now_us - static_cast<std::int64_t>(sent_.count - 1) * kFrameUs);
        site_->send_voice(static_cast<std::uint8_t>(sp->seat), sent_.packet(i));
        if (record) record(sp->seat, sent_.packet(i));
      }
    // The words this site says become its say symbols.
    spotted_.clear();
    if (sp->spotter && spot(*sp->spotter, frame_, spotted_, sp->spot_errors, "own speech", sp->seat))
      for (const auto& w : spotted_)
        if (on_spoken) on_spoken(sp->seat, symbol::Symbol::say(static_cast<std::uint16_t>(w.token)));
  }
}

void SiteVoice::playback_frame(std::int64_t now_us) {
  const double latency_ms = device_ != nullptr ? device_->output_latency_ms() : 0.0;
  // The tick shown when this frame is due (the loop may run a little after
  // it), plus the time its samples take to reach the speaker.
  const double late_ms = static_cast<double>(net::steady_clock_us() - now_us) / 1000.0;
  const double shown = (presented_tick ? presented_tick() : 0.0) + (latency_ms - late_ms) / kTickMs;
  std::fill(mix_.begin(), mix_.end(), voice::Sample{0});
  double worst_lateness = 0.0;
  for (auto& [seat, l] : listeners_) {
    const bool is_voice = l->buffer.pull(shown, frame_) == voice::FrameKind::voice;
    if (is_voice && !l->was_voice) {
      auto& heard = onsets_heard_[seat];
      if (heard.size() < kMaxOnsets) heard.push_back(now_us + static_cast<std::int64_t>(latency_ms * 1000.0));
    }
    l->was_voice = is_voice;
    l->mouth.update(frame_);
    voice::mix_into(mix_, frame_);
    worst_lateness = std::max(worst_lateness, l->buffer.lateness_p95_ms());
    ++l->frames;
    spotted_.clear();
    if (l->spotter && spot(*l->spotter, frame_, spotted_, l->spot_errors, "voice as heard", seat))
      for (const auto& w : spotted_)
        if (l->heard.size() < kMaxSaidKept) l->heard.push_back({static_cast<std::uint16_t>(w.token), shown});
  }
  motion_delay_.update(worst_lateness, voice::kFrameMs);
  if (device_ != nullptr) device_->write(mix_);
  if (options_.output != "device" && options_.output != "none" && output_wav_.size() < kMaxOutputSamples)
    output_wav_.insert(output_wav_.end(), mix_.begin(), mix_.end());
}

void SiteVoice::update() {
  const std::int64_t now = net::steady_clock_us();
  if (site_->phase() != net::LockstepSite::Phase::playing) {
    next_frame_us_ = now;  // the audio clock starts with the game
    return;
  }
  receive();
  if (now - next_frame_us_ > kMaxCatchUpUs) {
    const std::int64_t missed = (now - next_frame_us_) / kFrameUs;
    frames_skipped_ += static_cast<std::uint64_t>(missed);
    next_frame_us_ += missed * kFrameUs;
  }
  while (now >= next_frame_us_) {
    capture_frame(next_frame_us_);
    playback_frame(next_frame_us_);
    next_frame_us_ += kFrameUs;
  }
}

std::string SiteVoice::summary(double seconds) const {
  std::string s;
  char line[512];
  for (const auto& sp : speakers_) {
    const auto& st = sp->sender.stats();
    const double speaking_s = static_cast<double>(st.speaking_frames) * voice::kFrameMs / 1000.0;
    const double silent_s =
        std::max(0.0, static_cast<double>(st.frames_in - st.speaking_frames) * voice::kFrameMs / 1000.0);
    std::snprintf(
        line, sizeof line,
        "voice: seat %d said: %.1f s speaking of %.1f s, %llu packets, %.0f B/s while speaking, 0 B/s "
        "silent (%.1f s)\n",
        sp->seat, speaking_s, seconds, static_cast<unsigned long long>(st.packets_sent),
        speaking_s > 0 ? static_cast<double>(st.bytes_sent) / speaking_s : 0.0, silent_s);
    s += line;
  }
  for (const auto& [seat, l] : listeners_) {
    const auto st = l->buffer.stats();
    std::vector<double> offsets;
    l->buffer.played_offsets(offsets);
    const auto inside =
        std::count_if(offsets.begin(), offsets.end(), [](double o) { return o >= -15.0 && o <= 45.0; });
    std::snprintf(
        line, sizeof line,
        "voice: heard seat %d: %llu frames played, %llu concealed (%llu from the next packet), %llu late, "
        "%llu duplicate; voice delay %.0f ms; voice behind motion median %.1f ms, p5 %.1f ms, p95 %.1f "
        "ms, min %.1f, max %.1f; in the IS-191 window %.1f %% of %zu frames\n",
        seat, static_cast<unsigned long long>(st.played), static_cast<unsigned long long>(st.concealed),
        static_cast<unsigned long long>(st.fec_recovered), static_cast<unsigned long long>(st.late),
        static_cast<unsigned long long>(st.duplicate), st.voice_delay_ms, percentile(offsets, 0.5),
        percentile(offsets, 0.05), percentile(offsets, 0.95), st.offset_min_ms, st.offset_max_ms,
        offsets.empty() ? 0.0 : 100.0 * static_cast<double>(inside) / static_cast<double>(offsets.size()),
        offsets.size());
    s += line;
  }
  if (options_.listen) {
    // Match what was heard with what the sim ran, each at most once.
    std::vector<Said> said = said_;
    std::size_t right = 0, wrong = 0;
    std::vector<double> delays;
    for (const auto& [listened, l] : listeners_)
      for (const auto& h : l->heard) {
        const int seat = listened;  // a structured binding cannot be captured before C++20's clang 16
        auto it = std::find_if(said.begin(), said.end(), [&](const Said& x) {
          return !x.matched && x.seat == seat && x.token == h.token &&
                 std::abs(x.at_tick - h.at_tick) <= kMatchTicks;
        });
        if (it == said.end()) {
          ++wrong;
          continue;
        }
        it->matched = true;
        ++right;
        delays.push_back((h.at_tick - it->at_tick) * kTickMs);
      }
    std::snprintf(
        line, sizeof line,
        "voice: words heard here: %zu of %zu said right, %zu wrong; heard − run median %.0f ms, p95 "
        "%.0f ms\n",
        right, said.size(), wrong, percentile(delays, 0.5), percentile(delays, 0.95));
    s += line;
  }
  // Onsets as monotonic microseconds, for tools/voice_delay.sh to pair across processes.
  for (const auto& sp : speakers_)
    if (sp->spot_errors > 0)
      s += "voice: seat " + std::to_string(sp->seat) + ": " + std::to_string(sp->spot_errors) +
           " frames of its speech not spotted (the spotter failed)\n";
  for (const auto& [seat, l] : listeners_)
    if (l->spot_errors > 0)
      s += "voice: heard seat " + std::to_string(seat) + ": " + std::to_string(l->spot_errors) +
           " frames not spotted (the spotter failed)\n";
  for (const auto& [seat, times] : onsets_sent_) {
    s += "voice: onsets sent by seat " + std::to_string(seat);
    for (const auto t : times) s += " " + std::to_string(t);
    s += "\n";
  }
  for (const auto& [seat, times] : onsets_heard_) {
    s += "voice: onsets heard from seat " + std::to_string(seat);
    for (const auto t : times) s += " " + std::to_string(t);
    s += "\n";
  }
  if (frames_muted_ > 0)
    s += "voice: " + std::to_string(frames_muted_) + " frames of muted seats not played\n";
  if (frames_refused_ > 0)
    s += "voice: " + std::to_string(frames_refused_) + " frames refused, e.g. " + refused_example_ + "\n";
  if (frames_skipped_ > 0)
    s += "voice: " + std::to_string(frames_skipped_) + " frames skipped (the loop stalled)\n";
  return s;
}

Status SiteVoice::finish() {
  if (options_.output == "device" || options_.output == "none") return {};
  return voice::write_wav(options_.output, output_wav_);
}

Expected<std::vector<voice::Sample>> render_replay_voice(const net::Replay& replay) {
  // Frames are decoded per seat in the order they were spoken, not the order
  // they reached the recording site (Opus decodes each frame from the state
  // the previous one left): sorted by (seat, tick, sequence) first.
  struct Spoken {
    int seat;
    std::int32_t tick;
    std::uint16_t sequence;
    voice::VoicePacket packet;
  };
  std::vector<Spoken> spoken;
  spoken.reserve(replay.voice.size());
  std::size_t decoded = 0, skipped = 0, too_late = 0;
  for (const auto& v : replay.voice) {
    voice::VoicePacket packet;
    if (!voice::decode_voice_packet(v.frame, packet).ok()) {
      ++skipped;
      continue;
    }
    const std::int32_t tick = packet.tick;
    const std::uint16_t sequence = packet.sequence;
    spoken.push_back({v.seat, tick, sequence, std::move(packet)});
  }
  std::stable_sort(spoken.begin(), spoken.end(), [](const Spoken& a, const Spoken& b) {
    return std::tie(a.seat, a.tick, a.sequence) < std::tie(b.seat, b.tick, b.sequence);
  });
  std::map<int, voice::VoiceDecoder> decoders;
  // (seat, sequence, tick): a frame recorded twice plays once (the tick tells a wrapped sequence apart).
  std::set<std::tuple<int, std::uint16_t, std::int32_t>> seen;
  std::vector<voice::Sample> out, frame(voice::kFrameSamples);
  for (const auto& s : spoken) {
    const voice::VoicePacket& packet = s.packet;
    if (!seen.insert({s.seat, packet.sequence, packet.tick}).second) {
      ++skipped;
      continue;
    }
    auto it = decoders.find(s.seat);
    if (it == decoders.end()) {
      auto d = voice::VoiceDecoder::create();
      if (!d.ok()) return d.error();
      it = decoders.emplace(s.seat, std::move(d).value()).first;
    }
    if (!it->second.decode(packet.opus, frame).ok()) {
      ++skipped;
      continue;
    }
    const auto at = static_cast<std::size_t>(
        std::llround(packet.spoken_at() * voice::kSampleRate / static_cast<double>(net::kTicksPerSecond)));
    if (at + frame.size() > kMaxOutputSamples) {
      ++too_late;
      continue;
    }
    if (out.size() < at + frame.size()) out.resize(at + frame.size(), 0);
    voice::mix_into(std::span<voice::Sample>(out).subspan(at, frame.size()), frame);
    ++decoded;
  }
  if (decoded == 0 && skipped > 0)
    return fail("the replay's " + std::to_string(skipped) + " voice frames do not decode");
  if (too_late > 0)
    log_warn("voice", "the replay's voice track stops at " +
                          std::to_string(static_cast<int>(voice::kMaxWavSeconds)) +
                          " s: " + std::to_string(too_late) + " frames spoken later are left out");
  return out;
}

Status write_replay_voice(const net::Replay& replay, const std::string& path) {
  auto track = render_replay_voice(replay);
  if (!track.ok()) return track.error();
  return voice::write_wav(path, track.value());
}

}  // namespace rhp::app
