#include "rhp/symbol/recognizer.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>

namespace rhp::symbol {

namespace {

using body::Joint;

constexpr float kPi = 3.14159265358979f;
constexpr float kInfiniteDeg = 1000.0f;

float deg(float rad) { return rad * (180.0f / kPi); }
float rad(float degrees) { return degrees * (kPi / 180.0f); }

float angle_deg(const glm::vec3& a, const glm::vec3& b) {  // both unit
  return deg(std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f)));
}

// Half confidence exactly at a threshold, full at one `scale` past it: a
// gesture that barely qualifies is reported as doubtful.
float margin_factor(float margin, float scale) {
  return std::clamp(0.5f + 0.5f * margin / scale, 0.0f, 1.0f);
}

std::int16_t to_i16(float v, float lo, float hi) {
  return static_cast<std::int16_t>(std::lround(std::clamp(v, lo, hi)));
}

Symbol direction_symbol(const glm::vec3& d) {
  const auto q = [](float c) { return to_i16(c * 127.0f, -127.0f, 127.0f); };
  Symbol s = Symbol::pointing_toward(q(d.x), q(d.y), q(d.z));
  // A unit vector always has a component of magnitude >= 0.577, so never all zero.
  return s;
}

glm::vec3 symbol_direction(const Symbol& s) {
  const glm::vec3 v(s.param[0], s.param[1], s.param[2]);
  const float len = glm::length(v);
  return len > 0.0f ? v / len : glm::vec3(0.0f, 0.0f, 1.0f);
}

}  // namespace

Recognizer::Recognizer(RecognizerOptions options) : options_(options) {}

Status Recognizer::set_view(std::span<const ViewTarget> targets) {
  if (targets.size() > static_cast<std::size_t>(kMaxViewTargets)) {
    return fail("set_view: " + std::to_string(targets.size()) + " targets, at most " +
                std::to_string(kMaxViewTargets));
  }
  std::array<ViewTarget, kMaxViewTargets> view{};
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const ViewTarget& t = targets[i];
    const std::string where = "set_view: target " + std::to_string(i) + ": ";
    if (t.participant >= kMaxParticipants) {
      return fail(where + "participant " + std::to_string(t.participant) + " is out of range 0.." +
                  std::to_string(kMaxParticipants - 1));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (targets[j].participant == t.participant) {
        return fail(where + "participant " + std::to_string(t.participant) +
                    " is listed twice (also target " + std::to_string(j) + ")");
      }
    }
    const glm::vec3 d = t.direction;
    const float len = glm::length(d);
    if (!std::isfinite(d.x) || !std::isfinite(d.y) || !std::isfinite(d.z) || !(len > 1e-6f)) {
      return fail(where + "participant " + std::to_string(t.participant) +
                  ": direction is zero or not finite");
    }
    view[i] = {t.participant, d / len};
  }
  view_ = view;
  view_count_ = static_cast<int>(targets.size());
  return {};
}

const Recognizer::Sample& Recognizer::sample_back(int k) const {
  RHP_ASSERT(k >= 0 && k < history_size_, "Recognizer::sample_back out of range");
  return history_[static_cast<std::size_t>((history_head_ - k + kRecognizerHistory) % kRecognizerHistory)];
}

bool Recognizer::arm_stable(int arm, bool need_still) const {
  if (history_size_ == 0) return false;
  const Sample& now = sample_back(0);
  if (!now.arm_ok[arm]) return false;
  const float cos_limit = std::cos(rad(options_.stable_spread_deg));
  const std::int64_t window_us = std::int64_t{options_.stable_ms} * 1000;
  for (int k = 1; k < history_size_; ++k) {
    const Sample& s = sample_back(k);
    if (!s.arm_ok[arm]) return false;
    if (glm::dot(s.direction[arm], now.direction[arm]) < cos_limit) return false;
    if (need_still && std::abs(s.extension[arm] - now.extension[arm]) > options_.still_extension_spread) {
      return false;
    }
    if (now.t_us - s.t_us >= window_us) return true;
  }
  return false;  // not enough history to cover the window yet
}

