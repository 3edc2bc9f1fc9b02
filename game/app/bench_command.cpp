// `rhp bench runtime|palette|packs ...`: the benchmarks of tools/bench.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "game/app/alloc_counter.h"
#include "game/app/commands.h"
#include "game/app/site_assets.h"
#include "tools/bench/figure_bench.h"
#include "tools/bench/runtime_bench.h"

namespace rhp::app {

int run_runtime_bench(const RuntimeBenchOptions& o) {
  bench::RuntimeBenchConfig config;
  config.avatars = o.avatars;
  config.min_time_s = o.min_time_s;
  config.incremental_local_to_model = o.l2m == "incremental";
  config.busy = o.load == "busy";
  config.behavior_path = o.behavior_path.empty() ? asset_dir() + "/behavior/default.json" : o.behavior_path;
  config.motion_path = o.motion_path.empty() ? asset_dir() + "/motion/humanoid.json" : o.motion_path;
  config.allocation_count = allocation_count;
  const bool json = o.json;
  bench::RuntimeBenchResult r;
  std::string error;
  if (!bench::run_runtime_bench(config, r, error)) {
    std::fprintf(stderr, "rhp bench: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    std::printf(
        "{\"benchmark\":\"runtime\",\"avatars\":%d,\"bones\":%d,\"frames\":%lld,"
        "\"ns_per_avatar_frame\":%.1f,\"allocs_per_frame\":%.3f,\"events_per_avatar_second\":%.2f,\"driven_"
        "bones_per_avatar\":%.1f,"
        "\"load\":\"%s\",\"local_to_model\":\"%s\",\"recomputed_bones_per_avatar\":%.1f}\n",
        r.avatars, r.bones, static_cast<long long>(r.frames), r.ns_per_avatar_frame, r.allocs_per_frame,
        r.events_per_avatar_second, r.driven_bones_per_avatar, config.busy ? "busy" : "typical",
        config.incremental_local_to_model ? "incremental" : "full", r.recomputed_bones_per_avatar);
  } else {
    std::printf("runtime: %d avatars x %d bones, %s load, %lld frames\n", r.avatars, r.bones,
                config.busy ? "busy" : "typical", static_cast<long long>(r.frames));
    std::printf("  %.1f ns per avatar-frame (planner + motion + buffer/fusion + local-to-model)\n",
                r.ns_per_avatar_frame);
    std::printf("  %.3f heap allocations per frame\n", r.allocs_per_frame);
    std::printf("  %.2f planner events per avatar-second, %.1f bones driven by motions per avatar-frame\n",
                r.events_per_avatar_second, r.driven_bones_per_avatar);
    std::printf("  local-to-model %s: %.1f of %d bones recomputed per avatar-frame\n",
                config.incremental_local_to_model ? "incremental" : "full", r.recomputed_bones_per_avatar,
                r.bones);
  }
  return 0;
}

int run_palette_bench(const PaletteBenchOptions& o) {
  bench::PaletteBenchConfig config;
  config.allocation_count = allocation_count;
  config.avatars = o.avatars;
  config.min_time_s = o.min_time_s;
  const std::vector<std::string>& names = o.packs;
  const bool json = o.json;
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp bench: %s\n", models.error().message.c_str());
    return 1;
  }
  auto library = load_pack_library(models.value());
  if (!library.ok()) {
    std::fprintf(stderr, "rhp bench: %s\n", library.error().message.c_str());
    return 1;
  }
  for (const auto& name : names) {
    const auto* pack = library.value().find(name);
    if (pack == nullptr) {
      std::fprintf(stderr, "rhp bench: no avatar pack \"%s\"\n", name.c_str());
      return 1;
    }
    config.packs.push_back(pack);
  }
  config.behavior = models.value().behavior.get();
  bench::PaletteBenchResult r;
  std::string error;
  if (!bench::run_palette_bench(config, r, error)) {
    std::fprintf(stderr, "rhp bench: %s\n", error.c_str());
    return 1;
  }
  if (json) {
    std::printf(
        "{\"benchmark\":\"palette\",\"avatars\":%d,\"joints\":%zu,\"frames\":%lld,"
        "\"us_per_frame\":%.2f,\"allocs_per_frame\":%.3f}\n",
        r.avatars, r.joints_per_frame, static_cast<long long>(r.frames), r.us_per_frame, r.allocs_per_frame);
  } else {
    std::printf("palette: %d avatars (%zu joints in all), %lld frames\n", r.avatars, r.joints_per_frame,
                static_cast<long long>(r.frames));
    std::printf(
        "  %.2f us per frame for all avatars (retarget + skinning palette), %.3f allocations per frame\n",
        r.us_per_frame, r.allocs_per_frame);
  }
  return 0;
}

int run_packs_bench(const PacksBenchOptions& o) {
  const bool json = o.json;
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp bench: %s\n", models.error().message.c_str());
    return 1;
  }
  bench::PackLoadConfig config;
  config.context = models.value().pack_context();
  config.live_heap_bytes = live_heap_bytes;
  for (const char* name : {"human", "robot", "fish"})
    config.folders.push_back(asset_dir() + "/avatars/" + name);
  std::vector<bench::PackLoadResult> results;
  std::string error;
  if (!bench::run_pack_load_bench(config, results, error)) {
    std::fprintf(stderr, "rhp bench: %s\n", error.c_str());
    return 1;
  }
  for (const auto& r : results) {
    if (json)
      std::printf(
          "{\"benchmark\":\"pack_load\",\"pack\":\"%s\",\"file_bytes\":%zu,\"joints\":%zu,"
          "\"vertices\":%zu,\"load_ms_median\":%.3f,\"heap_bytes\":%zu}\n",
          r.name.c_str(), r.figure_file_bytes, r.joints, r.vertices, r.ms_median, r.heap_bytes);
    else
      std::printf(
          "%-6s  %7.1f KiB file, %3zu joints, %6zu vertices: load %.2f ms (median of %d), heap %.1f KiB\n",
          r.name.c_str(), static_cast<double>(r.figure_file_bytes) / 1024.0, r.joints, r.vertices,
          r.ms_median, config.repeats, static_cast<double>(r.heap_bytes) / 1024.0);
  }
  return 0;
}

}  // namespace rhp::app
