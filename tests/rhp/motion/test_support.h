// Shared by the motion tests: a small behavior model built in code, a small
// motion model text for it, the project's default models, and angle helpers.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <glm/gtc/quaternion.hpp>
#include <string>

#include "rhp/behavior/behavior_model.h"
#include "rhp/motion/motion_model.h"
#include "rhp/motion/quaternion_interp.h"

namespace rhp::motion::test {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kDeg = kPi / 180.0f;

inline std::string source_dir() {
  const char* dir = std::getenv("RHP_SOURCE_DIR");
  return dir != nullptr ? dir : RHP_SOURCE_DIR;
}

inline behavior::RawBehaviorModel::RawAction raw_action(const std::string& name,
                                                        std::vector<std::string> parts,
                                                        const std::string& symbol,
                                                        const std::string& side = "") {
  behavior::RawBehaviorModel::RawAction a;
  a.name = name;
  a.parts = std::move(parts);
  a.importance = 100;
  a.trigger_symbol = symbol;
  a.trigger_side = side;
  a.outward = 10;
  a.hold = 0;
  a.homeward = 10;
  return a;
}

// pointing (right arm+hand), wave (right arm+hand), walking (legs),
// head_turn (head), folding_arms (both arms and hands); mental: arousal, fatigue.
inline behavior::RawBehaviorModel small_raw_behavior() {
  behavior::RawBehaviorModel raw;
  raw.source = "small-behavior";
  raw.version = 1;
  raw.mental_parameters = {{"arousal", Fixed::from_ratio(1, 2)}, {"fatigue", Fixed()}};
  raw.idle_ticks = 60;
  raw.spontaneous_chance = Fixed();
  raw.actions.push_back(raw_action("pointing", {"right_arm", "right_hand"}, "pointing"));
  raw.actions.push_back(raw_action("wave", {"right_arm", "right_hand"}, "raise_hand", "right"));
  raw.actions.push_back(raw_action("walking", {"left_leg", "right_leg"}, "walking"));
  raw.actions.push_back(raw_action("head_turn", {"head"}, "head_turn"));
  raw.actions.push_back(
      raw_action("folding_arms", {"left_arm", "right_arm", "left_hand", "right_hand"}, "folding_arms"));
  return raw;
}

inline const behavior::BehaviorModel& small_behavior() {
  static const behavior::BehaviorModel model = [] {
    auto m = behavior::build(small_raw_behavior());
    if (!m) ADD_FAILURE() << m.error().message;
    return std::move(m).value();
  }();
  return model;
}

// A motion model for small_behavior(). Tests that need a broken model edit
// one unique piece of this text.
inline const char* const kSmallMotionText = R"({
  "format": "rhp.motion",
  "version": 1,
  "neutral": {
    "leftUpperArm": {"euler_deg": [0, 0, -75]},
    "rightUpperArm": {"euler_deg": [0, 0, 75]}
  },
  "mental_timing": {"arousal": [-0.3, 0.3, -0.2, 0.0], "fatigue": [0.3, -0.1, 0.25, 0.0]},
  "actions": {
    "pointing": {
      "outward": {"frames": 10, "timing": "linear", "keys": [
        {"frame": 0},
        {"frame": 4, "bones": {"rightUpperArm": {"euler_deg": [0, 45, 40]}}},
        {"frame": 9, "bones": {"rightUpperArm": {"euler_deg": [0, 85, 0]},
                               "rightLowerArm": {"euler_deg": [0, 10, 0]},
                               "rightMiddleProximal": {"euler_deg": [0, 0, 80]}}}]},
      "homeward": {"frames": 10, "timing": "linear", "keys": [{"frame": 0}, {"frame": 9}]},
      "aim": {"point": {"bone": "rightUpperArm", "elbow": "rightLowerArm", "tip": "rightIndexDistal"}}
    },
    "wave": {
      "outward": {"frames": 8, "timing": "ease-in-out", "keys": [
        {"frame": 0},
        {"frame": 7, "bones": {"rightUpperArm": {"euler_deg": [-90, 0, -80]}}}]},
      "homeward": {"frames": 8, "timing": "ease-in-out", "keys": [{"frame": 0}, {"frame": 7}]}
    },
    "walking": {
      "outward": {"frames": 5, "timing": "linear", "keys": [
        {"frame": 0},
        {"frame": 4, "bones": {"leftUpperLeg": {"euler_deg": [-20, 0, 0]}, "rightUpperLeg": {"euler_deg": [10, 0, 0]}}}]},
      "hold": {"frames": 9, "timing": "linear", "keys": [
        {"frame": 0, "bones": {"leftUpperLeg": {"euler_deg": [-20, 0, 0]}, "rightUpperLeg": {"euler_deg": [10, 0, 0]}}},
        {"frame": 4, "bones": {"leftUpperLeg": {"euler_deg": [10, 0, 0]}, "rightUpperLeg": {"euler_deg": [-20, 0, 0]}}},
        {"frame": 8, "bones": {"leftUpperLeg": {"euler_deg": [-20, 0, 0]}, "rightUpperLeg": {"euler_deg": [10, 0, 0]}}}]},
      "homeward": {"frames": 5, "timing": "linear", "keys": [{"frame": 0}, {"frame": 4}]}
    },
    "head_turn": {
      "outward": {"frames": 6, "timing": "ease-in-out", "keys": [
        {"frame": 0}, {"frame": 5, "bones": {"neck": {"euler_deg": [0, 10, 0]}, "head": {"euler_deg": [0, 20, 0]}}}]},
      "homeward": {"frames": 6, "timing": "ease-in-out", "keys": [{"frame": 0}, {"frame": 5}]},
      "aim": {"look": {"neck": "neck", "head": "head", "neck_share": 0.4}}
    },
    "folding_arms": {
      "outward": {"frames": 10, "timing": "linear", "keys": [
        {"frame": 0},
        {"frame": 9, "bones": {"leftUpperArm": {"euler_deg": [0, -30, -60]}, "leftLowerArm": {"euler_deg": [0, -110, 0]},
                               "rightUpperArm": {"euler_deg": [0, 30, 60]}, "rightLowerArm": {"euler_deg": [0, 110, 0]}}}]},
      "homeward": {"frames": 10, "timing": "linear", "keys": [{"frame": 0}, {"frame": 9}]}
    }
  }
})";