bool Recognizer::facing_stable() const {
  if (history_size_ == 0) return false;
  const Sample& now = sample_back(0);
  if (!now.facing_ok) return false;
  const float cos_limit = std::cos(rad(options_.head_stable_deg));
  const std::int64_t window_us = std::int64_t{options_.enter_hold_ms} * 1000;
  for (int k = 1; k < history_size_; ++k) {
    const Sample& s = sample_back(k);
    if (!s.facing_ok || glm::dot(s.facing, now.facing) < cos_limit) return false;
    if (now.t_us - s.t_us >= window_us) return true;
  }
  return false;
}

float Recognizer::angle_to_target(int index, const glm::vec3& head, const glm::vec3& origin,
                                  const glm::vec3& dir) const {
  const glm::vec3 point = head + view_[static_cast<std::size_t>(index)].direction * options_.view_distance_m;
  const glm::vec3 v = point - origin;
  const float len = glm::length(v);
  if (!(len > 1e-6f)) return kInfiniteDeg;
  return angle_deg(v / len, dir);
}

int Recognizer::nearest_target(const glm::vec3& head, const glm::vec3& origin, const glm::vec3& dir,
                               float* angle) const {
  int best = -1;
  float best_angle = kInfiniteDeg;
  for (int i = 0; i < view_count_; ++i) {
    const float a = angle_to_target(i, head, origin, dir);
    if (a < best_angle) {
      best_angle = a;
      best = i;
    }
  }
  *angle = best_angle;
  return best;
}

void Recognizer::start(Track& track, const Symbol& s, float confidence, std::int64_t t,
                       std::vector<Recognized>& out) {
  track.active = true;
  track.symbol = s;
  track.confidence = confidence;
  track.since_set = false;
  track.change_set = false;
  track.last_good_us = t;
  track.started_us = t;
  out.push_back({s, t, confidence});
}

void Recognizer::release(Track& track, std::int64_t t, std::vector<Recognized>& out) {
  if (!track.active) return;
  out.push_back({track.symbol.released(), t, track.confidence});
  track = Track{};
}

void Recognizer::step(Track& track, Cond cond, const Symbol& candidate, float confidence, bool may_start,
                      bool wants_restart, int enter_hold_ms, int exit_hold_ms, std::int64_t t,
                      std::vector<Recognized>& out) {
  const std::int64_t enter_us = std::int64_t{enter_hold_ms} * 1000;
  const std::int64_t exit_us = std::int64_t{exit_hold_ms} * 1000;
  if (cond == Cond::unknown) {
    // A start needs an unbroken run of good frames; an active symbol survives
    // a short dropout (occlusion, a tracking glitch).
    if (!track.active) {
      track.since_set = false;
      return;
    }
    if (t - track.last_good_us > std::int64_t{options_.grace_ms} * 1000) release(track, t, out);
    return;
  }
  track.last_good_us = t;
  if (!track.active) {
    if (cond == Cond::no) {
      track.since_set = false;
      return;
    }
    if (!track.since_set) {
      track.since_us = t;
      track.since_set = true;
    }
    // A blocked candidate keeps its timer: it starts as soon as the gesture
    // that excludes it ends.
    if (may_start && t - track.since_us >= enter_us) start(track, candidate, confidence, t, out);
    return;
  }
  if (cond == Cond::no) {
    track.change_set = false;
    if (!track.since_set) {
      track.since_us = t;
      track.since_set = true;
    }
    if (t - track.since_us >= exit_us) release(track, t, out);
    return;
  }
  track.since_set = false;
  if (!wants_restart) {
    track.change_set = false;
    return;
  }
  if (!track.change_set) {
    track.change_since_us = t;
    track.change_set = true;
  }
  if (t - track.change_since_us >= enter_us) {
    release(track, t, out);
    start(track, candidate, confidence, t, out);
  }
}

