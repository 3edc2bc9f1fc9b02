#include "rhp/symbol/recognizer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "rhp/body/pose.h"
#include "rhp/core/random.h"
#include "rhp/symbol/transfer_rules.h"

// Counts every allocation in this test binary, so a test can show that steady
// frames allocate nothing (the other tests are unaffected: it only counts).
// GCC sees operator delete's free() inlined next to `new` and calls the pair
// mismatched; here they are the matching malloc/free underneath both.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using rhp::body::BodyFrame;
using rhp::body::Bone;
using rhp::body::Joint;
using rhp::symbol::Edge;
using rhp::symbol::Label;
using rhp::symbol::Recognized;
using rhp::symbol::Recognizer;
using rhp::symbol::RecognizerOptions;
using rhp::symbol::Side;
using rhp::symbol::Symbol;
using rhp::symbol::TargetForm;
using rhp::symbol::ViewTarget;
using ::testing::HasSubstr;

constexpr float kPi = 3.14159265358979f;
float rad(float d) { return d * kPi / 180.0f; }

// ---------------------------------------------------------------------------
// Scripted figures: a few high-level parameters per keyframe (arm aim and
// extension, head yaw / pitch, body position and yaw), posed onto the default
// skeleton with a two-bone IK, then read out as a BodyFrame the way a capture
// source would (head a bit above the head bone, torso at the chest, ...).

struct ArmSpec {
  glm::vec3 dir{0.0f, -1.0f, 0.05f};   // shoulder → hand, body frame
  float extension = 0.98f;             // |shoulder→hand| / arm length
  glm::vec3 pole{0.0f, -1.0f, -0.5f};  // where the elbow goes (x is mirrored per side)
};

struct Figure {
  glm::vec3 root{0.0f};
  float body_yaw_deg = 0.0f;
  std::array<ArmSpec, 2> arm{};  // 0 left, 1 right
  float head_yaw_deg = 0.0f;
  float head_pitch_deg = 0.0f;
};

struct Key {
  int t_ms = 0;
  Figure figure;
};
using Script = std::vector<Key>;

