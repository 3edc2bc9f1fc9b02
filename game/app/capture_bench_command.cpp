// `rhp bench capture`, `rhp bench bandwidth` and `rhp capture-sim`: the camera
// rig measured on the closed loop (its cost per frame on one core, its joint
// error against the figure's bones, how early pointing is recognised), the
// symbol stream's bandwidth against raw capture, and the loop written out as
// video files for `rhp symbolize --camera`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "game/app/capture_loop.h"
#include "game/app/commands.h"
#include "game/render/context.h"
#include "rhp/acquire/bvh.h"
#include "rhp/acquire/camera_capture.h"
#include "rhp/acquire/camera_rig.h"
#include "rhp/core/binary.h"
#include "rhp/symbol/codec.h"
#include "rhp/symbol/raw_motion.h"
#include "rhp/symbol/symbolizer.h"

namespace rhp::app {

namespace {

using Clock = std::chrono::steady_clock;

struct LoopFrames {
  std::vector<std::vector<std::vector<std::uint8_t>>> images;  // [frame][camera] BGR
  std::vector<body::BodyFrame> truth;
  std::vector<acquire::CameraModel> cameras;
  std::vector<symbol::ViewTarget> view;
  std::vector<ScriptedGesture> script;
  double fps = 30.0;
  int width = 640, height = 480;
};

Expected<LoopFrames> render_loop(int cameras, int max_frames, double fps) {
  auto models = load_site_models();
  if (!models.ok()) return models.error();
  auto library = load_pack_library(models.value());
  if (!library.ok()) return library.error();
  CaptureLoopSpec spec;
  spec.cameras = cameras;
  spec.fps = fps;
  spec.script = default_capture_script();
  game::render::ContextOptions co;
  co.width = spec.width;
  co.height = spec.height;
  auto context = game::render::Context::create(co);
  if (!context.ok()) return context.error();
  auto loop = CaptureLoop::create(spec, models.value(), library.value(), context.value());
  if (!loop.ok()) return loop.error();
  LoopFrames f;
  f.cameras = loop.value()->cameras();
  f.view = loop.value()->view_targets();
  f.script = spec.script;
  f.fps = fps;
  const int n =
      max_frames > 0 ? std::min(max_frames, loop.value()->frame_count()) : loop.value()->frame_count();
  f.images.resize(static_cast<std::size_t>(n));
  f.truth.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    if (Status st = loop.value()->render(k, f.images[static_cast<std::size_t>(k)],
                                         f.truth[static_cast<std::size_t>(k)]);
        !st.ok())
      return st.error();
  }
  return f;
}

std::vector<acquire::ImageView> views_of(const LoopFrames& f, int k, int cameras) {
  std::vector<acquire::ImageView> v;
  for (int c = 0; c < cameras; ++c) {
    const auto& img = f.images[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)];
    v.push_back(acquire::ImageView{f.width, f.height, 3, static_cast<std::size_t>(f.width) * 3, img});
  }
  return v;
}

double percentile(std::vector<double> xs, double q) {
  if (xs.empty()) return 0.0;
  std::sort(xs.begin(), xs.end());
  return xs[static_cast<std::size_t>(q * static_cast<double>(xs.size() - 1) + 0.5)];
}
double mean(const std::vector<double>& xs) {
  double s = 0.0;
  for (double x : xs) s += x;
  return xs.empty() ? 0.0 : s / static_cast<double>(xs.size());
}

struct Accuracy {
  std::vector<double> tracked, solved;  // metres: blob points; elbows and knees
  std::vector<body::BodyFrame> frames;
};

Expected<Accuracy> run_rig(const LoopFrames& f, int cameras) {
  std::vector<acquire::CameraModel> cams(f.cameras.begin(), f.cameras.begin() + cameras);
  auto rig = acquire::CameraRig::create(cams);
  if (!rig.ok()) return rig.error();
  Accuracy a;
  body::BodyFrame out;
  for (std::size_t k = 0; k < f.images.size(); ++k) {
    const auto v = views_of(f, static_cast<int>(k), cameras);
    if (Status st = rig.value().process(v, f.truth[k].timestamp_us, out); !st.ok()) return st.error();
    a.frames.push_back(out);
    for (int j = 0; j < body::kJointCount; ++j) {
      if (out.joints[static_cast<std::size_t>(j)].confidence <= 0.0f) continue;
      const double e = glm::length(glm::dvec3(out.joints[static_cast<std::size_t>(j)].position) -
                                   glm::dvec3(f.truth[k].joints[static_cast<std::size_t>(j)].position));
      const auto joint = static_cast<body::Joint>(j);
      const bool solved = joint == body::Joint::left_elbow || joint == body::Joint::right_elbow ||
                          joint == body::Joint::left_knee || joint == body::Joint::right_knee;
      (solved ? a.solved : a.tracked).push_back(e);
    }
  }
  return a;
}

