// tools/bench — the avatar runtime benchmark behind `rhp bench runtime`: N
// avatars, each with its own action planner and motion generator, fed a
// cycling stream of symbols; one benchmark iteration is one frame of all N
// (planner tick + motion generation + buffer/fusion + local-to-model).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace rhp::bench {

struct RuntimeBenchConfig {
  int avatars = 1000;
  std::string behavior_path;
  std::string motion_path;
  double min_time_s = 2.0;
  // Local-to-model: recompute only changed bones and their descendants
  // (body::IncrementalLocalToModel, what the game uses) or all 55 every frame.
  bool incremental_local_to_model = true;
  // typical: an 8 s cycle of gestures with quiet stretches; busy: every avatar
  // walks all the time while its right arm and head never stop moving.
  bool busy = false;
  // Reads the process's heap allocation count (the `rhp` binary counts them).
  std::function<std::uint64_t()> allocation_count;
};

struct RuntimeBenchResult {
  int avatars = 0;
  int bones = 0;
  double ns_per_avatar_frame = 0.0;
  double allocs_per_frame = 0.0;
  std::int64_t frames = 0;
  double events_per_avatar_second = 0.0;     // planner events, at 30 frames per second
  double driven_bones_per_avatar = 0.0;      // bones a motion drove, on average
  double recomputed_bones_per_avatar = 0.0;  // bones local-to-model recomputed, on average
};

// Runs through Google Benchmark; returns an error message on failure (a model
// file that does not load) in `error`.
bool run_runtime_bench(const RuntimeBenchConfig& config, RuntimeBenchResult& result, std::string& error);

}  // namespace rhp::bench