glm::quat from_to(const glm::vec3& a, const glm::vec3& b) {
  const float d = glm::dot(a, b);
  if (d < -0.9999f) {
    const glm::vec3 axis = std::abs(a.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::angleAxis(kPi, glm::normalize(glm::cross(a, axis)));
  }
  const glm::vec3 c = glm::cross(a, b);
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

glm::vec3 lerp(const glm::vec3& a, const glm::vec3& b, float u) { return a + (b - a) * u; }

Figure interpolate(const Figure& a, const Figure& b, float u) {
  Figure f;
  f.root = lerp(a.root, b.root, u);
  f.body_yaw_deg = a.body_yaw_deg + (b.body_yaw_deg - a.body_yaw_deg) * u;
  for (int i = 0; i < 2; ++i) {
    const glm::vec3 d = lerp(glm::normalize(a.arm[i].dir), glm::normalize(b.arm[i].dir), u);
    f.arm[i].dir = glm::length(d) > 1e-4f ? glm::normalize(d) : b.arm[i].dir;
    f.arm[i].extension = a.arm[i].extension + (b.arm[i].extension - a.arm[i].extension) * u;
    f.arm[i].pole = lerp(a.arm[i].pole, b.arm[i].pole, u);
  }
  f.head_yaw_deg = a.head_yaw_deg + (b.head_yaw_deg - a.head_yaw_deg) * u;
  f.head_pitch_deg = a.head_pitch_deg + (b.head_pitch_deg - a.head_pitch_deg) * u;
  return f;
}

// Smoothstep between keys: limbs accelerate and settle like a person's.
Figure sample(const Script& s, int t_ms) {
  if (t_ms <= s.front().t_ms) return s.front().figure;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (t_ms <= s[i].t_ms) {
      const float u =
          static_cast<float>(t_ms - s[i - 1].t_ms) / static_cast<float>(s[i].t_ms - s[i - 1].t_ms);
      return interpolate(s[i - 1].figure, s[i].figure, u * u * (3.0f - 2.0f * u));
    }
  }
  return s.back().figure;
}

const rhp::body::Skeleton& skeleton() { return rhp::body::Skeleton::default_humanoid(); }

void pose_arm(rhp::body::Pose& pose, std::span<rhp::body::ModelTransform, rhp::body::kBoneCount> model,
              int side, const ArmSpec& spec, const glm::quat& body) {
  const Bone upper = side == 0 ? Bone::left_upper_arm : Bone::right_upper_arm;
  const Bone lower = side == 0 ? Bone::left_lower_arm : Bone::right_lower_arm;
  const Bone hand = side == 0 ? Bone::left_hand : Bone::right_hand;
  const Bone parent = side == 0 ? Bone::left_shoulder : Bone::right_shoulder;
  const glm::vec3 lower_rest = skeleton().rest_offset[rhp::body::index(lower)];
  const glm::vec3 hand_rest = skeleton().rest_offset[rhp::body::index(hand)];
  const float l1 = glm::length(lower_rest), l2 = glm::length(hand_rest);
  const glm::vec3 s = model[rhp::body::index(upper)].translation;
  const float c = std::clamp(spec.extension * (l1 + l2), std::abs(l1 - l2) + 0.01f, l1 + l2 - 1e-4f);
  const glm::vec3 u = glm::normalize(body * glm::normalize(spec.dir));
  const glm::vec3 h = s + u * c;
  const float along = (l1 * l1 - l2 * l2 + c * c) / (2.0f * c);
  const float out = std::sqrt(std::max(0.0f, l1 * l1 - along * along));
  glm::vec3 pole = body * glm::vec3(side == 0 ? spec.pole.x : -spec.pole.x, spec.pole.y, spec.pole.z);
  pole -= glm::dot(pole, u) * u;
  pole = glm::length(pole) > 1e-4f ? glm::normalize(pole) : glm::normalize(glm::cross(u, glm::vec3(0, 0, 1)));
  const glm::vec3 e = s + u * along + pole * out;
  const glm::quat parent_rot = model[rhp::body::index(parent)].rotation;
  const glm::quat upper_local =
      from_to(glm::normalize(lower_rest), glm::inverse(parent_rot) * glm::normalize(e - s));
  const glm::quat upper_world = parent_rot * upper_local;
  const glm::quat lower_local =
      from_to(glm::normalize(hand_rest), glm::inverse(upper_world) * glm::normalize(h - e));
  pose[upper] = upper_local;
  pose[lower] = lower_local;
}

struct FrameOptions {
  int hz = 60;
  float noise_m = 0.005f;
  float facing_noise_deg = 1.0f;
  float confidence = 1.0f;
  float facing_confidence = 1.0f;
  std::uint64_t seed = 1;
};

float noise(rhp::Pcg32& rng, float amplitude) {
  return (static_cast<float>(rng.below(20001)) / 10000.0f - 1.0f) * amplitude;
}

BodyFrame frame_of(const Figure& fig, std::int64_t t_us, const FrameOptions& o, rhp::Pcg32& rng) {
  rhp::body::Pose pose;
  const glm::quat body = glm::angleAxis(rad(fig.body_yaw_deg), glm::vec3(0, 1, 0));
  pose[Bone::hips] = body;
  pose.root_translation = fig.root;
  pose[Bone::neck] = glm::angleAxis(rad(fig.head_yaw_deg), glm::vec3(0, 1, 0)) *
                     glm::angleAxis(rad(-fig.head_pitch_deg), glm::vec3(1, 0, 0));
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model{};
  rhp::body::local_to_model(skeleton(), pose, model);
  for (int side = 0; side < 2; ++side) pose_arm(pose, model, side, fig.arm[side], body);
  rhp::body::local_to_model(skeleton(), pose, model);
  const auto at = [&](Bone b) { return model[rhp::body::index(b)].translation; };
  BodyFrame f;
  f.timestamp_us = t_us;
  const auto set = [&](Joint j, glm::vec3 p) {
    p += glm::vec3(noise(rng, o.noise_m), noise(rng, o.noise_m), noise(rng, o.noise_m));
    f[j] = {p, o.confidence};
  };
  set(Joint::head, at(Bone::head) + glm::vec3(0.0f, 0.08f, 0.0f));
  set(Joint::torso, at(Bone::chest));
  set(Joint::left_hand, at(Bone::left_hand));
  set(Joint::right_hand, at(Bone::right_hand));
  set(Joint::left_elbow, at(Bone::left_lower_arm));
  set(Joint::right_elbow, at(Bone::right_lower_arm));
  set(Joint::left_knee, at(Bone::left_lower_leg));
  set(Joint::right_knee, at(Bone::right_lower_leg));
  set(Joint::left_foot, at(Bone::left_foot));
  set(Joint::right_foot, at(Bone::right_foot));
  const glm::quat jitter = glm::angleAxis(rad(noise(rng, o.facing_noise_deg)), glm::vec3(0, 1, 0)) *
                           glm::angleAxis(rad(noise(rng, o.facing_noise_deg)), glm::vec3(1, 0, 0));
  f.facing = glm::normalize(jitter * (model[rhp::body::index(Bone::head)].rotation * glm::vec3(0, 0, 1)));
  f.facing_confidence = o.facing_confidence;
  return f;
}

std::vector<BodyFrame> frames(const Script& s, const FrameOptions& o = {}) {
  rhp::Pcg32 rng(o.seed);
  std::vector<BodyFrame> out;
  const int end_ms = s.back().t_ms;
  for (int i = 0;; ++i) {
    const std::int64_t t_us = std::int64_t{i} * 1000000 / o.hz;
    if (t_us > std::int64_t{end_ms} * 1000) break;
    out.push_back(frame_of(sample(s, static_cast<int>(t_us / 1000)), t_us, o, rng));
  }
  return out;
}

// Feeds every frame, then release_all at the end; returns all edges.
std::vector<Recognized> run(Recognizer& r, const std::vector<BodyFrame>& fs, bool release_at_end = true) {
  std::vector<Recognized> out;
  for (const BodyFrame& f : fs) r.on_frame(f, out);
  if (release_at_end) r.release_all(fs.back().timestamp_us + 1, out);
  return out;
}

std::vector<Symbol> starts(const std::vector<Recognized>& out) {
  std::vector<Symbol> s;
  for (const Recognized& r : out) {
    if (r.symbol.edge == Edge::start) s.push_back(r.symbol);
  }
  return s;
}

std::vector<Symbol> starts_of(const std::vector<Recognized>& out, Label l) {
  std::vector<Symbol> s;
  for (const Symbol& x : starts(out)) {
    if (x.label == l) s.push_back(x);
  }
  return s;
}

std::string describe(const std::vector<Recognized>& out) {
  std::string s;
  for (const Recognized& r : out)
    s += std::to_string(r.timestamp_us / 1000) + "ms " + to_string(r.symbol) + "; ";
  return s;
}

// The InputMapper contract: every start is followed by exactly one release of
// the same symbol, no release without a start, no symbol started twice at once,
// nothing left open (the runs end with release_all), valid symbols, confidences in 0..1.
void expect_balanced(const std::vector<Recognized>& out) {
  std::vector<Symbol> open;
  std::int64_t last_t = 0;
  for (const Recognized& r : out) {
    EXPECT_TRUE(rhp::symbol::validate(r.symbol).ok()) << to_string(r.symbol);
    EXPECT_GE(r.confidence, 0.0f);
    EXPECT_LE(r.confidence, 1.0f);
    EXPECT_GE(r.timestamp_us, last_t);
    last_t = r.timestamp_us;
    Symbol as_start = r.symbol;
    as_start.edge = Edge::start;
    const auto it = std::find(open.begin(), open.end(), as_start);
    if (r.symbol.edge == Edge::start) {
      EXPECT_EQ(it, open.end()) << "started twice: " << to_string(r.symbol);
      open.push_back(as_start);
    } else {
      EXPECT_NE(it, open.end()) << "release without start: " << to_string(r.symbol);
      if (it != open.end()) open.erase(it);
    }
  }
  EXPECT_TRUE(open.empty()) << "left open: " << describe(out);
}

// Four participants on the screen in front, left to right from the person's
// view: P1 at +50° (their left, +X) ... P4 at -50°, 5° below eye level.
glm::vec3 view_direction(float yaw_deg, float pitch_deg) {
  return {std::sin(rad(yaw_deg)) * std::cos(rad(pitch_deg)), std::sin(rad(pitch_deg)),
          std::cos(rad(yaw_deg)) * std::cos(rad(pitch_deg))};
}
const std::array<float, 4> kTargetYaw = {50.0f, 20.0f, -20.0f, -50.0f};
std::vector<ViewTarget> four_targets() {
  std::vector<ViewTarget> v;
  for (int i = 0; i < 4; ++i) {
    v.push_back({static_cast<rhp::symbol::ParticipantId>(i + 1), view_direction(kTargetYaw[i], -5.0f)});
  }
  return v;
}

Recognizer with_view(RecognizerOptions o = {}) {
  Recognizer r(o);
  const std::vector<ViewTarget> v = four_targets();
  EXPECT_TRUE(r.set_view(v).ok());
  return r;
}

// The arm direction (body frame) that puts the hand on the line from the true
// shoulder to the target point 2 m from the head: what a person aiming does.
glm::vec3 aim_at(int side, const glm::vec3& view_dir) {
  rhp::body::Pose pose;
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model{};
  rhp::body::local_to_model(skeleton(), pose, model);
  const glm::vec3 head = model[rhp::body::index(Bone::head)].translation + glm::vec3(0.0f, 0.08f, 0.0f);
  const glm::vec3 s =
      model[rhp::body::index(side == 0 ? Bone::left_upper_arm : Bone::right_upper_arm)].translation;
  return glm::normalize(head + view_dir * 2.0f - s);
}

Figure rest() { return Figure{}; }

Figure pointing(int side, const glm::vec3& dir, float extension) {
  Figure f;
  f.arm[side].dir = dir;
  f.arm[side].extension = extension;
  return f;
}

Figure hand_up(Figure f, int side) {
  f.arm[side].dir = glm::vec3(side == 0 ? 0.1f : -0.1f, 1.0f, 0.1f);
  f.arm[side].extension = 0.95f;
  return f;
}

Script hold(const Figure& f, int from_ms, int to_ms, const Figure& before = rest()) {
  return {{0, before}, {from_ms, f}, {to_ms, f}, {to_ms + 400, before}, {to_ms + 800, before}};
}

// A pointing gesture: rest until onset, the bent arm aims (onset + 350 ms), the
// elbow straightens along the aim (full extension at onset + 750 ms), holds,
// drops back.
constexpr int kOnsetMs = 200;
constexpr int kFullExtensionMs = kOnsetMs + 750;
Script point_gesture(int side, const glm::vec3& dir) {
  return {{0, rest()},
          {kOnsetMs, rest()},
          {kOnsetMs + 350, pointing(side, dir, 0.64f)},
          {kFullExtensionMs, pointing(side, dir, 1.0f)},
          {kFullExtensionMs + 800, pointing(side, dir, 1.0f)},
          {kFullExtensionMs + 1200, rest()},
          {kFullExtensionMs + 1600, rest()}};
}

// ---------------------------------------------------------------------------

TEST(Recognizer, PointingAtEachOfFourTargetsResolvesTheRightParticipant) {
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i < 4; ++i) {
      Recognizer r = with_view();
      const auto out = run(r, frames(point_gesture(side, aim_at(side, view_direction(kTargetYaw[i], -5.0f))),
                                     {.seed = static_cast<std::uint64_t>(10 + i)}));
      const auto s = starts(out);
      ASSERT_EQ(s.size(), 1u) << "side " << side << " target " << i << ": " << describe(out);
      EXPECT_EQ(s[0], Symbol::pointing_at(static_cast<rhp::symbol::ParticipantId>(i + 1))) << describe(out);
      expect_balanced(out);
    }
  }
}

