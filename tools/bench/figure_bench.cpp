#include "tools/bench/figure_bench.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include "game/present/avatar_presenter.h"
#include "tools/bench/bench_support.h"

namespace rhp::bench {
namespace {

constexpr int kCycleTicks = 240;

behavior::ActionEvent event(const behavior::BehaviorModel& model, const char* action, behavior::Phase phase,
                            std::int32_t tick) {
  behavior::ActionEvent e;
  e.tick = tick;
  e.action = *model.find(action);
  e.phase = phase;
  e.parts = model.action(e.action).parts;
  e.duration_ticks = 12;
  return e;
}

// One pack's poses over an 8 s cycle of gestures, from its own motion model.
std::vector<body::Pose> pose_cycle(const game::present::AvatarPack& pack,
                                   const behavior::BehaviorModel& model) {
  motion::AvatarMotion motion(*pack.motion, body::Skeleton::default_humanoid());
  const std::vector<glm::vec3> seats = {{2.0f, 1.4f, 2.0f}, {-2.0f, 1.4f, 2.0f}, {0.0f, 1.4f, 3.0f}};
  motion::TargetLayout layout{seats};
  std::vector<body::Pose> poses(kCycleTicks);
  for (int t = 0; t < kCycleTicks; ++t) {
    using behavior::Phase;
    if (t == 10) {
      auto e = event(model, "pointing", Phase::outward, t);
      e.from_symbol = true;
      e.symbol = symbol::Symbol::pointing_at(1);
      motion.apply(e, layout, {});
    }
    if (t == 70) motion.apply(event(model, "pointing", Phase::homeward, t), layout, {});
    if (t == 100) motion.apply(event(model, "hands_up", Phase::outward, t), layout, {});
    if (t == 160) motion.apply(event(model, "hands_up", Phase::homeward, t), layout, {});
    if (t == 170) {
      auto e = event(model, "head_turn", Phase::outward, t);
      e.from_symbol = true;
      e.symbol = symbol::Symbol::head_turn_to(2);
      motion.apply(e, layout, {});
    }
    if (t == 220) motion.apply(event(model, "head_turn", Phase::homeward, t), layout, {});
    motion.evaluate(t, poses[static_cast<std::size_t>(t)]);
  }
  return poses;
}

}  // namespace

bool run_palette_bench(const PaletteBenchConfig& config, PaletteBenchResult& result, std::string& error) {
  if (config.packs.empty() || config.behavior == nullptr) {
    error = "palette bench needs packs and a behavior model";
    return false;
  }
  std::vector<std::vector<body::Pose>> cycles;
  for (const auto* pack : config.packs) cycles.push_back(pose_cycle(*pack, *config.behavior));
  std::vector<game::present::AvatarPresenter> avatars;
  std::size_t joints = 0;
  for (int i = 0; i < config.avatars; ++i) {
    const auto& pack = *config.packs[static_cast<std::size_t>(i) % config.packs.size()];
    auto presenter = game::present::AvatarPresenter::create(pack);
    if (!presenter.ok()) {
      error = presenter.error().message;
      return false;
    }
    avatars.push_back(std::move(presenter).value());
    joints += pack.figure->joints().size();
  }
  std::int64_t frames = 0;
  std::uint64_t allocations = 0;
  int tick = 0;
  const double seconds =
      run_one_benchmark("figure/palettes", config.min_time_s, [&](benchmark::State& state) {
        const std::uint64_t before = config.allocation_count ? config.allocation_count() : 0;
        for (auto _ : state) {
          for (std::size_t i = 0; i < avatars.size(); ++i) {
            const auto& cycle = cycles[i % cycles.size()];
            avatars[i].set_pose(
                cycle[static_cast<std::size_t>(tick + static_cast<int>(i) * 37) % cycle.size()]);
            benchmark::DoNotOptimize(avatars[i].palette().data());
          }
          tick = (tick + 1) % kCycleTicks;
        }
        frames = static_cast<std::int64_t>(state.iterations());
        allocations = (config.allocation_count ? config.allocation_count() : 0) - before;
      });
  if (frames <= 0) {
    error = "benchmark did not run";
    return false;
  }
  result.avatars = config.avatars;
  result.joints_per_frame = joints;
  result.frames = frames;
  result.us_per_frame = seconds * 1e6 / static_cast<double>(frames);
  result.allocs_per_frame = static_cast<double>(allocations) / static_cast<double>(frames);
  return true;
}

bool run_pack_load_bench(const PackLoadConfig& config, std::vector<PackLoadResult>& results,
                         std::string& error) {
  for (const auto& folder : config.folders) {
    PackLoadResult r;
    std::vector<double> ms;
    for (int i = 0; i < std::max(1, config.repeats); ++i) {
      const std::size_t heap_before = config.live_heap_bytes ? config.live_heap_bytes() : 0;
      const auto start = std::chrono::steady_clock::now();
      auto report =
          std::make_unique<game::present::PackReport>(game::present::check_pack(folder, config.context));
      const auto stop = std::chrono::steady_clock::now();
      if (!report->pack) {
        error = folder + ": " + (report->problems.empty() ? "refused" : report->problems.front());
        return false;
      }
      // What the loaded pack holds: drop the report's text, keep the pack.
      auto pack = std::make_unique<game::present::AvatarPack>(std::move(*report->pack));
      report.reset();
      const std::size_t heap_after = config.live_heap_bytes ? config.live_heap_bytes() : 0;
      ms.push_back(std::chrono::duration<double, std::milli>(stop - start).count());
      r.name = pack->manifest.name;
      r.figure_file_bytes = pack->figure_bytes;
      r.joints = pack->figure->joints().size();
      r.vertices = 0;
      for (const auto& m : pack->figure->skinned_meshes()) r.vertices += m.positions.size();
      for (const auto& m : pack->figure->rigid_meshes()) r.vertices += m.positions.size();
      // The shared humanoid motion model is not the pack's: it was live before.
      r.heap_bytes = heap_after > heap_before ? heap_after - heap_before : 0;
    }
    std::sort(ms.begin(), ms.end());
    r.ms_median = ms[ms.size() / 2];
    results.push_back(r);
  }
  return true;
}

}  // namespace rhp::bench
