// `rhp symbolize`: a body source (a BVH file, cameras or video files through a
// calibrated rig, a VMC stream, or the scripted performer) through the
// recognisers and the transfer rules in force, printing the symbols a site
// would send with their times in seconds — one JSON object a line with --json,
// for evaluation. With --audio, a WAV file through the keyword spotter instead:
// the scenario's spoken words as say(token) symbols.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "game/app/capture_loop.h"
#include "game/app/commands.h"
#include "game/app/play_session.h"
#include "game/app/vmc_listener.h"
#include "game/sim/scenario.h"
#include "net/transport.h"
#include "rhp/acquire/bvh.h"
#include "rhp/acquire/camera_capture.h"
#include "rhp/acquire/camera_model.h"
#include "rhp/symbol/symbolizer.h"
#include "rhp/symbol/transfer_rules.h"
#include "rhp/voice/keyword_spotter.h"
#include "rhp/voice/wav_file.h"

namespace rhp::app {

namespace {

std::string json_line(const symbol::Recognized& r) {
  const symbol::Symbol& s = r.symbol;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "{\"t\":%.3f,\"edge\":\"%s\",\"label\":\"%s\",\"form\":\"%s\",\"params\":[%d,%d,%d,%d],"
                "\"symbol\":\"%s\",\"confidence\":%.2f}",
                static_cast<double>(r.timestamp_us) * 1e-6,
                s.edge == symbol::Edge::start ? "start" : "release",
                std::string(symbol::label_name(s.label)).c_str(),
                std::string(symbol::form_name(s.form)).c_str(), s.param[0], s.param[1], s.param[2],
                s.param[3], symbol::to_string(s).c_str(), static_cast<double>(r.confidence));
  return buf;
}

void print(const std::vector<symbol::Recognized>& edges, bool json, std::int64_t origin_us) {
  for (symbol::Recognized r : edges) {
    r.timestamp_us -= origin_us;
    if (json) {
      std::printf("%s\n", json_line(r).c_str());
    } else {
      std::printf("%8.3f  %s  (%.2f)\n", static_cast<double>(r.timestamp_us) * 1e-6,
                  symbol::to_string(r.symbol).c_str(), static_cast<double>(r.confidence));
    }
  }
  std::fflush(stdout);
}

// Only what loading a scenario needs: its declaration (the words) is read at
// load; no handler runs.
class WordsOnlyEngine final : public game::sim::ScenarioEngine {
 public:
  std::int32_t tick() const override { return 0; }
  const std::vector<ParticipantInfo>& participants() const override { return participants_; }
  void show(std::string_view) override {}
  void bubble(int, std::string_view) override {}
  void feedback(int, std::string_view) override {}
  void add_score(int, std::int64_t) override {}
  std::int64_t score(int) const override { return 0; }
  void set_timer(std::string_view, std::int32_t) override {}
  void cancel_timer(std::string_view) override {}
  void prompt(int, std::string_view) override {}
  void finish(std::string_view) override {}
  void log(std::string_view) override {}
  std::uint32_t random_below(std::uint32_t) override { return 0; }

 private:
  std::vector<ParticipantInfo> participants_;
};

std::string json_escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out;
}