TEST(Recognizer, PointingWhereNoOneIsGivesADirection) {
  // Straight ahead and a little up, between P2 and P3 (±20°): no participant within 12°.
  const glm::vec3 dir = glm::normalize(glm::vec3(0.0f, 0.25f, 1.0f));
  Recognizer r = with_view();
  const auto out = run(r, frames(point_gesture(1, dir)));
  const auto s = starts(out);
  ASSERT_EQ(s.size(), 1u) << describe(out);
  EXPECT_EQ(s[0].label, Label::pointing);
  ASSERT_EQ(s[0].form, TargetForm::direction);
  const glm::vec3 got = glm::normalize(glm::vec3(s[0].param[0], s[0].param[1], s[0].param[2]));
  // The estimated shoulder is off from the true one: a few degrees of error.
  EXPECT_GT(glm::dot(got, dir), std::cos(rad(8.0f))) << to_string(s[0]);
  expect_balanced(out);
}

TEST(Recognizer, ChangedTargetIsReleaseThenStart) {
  const glm::vec3 p2 = aim_at(1, view_direction(kTargetYaw[1], -5.0f));
  const glm::vec3 p4 = aim_at(1, view_direction(kTargetYaw[3], -5.0f));
  const Script s = {{0, rest()},
                    {300, pointing(1, p2, 1.0f)},
                    {1200, pointing(1, p2, 1.0f)},
                    {1500, pointing(1, p4, 1.0f)},
                    {2400, pointing(1, p4, 1.0f)},
                    {2800, rest()},
                    {3200, rest()}};
  Recognizer r = with_view();
  const auto out = run(r, frames(s));
  const auto pts = starts_of(out, Label::pointing);
  ASSERT_EQ(pts.size(), 2u) << describe(out);
  EXPECT_EQ(pts[0], Symbol::pointing_at(2));
  EXPECT_EQ(pts[1], Symbol::pointing_at(4));
  // The release of P2 comes right before the start of P4, at the same frame.
  const auto it = std::find_if(out.begin(), out.end(),
                               [](const Recognized& x) { return x.symbol == Symbol::pointing_at(4); });
  ASSERT_NE(it, out.begin());
  EXPECT_EQ((it - 1)->symbol, Symbol::pointing_at(2).released());
  EXPECT_EQ((it - 1)->timestamp_us, it->timestamp_us);
  expect_balanced(out);
}