float Recognizer::arm_speed_deg_s(int arm, int k) const {
  const Sample& a = sample_back(k);
  if (!a.arm_ok[arm]) return -1.0f;
  const std::int64_t gap_us = std::int64_t{options_.swing_speed_ms} * 1000;
  for (int j = k + 1; j < history_size_; ++j) {
    const Sample& b = sample_back(j);
    if (!b.arm_ok[arm]) return -1.0f;
    const std::int64_t dt_us = a.t_us - b.t_us;
    if (dt_us >= gap_us)
      return angle_deg(a.direction[arm], b.direction[arm]) * 1e6f / static_cast<float>(dt_us);
  }
  return -1.0f;
}

bool Recognizer::swing_ends_at(int arm, const glm::vec3& head, const glm::vec3& shoulder, int target) const {
  const RecognizerOptions& o = options_;
  if (target < 0 || history_size_ < 3) return false;
  const float speed = arm_speed_deg_s(arm, 0);
  if (!(speed > 0.0f)) return false;
  // The speed one step before, for the deceleration, and the swing's peak.
  const Sample& now = sample_back(0);
  const std::int64_t gap_us = std::int64_t{o.swing_speed_ms} * 1000;
  const std::int64_t window_us = std::int64_t{o.swing_window_ms} * 1000;
  float before = -1.0f, peak = speed;
  std::int64_t before_dt_us = 0;
  int before_k = 0;
  for (int k = 1; k < history_size_; ++k) {
    const Sample& s = sample_back(k);
    if (now.t_us - s.t_us > window_us || !s.arm_ok[arm]) break;
    const float v = arm_speed_deg_s(arm, k);
    if (v < 0.0f) break;
    if (before < 0.0f && now.t_us - s.t_us >= gap_us) {
      before = v;
      before_dt_us = now.t_us - s.t_us;
      before_k = k;
    }
    peak = std::max(peak, v);
  }
  if (before < 0.0f || peak < o.swing_min_peak_deg_s) return false;
  if (speed > o.swing_settle_fraction * peak || !(speed < before)) return false;
  // Where it stops at this deceleration: speed² / (2 · deceleration) further on,
  // turning the way it turns now.
  const float decel = (before - speed) * 1e6f / static_cast<float>(before_dt_us);
  const float ahead = std::min(speed * speed / (2.0f * decel), o.swing_max_predict_deg);
  const glm::vec3& d = now.direction[arm];
  const glm::vec3 motion = d - sample_back(before_k).direction[arm];
  const glm::vec3 tangent = motion - glm::dot(motion, d) * d;
  const float tangent_len = glm::length(tangent);
  if (!(tangent_len > 1e-6f)) return false;
  const float a = rad(ahead);
  const glm::vec3 stop = std::cos(a) * d + std::sin(a) * (tangent / tangent_len);
  float stop_angle = 0.0f;
  return nearest_target(head, shoulder, stop, &stop_angle) == target && stop_angle <= o.pointing_enter_deg;
}

bool Recognizer::pointing_may_start(int arm, const glm::vec3& head, const glm::vec3& shoulder,
                                    int target) const {
  const Sample& now = sample_back(0);
  const float ext = now.extension[arm];
  if (options_.early_pointing && target >= 0 && ext >= options_.pointing_early_extension &&
      (arm_stable(arm, false) || swing_ends_at(arm, head, shoulder, target))) {
    return true;
  }
  return ext >= options_.pointing_full_extension && arm_stable(arm, true);
}

