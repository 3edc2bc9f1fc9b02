// `rhp demo`: a headless session of the avatar runtime. A few avatars stand in
// a circle; a script plays the symbols their people would send (pointing,
// walking while pointing, raising a hand, hands up, a head turn, and a long
// quiet stretch for spontaneous actions). The transcript shows each symbol,
// each planned action event, what each motion buffer holds when it changes,
// and where each pointing arm ends up aiming.
// Stands in for the game until the game issue lands.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <memory>
#include <string>
#include <vector>

#include "game/app/commands.h"
#include "rhp/behavior/action_planner.h"
#include "rhp/behavior/behavior_model.h"
#include "rhp/body/pose.h"
#include "rhp/motion/avatar_motion.h"
#include "rhp/motion/motion_model.h"

namespace rhp::app {
namespace {

constexpr int kTicksPerSecond = 30;
constexpr float kCircleRadius = 1.8f;
constexpr float kChestHeight = 1.3f;

struct ScriptedSymbol {
  std::int32_t tick;
  int participant;
  symbol::Symbol symbol;
};

// The session's script: who sends what, when. Ticks at 30 Hz.
std::vector<ScriptedSymbol> demo_script(int avatars) {
  using symbol::Symbol;
  const auto p = [avatars](int i) { return static_cast<symbol::ParticipantId>(i % avatars); };
  std::vector<ScriptedSymbol> s = {
      {15, 0, Symbol::pointing_at(p(1))},
      {45, 0, Symbol::pointing_at(p(1)).released()},
      {60, 1, Symbol::pointing_at(p(2))},  // while walking: walking + pointing unify
      {100, 1, Symbol::pointing_at(p(2)).released()},
      {90, 2 % avatars, Symbol::raise_hand(symbol::Side::right)},
      {130, 2 % avatars, Symbol::raise_hand(symbol::Side::right).released()},
      {150, 2 % avatars, Symbol::hands_up()},
      {200, 2 % avatars, Symbol::hands_up().released()},
      {520, 1, Symbol::head_turn_to(p(0))},
      {560, 1, Symbol::head_turn_to(p(0)).released()},
  };
  for (std::int32_t t = 30; t < 120; t += 15) {
    s.push_back({t, 1, Symbol::walking(static_cast<std::int16_t>(t), 0, 50, 0)});
  }
  s.push_back({120, 1, Symbol::walking(120, 0, 0, 0).released()});
  return s;
}

struct DemoAvatar {
  DemoAvatar(const behavior::BehaviorModel& b, const motion::MotionModel& m, std::uint64_t seed)
      : planner(b, seed), motion(m, body::Skeleton::default_humanoid()), pose(body::Pose::identity()) {}
  behavior::ActionPlanner planner;
  motion::AvatarMotion motion;
  body::Pose pose;
  std::vector<glm::vec3> others;  // every participant's chest, in this avatar's model space
  int pointing_target = -1;       // participant to report the aim for, once the outward ends
  std::int32_t report_tick = -1;
  std::string last_buffer;          // the motion buffer as last printed
  bool habit_on_right_arm = false;  // a spontaneous action holds the right arm
  std::int32_t cue_release_tick = -1;
};

// After the scripted part, P0 points at P2 the first time a habit holds its
// right arm, so the pointing lands on a spontaneous action (homeward and
// outward on one tick, fused by the motion buffer), and lowers it 40 ticks on.
constexpr std::int32_t kCueAfterTick = 400;
constexpr std::int32_t kCueHoldTicks = 40;

// Participant i stands on a circle facing its centre. Model space of an
// avatar: +Z forward, +X its left, +Y up (VRM).
std::vector<glm::vec3> layout_for(int self, int avatars) {
  const auto seat = [avatars](int i) {
    const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(avatars);
    return glm::vec3(kCircleRadius * std::sin(a), 0.0f, kCircleRadius * std::cos(a));
  };
  const glm::vec3 origin = seat(self);
  const glm::vec3 forward = glm::normalize(-origin);
  const glm::vec3 left = glm::cross(glm::vec3(0, 1, 0), forward);
  std::vector<glm::vec3> out;
  for (int i = 0; i < avatars; ++i) {
    const glm::vec3 d = seat(i) - origin;
    out.emplace_back(glm::dot(d, left), kChestHeight, glm::dot(d, forward));
  }
  return out;
}

float pointing_error_deg(const DemoAvatar& a, const glm::vec3& target) {
  std::array<body::ModelTransform, body::kBoneCount> model;
  body::local_to_model(body::Skeleton::default_humanoid(), a.pose, model);
  const glm::vec3 shoulder = model[body::index(body::Bone::right_upper_arm)].translation;
  const glm::vec3 tip = model[body::index(body::Bone::right_index_distal)].translation;
  const float c = glm::dot(glm::normalize(tip - shoulder), glm::normalize(target - shoulder));
  return glm::degrees(std::acos(std::fmax(-1.0f, std::fmin(1.0f, c))));
}

}  // namespace

int run_demo(const DemoOptions& o) {
  const int avatars = o.avatars;
  const int seconds = o.seconds;
  const unsigned long seed = static_cast<unsigned long>(o.seed);
  const std::string behavior_path =
      o.behavior_path.empty() ? asset_dir() + "/behavior/default.json" : o.behavior_path;
  const std::string motion_path =
      o.motion_path.empty() ? asset_dir() + "/motion/humanoid.json" : o.motion_path;

  auto behavior = behavior::load_behavior_model(behavior_path);
  if (!behavior) {
    std::fprintf(stderr, "rhp demo: %s\n", behavior.error().message.c_str());
    return 1;
  }
  auto motion_model = motion::load_motion_model(motion_path, *behavior);
  if (!motion_model) {
    std::fprintf(stderr, "rhp demo: %s\n", motion_model.error().message.c_str());
    return 1;
  }

  std::printf("rhp demo: %d avatars in a circle, %d s at %d Hz, seed %lu\n", avatars, seconds,
              kTicksPerSecond, seed);
  std::printf("behavior model %s, motion model %s\n", behavior_path.c_str(), motion_path.c_str());

  std::vector<std::unique_ptr<DemoAvatar>> room;
  for (int i = 0; i < avatars; ++i) {
    room.push_back(
        std::make_unique<DemoAvatar>(*behavior, *motion_model, seed * 1000u + static_cast<unsigned>(i)));
    room.back()->others = layout_for(i, avatars);
  }
  // Mental state differs per person: P0 bored, P1 excited, the rest in between.
  const auto set_mental = [&](int who, const char* name, double value) {
    for (std::size_t k = 0; k < behavior->mental_parameters().size(); ++k) {
      if (behavior->mental_parameters()[k].name == name)
        room[who]->planner.set_mental(k, Fixed::from_double(value));
    }
  };
  set_mental(0, "boredom", 1.0);
  set_mental(0, "arousal", 0.1);
  set_mental(1, "arousal", 0.9);

  const auto script = demo_script(avatars);
  std::array<Fixed, behavior::kMaxMentalParameters> mental{};
  const std::size_t mental_count = behavior->mental_parameters().size();
  behavior::ActionEvents events;
  std::vector<symbol::Symbol> inbox;
  const std::int32_t end_tick = seconds * kTicksPerSecond;
  for (std::int32_t tick = 0; tick < end_tick; ++tick) {
    for (int i = 0; i < avatars; ++i) {
      DemoAvatar& a = *room[i];
      inbox.clear();
      for (const auto& s : script) {
        if (s.tick == tick && s.participant == i) inbox.push_back(s.symbol);
      }
      if (i == 0 && tick >= kCueAfterTick && a.cue_release_tick < 0 && a.habit_on_right_arm) {
        inbox.push_back(symbol::Symbol::pointing_at(static_cast<symbol::ParticipantId>(2 % avatars)));
        a.cue_release_tick = tick + kCueHoldTicks;
      }
      if (i == 0 && tick == a.cue_release_tick) {
        inbox.push_back(
            symbol::Symbol::pointing_at(static_cast<symbol::ParticipantId>(2 % avatars)).released());
      }
      for (const auto& s : inbox)
        std::printf("tick %4d  P%d sends %s\n", tick, i, symbol::to_string(s).c_str());
      a.planner.advance(tick, inbox, events);
      for (std::size_t k = 0; k < mental_count; ++k) mental[k] = a.planner.mental(k);
      for (const auto& e : events) {
        // to_string opens with "tick N: "; the transcript has its own tick column.
        const std::string text = behavior::to_string(e, *behavior);
        std::printf("tick %4d  P%d %s\n", tick, i, text.substr(text.find(": ") + 2).c_str());
        if (e.parts.contains(body::BodyPart::right_arm)) {
          a.habit_on_right_arm = e.phase == behavior::Phase::outward && !e.from_symbol;
        }
        a.motion.apply(e, motion::TargetLayout{a.others},
                       std::span<const Fixed>(mental.data(), mental_count));
        if (e.phase == behavior::Phase::outward && e.from_symbol &&
            e.symbol.label == symbol::Label::pointing && e.symbol.form == symbol::TargetForm::participant) {
          a.pointing_target = e.symbol.param[0];
          a.report_tick = tick + e.duration_ticks;
        }
      }
      a.motion.evaluate(static_cast<double>(tick), a.pose);
      std::string buffer = motion::describe(a.motion.buffer(), a.motion.model());
      if (buffer != a.last_buffer) {
        std::printf("tick %4d  P%d motion buffer %s\n", tick, i,
                    buffer.empty() ? "(empty: holding)" : buffer.c_str());
        a.last_buffer = std::move(buffer);
      }
      if (tick == a.report_tick && a.pointing_target >= 0) {
        std::printf("tick %4d  P%d right arm points %.1f deg off P%d\n", tick, i,
                    static_cast<double>(pointing_error_deg(a, a.others[a.pointing_target])),
                    a.pointing_target);
        a.report_tick = -1;
      }
    }
  }
  for (int i = 0; i < avatars; ++i) {
    std::printf("P%d planner checksum %016llx\n", i,
                static_cast<unsigned long long>(room[i]->planner.checksum()));
  }
  return 0;
}

}  // namespace rhp::app
