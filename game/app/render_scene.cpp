#include "game/app/render_scene.h"

#include <algorithm>
#include <map>

#include "rhp/core/assert.h"
#include "rhp/symbol/symbol.h"

namespace rhp::app {

namespace {

// Classroom roles of paper 5.2: the teacher and the students Mr. Blue, Green, White.
std::string name_for(game::render::SceneKind scene, std::size_t i) {
  if (scene == game::render::SceneKind::classroom) {
    static const char* kNames[] = {"Teacher", "Mr. Blue", "Mr. Green", "Mr. White"};
    if (i < 4) return kNames[i];
    return "Student " + std::to_string(i);
  }
  return "P" + std::to_string(i + 1);
}

}  // namespace

Expected<std::unique_ptr<RenderScene>> RenderScene::create(const SceneSpec& spec, const SiteModels& models,
                                                           const game::present::PackLibrary& library) {
  if (spec.packs.empty()) return fail("rhp render: no avatar packs named");
  std::unique_ptr<RenderScene> s(new RenderScene());
  s->spec_ = spec;
  const std::size_t n = spec.count == 0 ? spec.packs.size() : spec.count;
  // A room's symbols name at most kMaxParticipants participants; a bigger
  // picture (the 40-avatar classroom benchmark) aims among the first of them.
  const std::size_t addressable = std::min<std::size_t>(n, symbol::kMaxParticipants);
  s->placements_ = spec.scene == game::render::SceneKind::classroom ? game::render::classroom_placements(n)
                                                                    : game::render::stage_placements(n);

  std::map<std::string, std::size_t> gpu_index;
  for (std::size_t i = 0; i < n; ++i) {
    std::string note;
    const auto& pack = library.resolve(spec.packs[i % spec.packs.size()], spec.site_override, &note);
    if (!note.empty()) s->notes_.push_back(name_for(spec.scene, i) + ": " + note);
    auto presenter = game::present::AvatarPresenter::create(pack);
    if (!presenter.ok()) return presenter.error();
    s->presenters_.push_back(std::move(presenter).value());
    auto [it, inserted] = gpu_index.emplace(pack.manifest.name, s->gpu_.size());
    if (inserted) {
      auto gpu = game::render::GpuFigure::create(*pack.figure);
      if (!gpu.ok()) return gpu.error();
      s->gpu_.push_back(std::make_unique<game::render::GpuFigure>(std::move(gpu).value()));
    }
    s->gpu_of_.push_back(it->second);
    s->names_.push_back(i < spec.names.size() ? spec.names[i] : name_for(spec.scene, i));
  }
  // Where the others stand, seen from each avatar (its own frame), at chest height.
  s->layouts_.resize(n);
  s->speech_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::mat4 to_local = glm::inverse(s->placements_[i]);
    for (std::size_t k = 0; k < addressable; ++k)
      s->layouts_[i].push_back(glm::vec3(to_local * s->placements_[k] * glm::vec4(0.0f, 1.3f, 0.0f, 1.0f)));
  }

  if (!spec.action.empty() && spec.action != "neutral") {
    const auto& behavior = *models.behavior;
    const auto action = behavior.find(spec.action);
    if (!action) return fail("rhp render: unknown action \"" + spec.action + "\"");
    for (std::size_t i = 0; i < n; ++i) {
      behavior::ActionEvent e;
      e.tick = 0;
      e.action = *action;
      e.phase = behavior::Phase::outward;
      e.parts = behavior.action(*action).parts;
      e.duration_ticks = 12;
      const auto target = static_cast<symbol::ParticipantId>((i + 1) % addressable);
      if (spec.action == "pointing") {
        e.from_symbol = true;
        e.symbol = symbol::Symbol::pointing_at(target);
      } else if (spec.action == "head_turn") {
        e.from_symbol = true;
        e.symbol = symbol::Symbol::head_turn_to(target);
      }
      s->apply(i, e);
    }
  }
  s->update(spec.ticks);
  return s;
}

void RenderScene::apply(std::size_t i, const behavior::ActionEvent& event, std::span<const Fixed> mental) {
  presenters_[i].apply(event, motion::TargetLayout{layouts_[i]}, mental);
}

void RenderScene::set_speech(std::size_t i, float mouth_open, std::string bubble) {
  RHP_ASSERT(i < speech_.size(), "RenderScene::set_speech: no such avatar");
  speech_[i].mouth_open = mouth_open;
  speech_[i].bubble = std::move(bubble);
}

void RenderScene::update(double tick) {
  draws_.resize(presenters_.size());
  for (std::size_t i = 0; i < presenters_.size(); ++i) {
    presenters_[i].set_mouth_open(speech_[i].mouth_open);
    presenters_[i].update(tick);
    game::render::AvatarDraw& d = draws_[i];
    d.figure = gpu_[gpu_of_[i]].get();
    d.palette = presenters_[i].palette();
    d.joint_models = presenters_[i].joint_models();
    d.placement = placements_[i];
    d.tint = presenters_[i].pack().manifest.display_colour;
    d.name_tag = names_[i];
    d.bubble = speech_[i].bubble;  // copy-assign: reuses d.bubble's capacity
  }
}

game::render::FrameDesc RenderScene::frame(const game::render::Camera& camera) const {
  game::render::FrameDesc f;
  f.scene = spec_.scene;
  f.camera = camera;
  f.avatars = draws_;
  f.screen_text = spec_.screen_text;
  f.draw_name_tags = spec_.name_tags;
  return f;
}

}  // namespace rhp::app