TEST(Recognizer, HandsUpWhenBothHandsAreAboveTheHead) {
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(hand_up(hand_up(rest(), 0), 1), 400, 1500)));
  EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::hands_up()}) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, ConfidenceFollowsJointConfidenceAndMargin) {
  const Figure up = hand_up(hand_up(rest(), 0), 1);
  const auto confidence_with = [&](float joint_confidence) {
    Recognizer r = with_view();
    const auto out = run(r, frames(hold(up, 400, 1500), {.confidence = joint_confidence}));
    EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::hands_up()}) << describe(out);
    return out.empty() ? -1.0f : out.front().confidence;
  };
  const float sure = confidence_with(1.0f);
  const float unsure = confidence_with(0.7f);
  // Hands 30 cm above the head are well past the 5 cm threshold: full margin.
  EXPECT_NEAR(sure, 1.0f, 1e-6f);
  EXPECT_NEAR(unsure, 0.7f, 1e-6f);
  // Barely above the threshold: about half.
  Figure low = rest();
  for (int side = 0; side < 2; ++side) {
    low.arm[side].dir = glm::normalize(glm::vec3(side == 0 ? 0.2f : -0.2f, 0.55f, 0.8f));
    low.arm[side].extension = 1.0f;
  }
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(low, 400, 1500), {.noise_m = 0.0f}));
  ASSERT_EQ(starts(out), std::vector<Symbol>{Symbol::hands_up()}) << describe(out);
  EXPECT_GT(out.front().confidence, 0.5f);
  EXPECT_LT(out.front().confidence, 0.8f);
  // The release carries the start's confidence.
  EXPECT_EQ(out.back().confidence, out.front().confidence);
}

TEST(Recognizer, RaiseHandNamesTheSide) {
  for (int side = 0; side < 2; ++side) {
    Recognizer r = with_view();
    const auto out = run(r, frames(hold(hand_up(rest(), side), 400, 1500)));
    EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::raise_hand(side == 0 ? Side::left : Side::right)})
        << describe(out);
    expect_balanced(out);
  }
}

TEST(Recognizer, RaiseHandThenTheOtherHandBecomesHandsUpWithoutOverlap) {
  const Figure one = hand_up(rest(), 1);
  const Figure both = hand_up(one, 0);
  const Script s = {{0, rest()},  {400, one},     {1200, one},   {1600, both},
                    {2600, both}, {3000, rest()}, {3400, rest()}};
  Recognizer r = with_view();
  const auto out = run(r, frames(s));
  ASSERT_EQ(starts(out), (std::vector<Symbol>{Symbol::raise_hand(Side::right), Symbol::hands_up()}))
      << describe(out);
  // raise_hand is released before hands_up starts: the two never overlap.
  int active = 0, most = 0;
  for (const Recognized& x : out) {
    active += x.symbol.edge == Edge::start ? 1 : -1;
    most = std::max(most, active);
  }
  EXPECT_EQ(most, 1) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, PointingWithTheArmAboveTheHeadIsRaiseHand) {
  // Aimed 50° up: the hand ends above the head.
  const glm::vec3 up_forward = glm::normalize(glm::vec3(-0.1f, std::tan(rad(50.0f)), 1.0f));
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(pointing(1, up_forward, 1.0f), 500, 1600)));
  EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::raise_hand(Side::right)}) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, HeadTurnToTheParticipantBeingLookedAt) {
  Figure look;
  look.head_yaw_deg = kTargetYaw[0];
  look.head_pitch_deg = -5.0f;
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(look, 400, 1500)));
  EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::head_turn_to(1)}) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, HeadTurnAwayFromEveryoneGivesYawAndPitch) {
  Figure look;
  look.head_yaw_deg = -80.0f;  // far to their right, past P4
  look.head_pitch_deg = 20.0f;
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(look, 400, 1500)));
  const auto s = starts(out);
  ASSERT_EQ(s.size(), 1u) << describe(out);
  EXPECT_EQ(s[0].label, Label::head_turn);
  ASSERT_EQ(s[0].form, TargetForm::direction);
  EXPECT_NEAR(s[0].param[0], -80, 3);
  EXPECT_NEAR(s[0].param[1], 20, 3);
  expect_balanced(out);
}

TEST(Recognizer, NoHeadTurnWithoutFacingConfidence) {
  Figure look;
  look.head_yaw_deg = -80.0f;
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(look, 400, 1500), {.facing_confidence = 0.0f}));
  EXPECT_TRUE(out.empty()) << describe(out);
}

TEST(Recognizer, WalkingGivesPositionAndVelocityInCentimetres) {
  Figure start_fig, end_fig;
  end_fig.root = glm::vec3(2.4f, 0.0f, 0.0f);  // 0.8 m/s along +X for 3 s
  const Script s = {{0, start_fig}, {500, start_fig}, {3500, end_fig}, {4500, end_fig}};
  // Constant speed in between: linear keys every 100 ms defeat the smoothstep easing.
  Script linear = {{0, start_fig}, {500, start_fig}};
  for (int t = 600; t <= 3500; t += 100) {
    Figure f;
    f.root = glm::vec3(0.8f * static_cast<float>(t - 500) / 1000.0f, 0.0f, 0.0f);
    linear.push_back({t, f});
  }
  linear.push_back({4500, end_fig});
  Recognizer r = with_view();
  const auto out = run(r, frames(linear));
  const auto w = starts_of(out, Label::walking);
  ASSERT_GE(w.size(), 1u) << describe(out);
  EXPECT_LE(w.size(), 2u) << "a steady walk must not restart: " << describe(out);
  EXPECT_NEAR(w[0].param[2], 80, 12);  // v_x cm/s
  EXPECT_NEAR(w[0].param[3], 0, 8);    // v_y (site z) cm/s
  EXPECT_GT(w[0].param[0], 10);        // started a little way along
  EXPECT_LT(w[0].param[0], 100);
  EXPECT_NEAR(w[0].param[1], 0, 5);
  // Released after the stop (3.5 s) plus the hold, before the end.
  const auto rel = std::find_if(out.begin(), out.end(), [](const Recognized& x) {
    return x.symbol.label == Label::walking && x.symbol.edge == Edge::release;
  });
  ASSERT_NE(rel, out.end());
  EXPECT_GT(rel->timestamp_us, 3500000);
  EXPECT_LT(rel->timestamp_us, 4500000);
  EXPECT_EQ(starts(out).size(), w.size()) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, WalkingRestartsWhenTheDirectionChanges) {
  Script s = {{0, rest()}, {500, rest()}};
  glm::vec3 p(0.0f);
  for (int t = 600; t <= 4500; t += 100) {
    p += t <= 2500 ? glm::vec3(0.08f, 0.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 0.08f);
    Figure f;
    f.root = p;
    s.push_back({t, f});
  }
  Recognizer r = with_view();
  const auto out = run(r, frames(s));
  const auto w = starts_of(out, Label::walking);
  ASSERT_GE(w.size(), 2u) << describe(out);
  EXPECT_LE(w.size(), 4u) << describe(out);
  EXPECT_NEAR(w.front().param[2], 80, 12);
  EXPECT_NEAR(w.back().param[3], 80, 12);
  EXPECT_NEAR(w.back().param[2], 0, 12);
  expect_balanced(out);
}

