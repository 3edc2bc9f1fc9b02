// rhp::symbol — Recognizer: turns a person's BodyFrame stream into symbols with
// start / release edges (paper 3.1: "pointing(P3)", "hands_up", ...). Every
// gesture has separate enter / exit thresholds and hold times so noise near a
// threshold does not flicker, and pointing can start early, before the arm is
// fully extended. Results depend only on frame timestamps, never on a clock.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "rhp/body/body_frame.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"

namespace rhp::symbol {

// How the body is read (site frame: metres, +Y up, at rest facing +Z, left +X):
// - Lateral axis (toward the person's left) from the knees, which turn with the
//   body but not with the head or the arms; without confident knees, +X. The
//   body's forward is lateral × up (+Z at rest): the rest facing for head turns
//   and "in front" for folded arms. The facing is not used for it, or a turned
//   head would turn the body with it.
// - Shoulders: torso + shoulder_height·(head − torso) ± shoulder_half_width_m
//   along the lateral axis (within 7 cm of the default 1.7 m skeleton's);
//   "hips" the same with hip_height / hip_half_width_m: where a hand rests on
//   the waist (about the iliac crest), not the leg joint.
// - Arm extension: |shoulder→hand| / (|shoulder→elbow| + |elbow→hand|), so it
//   needs no calibrated arm length.
// - Pointing: a ViewTarget's direction is from the head, the arm's ray from
//   the shoulder, so each target is placed view_distance_m from the head and
//   the angle is between the ray and shoulder→that point (parallax-corrected;
//   with a huge view_distance_m it is the plain angle between directions).
// - head_turn_by: yaw about +Y from the body's forward, positive toward the
//   person's left (right-handed); pitch positive up; degrees, rounded.
// - walking(px, py, vx, vy): px, py = torso x, z in cm at the start edge;
//   vx, vy = torso x, z velocity in cm/s over walk_window_ms. A receiver dead-
//   reckons; walking restarts only when that goes off (see the options).
// Exclusions: hands_up and raise_hand never overlap (one is released before
// the other starts); a hand above the head is raise_hand, never pointing; an
// arm in raise_hand, hand_to_waist or folding_arms does not point; only one
// pointing at a time (the right arm wins a tie).

// Where another participant appears to this person: a unit direction in the
// site frame from the person's head (the site's view layout: their face on the
// screen in front, or their seat in the room).
struct ViewTarget {
  ParticipantId participant = 0;
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
};
inline constexpr int kMaxViewTargets = kMaxParticipants;

// Thresholds. Distances in metres, angles in degrees, times in milliseconds,
// speeds in m/s. "enter" thresholds must be passed to start a symbol, the looser
// "exit" thresholds to keep it; *_hold_ms is how long a condition must hold
// before the edge is emitted.
struct RecognizerOptions {
  // Joints below this confidence do not count: a frame that needs them neither
  // starts a symbol nor, for `grace_ms` after the last good frame, releases one.
  float min_joint_confidence = 0.5f;
  int grace_ms = 500;
  int enter_hold_ms = 150;
  int exit_hold_ms = 200;

  // Body estimate. BodyFrame has no shoulders or hips: they are placed on the
  // torso→head line (fraction of the way, negative = below the torso) and
  // ± half a width along the body's lateral axis (from the knees, else +X).
  float shoulder_height = 0.35f;
  float shoulder_half_width_m = 0.18f;
  float hip_height = -0.40f;
  float hip_half_width_m = 0.15f;