int run_symbolize_audio(const SymbolizeOptions& o) {
  auto source = load_scenario_source(o.scenario);
  if (!source.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", source.error().message.c_str());
    return 2;
  }
  WordsOnlyEngine engine;
  auto scenario = game::sim::Scenario::load(source.value().text, source.value().name, engine);
  if (!scenario.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", scenario.error().message.c_str());
    return 1;
  }
  const std::vector<std::string>& words = scenario.value()->info().words;
  if (words.empty()) {
    std::fprintf(stderr, "rhp symbolize: %s declares no words to say\n", source.value().name.c_str());
    return 2;
  }
  // A lesson's {B} is a participant's name: the lesson cast (play_session.cpp's
  // seat names), with and without the title, unless --names says otherwise.
  std::vector<std::string> names = o.names;
  if (names.empty() && o.scenario.rfind("lesson:", 0) == 0)
    names = {"Mr. Blue", "Mr. Green", "Mr. White", "Blue", "Green", "White", "Teacher"};
  auto audio = voice::read_wav(o.audio);
  if (!audio.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", audio.error().message.c_str());
    return 1;
  }
  auto spotter = voice::KeywordSpotter::create(words, names);
  if (!spotter.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", spotter.error().message.c_str());
    return 1;
  }
  // The voice activity takes its first frame for the room; a file that begins
  // mid-word would set the noise floor at the word. Half a second of silence
  // first, taken off the times again.
  constexpr double kLeadIn = 0.5;
  const std::vector<voice::Sample> lead_in(static_cast<std::size_t>(kLeadIn * voice::kSampleRate), 0);
  std::vector<voice::SpottedWord> spotted;
  Status st = spotter.value().process(lead_in, spotted);
  if (st.ok()) st = spotter.value().process(audio.value(), spotted);
  if (st.ok()) st = spotter.value().flush(spotted);
  for (voice::SpottedWord w : spotted) {
    w.start_s = std::max(0.0, w.start_s - kLeadIn);
    w.end_s = std::max(0.0, w.end_s - kLeadIn);
    w.decided_s -= kLeadIn;
    const symbol::Symbol s = symbol::Symbol::say(static_cast<std::uint16_t>(w.token));
    const std::string& token = words[w.token];
    if (o.json) {
      // t: when the site would send it (the spotter's decision); the word itself in start/end.
      std::printf(
          "{\"t\":%.3f,\"edge\":\"start\",\"label\":\"say\",\"params\":[%zu],\"symbol\":\"%s\","
          "\"confidence\":%.2f,\"token\":\"%s\",\"start\":%.3f,\"end\":%.3f}\n",
          w.decided_s, w.token, symbol::to_string(s).c_str(), w.confidence, json_escaped(token).c_str(),
          w.start_s, w.end_s);
    } else {
      std::printf("%8.3f  %s  \"%s\"  (%.2f)\n", w.decided_s, symbol::to_string(s).c_str(), token.c_str(),
                  w.confidence);
    }
  }
  std::fflush(stdout);
  if (!st.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s: %s\n", o.audio.c_str(), st.error().message.c_str());
    return 1;
  }
  return 0;
}

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

}  // namespace