// Median delay from each scripted pointing's start to the first start edge
// naming its target; counts the pointing starts that named anyone else. Only
// gestures that end inside the rendered frames count.
struct PointingDelay {
  std::vector<double> delays_s;
  int found = 0, gestures = 0, wrong = 0;
};
PointingDelay pointing_delay(const LoopFrames& f, const std::vector<body::BodyFrame>& frames, bool early) {
  symbol::RecognizerOptions options;
  options.early_pointing = early;
  symbol::Symbolizer sym(options);
  (void)sym.set_view(f.view);
  std::vector<symbol::Recognized> edges;
  for (const body::BodyFrame& b : frames) sym.on_frame(b, edges);
  PointingDelay d;
  const double rendered_s = static_cast<double>(frames.size()) / f.fps;
  for (const ScriptedGesture& g : f.script) {
    if (g.action != "pointing" || !g.target || g.end_s > rendered_s) continue;
    ++d.gestures;
    for (const symbol::Recognized& r : edges) {
      const double t = static_cast<double>(r.timestamp_us) * 1e-6;
      if (r.symbol.edge != symbol::Edge::start || r.symbol.label != symbol::Label::pointing) continue;
      if (t < g.start_s || t > g.end_s) continue;
      if (r.symbol == symbol::Symbol::pointing_at(*g.target)) {
        ++d.found;
        d.delays_s.push_back(t - g.start_s);
        break;
      }
      ++d.wrong;
    }
  }
  return d;
}

double time_rig(const LoopFrames& f, int cameras, double min_time_s, int& frames_done) {
  std::vector<acquire::CameraModel> cams(f.cameras.begin(), f.cameras.begin() + cameras);
  auto rig = acquire::CameraRig::create(cams);
  if (!rig.ok()) return 0.0;
  body::BodyFrame out;
  frames_done = 0;
  std::vector<std::vector<acquire::ImageView>> views;
  for (std::size_t k = 0; k < f.images.size(); ++k)
    views.push_back(views_of(f, static_cast<int>(k), cameras));
  const auto t0 = Clock::now();
  double elapsed = 0.0;
  std::int64_t t_us = 0;
  while (elapsed < min_time_s) {
    for (std::size_t k = 0; k < views.size(); ++k) {
      (void)rig.value().process(views[k], t_us, out);
      t_us += 33'333;
      ++frames_done;
    }
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return elapsed;
}

}  // namespace

