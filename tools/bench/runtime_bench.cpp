#include "tools/bench/runtime_bench.h"

#include <benchmark/benchmark.h>

#include <array>
#include <bit>
#include <memory>
#include <vector>

#include "rhp/behavior/action_planner.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/body/pose.h"
#include "rhp/motion/avatar_motion.h"
#include "rhp/motion/motion_model.h"
#include "tools/bench/bench_support.h"

namespace rhp::bench {
namespace {

constexpr int kCycleTicks = 240;

// The symbols avatar `i` sends on `tick`: a 8 s cycle of walking, pointing
// while walking, a head turn, hands up, and a quiet stretch, offset per avatar
// so the load is spread over frames as in a real room.
int symbols_for(int avatar, int avatars, std::int32_t tick, std::array<symbol::Symbol, 4>& out) {
  const int phase = (tick + avatar * 37) % kCycleTicks;
  const auto other = static_cast<symbol::ParticipantId>((avatar + 1 + phase / kCycleTicks) %
                                                        std::min(avatars, symbol::kMaxParticipants));
  int n = 0;
  if (phase < 120 && phase % 15 == 0) {
    out[n++] = symbol::Symbol::walking(static_cast<std::int16_t>(phase), 0, 60, 0);
  }
  if (phase == 120) out[n++] = symbol::Symbol::walking(120, 0, 0, 0).released();
  if (phase == 20) out[n++] = symbol::Symbol::pointing_at(other);
  if (phase == 80) out[n++] = symbol::Symbol::pointing_at(other).released();
  if (phase == 100) out[n++] = symbol::Symbol::head_turn_to(other);
  if (phase == 140) out[n++] = symbol::Symbol::head_turn_to(other).released();
  if (phase == 150) out[n++] = symbol::Symbol::hands_up();
  if (phase == 190) out[n++] = symbol::Symbol::hands_up().released();
  return n;
}

// The busy load: walking never stops, and pointing and head turns start and
// end every 20 ticks, so legs, right arm, right hand and head move on most frames.
int busy_symbols_for(int avatar, int avatars, std::int32_t tick, std::array<symbol::Symbol, 4>& out) {
  const int phase = (tick + avatar * 7) % 40;
  const auto other = static_cast<symbol::ParticipantId>((avatar + 1 + tick / 40) %
                                                        std::min(avatars, symbol::kMaxParticipants));
  int n = 0;
  if (tick % 15 == 0) out[n++] = symbol::Symbol::walking(static_cast<std::int16_t>(tick % 1000), 0, 60, 0);
  if (phase == 0) out[n++] = symbol::Symbol::pointing_at(other);
  if (phase == 10) out[n++] = symbol::Symbol::pointing_at(other).released();
  if (phase == 20) out[n++] = symbol::Symbol::head_turn_to(other);
  if (phase == 30) out[n++] = symbol::Symbol::head_turn_to(other).released();
  return n;
}

struct Avatar {
  Avatar(const behavior::BehaviorModel& behavior, const motion::MotionModel& motion_model,
         const body::Skeleton& skeleton, std::uint64_t seed)
      : planner(behavior, seed), motion(motion_model, skeleton), pose(body::Pose::identity()) {}
  behavior::ActionPlanner planner;
  motion::AvatarMotion motion;
  body::Pose pose;
  std::array<body::ModelTransform, body::kBoneCount> model{};
  body::IncrementalLocalToModel incremental;
  std::array<Fixed, behavior::kMaxMentalParameters> mental{};
};

struct World {
  behavior::BehaviorModel behavior;
  motion::MotionModel motion_model;
  std::vector<std::unique_ptr<Avatar>> avatars;
  std::vector<glm::vec3> seats;
  std::int32_t tick = 0;
  std::uint64_t events = 0;
  std::uint64_t driven_bones = 0;
  std::uint64_t recomputed_bones = 0;
  bool incremental = true;
  bool busy = false;