TEST(Recognizer, FoldingArms) {
  Figure f;
  // Forearms across the chest: each hand ends at the other arm's elbow.
  f.arm[0] = {glm::normalize(glm::vec3(-0.63f, -0.30f, 0.40f)), 0.78f, glm::vec3(1.0f, -0.8f, 0.3f)};
  f.arm[1] = {glm::normalize(glm::vec3(0.63f, -0.25f, 0.40f)), 0.78f, glm::vec3(1.0f, -0.8f, 0.3f)};
  Recognizer r = with_view();
  const auto out = run(r, frames(hold(f, 500, 1600)));
  EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::folding_arms()}) << describe(out);
  expect_balanced(out);
}

TEST(Recognizer, HandToWaistNamesTheSide) {
  for (int side = 0; side < 2; ++side) {
    Figure f;
    f.arm[side] = {glm::normalize(glm::vec3(0.05f, -1.0f, 0.05f)), 0.74f, glm::vec3(1.0f, 0.0f, -0.3f)};
    Recognizer r = with_view();
    const auto out = run(r, frames(hold(f, 500, 1600)));
    EXPECT_EQ(starts(out), std::vector<Symbol>{Symbol::hand_to_waist(side == 0 ? Side::left : Side::right)})
        << describe(out);
    expect_balanced(out);
  }
}

TEST(Recognizer, IdleStandingWithSwayGivesNoSymbolsOverTenSeconds) {
  Script s;
  for (int t = 0; t <= 10000; t += 250) {
    Figure f;
    const float ph = static_cast<float>(t) / 1000.0f;
    f.root = glm::vec3(0.015f * std::sin(ph * 1.9f), 0.0f, 0.01f * std::sin(ph * 1.3f));
    f.body_yaw_deg = 3.0f * std::sin(ph * 0.7f);
    f.head_yaw_deg = 6.0f * std::sin(ph * 0.9f);
    f.head_pitch_deg = 3.0f * std::sin(ph * 1.1f);
    f.arm[0].dir =
        glm::normalize(glm::vec3(0.05f * std::sin(ph), -1.0f, 0.08f + 0.04f * std::sin(ph * 1.7f)));
    f.arm[1].dir = glm::normalize(glm::vec3(-0.05f * std::sin(ph * 1.2f), -1.0f, 0.08f));
    s.push_back({t, f});
  }
  Recognizer r = with_view();
  const auto out = run(r, frames(s, {.hz = 30, .noise_m = 0.008f, .seed = 99}));
  EXPECT_TRUE(out.empty()) << describe(out);
}

TEST(Recognizer, HandHoveringAtTheThresholdDoesNotFlicker) {
  // The right hand held right at head height + the enter threshold, with 1 cm
  // noise: it may start once, but never start-release-start.
  Figure f = rest();
  rhp::body::Pose pose;
  std::array<rhp::body::ModelTransform, rhp::body::kBoneCount> model{};
  rhp::body::local_to_model(skeleton(), pose, model);
  const glm::vec3 head = model[rhp::body::index(Bone::head)].translation + glm::vec3(0.0f, 0.08f, 0.0f);
  const glm::vec3 sh = model[rhp::body::index(Bone::right_upper_arm)].translation;
  const glm::vec3 hand = glm::vec3(sh.x - 0.05f, head.y + 0.05f, 0.25f);
  f.arm[1].dir = glm::normalize(hand - sh);
  f.arm[1].extension = glm::length(hand - sh) / 0.53f;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Recognizer r = with_view();
    const auto out = run(r, frames(hold(f, 300, 5000), {.noise_m = 0.01f, .seed = seed}));
    EXPECT_LE(starts(out).size(), 1u) << "seed " << seed << ": " << describe(out);
    expect_balanced(out);
  }
}

TEST(Recognizer, PointingAtTheEdgeOfATargetsConeDoesNotFlicker) {
  // Aimed 9..18° to the side of P2 (the enter angle is 12°; the estimated
  // shoulder shifts the measured angle a little) with 5 mm noise for 4 s: it
  // may start as a direction and then settle on P2, but never swaps back. The
  // sweep reaches 6° past the enter angle so that which offsets fall on which
  // side does not hang on the compiler's rounding (clang and gcc differ at 15°).
  int as_direction = 0, as_participant = 0;
  for (float offset = 9.0f; offset <= 18.0f; offset += 1.0f) {
    const glm::vec3 edge = aim_at(1, view_direction(kTargetYaw[1] - offset, -5.0f));
    Recognizer r = with_view();
    const Script s = {{0, rest()},
                      {400, pointing(1, edge, 1.0f)},
                      {4400, pointing(1, edge, 1.0f)},
                      {4800, rest()},
                      {5200, rest()}};
    const auto out = run(r, frames(s, {.seed = static_cast<std::uint64_t>(offset)}));
    const auto pts = starts_of(out, Label::pointing);
    ASSERT_GE(pts.size(), 1u) << describe(out);
    EXPECT_LE(pts.size(), 2u) << "offset " << offset << ": " << describe(out);
    if (pts.size() == 2) {
      EXPECT_EQ(pts[1], Symbol::pointing_at(2)) << describe(out);
    }
    (pts.back().form == TargetForm::direction ? as_direction : as_participant) += 1;
    expect_balanced(out);
  }
  // The sweep really crosses the boundary.
  EXPECT_GT(as_direction, 0);
  EXPECT_GT(as_participant, 0);
}

