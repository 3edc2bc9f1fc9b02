// game::app — a scene of posed avatars ready to draw: packs resolved at this
// site, placed by the scene's layout, each acting one action (aimed at the
// next participant where the action takes a target), uploaded to the GPU.
// Shared by `rhp render` and `rhp bench render`.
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
#include "game/render/scene_layout.h"

namespace rhp::app {

struct SceneSpec {
  game::render::SceneKind scene = game::render::SceneKind::stage;
  std::vector<std::string> packs = {"human", "robot", "fish"};  // cycled over the avatars
  std::size_t count = 0;                                        // 0: one per pack named
  std::string site_override;                                    // show everyone as this pack
  std::string action;                                           // "" or "neutral": the neutral posture
  double ticks = 30.0;      // how far into the action (sim ticks at 30 Hz)
  std::string screen_text;  // the classroom board
  bool name_tags = true;
  std::vector<std::string> names;  // name tags; empty: P1.. or the classroom cast
};

class RenderScene {
 public:
  // Needs a current render Context. Errors name the pack or the action.
  static Expected<std::unique_ptr<RenderScene>> create(const SceneSpec& spec, const SiteModels& models,
                                                       const game::present::PackLibrary& library);

  // Hands avatar `i` a planner event of the sim (presentation of a game).
  void apply(std::size_t i, const behavior::ActionEvent& event, std::span<const Fixed> mental = {});
  void set_screen_text(std::string text) { spec_.screen_text = std::move(text); }
  // Avatar `i` speaks: how open its mouth is (0..1, clamped; from the voice's
  // loudness) and the words recognised (a speech bubble; empty: none). Both
  // show from the next update() until set again. `i` < size().
  void set_speech(std::size_t i, float mouth_open, std::string bubble);
  // Moves every avatar's motion to `tick` and rebuilds the draw list.
  void update(double tick);
  game::render::FrameDesc frame(const game::render::Camera& camera) const;
  const std::vector<glm::mat4>& placements() const { return placements_; }
  const std::vector<std::string>& notes() const { return notes_; }
  std::size_t size() const { return presenters_.size(); }

 private:
  RenderScene() = default;

  SceneSpec spec_;
  std::vector<glm::mat4> placements_;
  std::vector<game::present::AvatarPresenter> presenters_;
  std::vector<std::unique_ptr<game::render::GpuFigure>> gpu_;  // one per distinct pack
  std::vector<std::size_t> gpu_of_;                            // per avatar
  std::vector<std::string> names_;
  struct Speech {
    float mouth_open = 0.0f;
    std::string bubble;
  };
  std::vector<Speech> speech_;  // per avatar
  std::vector<game::render::AvatarDraw> draws_;
  std::vector<std::vector<glm::vec3>> layouts_;  // per avatar: where the others are, in its frame
  std::vector<std::string> notes_;
};

}  // namespace rhp::app