void Recognizer::recognize_pointing(const body::BodyFrame& f, const glm::vec3& head,
                                    const std::array<glm::vec3, 2>& shoulder,
                                    const std::array<bool, 2>& hand_up, const std::array<bool, 2>& blocked,
                                    std::vector<Recognized>& out) {
  const RecognizerOptions& o = options_;
  const std::int64_t t = f.timestamp_us;
  const Sample& now = sample_back(0);
  const auto joint_confidence = [&](int arm) {
    const Joint hand = arm == 0 ? Joint::left_hand : Joint::right_hand;
    const Joint elbow = arm == 0 ? Joint::left_elbow : Joint::right_elbow;
    return std::min(
        {f[hand].confidence, f[elbow].confidence, f[Joint::head].confidence, f[Joint::torso].confidence});
  };
  // Candidate symbol for an arm: the participant within the enter angle, else a direction.
  // *target: the view target resolved, or -1.
  const auto candidate = [&](int arm, int* target, float* confidence) {
    const glm::vec3& d = now.direction[arm];
    float a = 0.0f;
    const int best = nearest_target(head, shoulder[arm], d, &a);
    const bool has = best >= 0 && a <= o.pointing_enter_deg;
    *target = has ? best : -1;
    const float ext_margin =
        margin_factor(now.extension[arm] -
                          (o.early_pointing && has ? o.pointing_early_extension : o.pointing_full_extension),
                      0.2f);
    const float angle_margin = has ? margin_factor(o.pointing_enter_deg - a, o.pointing_enter_deg) : 1.0f;
    *confidence = joint_confidence(arm) * std::min(ext_margin, angle_margin);
    return has ? Symbol::pointing_at(view_[static_cast<std::size_t>(best)].participant) : direction_symbol(d);
  };

  if (pointing_.active) {
    const int arm = pointing_arm_;
    if (!now.arm_ok[arm]) {
      if (t - pointing_.last_good_us > std::int64_t{o.grace_ms} * 1000) release(pointing_, t, out);
      return;
    }
    pointing_.last_good_us = t;
    const glm::vec3& d = now.direction[arm];
    const bool pose_holds = now.extension[arm] >= o.pointing_exit_extension &&
                            deg(std::asin(std::clamp(d.y, -1.0f, 1.0f))) >= o.pointing_exit_elevation_deg &&
                            !hand_up[arm] && !blocked[arm];
    if (!pose_holds) {
      if (!pointing_.since_set) {
        pointing_.since_us = t;
        pointing_.since_set = true;
      }
      if (t - pointing_.since_us >= std::int64_t{o.exit_hold_ms} * 1000) release(pointing_, t, out);
      return;
    }
    pointing_.since_set = false;
    // While the arm moves the target stays; it is re-resolved once it settles.
    if (!arm_stable(arm, false)) return;
    const Symbol& current = pointing_.symbol;
    bool changed = false;
    if (current.form == TargetForm::participant) {
      int index = -1;
      for (int i = 0; i < view_count_; ++i) {
        if (view_[static_cast<std::size_t>(i)].participant == current.param[0]) index = i;
      }
      const float a = index >= 0 ? angle_to_target(index, head, shoulder[arm], d) : kInfiniteDeg;
      float best_angle = 0.0f;
      const int best = nearest_target(head, shoulder[arm], d, &best_angle);
      changed = a > o.pointing_exit_deg ||
                (best >= 0 && best != index && best_angle + o.pointing_switch_margin_deg < a);
    } else {
      float best_angle = 0.0f;
      const int best = nearest_target(head, shoulder[arm], d, &best_angle);
      changed = (best >= 0 && best_angle <= o.pointing_enter_deg) ||
                angle_deg(symbol_direction(current), d) > o.pointing_direction_change_deg;
    }
    if (!changed) return;
    int target = -1;
    float confidence = 0.0f;
    const Symbol next = candidate(arm, &target, &confidence);
    if (next == current || !pointing_may_start(arm, head, shoulder[arm], target)) return;
    release(pointing_, t, out);
    start(pointing_, next, confidence, t, out);
    pointing_arm_ = arm;
    return;
  }

  // Right arm first: with both arms qualifying in the same frame, the usual pointing hand wins.
  for (int arm : {1, 0}) {
    if (!now.arm_ok[arm] || blocked[arm] || hand_up[arm]) continue;
    const glm::vec3& d = now.direction[arm];
    if (deg(std::asin(std::clamp(d.y, -1.0f, 1.0f))) < o.pointing_enter_elevation_deg) continue;
    int target = -1;
    float confidence = 0.0f;
    const Symbol s = candidate(arm, &target, &confidence);
    if (!pointing_may_start(arm, head, shoulder[arm], target)) continue;
    start(pointing_, s, confidence, t, out);
    pointing_arm_ = arm;
    return;
  }
}