TEST(Recognizer, LowConfidenceFramesNeitherStartNorRelease) {
  const Figure up = hand_up(hand_up(rest(), 0), 1);
  // Held up the whole time, but the hands are unsure for the first second:
  // no start then; later a 300 ms dropout (under the 500 ms grace) releases nothing.
  std::vector<BodyFrame> fs = frames(hold(up, 100, 3000));
  for (BodyFrame& f : fs) {
    const std::int64_t ms = f.timestamp_us / 1000;
    if (ms < 1000 || (ms >= 2000 && ms < 2300)) {
      f[Joint::left_hand].confidence = 0.3f;
      f[Joint::right_hand].confidence = 0.3f;
    }
  }
  Recognizer r = with_view();
  std::vector<Recognized> out;
  for (const BodyFrame& f : fs) r.on_frame(f, out);
  ASSERT_EQ(starts(out), std::vector<Symbol>{Symbol::hands_up()}) << describe(out);
  EXPECT_GE(out[0].timestamp_us, 1000000 + 150000) << "needs the hold time of good frames";
  const auto rel = std::find_if(out.begin(), out.end(),
                                [](const Recognized& x) { return x.symbol.edge == Edge::release; });
  ASSERT_NE(rel, out.end());
  EXPECT_GT(rel->timestamp_us, 3000000) << "the dropout at 2.0 s must not release: " << describe(out);
  r.release_all(fs.back().timestamp_us + 1, out);
  expect_balanced(out);
}

TEST(Recognizer, LongDropoutReleasesAfterTheGrace) {
  const Figure up = hand_up(hand_up(rest(), 0), 1);
  std::vector<BodyFrame> fs = frames(hold(up, 100, 3000));
  for (BodyFrame& f : fs) {
    if (f.timestamp_us >= 1500000) f[Joint::left_hand].confidence = 0.1f;
  }
  Recognizer r = with_view();
  std::vector<Recognized> out;
  for (const BodyFrame& f : fs) r.on_frame(f, out);
  ASSERT_EQ(out.size(), 2u) << describe(out);
  EXPECT_EQ(out[1].symbol, Symbol::hands_up().released());
  EXPECT_GT(out[1].timestamp_us, 1500000 + 500000 - 20000);
  EXPECT_LT(out[1].timestamp_us, 1500000 + 500000 + 40000);
}

TEST(Recognizer, ReleaseAllReleasesWhatIsActive) {
  Recognizer r = with_view();
  std::vector<Recognized> out;
  for (const BodyFrame& f : frames({{0, rest()}, {300, hand_up(rest(), 0)}, {1500, hand_up(rest(), 0)}})) {
    r.on_frame(f, out);
  }
  ASSERT_EQ(out.size(), 1u) << describe(out);
  r.release_all(2000000, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].symbol, Symbol::raise_hand(Side::left).released());
  EXPECT_EQ(out[1].timestamp_us, 2000000);
  r.release_all(2100000, out);
  EXPECT_EQ(out.size(), 2u) << "nothing left to release";
}

TEST(Recognizer, FramesOutOfOrderAreIgnored) {
  Recognizer r = with_view();
  std::vector<Recognized> out;
  BodyFrame f;
  f.timestamp_us = 1000;
  r.on_frame(f, out);
  r.on_frame(f, out);
  f.timestamp_us = 500;
  r.on_frame(f, out);
  EXPECT_EQ(r.ignored_frames(), 2);
  EXPECT_TRUE(out.empty());
}

TEST(Recognizer, SetViewRefusesBadTargets) {
  Recognizer r;
  std::vector<ViewTarget> too_many(rhp::symbol::kMaxViewTargets + 1);
  for (std::size_t i = 0; i < too_many.size(); ++i) too_many[i].participant = static_cast<std::uint8_t>(i);
  auto s = r.set_view(too_many);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("set_view: 65 targets, at most 64"));

  s = r.set_view(std::vector<ViewTarget>{{1, {0, 0, 1}}, {64, {0, 0, 1}}});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("target 1: participant 64 is out of range 0..63"));

  s = r.set_view(std::vector<ViewTarget>{{1, {0, 0, 1}}, {2, {1, 0, 0}}, {1, {0, 1, 0}}});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("target 2: participant 1 is listed twice (also target 0)"));

  s = r.set_view(std::vector<ViewTarget>{{3, {0, 0, 0}}});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("target 0: participant 3: direction is zero or not finite"));

  s = r.set_view(std::vector<ViewTarget>{{3, {0, std::nanf(""), 1}}});
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("direction is zero or not finite"));
}

// ---------------------------------------------------------------------------
// Early pointing: scripted gestures with and without feints.

struct Gesture {
  std::string name;
  Script script;
  std::optional<Symbol> final_target;  // nullopt: the arm never really points
  int onset_ms = kOnsetMs;
  int full_extension_ms = kFullExtensionMs;
  int feint_count = 0;  // 1 for the feints
};