int run_symbolize(const SymbolizeOptions& o) {
  if (!o.audio.empty()) {
    if (!o.bvh.empty() || !o.cameras.empty() || o.vmc_port > 0 || o.scripted) {
      std::fprintf(stderr, "rhp symbolize: --audio is a source of its own; give no other\n");
      return 2;
    }
    return run_symbolize_audio(o);
  }
  const int kinds =
      (o.bvh.empty() ? 0 : 1) + (o.cameras.empty() ? 0 : 1) + (o.vmc_port > 0 ? 1 : 0) + (o.scripted ? 1 : 0);
  if (kinds != 1) {
    std::fprintf(stderr,
                 "rhp symbolize: give exactly one source: FILE.bvh, --camera (with --calibration), --vmc "
                 "PORT or --scripted\n");
    return 2;
  }
  // The transfer rules in force.
  const std::string rules_path = o.rules.empty() ? asset_dir() + "/transfer_rules/default.json" : o.rules;
  auto rules = symbol::load_transfer_rules(rules_path);
  if (!rules.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", rules.error().message.c_str());
    return 1;
  }
  const symbol::Situation* situation = nullptr;
  if (o.situation != "all") {
    situation = rules.value().situation(o.situation);
    if (!situation) {
      std::fprintf(stderr, "rhp symbolize: %s has no situation \"%s\"\n", rules_path.c_str(),
                   o.situation.c_str());
      return 2;
    }
  }
  symbol::RecognizerOptions options;
  options.early_pointing = !o.no_early;
  symbol::Symbolizer symbolizer(options);
  std::vector<symbol::Recognized> edges;
  symbolizer.set_situation(situation, 0, edges);
  const auto view = front_row_view(o.participants);
  if (Status st = symbolizer.set_view(view); !st.ok()) {
    std::fprintf(stderr, "rhp symbolize: %s\n", st.error().message.c_str());
    return 2;
  }

  std::int64_t last_us = 0;
  auto feed = [&](const body::BodyFrame& f, std::int64_t origin_us) {
    edges.clear();
    symbolizer.on_frame(f, edges);
    print(edges, o.json, origin_us);
    last_us = f.timestamp_us;
  };
  auto finish = [&](std::int64_t origin_us) {
    edges.clear();
    symbolizer.release_all(last_us, edges);
    print(edges, o.json, origin_us);
  };

  if (!o.bvh.empty()) {
    acquire::BvhOptions bo;
    bo.unit_scale = static_cast<float>(o.unit_scale);
    auto clip = acquire::load_bvh(o.bvh, bo);
    if (!clip.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", clip.error().message.c_str());
      return 1;
    }
    for (body::Joint j : clip.value().unmapped())
      std::fprintf(stderr, "rhp symbolize: %s: no joint for %s\n", o.bvh.c_str(),
                   std::string(body::joint_name(j)).c_str());
    for (int k = 0; k < clip.value().frame_count(); ++k) feed(clip.value().body_frame(k), 0);
    finish(0);
    return 0;
  }

  if (o.scripted) {
    auto session = scripted_session(30.0, o.participants);
    if (!session.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", session.error().message.c_str());
      return 1;
    }
    ScriptedPerformer& performer = *session.value().performer;
    body::BodyFrame f;
    for (int k = 0; k < performer.frame_count(); ++k) {
      performer.pose(k, f);
      feed(f, 0);
    }
    finish(0);
    return 0;
  }

  // Live sources: until the source ends or fails, --seconds pass, or Ctrl-C.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const std::int64_t origin = net::steady_clock_us();
  std::unique_ptr<acquire::BodySource> source;
  acquire::LiveCameraRig* rig_source = nullptr;
  if (o.vmc_port > 0) {
    auto vmc = VmcListener::open(o.vmc_port, o.bind);
    if (!vmc.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", vmc.error().message.c_str());
      return 1;
    }
    source = std::move(vmc).value();
  } else {
    if (o.calibration.empty()) {
      std::fprintf(stderr, "rhp symbolize: --camera needs --calibration cameras.yaml (from rhp calibrate)\n");
      return 2;
    }
    auto cams = acquire::load_cameras(o.calibration);
    if (!cams.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", cams.error().message.c_str());
      return 1;
    }
    if (cams.value().size() != o.cameras.size()) {
      std::fprintf(stderr, "rhp symbolize: %s calibrates %zu cameras, %zu --camera given\n",
                   o.calibration.c_str(), cams.value().size(), o.cameras.size());
      return 2;
    }
    const int w = cams.value()[0].width, h = cams.value()[0].height;
    auto frames = acquire::VideoFrames::open(o.cameras, w, h);
    if (!frames.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", frames.error().message.c_str());
      return 1;
    }
    const double fps = frames.value().fps() > 0.0 ? frames.value().fps() : 30.0;
    auto rig = acquire::CameraRig::create(std::move(cams).value());
    if (!rig.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", rig.error().message.c_str());
      return 1;
    }
    // Video files are read as fast as the rig goes, stamped at the files' rate;
    // cameras on the clock.
    bool files = true;
    for (const std::string& c : o.cameras)
      files =
          files && c.find_first_not_of("0123456789") != std::string::npos && c.rfind("/dev/video", 0) != 0;
    auto frame_index = std::make_shared<std::int64_t>(0);
    std::function<std::int64_t()> clock = [files, fps, frame_index] {
      if (files) return static_cast<std::int64_t>(static_cast<double>((*frame_index)++) * 1e6 / fps);
      return net::steady_clock_us();
    };
    auto live =
        acquire::LiveCameraRig::start(std::move(frames).value(), std::move(rig).value(), clock, false);
    if (!live.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", live.error().message.c_str());
      return 1;
    }
    rig_source = live.value().get();
    source = std::move(live).value();
  }
  const bool file_clock = rig_source != nullptr &&
                          o.cameras[0].find_first_not_of("0123456789") != std::string::npos &&
                          o.cameras[0].rfind("/dev/video", 0) != 0;
  std::fprintf(stderr, "rhp symbolize: reading %s\n", source->name().c_str());
  std::vector<body::BodyFrame> frames;
  int code = 0;
  while (!g_stop) {
    frames.clear();
    const Status st = source->poll(frames);
    for (const body::BodyFrame& f : frames) feed(f, file_clock ? 0 : origin);
    if (!st.ok()) {
      std::fprintf(stderr, "rhp symbolize: %s\n", st.error().message.c_str());
      code = 1;
      break;
    }
    if (rig_source && rig_source->finished() && frames.empty()) {
      frames.clear();
      (void)source->poll(frames);
      for (const body::BodyFrame& f : frames) feed(f, file_clock ? 0 : origin);
      break;
    }
    if (o.seconds > 0 && net::steady_clock_us() - origin > static_cast<std::int64_t>(o.seconds) * 1'000'000)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  finish(file_clock ? 0 : origin);
  return code;
}

}  // namespace rhp::app
