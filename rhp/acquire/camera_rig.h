// rhp::acquire — the camera rig (paper 3.1): one to N calibrated cameras round
// the person. Per camera the blob front end finds head, hands, torso, hips and
// feet; blobs are associated with joints by the joints' predicted positions;
// every joint seen by two or more cameras is triangulated (linear DLT over all
// of them, dropping outliers), one seen by a single camera is placed on its
// ray at the depth its body constrains (the one-camera mode: head depth from
// its apparent size, torso and hips under the head, hands on their arm's
// reach); a standing shoe is where its rays meet the floor; a 1€ filter
// smooths each joint; elbows and knees come from two-bone IK with a swivel
// hint, in the body's axes (sideways from the feet, so a turned head does not
// turn the hips); the face features inside the head blob give the facing.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rhp/acquire/blob_tracker.h"
#include "rhp/acquire/body_source.h"
#include "rhp/acquire/camera_model.h"
#include "rhp/acquire/image_view.h"
#include "rhp/acquire/one_euro.h"
#include "rhp/body/body_frame.h"
#include "rhp/core/expected.h"

namespace rhp::acquire {

inline constexpr int kMaxRigCameras = 8;

// The person's size: every segment of the default humanoid (1.7 m) scaled by
// height / 1.7. The calibration pose measures it.
struct BodyDimensions {
  double height_m = 1.7;
  double scale() const { return height_m / 1.7; }
};

struct RigOptions {
  // How far (pixels at the camera's resolution) a blob may be from where its
  // joint was predicted and still be that joint.
  double gate_px = 90.0;
  double hand_gate_px = 160.0;
  // While every point is tracked, each camera looks only within this margin
  // of the box round the points' predicted pixels (0: always the whole frame).
  double search_margin_px = 120.0;
  // The first frames (and after a loss) search most of the image.
  double acquire_gate_px = 400.0;
  // A triangulated joint whose views disagree by more than this is refit without the worst view.
  double outlier_px = 4.0;
  OneEuroFilter::Params filter{1.5, 0.3, 1.0};
  bool filter_joints = true;
};

// What the last frame saw, for tests, the HUD and benchmarks.
struct RigFrameStats {
  int cameras = 0;
  // Per body::Joint: how many cameras saw it (0 for elbows and knees, which are solved).
  std::array<int, body::kJointCount> views{};
  int facing_views = 0;
};

// The tracked points the blobs give directly.
enum class RigPoint : std::uint8_t { head, left_hand, right_hand, torso, hips, left_foot, right_foot };
inline constexpr int kRigPointCount = 7;

class CameraRig {
 public:
  // 1..kMaxRigCameras cameras, each with a positive image size; a rig of
  // cameras with differing names is fine, duplicate names are refused.
  static Expected<CameraRig> create(std::vector<CameraModel> cameras,
                                    ColourModel colours = ColourModel::defaults(), BodyDimensions body = {},
                                    RigOptions options = {});
  CameraRig(CameraRig&&) noexcept;
  CameraRig& operator=(CameraRig&&) noexcept;
  ~CameraRig();

  // One synchronised set of frames, `images[i]` from camera i (BGR or RGBA, the
  // camera's size), taken at `t_us`. Writes the person into `out` (joints not
  // found have confidence 0). A frame of the wrong size is refused, naming
  // the camera; the rig keeps its state.
  Status process(std::span<const ImageView> images, std::int64_t t_us, body::BodyFrame& out);

  // The calibration pose: the person stands at `feet_at` (site frame) in a T-pose
  // facing +Z. Learns the shirt, trousers and shoes colours (skin too, unless
  // `keep_skin`) from where the default body projects in every camera, and the
  // person's height from the triangulated head. The message names what could not be learned.
  Status learn_from_calibration_pose(std::span<const ImageView> images, glm::dvec3 feet_at,
                                     bool keep_skin = false);

  // Forgets the tracked person (the next frame searches from the rest pose).
  void reset();

  const std::vector<CameraModel>& cameras() const;
  const ColourModel& colours() const;
  const BodyDimensions& body() const;
  const RigFrameStats& last_stats() const;
  // The blobs camera `i` saw in the last frame.
  const CameraBlobs& last_blobs(int i) const;

 private:
  struct State;
  explicit CameraRig(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

// Where the rig's points sit on a body in the default humanoid's T-pose,
// standing at the origin facing +Z (site frame) — the rest pose it predicts
// from before it has seen anyone, and the spots it samples colours from.
glm::dvec3 rest_point(RigPoint p, const BodyDimensions& body);

}  // namespace rhp::acquire