inline std::string replaced(std::string text, const std::string& what, const std::string& with) {
  const auto at = text.find(what);
  EXPECT_NE(at, std::string::npos) << "test text has no " << what;
  if (at == std::string::npos) return text;
  EXPECT_EQ(text.find(what, at + 1), std::string::npos) << "test text has " << what << " twice";
  return text.replace(at, what.size(), with);
}

inline const MotionModel& small_motion() {
  static const MotionModel model = [] {
    auto m = motion_model_from_text(kSmallMotionText, "small.json", small_behavior());
    if (!m) ADD_FAILURE() << m.error().message;
    return m ? std::move(m).value() : MotionModel();
  }();
  return model;
}

inline const behavior::BehaviorModel& default_behavior() {
  static const behavior::BehaviorModel model = [] {
    auto m = behavior::load_behavior_model(source_dir() + "/assets/behavior/default.json");
    if (!m) ADD_FAILURE() << m.error().message;
    return std::move(m).value();
  }();
  return model;
}

inline const MotionModel& default_motion() {
  static const MotionModel model = [] {
    auto m = load_motion_model(source_dir() + "/assets/motion/humanoid.json", default_behavior());
    if (!m) ADD_FAILURE() << m.error().message;
    return m ? std::move(m).value() : MotionModel();
  }();
  return model;
}

inline behavior::ActionId id_of(const behavior::BehaviorModel& m, std::string_view name) {
  const auto id = m.find(name);
  EXPECT_TRUE(id.has_value()) << name;
  return id.value_or(0);
}

inline glm::quat rot_z(float degrees) { return from_axis_angle({0.0f, 0.0f, 1.0f}, degrees * kDeg); }
inline float degrees_between(const glm::quat& a, const glm::quat& b) { return angle_between(a, b) / kDeg; }

}  // namespace rhp::motion::test