std::vector<Gesture> gesture_set() {
  std::vector<Gesture> g;
  for (int i = 0; i < 4; ++i) {
    g.push_back({"point P" + std::to_string(i + 1),
                 point_gesture(1, aim_at(1, view_direction(kTargetYaw[i], -5.0f))),
                 Symbol::pointing_at(static_cast<rhp::symbol::ParticipantId>(i + 1))});
  }
  // Feint: aims at P2, pauses 150 ms half-extended, swings to P3 while extending.
  const glm::vec3 p2 = aim_at(1, view_direction(kTargetYaw[1], -5.0f));
  const glm::vec3 p3 = aim_at(1, view_direction(kTargetYaw[2], -5.0f));
  g.push_back({"feint P2->P3",
               {{0, rest()},
                {kOnsetMs, rest()},
                {kOnsetMs + 350, pointing(1, p2, 0.64f)},
                {kOnsetMs + 500, pointing(1, p2, 0.66f)},
                {kOnsetMs + 900, pointing(1, p3, 1.0f)},
                {kOnsetMs + 1700, pointing(1, p3, 1.0f)},
                {kOnsetMs + 2100, rest()},
                {kOnsetMs + 2500, rest()}},
               Symbol::pointing_at(3),
               kOnsetMs,
               kOnsetMs + 900,
               1});
  // Feint: the arm rises toward P1, hesitates, drops.
  const glm::vec3 p1 = aim_at(1, view_direction(kTargetYaw[0], -5.0f));
  g.push_back({"rise and drop (hesitant)",
               {{0, rest()},
                {kOnsetMs, rest()},
                {kOnsetMs + 350, pointing(1, p1, 0.64f)},
                {kOnsetMs + 450, pointing(1, p1, 0.65f)},
                {kOnsetMs + 800, rest()},
                {kOnsetMs + 1300, rest()}},
               std::nullopt,
               kOnsetMs,
               -1,
               1});
  // Feint: rises and drops in one movement.
  const glm::vec3 p4 = aim_at(1, view_direction(kTargetYaw[3], -5.0f));
  g.push_back({"rise and drop (quick)",
               {{0, rest()},
                {kOnsetMs, rest()},
                {kOnsetMs + 350, pointing(1, p4, 0.64f)},
                {kOnsetMs + 700, rest()},
                {kOnsetMs + 1200, rest()}},
               std::nullopt,
               kOnsetMs,
               -1,
               1});
  return g;
}

struct RecognitionStats {
  std::vector<double> delay_ms;          // onset → first start of the final target
  std::vector<double> ahead_of_full_ms;  // full extension time − that start
  int starts = 0;                        // first starts in all gestures
  int false_alarms = 0;                  // wrong target, or released before full extension / never extended
  int missed = 0;                        // a real pointing never recognised
  int false_alarms_on_plain = 0;         // false alarms on gestures without a feint
  static double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
};

// Each gesture rendered with `seeds` noise seeds, once, shared by both modes.
struct RenderedGesture {
  const Gesture* gesture;
  std::vector<BodyFrame> frames;
};
std::vector<RenderedGesture> render(const std::vector<Gesture>& gestures, int seeds) {
  std::vector<RenderedGesture> out;
  for (const Gesture& g : gestures) {
    for (int seed = 1; seed <= seeds; ++seed) {
      out.push_back({&g, frames(g.script, {.seed = static_cast<std::uint64_t>(seed * 31)})});
    }
  }
  return out;
}

RecognitionStats measure(bool early, const std::vector<RenderedGesture>& set, RecognizerOptions o = {}) {
  RecognitionStats st;
  o.early_pointing = early;
  for (const RenderedGesture& rg : set) {
    const Gesture& g = *rg.gesture;
    {
      Recognizer r = with_view(o);
      const auto out = run(r, rg.frames);
      expect_balanced(out);
      bool first = true;
      bool found_final = false;
      for (std::size_t i = 0; i < out.size(); ++i) {
        const Recognized& x = out[i];
        if (x.symbol.label != Label::pointing || x.symbol.edge != Edge::start) continue;
        if (first) {
          ++st.starts;
          first = false;
          // When was it released?
          std::int64_t released_us = -1;
          for (std::size_t j = i + 1; j < out.size(); ++j) {
            if (out[j].symbol == x.symbol.released()) {
              released_us = out[j].timestamp_us;
              break;
            }
          }
          const bool wrong = !g.final_target || !(x.symbol == *g.final_target);
          const bool early_release =
              g.full_extension_ms < 0 || released_us < std::int64_t{g.full_extension_ms} * 1000;
          if (wrong || early_release) {
            ++st.false_alarms;
            if (g.feint_count == 0) ++st.false_alarms_on_plain;
          }
        }
        if (g.final_target && x.symbol == *g.final_target && !found_final) {
          found_final = true;
          st.delay_ms.push_back(static_cast<double>(x.timestamp_us) / 1000.0 - g.onset_ms);
          st.ahead_of_full_ms.push_back(g.full_extension_ms - static_cast<double>(x.timestamp_us) / 1000.0);
        }
      }
      if (g.final_target && !found_final) ++st.missed;
    }
  }
  return st;
}

TEST(RecognitionStats, EarlyPointingIsEarlierAndOnlyFeintsFoolIt) {
  constexpr int kSeeds = 3;
  const std::vector<Gesture> gestures = gesture_set();
  const std::vector<RenderedGesture> set = render(gestures, kSeeds);
  const RecognitionStats early = measure(true, set);
  const RecognitionStats late = measure(false, set);
  const auto print = [](const char* name, const RecognitionStats& s) {
    std::cout << "[pointing " << name << "] median onset->symbol " << RecognitionStats::median(s.delay_ms)
              << " ms, median ahead of full extension " << RecognitionStats::median(s.ahead_of_full_ms)
              << " ms, first starts " << s.starts << ", false alarms " << s.false_alarms << " ("
              << (s.starts > 0 ? 100.0 * s.false_alarms / s.starts : 0.0) << " %), on feint-free gestures "
              << s.false_alarms_on_plain << ", missed " << s.missed << "\n";
  };
  print("early", early);
  print("late ", late);
  EXPECT_EQ(early.missed, 0);
  EXPECT_EQ(late.missed, 0);
  EXPECT_LT(RecognitionStats::median(early.delay_ms), RecognitionStats::median(late.delay_ms));
  EXPECT_GT(RecognitionStats::median(early.ahead_of_full_ms), 100.0);  // well before full extension
  EXPECT_GT(RecognitionStats::median(late.delay_ms), 0.0);
  EXPECT_LT(RecognitionStats::median(late.delay_ms), 1500.0);
  EXPECT_EQ(late.false_alarms, 0) << "waiting for full extension must not be fooled by these feints";
  // Early starts pay for speed: feints (3 of the 7 gestures) may fool them, real pointings never.
  EXPECT_EQ(early.false_alarms_on_plain, 0);
  EXPECT_LE(early.false_alarms, 3 * kSeeds);
}

