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
namespace {

int usage() {
  std::fprintf(
      stderr,
      "usage: rhp bench runtime [--avatars N] [--json] [--min-time SECONDS] [--l2m incremental|full]\n"
      "          [--load typical|busy]\n"
      "          [--behavior FILE] [--motion FILE]\n"
      "  Cost of one avatar-frame (planner tick + motion generation + buffer/fusion +\n"
      "  local-to-model, 55-bone humanoid) and heap allocations per steady frame.\n"
      "usage: rhp bench palette [--avatars N] [--packs human,robot,fish] [--json] [--min-time SECONDS]\n"
      "  CPU time per frame to retarget every avatar's pose onto its pack's skeleton\n"
      "  and compute its skinning palette.\n"
      "usage: rhp bench packs [--json]\n"
      "  Load time (median of 9) and heap held by each bundled avatar pack.\n"
      "usage: rhp bench render [--scene stage|classroom] [--count N] [--size WxH] [--json] ...\n"
      "  Frames per second offscreen (see rhp render --help for the scene options).\n");
  return 2;
}

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t comma = s.find(',', start);
    const std::size_t end = comma == std::string::npos ? s.size() : comma;
    if (end > start) out.push_back(s.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

bool parse_int(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 1 || v > 1000000) return false;
  out = static_cast<int>(v);
  return true;
}

int run_palette_bench(const std::vector<std::string>& args);
int run_packs_bench(const std::vector<std::string>& args);

}  // namespace

int run_bench(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "palette") return run_palette_bench(args);
  if (!args.empty() && args[0] == "packs") return run_packs_bench(args);
  if (!args.empty() && args[0] == "render") return run_render_bench(args);
  if (args.empty() || args[0] != "runtime") return usage();
  bench::RuntimeBenchConfig config;
  config.behavior_path = asset_dir() + "/behavior/default.json";
  config.motion_path = asset_dir() + "/motion/humanoid.json";
  config.allocation_count = allocation_count;
  bool json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--json") {
      json = true;
    } else if (a == "--avatars" && has_value) {
      if (!parse_int(args[++i], config.avatars)) {
        std::fprintf(stderr, "rhp bench: --avatars wants a count from 1 to 1000000, got '%s'\n",
                     args[i].c_str());
        return 2;
      }
    } else if (a == "--min-time" && has_value) {
      config.min_time_s = std::strtod(args[++i].c_str(), nullptr);
      if (!(config.min_time_s > 0.0)) {
        std::fprintf(stderr, "rhp bench: --min-time wants seconds > 0\n");
        return 2;
      }
    } else if (a == "--l2m" && has_value) {
      const std::string& mode = args[++i];
      if (mode != "incremental" && mode != "full") return usage();
      config.incremental_local_to_model = mode == "incremental";
    } else if (a == "--load" && has_value) {
      const std::string& load = args[++i];
      if (load != "typical" && load != "busy") return usage();
      config.busy = load == "busy";
    } else if (a == "--behavior" && has_value) {
      config.behavior_path = args[++i];
    } else if (a == "--motion" && has_value) {
      config.motion_path = args[++i];
    } else {
      return usage();
    }
  }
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

namespace {

int run_palette_bench(const std::vector<std::string>& args) {
  bench::PaletteBenchConfig config;
  config.allocation_count = allocation_count;
  std::vector<std::string> names = {"human", "robot", "fish"};
  bool json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_value = i + 1 < args.size();
    if (a == "--json") {
      json = true;
    } else if (a == "--avatars" && has_value) {
      if (!parse_int(args[++i], config.avatars)) return usage();
    } else if (a == "--packs" && has_value) {
      names = split_commas(args[++i]);
    } else if (a == "--min-time" && has_value) {
      config.min_time_s = std::strtod(args[++i].c_str(), nullptr);
      if (!(config.min_time_s > 0.0)) return usage();
    } else {
      return usage();
    }
  }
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
    std::printf("{\"benchmark\":\"palette\",\"avatars\":%d,\"joints\":%zu,\"frames\":%lld,"
                "\"us_per_frame\":%.2f,\"allocs_per_frame\":%.3f}\n",
                r.avatars, r.joints_per_frame, static_cast<long long>(r.frames), r.us_per_frame,
                r.allocs_per_frame);
  } else {
    std::printf("palette: %d avatars (%zu joints in all), %lld frames\n", r.avatars, r.joints_per_frame,
                static_cast<long long>(r.frames));
    std::printf("  %.2f us per frame for all avatars (retarget + skinning palette), %.3f allocations per frame\n",
                r.us_per_frame, r.allocs_per_frame);
  }
  return 0;
}

int run_packs_bench(const std::vector<std::string>& args) {
  bool json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--json")
      json = true;
    else
      return usage();
  }
  auto models = load_site_models();
  if (!models.ok()) {
    std::fprintf(stderr, "rhp bench: %s\n", models.error().message.c_str());
    return 1;
  }
  bench::PackLoadConfig config;
  config.context = models.value().pack_context();
  config.live_heap_bytes = live_heap_bytes;
  for (const char* name : {"human", "robot", "fish"}) config.folders.push_back(asset_dir() + "/avatars/" + name);
  std::vector<bench::PackLoadResult> results;
  std::string error;
  if (!bench::run_pack_load_bench(config, results, error)) {
    std::fprintf(stderr, "rhp bench: %s\n", error.c_str());
    return 1;
  }
  for (const auto& r : results) {
    if (json)
      std::printf("{\"benchmark\":\"pack_load\",\"pack\":\"%s\",\"file_bytes\":%zu,\"joints\":%zu,"
                  "\"vertices\":%zu,\"load_ms_median\":%.3f,\"heap_bytes\":%zu}\n",
                  r.name.c_str(), r.figure_file_bytes, r.joints, r.vertices, r.ms_median, r.heap_bytes);
    else
      std::printf("%-6s  %7.1f KiB file, %3zu joints, %6zu vertices: load %.2f ms (median of %d), heap %.1f KiB\n",
                  r.name.c_str(), static_cast<double>(r.figure_file_bytes) / 1024.0, r.joints, r.vertices,
                  r.ms_median, config.repeats, static_cast<double>(r.heap_bytes) / 1024.0);
  }
  return 0;
}

}  // namespace

}  // namespace rhp::app
