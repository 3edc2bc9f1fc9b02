// game::app — the camera rig's closed loop: the human avatar acts out a
// scripted sequence of gestures, two or three virtual calibrated cameras draw
// it offscreen (Mesa), and those images are what a real rig would see. The
// script is the ground truth for the symbols, the figure's own bones for the
// joints. Used by the closed-loop test, `rhp bench capture` and
// `rhp capture-sim` (which writes the views as video files).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "game/app/site_assets.h"
#include "game/present/avatar_presenter.h"
#include "game/render/camera.h"
#include "game/render/gpu_figure.h"
#include "game/render/renderer.h"
#include "rhp/acquire/camera_model.h"
#include "rhp/body/body_frame.h"
#include "rhp/symbol/recognizer.h"
#include "rhp/symbol/symbol.h"

namespace rhp::app {

// One scripted gesture: the action of the behavior model, its target (for
// pointing and head_turn), when its outward starts and when its homeward does.
struct ScriptedGesture {
  std::string action;
  std::optional<symbol::ParticipantId> target;
  double start_s = 0.0;
  double end_s = 0.0;
};

struct CaptureLoopSpec {
  int width = 640, height = 480;
  int cameras = 3;  // 1..3, on an arc in front of the person
  double fps = 30.0;
  double duration_s = 0.0;  // 0: the script's end plus a second
  std::vector<ScriptedGesture> script;
  // The pointing game's room at this site: the other participants appear in
  // front of the person, on a row 2.5 m away (their chest height, 1.3 m).
  int participants = 5;       // the person is participant 0
  bool draw_scenery = false;  // a plain backdrop, as a capture room has
};

// The default script: idle, point at P1, hands up, head turn to P4, point at
// P4, raise the right hand, point at P2, idle.
std::vector<ScriptedGesture> default_capture_script();

// The person of the loop without the cameras: the script played through the
// human pack's motion model, frame by frame, with the joints as ground truth.
// No GL: `rhp bench bandwidth` and `rhp symbolize --scripted` use it headless.
class ScriptedPerformer {
 public:
  static Expected<std::unique_ptr<ScriptedPerformer>> create(const CaptureLoopSpec& spec,
                                                             const SiteModels& models,
                                                             const game::present::PackLibrary& library);
  int frame_count() const { return frame_count_; }
  const std::vector<symbol::ViewTarget>& view_targets() const { return view_targets_; }
  // Poses the avatar for frame k (k must not decrease between calls) and
  // writes its joints as the rig defines them (rhp::acquire::rest_point).
  void pose(int k, body::BodyFrame& truth);
  const game::present::AvatarPresenter& presenter() const { return *presenter_; }
  game::present::AvatarPresenter& presenter() { return *presenter_; }
  // Plays the whole script from the start and writes it as a BVH file: the
  // body's bones (no fingers, eyes or jaw) with VRM names, metres, ZXY
  // rotations — what `rhp symbolize FILE.bvh` reads back. Resets the performer.
  Status write_bvh(const std::string& path);

 private:
  ScriptedPerformer() = default;
  struct Pending {
    double at_s;
    behavior::ActionEvent event;
  };
  CaptureLoopSpec spec_;
  std::unique_ptr<game::present::AvatarPresenter> presenter_;
  std::vector<glm::vec3> layout_;
  std::vector<symbol::ViewTarget> view_targets_;
  std::vector<Pending> pending_;  // by time
  std::size_t next_ = 0;
  int frame_count_ = 0;
};

class CaptureLoop {
 public:
  // Needs a current render Context of spec.width x spec.height (offscreen).
  static Expected<std::unique_ptr<CaptureLoop>> create(const CaptureLoopSpec& spec, const SiteModels& models,
                                                       const game::present::PackLibrary& library,
                                                       const game::render::Context& context);
  ~CaptureLoop();

  int frame_count() const { return performer_->frame_count(); }
  double frame_time_s() const { return 1.0 / spec_.fps; }
  const std::vector<acquire::CameraModel>& cameras() const { return cameras_; }
  // Where each other participant appears to the person (from the head).
  const std::vector<symbol::ViewTarget>& view_targets() const { return performer_->view_targets(); }
  const CaptureLoopSpec& spec() const { return spec_; }

  // Poses the avatar for frame k and draws it from every camera: `bgr[i]` gets
  // camera i's image (BGR, top row first, width*3 bytes a row); `truth` the
  // figure's joints as the rig defines them (rhp::acquire::rest_point).
  Status render(int k, std::vector<std::vector<std::uint8_t>>& bgr, body::BodyFrame& truth);
  // Draws the avatar in `pose` (the calibration pose: Pose::identity() is the
  // T-pose) from every camera, outside the script.
  Status render_pose(const body::Pose& pose, std::vector<std::vector<std::uint8_t>>& bgr);

 private:
  CaptureLoop() = default;
  Status draw(const game::present::AvatarPresenter& presenter, std::vector<std::vector<std::uint8_t>>& bgr);

  CaptureLoopSpec spec_;
  const game::render::Context* context_ = nullptr;
  std::unique_ptr<ScriptedPerformer> performer_;
  std::unique_ptr<game::render::Renderer> renderer_;
  std::unique_ptr<game::render::GpuFigure> gpu_;
  std::vector<game::render::Camera> views_;
  std::vector<acquire::CameraModel> cameras_;
};

// The default script's performer with the site's models and packs it needs,
// kept together so the pack the performer poses outlives it. For the
// headless commands (symbolize --scripted, bench bandwidth, capture-sim).
struct ScriptedSession {
  SiteModels models;
  std::unique_ptr<game::present::PackLibrary> library;
  std::unique_ptr<ScriptedPerformer> performer;
};
Expected<ScriptedSession> scripted_session(double fps = 30.0, int participants = 5);

// Where the other participants of a room appear to a person at the origin: on
// a row 2.5 m in front at chest height, participant 1 on the person's left
// (+X). Index 0 is the person. Shared by the loop and `rhp symbolize`.
std::vector<glm::vec3> front_row_layout(int participants);
std::vector<symbol::ViewTarget> front_row_view(int participants);

}  // namespace rhp::app