TEST(Recognizer, FeintEndsOnTheFinalTarget) {
  for (const bool early : {true, false}) {
    RecognizerOptions o;
    o.early_pointing = early;
    Recognizer r = with_view(o);
    const Gesture g = gesture_set()[4];
    const auto out = run(r, frames(g.script));
    const auto pts = starts_of(out, Label::pointing);
    ASSERT_FALSE(pts.empty()) << describe(out);
    EXPECT_EQ(pts.back(), Symbol::pointing_at(3)) << describe(out);
    if (!early) {
      EXPECT_EQ(pts.size(), 1u) << describe(out);
    }
    expect_balanced(out);
  }
}

// A straight arm (extension tells nothing) swung from rest to P2 in 400 ms and
// held: early pointing names P2 while the swing is still ending, before the
// direction is stable, at 30 and 60 frames/s and under noise; never anyone else.
TEST(Recognizer, EarlyPointingCatchesAStraightArmSwingBeforeItSettles) {
  Figure down = rest();
  down.arm[1].extension = 1.0f;
  const Figure at_p2 = pointing(1, aim_at(1, view_direction(kTargetYaw[1], -5.0f)), 1.0f);
  const Script swing = {{0, down}, {300, down}, {700, at_p2}, {1700, at_p2}, {2100, down}, {2500, down}};
  for (const int hz : {30, 60}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const auto fs = frames(swing, {.hz = hz, .seed = seed});
      std::array<std::int64_t, 2> start_us{-1, -1};
      for (const bool early : {false, true}) {
        RecognizerOptions o;
        o.early_pointing = early;
        Recognizer r = with_view(o);
        const auto out = run(r, fs);
        expect_balanced(out);
        const auto pts = starts_of(out, Label::pointing);
        ASSERT_EQ(pts.size(), 1u) << hz << " Hz, seed " << seed << ": " << describe(out);
        EXPECT_EQ(pts[0], Symbol::pointing_at(2)) << describe(out);
        for (const Recognized& x : out) {
          if (x.symbol == Symbol::pointing_at(2)) start_us[early] = x.timestamp_us;
        }
      }
      // The arm arrives at 700 ms; the stable direction is seen ~100 ms later.
      EXPECT_GE(start_us[0], 700000) << hz << " Hz, seed " << seed;
      EXPECT_LT(start_us[1], 700000) << hz << " Hz, seed " << seed;
      EXPECT_GE(start_us[0] - start_us[1], 80000) << hz << " Hz, seed " << seed;
    }
  }
}

// A straight arm swept from P1 across P2 and P3 to P4 at speed: the swing ends
// on P4, and the participants it passed are never named.
TEST(Recognizer, ASwingSweepingPastParticipantsNamesOnlyWhereItEnds) {
  const Figure at_p1 = pointing(1, aim_at(1, view_direction(kTargetYaw[0], -5.0f)), 1.0f);
  const Figure at_p4 = pointing(1, aim_at(1, view_direction(kTargetYaw[3], -5.0f)), 1.0f);
  Figure down = rest();
  down.arm[1].extension = 1.0f;
  // Rise to P1, hold there too briefly for any start, sweep to P4 in 500 ms.
  const Script sweep = {{0, down},     {200, down},   {500, at_p1}, {520, at_p1},
                        {1020, at_p4}, {2000, at_p4}, {2400, down}, {2800, down}};
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    Recognizer r = with_view();
    const auto out = run(r, frames(sweep, {.hz = 30, .seed = seed}));
    expect_balanced(out);
    const auto pts = starts_of(out, Label::pointing);
    ASSERT_FALSE(pts.empty()) << describe(out);
    for (const Symbol& p : pts) {
      EXPECT_NE(p, Symbol::pointing_at(2)) << describe(out);
      EXPECT_NE(p, Symbol::pointing_at(3)) << describe(out);
    }
    EXPECT_EQ(pts.back(), Symbol::pointing_at(4)) << describe(out);
  }
}

TEST(Recognizer, ArmThatRisesAndDropsWithoutEarlyPointingGivesNothing) {
  RecognizerOptions o;
  o.early_pointing = false;
  for (int k : {5, 6}) {
    Recognizer r = with_view(o);
    const auto out = run(r, frames(gesture_set()[static_cast<std::size_t>(k)].script));
    EXPECT_TRUE(out.empty()) << describe(out);
  }
}

TEST(Recognizer, SteadyFramesDoNotAllocate) {
  // A feint (start, release + start, release) plus a walk, all with a warmed-up output buffer.
  std::vector<BodyFrame> fs = frames(gesture_set()[4].script);
  Recognizer r = with_view();
  std::vector<Recognized> out;
  out.reserve(64);
  const long before = g_allocations.load();
  for (const BodyFrame& f : fs) r.on_frame(f, out);
  r.release_all(fs.back().timestamp_us + 1, out);
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_GE(out.size(), 2u);
}

TEST(Recognizer, SeatedSituationDropsWalking) {
  // Recogniser output goes through the transfer rules: a seated situation sends no walking.
  const auto rules =
      rhp::symbol::load_transfer_rules(std::string(RHP_SOURCE_DIR) + "/assets/transfer_rules/default.json");
  ASSERT_TRUE(rules.ok()) << rules.error().message;
  Script s = {{0, rest()}, {500, rest()}};
  for (int t = 600; t <= 2500; t += 100) {
    Figure f;
    f.root = glm::vec3(0.08f * static_cast<float>(t - 500) / 100.0f, 0.0f, 0.0f);
    s.push_back({t, f});
  }
  const Figure end_fig = s.back().figure;
  s.push_back({2600, hand_up(end_fig, 1)});
  s.push_back({3600, hand_up(end_fig, 1)});
  Recognizer r = with_view();
  const auto out = run(r, frames(s));
  ASSERT_FALSE(starts_of(out, Label::walking).empty()) << describe(out);
  ASSERT_FALSE(starts_of(out, Label::raise_hand).empty()) << describe(out);
  const rhp::symbol::Situation& seated = *rules->situation("seated");
  for (const Recognized& x : out) {
    const std::optional<Symbol> sent = rhp::symbol::apply(seated, x.symbol);
    if (x.symbol.label == Label::walking) {
      EXPECT_EQ(sent, std::nullopt);
    } else {
      EXPECT_EQ(sent, x.symbol);
    }
  }
}

}  // namespace