  // Pointing: the ray from the estimated shoulder through the hand. With
  // early_pointing a pointing at a participant starts once the arm is >=
  // pointing_early_extension and either its direction is stable or a swing is
  // ending on that participant (below); otherwise (and always for
  // pointing_toward) only at pointing_full_extension and still. On
  // the test's scripted gestures (recognizer_test.cpp, RecognitionStats) early
  // starts ~400 ms sooner, ~420 ms before full extension, and every feint there
  // (3 of 7 gestures) fools it at first; late starts are never fooled. On the
  // closed loop's rendered figure, whose arm swings up straight, the swing rule
  // starts ~130 ms sooner (`rhp bench capture`).
  bool early_pointing = true;
  float pointing_early_extension = 0.60f;       // |shoulder→hand| / (upper + lower arm), early start
  float pointing_full_extension = 0.90f;        // the same, start without early pointing
  float pointing_exit_extension = 0.50f;        // kept while above this
  float pointing_enter_elevation_deg = -40.0f;  // ray at least this far above horizontal
  float pointing_exit_elevation_deg = -50.0f;
  float pointing_enter_deg = 12.0f;             // a participant is the target within this angle
  float pointing_exit_deg = 20.0f;              // the current target is kept within this angle...
  float pointing_switch_margin_deg = 5.0f;      // ...unless another is nearer by this much
  float pointing_direction_change_deg = 15.0f;  // pointing_toward restarts past this
  // ViewTargets are taken to lie this far from the head, so the shoulder's ray
  // is compared with the direction shoulder → target point (parallax-corrected).
  float view_distance_m = 2.0f;
  // The arm is "stable" when its smoothed direction stays within
  // stable_spread_deg of the current one over the last stable_ms; "still" also
  // needs the extension to vary less than still_extension_spread.
  int stable_ms = 100;
  float stable_spread_deg = 8.0f;
  float still_extension_spread = 0.05f;
  float direction_smoothing_ms = 40.0f;  // time constant of the direction filter
  // Early pointing on a swing (a straight arm raised or swept to its target,
  // where extension tells nothing): the arm's angular speed, measured over
  // swing_speed_ms, has fallen below swing_settle_fraction of its peak in the
  // last swing_window_ms (which reached swing_min_peak_deg_s) and is still
  // falling, and both the arm's direction and where it will stop at that
  // deceleration (at most swing_max_predict_deg further) resolve to the same
  // participant. A swing that sweeps past a participant at speed never names it.
  int swing_speed_ms = 30;
  int swing_window_ms = 600;
  float swing_min_peak_deg_s = 60.0f;
  float swing_settle_fraction = 0.5f;
  float swing_max_predict_deg = 15.0f;

  // A hand is above the head when hand.y - head.y exceeds these.
  float hand_above_head_enter_m = 0.05f;
  float hand_above_head_exit_m = -0.03f;

  // Head turn: angle between facing and the body's rest forward.
  float head_turn_enter_deg = 15.0f;
  float head_turn_exit_deg = 10.0f;
  float head_target_deg = 12.0f;       // a ViewTarget within this of the facing is the target
  float head_turn_change_deg = 15.0f;  // head_turn_by restarts when yaw or pitch move this much
  // A head turn starts or changes only once the facing has stayed within this
  // of the current one for enter_hold_ms: a head sweeping past gives no symbols.
  float head_stable_deg = 6.0f;

  // Walking: torso ground-plane speed over walk_window_ms.
  float walk_enter_m_s = 0.30f;
  float walk_exit_m_s = 0.15f;
  int walk_window_ms = 300;
  int walk_hold_ms = 400;  // both to start and to release
  // Restart walking when the receiver's dead reckoning (start position +
  // velocity × time) is off by this much, or the velocity changes by this much.
  float walk_restart_position_m = 0.30f;
  float walk_restart_velocity_m_s = 0.20f;

  // Folding arms: each hand within this of the opposite elbow, and in front of
  // the torso by fold_front_m.
  float fold_enter_m = 0.15f;
  float fold_exit_m = 0.20f;
  float fold_front_m = 0.03f;

  // Hand to waist: hand within this of the estimated hip, elbow out to the
  // side (lateral distance from the torso) by elbow_out_*.
  float waist_enter_m = 0.12f;
  float waist_exit_m = 0.17f;
  float elbow_out_enter_m = 0.26f;
  float elbow_out_exit_m = 0.22f;
};

struct Recognized {
  Symbol symbol;
  std::int64_t timestamp_us = 0;  // of the frame that decided the edge
  // 0..1: the needed joints' lowest confidence times how far past the enter
  // threshold the gesture was (half at the threshold, full at a clear margin).
  // A release carries its start's confidence.
  float confidence = 0.0f;
};

// Frames kept for the time windows (stability, walking speed). 256 frames cover
// the longest default window (300 ms) up to 850 Hz; at higher rates the windows
// shrink to what the history holds (stability then reads as not yet stable).
inline constexpr int kRecognizerHistory = 256;
// Frames with a timestamp outside 0..kMaxTimestampUs (about 285 years) are
// ignored, so no time difference can overflow.
inline constexpr std::int64_t kMaxTimestampUs = std::int64_t{1} << 53;
// Joint coordinates beyond this (metres) are treated as not seen.
inline constexpr float kMaxCoordinateM = 1000.0f;

class Recognizer {
 public:
  explicit Recognizer(RecognizerOptions options = {});

  // Replaces the view layout (copied; the span need not outlive the call).
  // Active symbols keep their targets until the next stable frame re-resolves
  // them. Returns a Status rather than nothing because the layout comes from
  // the site's configuration: it refuses (and keeps the old layout) more than
  // kMaxViewTargets targets, a participant id out of range or listed twice,
  // and a direction that is zero or not finite; the message names the index.
  Status set_view(std::span<const ViewTarget> targets);

