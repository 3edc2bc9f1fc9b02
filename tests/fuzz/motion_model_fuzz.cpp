// Fuzz target: motion model parse + build of arbitrary text, against a small
// behavior model made in code. Any input must give a model or an error
// message, never a crash; a model that builds must also evaluate cleanly.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/behavior/behavior_model.h"
#include "rhp/motion/avatar_motion.h"
#include "rhp/motion/motion_model.h"

namespace {

rhp::behavior::RawBehaviorModel::RawAction action(const char* name, std::vector<std::string> parts,
                                                  const char* symbol, const char* side = "") {
  rhp::behavior::RawBehaviorModel::RawAction a;
  a.name = name;
  a.parts = std::move(parts);
  a.importance = 100;
  a.trigger_symbol = symbol;
  a.trigger_side = side;
  a.outward = 10;
  a.homeward = 10;
  return a;
}

const rhp::behavior::BehaviorModel& behavior_model() {
  static const rhp::behavior::BehaviorModel model = [] {
    rhp::behavior::RawBehaviorModel raw;
    raw.source = "fuzz-behavior";
    raw.version = 1;
    raw.mental_parameters = {{"arousal", rhp::Fixed::from_ratio(1, 2)}, {"fatigue", rhp::Fixed()}};
    raw.idle_ticks = 60;
    raw.actions.push_back(action("pointing", {"right_arm", "right_hand"}, "pointing"));
    raw.actions.push_back(action("walking", {"left_leg", "right_leg"}, "walking"));
    raw.actions.push_back(action("head_turn", {"head"}, "head_turn"));
    auto built = rhp::behavior::build(raw);
    if (!built) __builtin_trap();
    return std::move(built).value();
  }();
  return model;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto model = rhp::motion::motion_model_from_text(text, "fuzz.json", behavior_model());
  if (!model) {
    if (model.error().message.rfind("fuzz.json: ", 0) != 0) __builtin_trap();  // every message names the file
    return 0;
  }
  // A model that builds must play: every action out and home, aimed, at odd ticks.
  const auto& skeleton = rhp::body::Skeleton::default_humanoid();
  rhp::motion::AvatarMotion avatar(*model, skeleton);
  const std::array<glm::vec3, 2> seats = {glm::vec3(0.0f, 1.5f, 3.0f), glm::vec3(0.1f, 1.3f, 0.1f)};
  const rhp::motion::TargetLayout layout{seats};
  rhp::body::Pose pose = rhp::body::Pose::identity();
  std::int32_t tick = 0;
  for (std::size_t id = 0; id < model->action_count(); ++id) {
    rhp::behavior::ActionEvent e;
    e.action = static_cast<rhp::behavior::ActionId>(id);
    e.parts = behavior_model().action(e.action).parts;
    e.tick = tick;
    e.duration_ticks = static_cast<std::uint16_t>(3 + id * 7);
    e.from_symbol = true;
    e.symbol = id == 2 ? rhp::symbol::Symbol::head_turn_by(-30, 10)
                       : rhp::symbol::Symbol::pointing_at(id % 2 == 0 ? 0 : 1);
    avatar.apply(e, layout, {});
    for (int k = 0; k < 4; ++k) avatar.evaluate(tick + 0.7 * k, pose);
    e.phase = rhp::behavior::Phase::homeward;
    e.tick = tick + 2;
    avatar.apply(e, layout, {});
    for (int k = 0; k < 40; ++k) avatar.evaluate(tick + 2 + 0.5 * k, pose);
    tick += 30;
  }
  for (const glm::quat& q : pose.rotation) {
    if (!(q.w == q.w) || !(q.x == q.x)) __builtin_trap();  // NaN from a model that passed the builder
  }
  return 0;
}
