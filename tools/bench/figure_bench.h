// tools/bench — the figure benchmarks behind `rhp bench palette` and
// `rhp bench packs`: skinning palettes per frame for a room of avatars
// (retarget of a normalised pose onto each pack's skeleton + palette), and
// what loading each avatar pack costs in time and heap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "game/present/avatar_pack.h"

namespace rhp::bench {

struct PaletteBenchConfig {
  int avatars = 40;
  // Avatars cycle through these packs (each must be loaded, with a motion model).
  std::vector<const game::present::AvatarPack*> packs;
  const behavior::BehaviorModel* behavior = nullptr;
  double min_time_s = 1.0;
  std::function<std::uint64_t()> allocation_count;
};

struct PaletteBenchResult {
  int avatars = 0;
  std::size_t joints_per_frame = 0;  // summed over the avatars
  std::int64_t frames = 0;
  double us_per_frame = 0.0;  // all avatars' palettes for one frame
  double allocs_per_frame = 0.0;
};

// Poses come from each pack's own motion model playing a cycle of pointing,
// hands up and head turns (made before timing starts); the timed part is
// retarget + palette for every avatar.
bool run_palette_bench(const PaletteBenchConfig& config, PaletteBenchResult& result, std::string& error);

struct PackLoadResult {
  std::string name;
  std::size_t figure_file_bytes = 0;
  std::size_t joints = 0;
  std::size_t vertices = 0;
  double ms_median = 0.0;      // check_pack (read, parse, validate, map, motion model)
  std::size_t heap_bytes = 0;  // live heap held by the loaded pack
};

struct PackLoadConfig {
  std::vector<std::string> folders;
  game::present::PackContext context;
  int repeats = 9;
  std::function<std::size_t()> live_heap_bytes;  // the process's live heap (the `rhp` binary counts it)
};

bool run_pack_load_bench(const PackLoadConfig& config, std::vector<PackLoadResult>& results,
                         std::string& error);

}  // namespace rhp::bench