int run_capture_bench(const CaptureBenchOptions& o) {
  acquire::set_vision_threads(1);  // one core: OpenCV's own thread pool off
  auto loop = render_loop(3, o.frames, 30.0);
  if (!loop.ok()) {
    std::fprintf(stderr, "rhp bench capture: %s\n", loop.error().message.c_str());
    return 1;
  }
  const LoopFrames& f = loop.value();
  int n1 = 0, n2 = 0, nb = 0;
  const double t1 = time_rig(f, 1, o.min_time_s, n1);
  const double t2 = time_rig(f, 2, o.min_time_s, n2);
  // The floor the issue names: BGR→HSV, inRange + 3x3 open for 5 classes, contours + moments.
  {
    const auto t0 = Clock::now();
    double elapsed = 0.0;
    while (elapsed < o.min_time_s) {
      for (std::size_t k = 0; k < f.images.size(); ++k) {
        acquire::baseline_blob_front_end(views_of(f, static_cast<int>(k), 1)[0]);
        ++nb;
      }
      elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    const double ms = elapsed * 1e3 / nb;
    nb = static_cast<int>(ms * 1e3);  // keep microseconds
  }
  auto acc3 = run_rig(f, 3);
  auto acc2 = run_rig(f, 2);
  auto acc1 = run_rig(f, 1);
  for (const auto* acc : {&acc3, &acc2, &acc1}) {
    if (!acc->ok()) {
      std::fprintf(stderr, "rhp bench capture: %s\n", acc->error().message.c_str());
      return 1;
    }
  }
  const PointingDelay early = pointing_delay(f, acc3.value().frames, true);
  const PointingDelay late = pointing_delay(f, acc3.value().frames, false);
  // The same on the figure's own joints: what recognition costs without the rig.
  const PointingDelay early_truth = pointing_delay(f, f.truth, true);
  const PointingDelay late_truth = pointing_delay(f, f.truth, false);
  const double fps1 = n1 / t1, fps2 = n2 / t2;
  const double floor_ms = nb / 1e3;
  if (o.json) {
    std::printf(
        "{\"benchmark\":\"capture\",\"width\":%d,\"height\":%d,\"frames\":%zu,\"fps_1_camera\":%.1f,"
        "\"fps_2_cameras\":%.1f,\"ms_per_camera_frame\":%.3f,\"floor_ms_per_frame\":%.3f,"
        "\"error_mean_m_3cams\":%.4f,\"error_p95_m_3cams\":%.4f,\"error_mean_m_2cams\":%.4f,"
        "\"error_p95_m_2cams\":%.4f,\"solved_error_mean_m\":%.4f,\"solved_error_p95_m\":%.4f,"
        "\"pointing_found\":%d,\"pointing_gestures\":%d,\"pointing_wrong_early\":%d,\"pointing_wrong_late\":%"
        "d,"
        "\"pointing_delay_median_s_early\":%.3f,\"pointing_delay_median_s_late\":%.3f,"
        "\"truth_pointing_found\":%d,\"truth_pointing_delay_median_s_early\":%.3f,"
        "\"truth_pointing_delay_median_s_late\":%.3f}\n",
        f.width, f.height, f.images.size(), fps1, fps2, 1e3 / fps2 / 2.0, floor_ms,
        mean(acc3.value().tracked), percentile(acc3.value().tracked, 0.95), mean(acc2.value().tracked),
        percentile(acc2.value().tracked, 0.95), mean(acc3.value().solved),
        percentile(acc3.value().solved, 0.95), early.found, early.gestures, early.wrong, late.wrong,
        percentile(early.delays_s, 0.5), percentile(late.delays_s, 0.5), early_truth.found,
        percentile(early_truth.delays_s, 0.5), percentile(late_truth.delays_s, 0.5));
  } else {
    std::printf("capture rig on the closed loop (%zu frames, %dx%d, one core)\n", f.images.size(), f.width,
                f.height);
    std::printf("  1 camera : %7.1f frames/s\n", fps1);
    std::printf(
        "  2 cameras: %7.1f frames/s (%.2f ms per camera frame; the bare blob front end costs %.2f ms)\n",
        fps2, 1e3 / fps2 / 2.0, floor_ms);
    std::printf("  joint error, 3 cameras: mean %.1f mm, p95 %.1f mm (head, torso, hands, feet)\n",
                mean(acc3.value().tracked) * 1e3, percentile(acc3.value().tracked, 0.95) * 1e3);
    std::printf("  joint error, 2 cameras: mean %.1f mm, p95 %.1f mm\n", mean(acc2.value().tracked) * 1e3,
                percentile(acc2.value().tracked, 0.95) * 1e3);
    std::printf("  joint error, 1 camera (depth from the body's size): mean %.1f mm, p95 %.1f mm\n",
                mean(acc1.value().tracked) * 1e3, percentile(acc1.value().tracked, 0.95) * 1e3);
    std::printf("  elbows and knees (IK), 3 cameras: mean %.1f mm, p95 %.1f mm\n",
                mean(acc3.value().solved) * 1e3, percentile(acc3.value().solved, 0.95) * 1e3);
    std::printf(
        "  pointing: %d of %d found; median delay from gesture start %.0f ms early, %.0f ms without; "
        "wrong targets named first: %d early, %d without\n",
        early.found, early.gestures, percentile(early.delays_s, 0.5) * 1e3,
        percentile(late.delays_s, 0.5) * 1e3, early.wrong, late.wrong);
    std::printf(
        "  pointing on the figure's own joints: %d of %d found; median delay %.0f ms early, %.0f ms "
        "without\n",
        early_truth.found, early_truth.gestures, percentile(early_truth.delays_s, 0.5) * 1e3,
        percentile(late_truth.delays_s, 0.5) * 1e3);
  }
  return 0;
}

int run_bandwidth_bench(const BandwidthBenchOptions& o) {
  const std::string rules_path = asset_dir() + "/transfer_rules/default.json";
  auto rules = symbol::load_transfer_rules(rules_path);
  if (!rules.ok()) {
    std::fprintf(stderr, "rhp bench bandwidth: %s\n", rules.error().message.c_str());
    return 1;
  }
  const symbol::Situation* situation = rules.value().situation(o.situation);
  if (!situation) {
    std::fprintf(stderr, "rhp bench bandwidth: %s has no situation \"%s\"\n", rules_path.c_str(),
                 o.situation.c_str());
    return 2;
  }
  // The session's body frames.
  std::vector<body::BodyFrame> frames;
  double source_hz = 30.0;
  std::string source = "scripted performer";
  if (!o.bvh.empty()) {
    auto clip = acquire::load_bvh(o.bvh);
    if (!clip.ok()) {
      std::fprintf(stderr, "rhp bench bandwidth: %s\n", clip.error().message.c_str());
      return 1;
    }
    for (int k = 0; k < clip.value().frame_count(); ++k) frames.push_back(clip.value().body_frame(k));
    source_hz = 1.0 / clip.value().frame_time_s();
    source = o.bvh;
  } else {
    auto session = scripted_session();
    if (!session.ok()) {
      std::fprintf(stderr, "rhp bench bandwidth: %s\n", session.error().message.c_str());
      return 1;
    }
    ScriptedPerformer& performer = *session.value().performer;
    frames.resize(static_cast<std::size_t>(performer.frame_count()));
    for (int k = 0; k < performer.frame_count(); ++k) performer.pose(k, frames[static_cast<std::size_t>(k)]);
  }
  if (frames.size() < 2) {
    std::fprintf(stderr, "rhp bench bandwidth: the session has fewer than two frames\n");
    return 1;
  }
  const double capture_hz = o.capture_hz > 0.0 ? o.capture_hz : source_hz;
  const double seconds =
      static_cast<double>(frames.back().timestamp_us - frames.front().timestamp_us) * 1e-6 + 1.0 / source_hz;

  // What the site sends: the symbolizer's edges, packed per sim tick (30 Hz)
  // as the lockstep carries them, plus raw parts where the situation says so.
  symbol::Symbolizer sym;
  (void)sym.set_view(front_row_view(5));
  std::vector<symbol::Recognized> edges;
  sym.set_situation(situation, 0, edges);
  symbol::RawPartStream raw(body::Skeleton::default_humanoid());
  constexpr double kTickHz = 30.0;
  std::int64_t tick = -1;
  std::vector<symbol::Symbol> pending;
  std::uint64_t symbol_bytes = 0, raw_bytes = 0, messages = 0, edge_count = 0;
  std::vector<std::uint8_t> bytes;
  auto flush = [&] {
    if (pending.empty()) return;
    for (std::size_t at = 0; at < pending.size(); at += symbol::kMaxSymbolsPerMessage) {
      const std::size_t n = std::min(symbol::kMaxSymbolsPerMessage, pending.size() - at);
      bytes.clear();
      BinaryWriter w(bytes);
      symbol::encode_symbols(std::span<const symbol::Symbol>(pending.data() + at, n), w);
      symbol_bytes += w.size();
      ++messages;
    }
    pending.clear();
  };
  for (const body::BodyFrame& b : frames) {
    const auto t =
        static_cast<std::int64_t>(std::floor(static_cast<double>(b.timestamp_us) * 1e-6 * kTickHz));
    if (t != tick) {
      flush();
      for (std::int64_t k = tick + 1; k <= t; ++k) raw_bytes += raw.update(*situation, k, b).size();
      tick = t;
    }
    edges.clear();
    sym.on_frame(b, edges);
    for (const auto& e : edges) pending.push_back(e.symbol);
    edge_count += edges.size();
  }
  edges.clear();
  sym.release_all(frames.back().timestamp_us, edges);
  for (const auto& e : edges) pending.push_back(e.symbol);
  edge_count += edges.size();
  flush();

  const double sent_per_s = static_cast<double>(symbol_bytes + raw_bytes) / seconds;
  const double raw_per_s = 15.0 * 3.0 * 4.0 * capture_hz;  // 15 joints x 3 float32 coordinates per frame
  if (o.json) {
    std::printf(
        "{\"benchmark\":\"bandwidth\",\"source\":\"%s\",\"situation\":\"%s\",\"seconds\":%.2f,\"capture_hz\":"
        "%.1f,"
        "\"symbol_edges\":%llu,\"symbol_messages\":%llu,\"symbol_only_bytes\":%llu,\"raw_part_bytes\":%llu,"
        "\"symbol_bytes_per_s\":%.2f,\"raw_bytes_per_s\":%.1f,\"ratio\":%.6f,\"ratio_percent\":%.4f}\n",
        source.c_str(), o.situation.c_str(), seconds, capture_hz, static_cast<unsigned long long>(edge_count),
        static_cast<unsigned long long>(messages), static_cast<unsigned long long>(symbol_bytes),
        static_cast<unsigned long long>(raw_bytes), sent_per_s, raw_per_s, sent_per_s / raw_per_s,
        100.0 * sent_per_s / raw_per_s);
  } else {
    std::printf("session: %s, %.1f s, situation %s\n", source.c_str(), seconds, o.situation.c_str());
    std::printf(
        "  symbol stream: %llu edges in %llu messages, %llu B symbols + %llu B raw parts = %.1f B/s\n",
        static_cast<unsigned long long>(edge_count), static_cast<unsigned long long>(messages),
        static_cast<unsigned long long>(symbol_bytes), static_cast<unsigned long long>(raw_bytes),
        sent_per_s);
    std::printf("  raw capture  : 15 joints x 3 x 4 B at %.0f Hz = %.0f B/s\n", capture_hz, raw_per_s);
    std::printf("  ratio        : %.3f %% (the paper reports 0.35 %%)\n", 100.0 * sent_per_s / raw_per_s);
  }
  return 0;
}

int run_capture_sim(const CaptureSimOptions& o) {
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "rhp capture-sim: cannot make %s: %s\n", o.out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  // The performance as BVH (no GL needed), then, unless --bvh-only, as video.
  {
    auto session = scripted_session(o.fps);
    if (!session.ok()) {
      std::fprintf(stderr, "rhp capture-sim: %s\n", session.error().message.c_str());
      return 1;
    }
    ScriptedPerformer& performer = *session.value().performer;
    const std::vector<ScriptedGesture> script = default_capture_script();
    if (Status st = performer.write_bvh(o.out_dir + "/performance.bvh"); !st.ok()) {
      std::fprintf(stderr, "rhp capture-sim: %s\n", st.error().message.c_str());
      return 1;
    }
    std::ofstream out(o.out_dir + "/script.jsonl");
    for (const ScriptedGesture& g : script) {
      out << "{\"action\":\"" << g.action
          << "\",\"target\":" << (g.target ? std::to_string(*g.target) : "null") << ",\"start\":" << g.start_s
          << ",\"end\":" << g.end_s << "}\n";
    }
    if (!out) {
      std::fprintf(stderr, "rhp capture-sim: cannot write %s/script.jsonl\n", o.out_dir.c_str());
      return 1;
    }
  }
  if (o.bvh_only) {
    std::printf("rhp capture-sim: performance.bvh and script.jsonl in %s\n", o.out_dir.c_str());
    return 0;
  }
  auto loop = render_loop(o.cameras, 0, o.fps);
  if (!loop.ok()) {
    std::fprintf(stderr, "rhp capture-sim: %s\n", loop.error().message.c_str());
    return 1;
  }
  const LoopFrames& f = loop.value();
  for (int c = 0; c < o.cameras; ++c) {
    const std::string path = o.out_dir + "/camera" + std::to_string(c) + ".avi";
    auto rec = acquire::VideoRecorder::open(path, f.width, f.height, f.fps);
    if (!rec.ok()) {
      std::fprintf(stderr, "rhp capture-sim: %s\n", rec.error().message.c_str());
      return 1;
    }
    for (std::size_t k = 0; k < f.images.size(); ++k) {
      if (Status st =
              rec.value().write(views_of(f, static_cast<int>(k), o.cameras)[static_cast<std::size_t>(c)]);
          !st.ok()) {
        std::fprintf(stderr, "rhp capture-sim: %s\n", st.error().message.c_str());
        return 1;
      }
    }
  }
  if (Status st = acquire::save_cameras(o.out_dir + "/cameras.yaml", f.cameras); !st.ok()) {
    std::fprintf(stderr, "rhp capture-sim: %s\n", st.error().message.c_str());
    return 1;
  }
  std::printf(
      "rhp capture-sim: %zu frames from %d cameras in %s (camera<N>.avi, cameras.yaml, performance.bvh, "
      "script.jsonl)\n",
      f.images.size(), o.cameras, o.out_dir.c_str());
  return 0;
}

}  // namespace rhp::app