  // One frame of every avatar. Allocation-free once the world is built.
  void frame() {
    const auto& skeleton = body::Skeleton::default_humanoid();
    const motion::TargetLayout layout{seats};
    std::array<symbol::Symbol, 4> symbols;
    behavior::ActionEvents planned;
    const int n = static_cast<int>(avatars.size());
    for (int i = 0; i < n; ++i) {
      Avatar& a = *avatars[i];
      const int count = busy ? busy_symbols_for(i, n, tick, symbols) : symbols_for(i, n, tick, symbols);
      a.planner.advance(
          tick, std::span<const symbol::Symbol>(symbols.data(), static_cast<std::size_t>(count)), planned);
      const std::size_t mental_count = behavior.mental_parameters().size();
      for (std::size_t k = 0; k < mental_count; ++k) a.mental[k] = a.planner.mental(k);
      for (const auto& e : planned)
        a.motion.apply(e, layout, std::span<const Fixed>(a.mental.data(), mental_count));
      events += planned.size();
      a.motion.evaluate(static_cast<double>(tick), a.pose);
      driven_bones += static_cast<std::uint64_t>(std::popcount(a.motion.buffer().driven_bones()));
      if (incremental) {
        const auto model = a.incremental.update(skeleton, a.pose);
        recomputed_bones += static_cast<std::uint64_t>(std::popcount(a.incremental.last_recomputed()));
        benchmark::DoNotOptimize(model[body::kBoneCount - 1]);
      } else {
        body::local_to_model(skeleton, a.pose, a.model);
        recomputed_bones += body::kBoneCount;
        benchmark::DoNotOptimize(a.model[body::kBoneCount - 1]);
      }
    }
    ++tick;
  }
};

}  // namespace

bool run_runtime_bench(const RuntimeBenchConfig& config, RuntimeBenchResult& result, std::string& error) {
  auto behavior = behavior::load_behavior_model(config.behavior_path);
  if (!behavior) {
    error = behavior.error().message;
    return false;
  }
  auto world = std::make_unique<World>();
  world->behavior = std::move(*behavior);
  world->incremental = config.incremental_local_to_model;
  world->busy = config.busy;
  auto motion_model = motion::load_motion_model(config.motion_path, world->behavior);
  if (!motion_model) {
    error = motion_model.error().message;
    return false;
  }
  world->motion_model = std::move(*motion_model);
  // Participants stand on a circle of 3 m around each avatar's origin.
  for (int p = 0; p < symbol::kMaxParticipants; ++p) {
    const float a = 6.2831853f * static_cast<float>(p) / symbol::kMaxParticipants;
    world->seats.emplace_back(3.0f * std::sin(a), 1.4f, 3.0f * std::cos(a));
  }
  for (int i = 0; i < config.avatars; ++i) {
    world->avatars.push_back(std::make_unique<Avatar>(world->behavior, world->motion_model,
                                                      body::Skeleton::default_humanoid(), 1000u + i));
  }
  // Warm up a full cycle so every buffer has been through every action.
  for (int t = 0; t < 2 * kCycleTicks; ++t) world->frame();

  std::int64_t frames = 0;
  std::uint64_t allocations = 0;
  std::uint64_t events = 0;
  std::uint64_t driven = 0;
  std::uint64_t recomputed = 0;
  const double seconds =
      run_one_benchmark("runtime/avatar_frames", config.min_time_s, [&](benchmark::State& state) {
        const std::uint64_t allocs_before = config.allocation_count ? config.allocation_count() : 0;
        const std::uint64_t events_before = world->events;
        const std::uint64_t driven_before = world->driven_bones;
        const std::uint64_t recomputed_before = world->recomputed_bones;
        for (auto _ : state) world->frame();
        const std::uint64_t allocs_after = config.allocation_count ? config.allocation_count() : 0;
        frames = static_cast<std::int64_t>(state.iterations());
        allocations = allocs_after - allocs_before;
        events = world->events - events_before;
        driven = world->driven_bones - driven_before;
        recomputed = world->recomputed_bones - recomputed_before;
        state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(world->avatars.size()));
      });

  if (frames <= 0) {
    error = "benchmark did not run";
    return false;
  }
  result.avatars = config.avatars;
  result.bones = body::kBoneCount;
  result.frames = frames;
  result.ns_per_avatar_frame = seconds * 1e9 / (static_cast<double>(frames) * config.avatars);
  result.allocs_per_frame = static_cast<double>(allocations) / static_cast<double>(frames);
  result.events_per_avatar_second =
      static_cast<double>(events) * 30.0 / (static_cast<double>(frames) * config.avatars);
  result.driven_bones_per_avatar =
      static_cast<double>(driven) / (static_cast<double>(frames) * config.avatars);
  result.recomputed_bones_per_avatar =
      static_cast<double>(recomputed) / (static_cast<double>(frames) * config.avatars);
  return true;
}

}  // namespace rhp::bench