  // Consumes one frame and appends the edges it decides to `out` (releases
  // before starts). Every start is followed later by exactly one release; a
  // changed target or parameter is a release then a start. A frame whose
  // timestamp is not after the previous one, or outside 0..kMaxTimestampUs, is
  // ignored; joints that are NaN or absurdly far count as unseen. Allocates
  // nothing itself (only `out` may grow).
  void on_frame(const body::BodyFrame& frame, std::vector<Recognized>& out);
  // Releases every active symbol at `t_us` (source lost, situation changed)
  // and forgets the history.
  void release_all(std::int64_t t_us, std::vector<Recognized>& out);

  const RecognizerOptions& options() const { return options_; }
  // Frames ignored because their timestamp went backwards or repeated.
  int ignored_frames() const { return ignored_frames_; }

 private:
  // One recognised gesture's state: inactive (maybe a candidate since
  // `since_us`) or active with `symbol` (maybe failing its exit test since
  // `since_us`, or showing a changed candidate since `change_since_us`).
  struct Track {
    bool active = false;
    Symbol symbol{};
    float confidence = 0.0f;
    std::int64_t since_us = 0;
    bool since_set = false;
    std::int64_t change_since_us = 0;
    bool change_set = false;
    std::int64_t last_good_us = 0;
    std::int64_t started_us = 0;
  };
  enum class Cond : std::uint8_t { unknown, no, yes };
  // The per-frame facts the windows look back over.
  struct Sample {
    std::int64_t t_us = 0;
    std::array<bool, 2> arm_ok{};
    std::array<glm::vec3, 2> direction{};  // smoothed shoulder→hand, unit
    std::array<float, 2> extension{};
    bool torso_ok = false;
    float torso_x = 0.0f, torso_z = 0.0f;
    bool facing_ok = false;
    glm::vec3 facing{0.0f, 0.0f, 1.0f};  // unit
  };

  void step(Track& track, Cond cond, const Symbol& candidate, float confidence, bool may_start,
            bool wants_restart, int enter_hold_ms, int exit_hold_ms, std::int64_t t,
            std::vector<Recognized>& out);
  void start(Track& track, const Symbol& s, float confidence, std::int64_t t, std::vector<Recognized>& out);
  void release(Track& track, std::int64_t t, std::vector<Recognized>& out);
  const Sample& sample_back(int k) const;  // k = 0 newest
  bool arm_stable(int arm, bool need_still) const;
  bool facing_stable() const;
  // Nearest view target to a ray from `origin`, parallax-corrected; -1 if none.
  int nearest_target(const glm::vec3& head, const glm::vec3& origin, const glm::vec3& dir,
                     float* angle_deg) const;
  float angle_to_target(int index, const glm::vec3& head, const glm::vec3& origin,
                        const glm::vec3& dir) const;
  // Angular speed of an arm (deg/s) between sample k and the first older one
  // at least swing_speed_ms before it; -1 without such a pair.
  float arm_speed_deg_s(int arm, int k) const;
  // A swing of `arm` is ending on view target `target` (see swing_* options).
  bool swing_ends_at(int arm, const glm::vec3& head, const glm::vec3& shoulder, int target) const;
  // `target`: the view target the arm's direction resolves to, or -1.
  bool pointing_may_start(int arm, const glm::vec3& head, const glm::vec3& shoulder, int target) const;
  void recognize_pointing(const body::BodyFrame& f, const glm::vec3& head,
                          const std::array<glm::vec3, 2>& shoulder, const std::array<bool, 2>& hand_up,
                          const std::array<bool, 2>& blocked, std::vector<Recognized>& out);

  RecognizerOptions options_;
  std::array<ViewTarget, kMaxViewTargets> view_{};
  int view_count_ = 0;

  std::array<Sample, kRecognizerHistory> history_{};
  int history_head_ = 0;  // index of the newest sample
  int history_size_ = 0;
  bool have_frame_ = false;
  std::int64_t last_t_us_ = 0;
  int ignored_frames_ = 0;

  Track pointing_;
  int pointing_arm_ = 0;  // 0 left, 1 right: the arm of the active pointing
  Track hands_up_;
  std::array<Track, 2> raise_hand_{};
  Track head_turn_;
  Track walking_;
  std::int64_t walk_start_us_ = 0;
  float walk_px_ = 0.0f, walk_pz_ = 0.0f, walk_vx_ = 0.0f, walk_vz_ = 0.0f;
  Track folding_arms_;
  std::array<Track, 2> hand_to_waist_{};
};

}  // namespace rhp::symbol
