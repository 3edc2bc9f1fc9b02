#include "rhp/motion/avatar_motion.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <new>
#include <vector>

#include "rhp/behavior/action_planner.h"
#include "rhp/motion/aim.h"
#include "test_support.h"

// Every heap allocation of this test binary is counted, so a test can show
// that a steady frame allocates nothing.
namespace {
std::atomic<std::uint64_t> g_allocations{0};
void* counted(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace
void* operator new(std::size_t size) { return counted(size); }
void* operator new[](std::size_t size) { return counted(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rhp::motion {
namespace {

using behavior::ActionEvent;
using behavior::ActionEvents;
using behavior::Phase;
using body::Bone;
using test::default_behavior;
using test::default_motion;
using test::degrees_between;
using test::id_of;
using test::kDeg;

const body::Skeleton& skeleton() { return body::Skeleton::default_humanoid(); }

using Transforms = std::array<body::ModelTransform, body::kBoneCount>;
Transforms model_of(const body::Pose& pose) {
  Transforms xf;
  body::local_to_model(skeleton(), pose, xf);
  return xf;
}
glm::vec3 tip_of(const Transforms& xf, Bone b) {
  const auto& t = xf[body::index(b)];
  return t.translation + t.rotation * skeleton().rest_offset[body::index(b)];
}
float degrees_between_vectors(const glm::vec3& a, const glm::vec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)) / kDeg;
}

// Participants on a 3 m circle at standing head height; P0 straight ahead.
std::vector<glm::vec3> seats() {
  std::vector<glm::vec3> s;
  for (int p = 0; p < 8; ++p) {
    const float a = 2.0f * test::kPi * static_cast<float>(p) / 8.0f;
    s.emplace_back(3.0f * std::sin(a), 1.5f, 3.0f * std::cos(a));
  }
  return s;
}

// A planner and an avatar driven together, one tick at a time.
struct Rig {
  explicit Rig(std::uint64_t seed = 7)
      : planner(default_behavior(), seed),
        avatar(default_motion(), skeleton()),
        pose(body::Pose::identity()) {}

  // Plans `tick` from `symbols`, applies every event (or those `keep` accepts), evaluates.
  template <typename Keep>
  const ActionEvents& step(std::int32_t tick, std::span<const symbol::Symbol> symbols, Keep keep) {
    planner.advance(tick, symbols, events);
    std::array<Fixed, behavior::kMaxMentalParameters> mental{};
    const std::size_t n = default_behavior().mental_parameters().size();
    for (std::size_t k = 0; k < n; ++k) mental[k] = planner.mental(k);
    for (const ActionEvent& e : events) {
      if (keep(e)) avatar.apply(e, TargetLayout{layout}, std::span<const Fixed>(mental.data(), n));
    }
    avatar.evaluate(static_cast<double>(tick), pose);
    return events;
  }
  const ActionEvents& step(std::int32_t tick, std::span<const symbol::Symbol> symbols = {}) {
    return step(tick, symbols, [](const ActionEvent&) { return true; });
  }

  behavior::ActionPlanner planner;
  AvatarMotion avatar;
  body::Pose pose;
  ActionEvents events;
  std::vector<glm::vec3> layout = seats();
};

ActionEvent event(std::string_view action, Phase phase, std::int32_t tick) {
  const auto id = id_of(default_behavior(), action);
  const behavior::Action& a = default_behavior().action(id);
  ActionEvent e;
  e.tick = tick;
  e.action = id;
  e.phase = phase;
  e.parts = a.parts;
  e.duration_ticks = phase == Phase::outward ? a.durations.outward : a.durations.homeward;
  return e;
}

TEST(AvatarMotion, StartsInTheNeutralPosture) {
  AvatarMotion avatar(default_motion(), skeleton());
  body::Pose pose = body::Pose::identity();
  avatar.evaluate(0.0, pose);
  for (int i = 0; i < body::kBoneCount; ++i)
    EXPECT_EQ(pose.rotation[i], default_motion().neutral().rotation[i]);
}

TEST(AvatarMotion, PointingAtAParticipantAimsTheArmAtThem) {
  const std::vector<glm::vec3> layout = seats();
  for (int target_index : {0, 1, 2, 6, 7}) {
    const auto target = static_cast<symbol::ParticipantId>(target_index);
    Rig rig;
    const symbol::Symbol point = symbol::Symbol::pointing_at(target);
    const auto& events = rig.step(0, std::span<const symbol::Symbol>(&point, 1));
    ASSERT_EQ(events.size(), 1u);
    ASSERT_EQ(events[0].phase, Phase::outward);
    const std::int32_t end = events[0].duration_ticks - 1;
    for (std::int32_t t = 1; t <= end; ++t) rig.step(t);
    const Transforms xf = model_of(rig.pose);
    const glm::vec3 shoulder = xf[body::index(Bone::right_upper_arm)].translation;
    const glm::vec3 pointing = tip_of(xf, Bone::right_index_distal) - shoulder;
    EXPECT_LT(degrees_between_vectors(pointing, layout[target] - shoulder), 3.0f) << "P" << int(target);
  }
}

TEST(AvatarMotion, PointingTowardADirectionAimsTheArm) {
  AvatarMotion avatar(default_motion(), skeleton());
  ActionEvent e = event("pointing", Phase::outward, 0);
  e.from_symbol = true;
  e.symbol = symbol::Symbol::pointing_toward(-90, 60, 60);
  avatar.apply(e, {}, {});
  body::Pose pose;
  avatar.evaluate(e.duration_ticks - 1, pose);
  const Transforms xf = model_of(pose);
  const glm::vec3 pointing =
      tip_of(xf, Bone::right_index_distal) - xf[body::index(Bone::right_upper_arm)].translation;
  EXPECT_LT(degrees_between_vectors(pointing, {-90.0f, 60.0f, 60.0f}), 3.0f);
}

TEST(AvatarMotion, PointingWithoutATargetKeepsTheAuthoredPosture) {
  AvatarMotion avatar(default_motion(), skeleton());
  ActionEvent e = event("pointing", Phase::outward, 0);
  e.from_symbol = true;
  e.symbol = symbol::Symbol::pointing_at(12);  // not in the (empty) layout
  const Motion m = avatar.generate(e, {}, {});
  EXPECT_TRUE(m.aimed.empty());
  avatar.apply(e, {}, {});
  body::Pose pose;
  avatar.evaluate(20.0, pose);
  const MotionClip& clip = default_motion().action(e.action).outward;
  const auto keys = clip.keys(*clip.channel(Bone::right_upper_arm));
  EXPECT_EQ(pose[Bone::right_upper_arm], keys[keys.size() - 1].segment.start);
}

TEST(AvatarMotion, HeadTurnFacesItsTarget) {
  const std::vector<glm::vec3> layout = seats();
  Rig rig;
  const symbol::Symbol look = symbol::Symbol::head_turn_to(2);  // at the avatar's left
  const auto& events = rig.step(0, std::span<const symbol::Symbol>(&look, 1));
  ASSERT_EQ(events.size(), 1u);
  const std::int32_t duration = events[0].duration_ticks;
  for (std::int32_t t = 1; t < duration + 2; ++t) rig.step(t);
  const Transforms xf = model_of(rig.pose);
  const auto& head = xf[body::index(Bone::head)];
  EXPECT_LT(degrees_between_vectors(head.rotation * glm::vec3(0, 0, 1), layout[2] - head.translation), 3.0f);
  // Split over neck and head: the neck turned too, but less than the whole way.
  const float neck = degrees_between(glm::quat(1, 0, 0, 0), rig.pose[Bone::neck]);
  EXPECT_GT(neck, 10.0f);
  EXPECT_LT(neck, 60.0f);

  AvatarMotion avatar(default_motion(), skeleton());
  ActionEvent e = event("head_turn", Phase::outward, 0);
  e.from_symbol = true;
  e.symbol = symbol::Symbol::head_turn_by(-40, 20);
  avatar.apply(e, {}, {});
  body::Pose pose;
  avatar.evaluate(30.0, pose);
  const Transforms xf2 = model_of(pose);
  EXPECT_LT(degrees_between_vectors(xf2[body::index(Bone::head)].rotation * glm::vec3(0, 0, 1),
                                    direction_from_yaw_pitch(-40.0f, 20.0f)),
            1.0f);
}

TEST(AvatarMotion, HomewardAfterAnAimedOutwardIsContinuous) {
  Rig rig;
  const symbol::Symbol point = symbol::Symbol::pointing_at(1);
  const symbol::Symbol release = point.released();
  std::vector<body::Pose> poses;
  rig.step(0, std::span<const symbol::Symbol>(&point, 1));
  poses.push_back(rig.pose);
  for (std::int32_t t = 1; t < 40; ++t) {
    rig.step(t, t == 4 ? std::span<const symbol::Symbol>(&release, 1) : std::span<const symbol::Symbol>());
    poses.push_back(rig.pose);
  }
  // The outward's largest step is the yardstick: nothing in the whole gesture jumps more.
  float outward_max = 0.0f;
  for (std::size_t t = 1; t < 9; ++t) {
    outward_max = std::max(
        outward_max, degrees_between(poses[t - 1][Bone::right_upper_arm], poses[t][Bone::right_upper_arm]));
  }
  for (std::size_t t = 1; t < poses.size(); ++t) {
    EXPECT_LE(degrees_between(poses[t - 1][Bone::right_upper_arm], poses[t][Bone::right_upper_arm]),
              outward_max + 0.01f)
        << "tick " << t;
  }
  EXPECT_LT(
      degrees_between(poses.back()[Bone::right_upper_arm], default_motion().neutral()[Bone::right_upper_arm]),
      1e-4f);
}

TEST(AvatarMotion, MentalParametersChangeTheTiming) {
  AvatarMotion calm(default_motion(), skeleton());
  AvatarMotion excited(default_motion(), skeleton());
  const ActionEvent e = event("hands_up", Phase::outward, 0);
  const std::size_t arousal = 0;
  ASSERT_EQ(default_behavior().mental_parameters()[arousal].name, "arousal");
  std::array<Fixed, 3> low{};
  std::array<Fixed, 3> high{};
  high[arousal] = Fixed::from_int(1);
  calm.apply(e, {}, low);
  excited.apply(e, {}, high);
  body::Pose a;
  body::Pose b;
  calm.evaluate(3.0, a);
  excited.evaluate(3.0, b);
  const glm::quat neutral = default_motion().neutral()[Bone::left_upper_arm];
  // The excited avatar is further along early on; both arrive at the same posture.
  EXPECT_GT(degrees_between(neutral, b[Bone::left_upper_arm]),
            degrees_between(neutral, a[Bone::left_upper_arm]) + 3.0f);
  calm.evaluate(11.0, a);
  excited.evaluate(11.0, b);
  EXPECT_EQ(a[Bone::left_upper_arm], b[Bone::left_upper_arm]);
}

// Scene (a), paper 4.2.3: the arms are folded (a spontaneous habit), then a
// pointing symbol arrives. The planner sends homeward(folding_arms) and
// outward(pointing) on one tick, and the motion layer fuses them.
TEST(AvatarMotion, SceneA_FoldedArmsThenPointingFuseWithoutAJump) {
  const auto folding = id_of(default_behavior(), "folding_arms");
  const auto pointing = id_of(default_behavior(), "pointing");
  // Mental parameters under which folding arms is the only habit with weight.
  auto bored = [](Rig& rig) {
    const auto params = default_behavior().mental_parameters();
    for (std::size_t k = 0; k < params.size(); ++k) {
      if (params[k].name == "arousal") rig.planner.set_mental(k, Fixed::from_int(-2));
      if (params[k].name == "boredom") rig.planner.set_mental(k, Fixed::from_int(1));
      if (params[k].name == "fatigue") rig.planner.set_mental(k, Fixed::from_int(-1));
    }
  };
  Rig fused;
  bored(fused);
  std::int32_t tick = 0;
  std::int32_t folded_at = -1;
  for (; tick < 2000 && folded_at < 0; ++tick) {
    for (const ActionEvent& e : fused.step(tick)) {
      if (e.action == folding && e.phase == Phase::outward) folded_at = tick;
    }
  }
  ASSERT_GE(folded_at, 0) << "the planner never folded the arms";
  const std::int32_t fold_ticks = default_behavior().action(folding).durations.outward;
  for (; tick < folded_at + fold_ticks + 5; ++tick) fused.step(tick);
  ASSERT_EQ(fused.planner.holder(body::BodyPart::right_arm), folding);

  // Two witnesses from the same history: one sees only the homeward, one
  // only the outward (from the same folded posture).
  Rig home_only = fused;
  Rig out_only = fused;

  const std::int32_t t0 = tick;
  const body::Pose before = fused.pose;  // what the avatar showed the tick before the symbol
  const symbol::Symbol point = symbol::Symbol::pointing_at(1);
  const auto& events = fused.step(t0, std::span<const symbol::Symbol>(&point, 1));
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].action, folding);
  EXPECT_EQ(events[0].phase, Phase::homeward);
  EXPECT_EQ(events[1].action, pointing);
  EXPECT_EQ(events[1].phase, Phase::outward);
  EXPECT_EQ(fused.avatar.last_push(), PushResult::fused);
  home_only.step(t0, std::span<const symbol::Symbol>(&point, 1),
                 [](const ActionEvent& e) { return e.phase == Phase::homeward; });
  out_only.step(t0, std::span<const symbol::Symbol>(&point, 1),
                [](const ActionEvent& e) { return e.phase == Phase::outward; });

  const std::int32_t m = events[1].duration_ticks;
  std::vector<body::Pose> fused_poses{fused.pose};
  std::vector<body::Pose> home_poses{home_only.pose};
  std::vector<body::Pose> out_poses{out_only.pose};
  for (std::int32_t t = t0 + 1; t <= t0 + m + 3; ++t) {
    fused.step(t);
    home_only.step(t);
    out_only.step(t);
    fused_poses.push_back(fused.pose);
    home_poses.push_back(home_only.pose);
    out_poses.push_back(out_only.pose);
  }
  auto step = [](const std::vector<body::Pose>& poses, std::size_t i, Bone b) {
    return degrees_between(poses[i - 1][b], poses[i][b]);
  };
  const Bone fused_bones[] = {Bone::right_upper_arm, Bone::right_lower_arm, Bone::right_hand};
  for (Bone b : fused_bones) {
    float normal = 0.0f;  // one frame's normal motion: the largest step of either source alone
    for (std::size_t i = 1; i < fused_poses.size(); ++i)
      normal = std::max({normal, step(home_poses, i, b), step(out_poses, i, b)});
    ASSERT_GT(normal, 1.0f) << body::vrm_name(b);
    // No jump where the fusion starts (into frames 0 and 1) or ends (into the
    // outward's last frame and after it).
    const std::size_t last = static_cast<std::size_t>(m) - 1;
    for (std::size_t i : {std::size_t{1}, last, last + 1, last + 2}) {
      EXPECT_LE(step(fused_poses, i, b), normal + 0.01f) << body::vrm_name(b) << " frame " << i;
    }
    // In between it blends two moving motions, so it may outpace either a little, not by much.
    for (std::size_t i = 1; i <= last; ++i) {
      EXPECT_LE(step(fused_poses, i, b), 1.5f * normal) << body::vrm_name(b) << " frame " << i;
    }
    EXPECT_LE(degrees_between(before[b], fused_poses[0][b]), normal + 0.01f) << body::vrm_name(b);
    // It starts where the homeward is and ends where the outward ends.
    EXPECT_LT(degrees_between(fused_poses[0][b], home_poses[0][b]), 1e-3f) << body::vrm_name(b);
    EXPECT_LT(degrees_between(fused_poses[last][b], out_poses[last][b]), 1e-3f) << body::vrm_name(b);
  }
  // The left arm is the homeward's alone, exactly.
  for (std::size_t i = 0; i < fused_poses.size(); ++i) {
    EXPECT_EQ(fused_poses[i][Bone::left_upper_arm], home_poses[i][Bone::left_upper_arm]) << i;
    EXPECT_EQ(fused_poses[i][Bone::left_lower_arm], home_poses[i][Bone::left_lower_arm]) << i;
  }
}

// Scene (b), paper 4.2.2: walking and pointing become one motion "walking
// pointing", and each body part moves exactly as its own motion alone.
TEST(AvatarMotion, SceneB_WalkingAndPointingUnifyAndKeepTheirOwnMotion) {
  const auto walking = id_of(default_behavior(), "walking");
  const auto pointing = id_of(default_behavior(), "pointing");
  Rig both;
  Rig walk_only;
  Rig point_only;
  const symbol::Symbol walk = symbol::Symbol::walking(0, 0, 60, 0);
  const symbol::Symbol point = symbol::Symbol::pointing_at(3);
  for (std::int32_t t = 0; t < 120; ++t) {
    std::vector<symbol::Symbol> s;
    if (t == 0) s.push_back(walk);
    if (t == 20) s.push_back(point);
    auto only = [](behavior::ActionId id) { return [id](const ActionEvent& e) { return e.action == id; }; };
    both.step(t, s);
    walk_only.step(t, s, only(walking));
    point_only.step(t, s, only(pointing));
    if (t == 20) {
      EXPECT_EQ(both.avatar.last_push(), PushResult::unified);
      ASSERT_EQ(both.avatar.buffer().entry_count(), 1u);
      EXPECT_EQ(both.avatar.buffer().channels().size(), 2u);
      EXPECT_EQ(describe(both.avatar.buffer(), default_motion()), "[walking pointing]");
    }
    for (body::BodyPart part : {body::BodyPart::left_leg, body::BodyPart::right_leg}) {
      for (Bone b : body::bones_of(part)) EXPECT_EQ(both.pose[b], walk_only.pose[b]) << "tick " << t;
    }
    for (body::BodyPart part : {body::BodyPart::right_arm, body::BodyPart::right_hand}) {
      for (Bone b : body::bones_of(part)) EXPECT_EQ(both.pose[b], point_only.pose[b]) << "tick " << t;
    }
  }
  // Both really moved.
  EXPECT_GT(
      degrees_between(both.pose[Bone::right_upper_arm], default_motion().neutral()[Bone::right_upper_arm]),
      30.0f);
}

TEST(AvatarMotion, SteadyFramesDoNotAllocate) {
  Rig rig;
  const std::vector<glm::vec3> layout = seats();
  // A busy cycle: walking, pointing, a head turn, hands up, releases, idle habits.
  auto symbols_at = [](std::int32_t t, std::array<symbol::Symbol, 4>& out) {
    const std::int32_t phase = t % 240;
    std::size_t n = 0;
    if (phase < 120 && phase % 15 == 0)
      out[n++] = symbol::Symbol::walking(static_cast<std::int16_t>(phase), 0, 60, 0);
    if (phase == 120) out[n++] = symbol::Symbol::walking(120, 0, 0, 0).released();
    if (phase == 20) out[n++] = symbol::Symbol::pointing_at(2);
    if (phase == 80) out[n++] = symbol::Symbol::pointing_at(2).released();
    if (phase == 100) out[n++] = symbol::Symbol::head_turn_to(5);
    if (phase == 140) out[n++] = symbol::Symbol::head_turn_to(5).released();
    if (phase == 150) out[n++] = symbol::Symbol::hands_up();
    if (phase == 190) out[n++] = symbol::Symbol::hands_up().released();
    return n;
  };
  std::array<symbol::Symbol, 4> symbols;
  std::array<Fixed, behavior::kMaxMentalParameters> mental{};
  const std::size_t mental_count = default_behavior().mental_parameters().size();
  const TargetLayout targets{layout};
  auto frame = [&](std::int32_t t) {
    const std::size_t n = symbols_at(t, symbols);
    rig.planner.advance(t, std::span<const symbol::Symbol>(symbols.data(), n), rig.events);
    for (std::size_t k = 0; k < mental_count; ++k) mental[k] = rig.planner.mental(k);
    for (const ActionEvent& e : rig.events) {
      rig.avatar.apply(e, targets, std::span<const Fixed>(mental.data(), mental_count));
    }
    rig.avatar.evaluate(t, rig.pose);
    rig.avatar.evaluate(t + 0.5, rig.pose);  // a render frame between ticks
  };
  std::int32_t t = 0;
  for (; t < 480; ++t) frame(t);  // warm up: every action has run once
  std::uint64_t events = 0;
  const std::uint64_t before = g_allocations.load();
  for (; t < 480 + 720; ++t) {
    frame(t);
    events += rig.events.size();
  }
  const std::uint64_t after = g_allocations.load();
  EXPECT_EQ(after - before, 0u);
  EXPECT_GT(events, 10u);  // the frames did real work
}

}  // namespace
}  // namespace rhp::motion