void Recognizer::on_frame(const body::BodyFrame& f, std::vector<Recognized>& out) {
  const RecognizerOptions& o = options_;
  const std::int64_t t = f.timestamp_us;
  if (t < 0 || t > kMaxTimestampUs || (have_frame_ && t <= last_t_us_)) {
    ++ignored_frames_;
    return;
  }
  const float dt_ms = have_frame_ ? static_cast<float>(t - last_t_us_) / 1000.0f : 0.0f;
  have_frame_ = true;
  last_t_us_ = t;
  const std::size_t first_new = out.size();

  const float min_conf = o.min_joint_confidence;
  // A joint counts when it is confident and its position is a real place: a
  // NaN or a coordinate beyond kMaxCoordinateM from a broken source is unseen.
  const auto good = [&](Joint j) {
    const glm::vec3& p = f[j].position;
    return f[j].confidence >= min_conf && std::abs(p.x) <= kMaxCoordinateM &&
           std::abs(p.y) <= kMaxCoordinateM && std::abs(p.z) <= kMaxCoordinateM;
  };
  const auto pos = [&](Joint j) { return f[j].position; };
  const auto conf = [&](Joint j) { return std::clamp(f[j].confidence, 0.0f, 1.0f); };
  constexpr std::array<Joint, 2> kHand = {Joint::left_hand, Joint::right_hand};
  constexpr std::array<Joint, 2> kElbow = {Joint::left_elbow, Joint::right_elbow};

  // The body's lateral axis (toward its left) from the knees, which turn with
  // the body but not with the head or arms; without them, the rest frame (+X).
  glm::vec3 left(1.0f, 0.0f, 0.0f);
  if (good(Joint::left_knee) && good(Joint::right_knee)) {
    glm::vec3 v = pos(Joint::left_knee) - pos(Joint::right_knee);
    v.y = 0.0f;
    const float len = glm::length(v);
    if (len > 0.05f) left = v / len;
  }
  const glm::vec3 up(0.0f, 1.0f, 0.0f);
  const glm::vec3 forward = glm::cross(left, up);  // +X × +Y = +Z at rest

  const bool core_ok = good(Joint::head) && good(Joint::torso);
  const glm::vec3 head = pos(Joint::head);
  const glm::vec3 torso = pos(Joint::torso);
  const glm::vec3 axis = head - torso;
  const glm::vec3 shoulder_base = torso + o.shoulder_height * axis;
  const std::array<glm::vec3, 2> shoulder = {shoulder_base + o.shoulder_half_width_m * left,
                                             shoulder_base - o.shoulder_half_width_m * left};
  const glm::vec3 hip_base = torso + o.hip_height * axis;
  const std::array<glm::vec3, 2> hip = {hip_base + o.hip_half_width_m * left,
                                        hip_base - o.hip_half_width_m * left};

  // This frame's sample: smoothed arm directions, extensions, torso.
  Sample s;
  s.t_us = t;
  const Sample* previous = history_size_ > 0 ? &sample_back(0) : nullptr;
  for (int arm = 0; arm < 2; ++arm) {
    if (!core_ok || !good(kHand[arm]) || !good(kElbow[arm])) continue;
    const glm::vec3 hand = pos(kHand[arm]);
    const glm::vec3 elbow = pos(kElbow[arm]);
    const float reach = glm::length(elbow - shoulder[arm]) + glm::length(hand - elbow);
    const glm::vec3 ray = hand - shoulder[arm];
    const float len = glm::length(ray);
    if (!(reach > 1e-4f) || !(len > 1e-4f)) continue;
    glm::vec3 dir = ray / len;
    if (previous != nullptr && previous->arm_ok[arm]) {
      const float alpha = 1.0f - std::exp(-dt_ms / o.direction_smoothing_ms);
      const glm::vec3 mixed = previous->direction[arm] + alpha * (dir - previous->direction[arm]);
      const float mixed_len = glm::length(mixed);
      if (mixed_len > 1e-4f) dir = mixed / mixed_len;
    }
    s.arm_ok[arm] = true;
    s.direction[arm] = dir;
    s.extension[arm] = len / reach;
  }
  s.torso_ok = good(Joint::torso);
  {
    const float len = glm::length(f.facing);
    s.facing_ok = f.facing_confidence >= min_conf && std::isfinite(len) && len > 1e-6f && len < 1e6f;
    if (s.facing_ok) s.facing = f.facing / len;
  }
  s.torso_x = torso.x;
  s.torso_z = torso.z;
  history_head_ = (history_head_ + 1) % kRecognizerHistory;
  history_[static_cast<std::size_t>(history_head_)] = s;
  history_size_ = std::min(history_size_ + 1, kRecognizerHistory);

  // Hands above the head, with hysteresis per gesture: `up_enter` to start, `up_hold` to keep.
  std::array<bool, 2> hand_ok{}, up_enter{}, up_hold{};
  std::array<float, 2> up_margin{};
  for (int arm = 0; arm < 2; ++arm) {
    hand_ok[arm] = core_ok && good(kHand[arm]);
    up_margin[arm] = pos(kHand[arm]).y - head.y;
    up_enter[arm] = hand_ok[arm] && up_margin[arm] > o.hand_above_head_enter_m;
    up_hold[arm] = hand_ok[arm] && up_margin[arm] > o.hand_above_head_exit_m;
  }
  const auto cond_of = [](bool known, bool holds) {
    return !known ? Cond::unknown : holds ? Cond::yes : Cond::no;
  };

  // raise_hand(side): that hand above the head, the other low (below the shoulders).
  for (int arm = 0; arm < 2; ++arm) {
    const int other = 1 - arm;
    Track& tr = raise_hand_[static_cast<std::size_t>(arm)];
    const bool known = hand_ok[arm] && hand_ok[other];
    const bool holds =
        tr.active ? up_hold[arm] && !up_enter[other] : up_enter[arm] && pos(kHand[other]).y < shoulder_base.y;
    const float c = std::min({conf(kHand[arm]), conf(kHand[other]), conf(Joint::head), conf(Joint::torso)}) *
                    margin_factor(up_margin[arm] - o.hand_above_head_enter_m, 0.15f);
    const bool may_start = !hands_up_.active && !(pointing_.active && pointing_arm_ == arm);
    step(tr, cond_of(known, holds), Symbol::raise_hand(arm == 0 ? Side::left : Side::right), c, may_start,
         false, o.enter_hold_ms, o.exit_hold_ms, t, out);
  }
  {
    const bool known = hand_ok[0] && hand_ok[1];
    const bool holds = hands_up_.active ? up_hold[0] && up_hold[1] : up_enter[0] && up_enter[1];
    const float c =
        std::min({conf(Joint::left_hand), conf(Joint::right_hand), conf(Joint::head), conf(Joint::torso)}) *
        margin_factor(std::min(up_margin[0], up_margin[1]) - o.hand_above_head_enter_m, 0.15f);
    const bool may_start = !raise_hand_[0].active && !raise_hand_[1].active && !pointing_.active;
    step(hands_up_, cond_of(known, holds), Symbol::hands_up(), c, may_start, false, o.enter_hold_ms,
         o.exit_hold_ms, t, out);
  }

  // folding_arms: each hand near the opposite elbow, both in front of the torso.
  {
    const bool known = core_ok && good(Joint::left_hand) && good(Joint::right_hand) &&
                       good(Joint::left_elbow) && good(Joint::right_elbow);
    const float d = std::max(glm::length(pos(Joint::left_hand) - pos(Joint::right_elbow)),
                             glm::length(pos(Joint::right_hand) - pos(Joint::left_elbow)));
    const float front = std::min(glm::dot(pos(Joint::left_hand) - torso, forward),
                                 glm::dot(pos(Joint::right_hand) - torso, forward));
    const bool holds = folding_arms_.active ? d < o.fold_exit_m && front > 0.0f
                                            : d < o.fold_enter_m && front > o.fold_front_m;
    const float c = std::min({conf(Joint::left_hand), conf(Joint::right_hand), conf(Joint::left_elbow),
                              conf(Joint::right_elbow), conf(Joint::torso)}) *
                    margin_factor(o.fold_enter_m - d, 0.1f);
    step(folding_arms_, cond_of(known, holds), Symbol::folding_arms(), c, !pointing_.active, false,
         o.enter_hold_ms, o.exit_hold_ms, t, out);
  }

  // hand_to_waist(side): hand near that hip, elbow out to the side.
  for (int arm = 0; arm < 2; ++arm) {
    Track& tr = hand_to_waist_[static_cast<std::size_t>(arm)];
    const bool known = core_ok && good(kHand[arm]) && good(kElbow[arm]);
    const float d = glm::length(pos(kHand[arm]) - hip[arm]);
    const float out_side = glm::dot(pos(kElbow[arm]) - torso, arm == 0 ? left : -left);
    const bool holds = tr.active ? d < o.waist_exit_m && out_side > o.elbow_out_exit_m
                                 : d < o.waist_enter_m && out_side > o.elbow_out_enter_m;
    const float c = std::min({conf(kHand[arm]), conf(kElbow[arm]), conf(Joint::torso), conf(Joint::head)}) *
                    margin_factor(o.waist_enter_m - d, 0.1f);
    const bool may_start = !(pointing_.active && pointing_arm_ == arm) && !folding_arms_.active;
    step(tr, cond_of(known, holds), Symbol::hand_to_waist(arm == 0 ? Side::left : Side::right), c, may_start,
         false, o.enter_hold_ms, o.exit_hold_ms, t, out);
  }

  // Pointing, blocked per arm by the gestures that use that arm.
  {
    std::array<bool, 2> blocked{};
    for (int arm = 0; arm < 2; ++arm) {
      blocked[static_cast<std::size_t>(arm)] = hands_up_.active || folding_arms_.active ||
                                               raise_hand_[static_cast<std::size_t>(arm)].active ||
                                               hand_to_waist_[static_cast<std::size_t>(arm)].active;
    }
    recognize_pointing(f, head, shoulder, up_enter, blocked, out);
  }

  // head_turn: only from a reported facing; yaw toward the body's left is
  // positive (right-handed about +Y), pitch up is positive.
  {
    const bool known = s.facing_ok;
    const glm::vec3 facing = known ? s.facing : forward;
    const bool stable = facing_stable();
    const float turn = angle_deg(facing, forward);
    const bool holds = head_turn_.active ? turn > o.head_turn_exit_deg : turn > o.head_turn_enter_deg;
    float target_angle = kInfiniteDeg;
    int best = -1;
    for (int i = 0; i < view_count_; ++i) {
      const float a = angle_deg(view_[static_cast<std::size_t>(i)].direction, facing);
      // The current target wins ties and keeps a wider cone (hysteresis).
      const bool current = head_turn_.active && head_turn_.symbol.form == TargetForm::participant &&
                           head_turn_.symbol.param[0] == view_[static_cast<std::size_t>(i)].participant;
      const float effective = current ? a - 0.5f * o.head_target_deg : a;
      if (effective < target_angle) {
        target_angle = effective;
        best = i;
      }
    }
    Symbol candidate;
    if (best >= 0 && target_angle <= o.head_target_deg) {
      candidate = Symbol::head_turn_to(view_[static_cast<std::size_t>(best)].participant);
    } else {
      const float yaw = deg(std::atan2(glm::dot(facing, left), glm::dot(facing, forward)));
      const float pitch = deg(std::asin(std::clamp(facing.y, -1.0f, 1.0f)));
      candidate = Symbol::head_turn_by(to_i16(yaw, -180.0f, 180.0f), to_i16(pitch, -90.0f, 90.0f));
    }
    bool wants_restart = false;
    if (head_turn_.active) {
      const Symbol& cur = head_turn_.symbol;
      if (cur.form != candidate.form) {
        wants_restart = true;
      } else if (cur.form == TargetForm::participant) {
        wants_restart = cur.param[0] != candidate.param[0];
      } else {
        const int dyaw = std::abs(cur.param[0] - candidate.param[0]);
        const int wrapped = std::min(dyaw, 360 - dyaw);
        wants_restart =
            static_cast<float>(wrapped) > o.head_turn_change_deg ||
            static_cast<float>(std::abs(cur.param[1] - candidate.param[1])) > o.head_turn_change_deg;
      }
    }
    const float c =
        std::clamp(f.facing_confidence, 0.0f, 1.0f) * margin_factor(turn - o.head_turn_enter_deg, 15.0f);
    step(head_turn_, cond_of(known, holds), candidate, std::min(c, 1.0f), stable, wants_restart && stable,
         o.enter_hold_ms, o.exit_hold_ms, t, out);
  }

  // walking: torso ground-plane velocity over the window, sustained.
  {
    const std::int64_t window_us = std::int64_t{o.walk_window_ms} * 1000;
    bool known = false;
    float vx = 0.0f, vz = 0.0f;
    if (s.torso_ok) {
      for (int k = 1; k < history_size_; ++k) {
        const Sample& old = sample_back(k);
        if (!old.torso_ok) break;
        const std::int64_t age = t - old.t_us;
        if (age >= window_us) {
          const float dt_s = static_cast<float>(age) / 1e6f;
          vx = (s.torso_x - old.torso_x) / dt_s;
          vz = (s.torso_z - old.torso_z) / dt_s;
          known = true;
          break;
        }
      }
    }
    const float speed = std::sqrt(vx * vx + vz * vz);
    const bool holds = walking_.active ? speed > o.walk_exit_m_s : speed > o.walk_enter_m_s;
    const Symbol candidate = Symbol::walking(
        to_i16(s.torso_x * 100.0f, -32767.0f, 32767.0f), to_i16(s.torso_z * 100.0f, -32767.0f, 32767.0f),
        to_i16(vx * 100.0f, -32767.0f, 32767.0f), to_i16(vz * 100.0f, -32767.0f, 32767.0f));
    bool wants_restart = false;
    if (walking_.active) {
      const float age_s = static_cast<float>(t - walk_start_us_) / 1e6f;
      const float ex = walk_px_ + walk_vx_ * age_s - s.torso_x;
      const float ez = walk_pz_ + walk_vz_ * age_s - s.torso_z;
      const float dvx = vx - walk_vx_, dvz = vz - walk_vz_;
      wants_restart = std::sqrt(ex * ex + ez * ez) > o.walk_restart_position_m ||
                      std::sqrt(dvx * dvx + dvz * dvz) > o.walk_restart_velocity_m_s;
    }
    const float c = conf(Joint::torso) * margin_factor(speed - o.walk_enter_m_s, 0.3f);
    step(walking_, cond_of(known, holds), candidate, c, true, wants_restart, o.walk_hold_ms, o.walk_hold_ms,
         t, out);
    if (walking_.active && walking_.started_us == t) {
      walk_start_us_ = t;
      walk_px_ = s.torso_x;
      walk_pz_ = s.torso_z;
      walk_vx_ = vx;
      walk_vz_ = vz;
    }
  }

  // Releases first, so a receiver never sees two exclusive gestures overlap
  // inside one frame (raise_hand released, then hands_up started). In place, no allocation.
  for (std::size_t i = first_new + 1; i < out.size(); ++i) {
    for (std::size_t j = i;
         j > first_new && out[j].symbol.edge == Edge::release && out[j - 1].symbol.edge == Edge::start; --j) {
      std::swap(out[j], out[j - 1]);
    }
  }
}

void Recognizer::release_all(std::int64_t t_us, std::vector<Recognized>& out) {
  release(pointing_, t_us, out);
  release(hands_up_, t_us, out);
  for (Track& tr : raise_hand_) release(tr, t_us, out);
  release(head_turn_, t_us, out);
  release(walking_, t_us, out);
  release(folding_arms_, t_us, out);
  for (Track& tr : hand_to_waist_) release(tr, t_us, out);
  // Also forget pending candidates: what comes next starts from scratch.
  pointing_ = Track{};
  hands_up_ = Track{};
  raise_hand_ = {};
  head_turn_ = Track{};
  walking_ = Track{};
  folding_arms_ = Track{};
  hand_to_waist_ = {};
  history_size_ = 0;
}

}  // namespace rhp::symbol
