// `rhp bench runtime [--avatars N] [--json] [--min-time S]`
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "game/app/alloc_counter.h"
#include "game/app/commands.h"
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
      "  local-to-model, 55-bone humanoid) and heap allocations per steady frame.\n");
  return 2;
}

bool parse_int(const std::string& s, int& out) {
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v < 1 || v > 1000000) return false;
  out = static_cast<int>(v);
  return true;
}

}  // namespace

int run_bench(const std::vector<std::string>& args) {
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

}  // namespace rhp::app
