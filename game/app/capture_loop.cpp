#include "game/app/capture_loop.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/euler_angles.hpp>
#include <numbers>

#include "rhp/body/pose.h"

namespace rhp::app {

namespace {

constexpr double kTickHz = 30.0;  // the sim's tick rate, which the motion model counts in
constexpr std::uint16_t kOutwardTicks = 12, kHomewardTicks = 12;

glm::vec3 at(const body::ModelTransform& t, glm::vec3 local) { return t.translation + t.rotation * local; }

}  // namespace

std::vector<ScriptedGesture> default_capture_script() {
  return {
      {"pointing", 1, 1.5, 3.0},  {"hands_up", std::nullopt, 4.0, 5.5},           {"head_turn", 4, 6.5, 8.0},
      {"pointing", 4, 9.0, 10.5}, {"raise_right_hand", std::nullopt, 11.5, 12.7}, {"pointing", 2, 13.5, 15.0},
  };
}

std::vector<glm::vec3> front_row_layout(int participants) {
  std::vector<glm::vec3> layout = {glm::vec3(0.0f, 1.3f, 0.0f)};
  const int others = participants - 1;
  for (int k = 0; k < others; ++k) {
    const float x = others == 1 ? 0.0f : 1.8f - 3.6f * static_cast<float>(k) / static_cast<float>(others - 1);
    layout.push_back(glm::vec3(x, 1.3f, 2.5f));
  }
  return layout;
}

std::vector<symbol::ViewTarget> front_row_view(int participants) {
  const std::vector<glm::vec3> layout = front_row_layout(participants);
  const glm::vec3 eye(0.0f, 1.63f, 0.0f);
  std::vector<symbol::ViewTarget> view;
  for (std::size_t p = 1; p < layout.size(); ++p)
    view.push_back(
        symbol::ViewTarget{static_cast<symbol::ParticipantId>(p), glm::normalize(layout[p] - eye)});
  return view;
}

Expected<std::unique_ptr<ScriptedPerformer>> ScriptedPerformer::create(
    const CaptureLoopSpec& spec, const SiteModels& models, const game::present::PackLibrary& library) {
  if (spec.participants < 2 || spec.participants > 9) return fail("capture loop: 2 to 9 participants");
  if (!(spec.fps > 0.0 && spec.fps <= 240.0)) return fail("capture loop: a frame rate of 0..240 fps");
  std::unique_ptr<ScriptedPerformer> p(new ScriptedPerformer());
  p->spec_ = spec;
  const auto& pack = library.resolve("human", "", nullptr);
  auto presenter = game::present::AvatarPresenter::create(pack);
  if (!presenter.ok()) return presenter.error();
  p->presenter_ = std::make_unique<game::present::AvatarPresenter>(std::move(presenter).value());
  p->layout_ = front_row_layout(spec.participants);
  p->view_targets_ = front_row_view(spec.participants);

  // The script as planner events.
  const behavior::BehaviorModel& behavior = *models.behavior;
  double last = 0.0;
  for (const ScriptedGesture& g : spec.script) {
    const auto action = behavior.find(g.action);
    if (!action) return fail("capture loop: the behavior model has no action \"" + g.action + "\"");
    if (!(g.end_s > g.start_s)) return fail("capture loop: " + g.action + " ends before it starts");
    behavior::ActionEvent e;
    e.action = *action;
    e.parts = behavior.action(*action).parts;
    if (g.target) {
      e.from_symbol = true;
      e.symbol = g.action == "head_turn" ? symbol::Symbol::head_turn_to(*g.target)
                                         : symbol::Symbol::pointing_at(*g.target);
    }
    e.tick = static_cast<std::int32_t>(std::lround(g.start_s * kTickHz));
    e.phase = behavior::Phase::outward;
    e.duration_ticks = kOutwardTicks;
    p->pending_.push_back(Pending{g.start_s, e});
    e.tick = static_cast<std::int32_t>(std::lround(g.end_s * kTickHz));
    e.phase = behavior::Phase::homeward;
    e.duration_ticks = kHomewardTicks;
    p->pending_.push_back(Pending{g.end_s, e});
    last = std::max(last, g.end_s);
  }
  std::stable_sort(p->pending_.begin(), p->pending_.end(),
                   [](const Pending& a, const Pending& b) { return a.at_s < b.at_s; });
  const double duration = spec.duration_s > 0.0 ? spec.duration_s : last + 1.0;
  p->frame_count_ = static_cast<int>(std::floor(duration * spec.fps));
  return p;
}

void ScriptedPerformer::pose(int k, body::BodyFrame& truth) {
  const double t = static_cast<double>(k) / spec_.fps;
  while (next_ < pending_.size() && pending_[next_].at_s <= t + 1e-9) {
    presenter_->apply(pending_[next_].event, motion::TargetLayout{layout_}, {});
    ++next_;
  }
  presenter_->update(t * kTickHz);

  // The normalised pose on the default skeleton (the human pack's own), at the
  // points the rig tracks.
  std::array<body::ModelTransform, body::kBoneCount> model{};
  body::local_to_model(body::Skeleton::default_humanoid(), presenter_->pose(), model);
  auto bone = [&](body::Bone b) { return model[static_cast<std::size_t>(body::index(b))]; };
  truth = body::BodyFrame{};
  truth.timestamp_us = static_cast<std::int64_t>(std::llround(t * 1e6));
  auto set = [&](body::Joint j, glm::vec3 pos) {
    truth[j].position = pos;
    truth[j].confidence = 1.0f;
  };
  using body::Bone;
  using body::Joint;
  set(Joint::head, at(bone(Bone::head), {0.0f, 0.09f, 0.005f}));
  set(Joint::torso, at(bone(Bone::chest), {0.0f, 0.05f, 0.0f}));
  set(Joint::left_hand, at(bone(Bone::left_hand), {0.07f, 0.0f, 0.0f}));
  set(Joint::right_hand, at(bone(Bone::right_hand), {-0.07f, 0.0f, 0.0f}));
  set(Joint::left_elbow, bone(Bone::left_lower_arm).translation);
  set(Joint::right_elbow, bone(Bone::right_lower_arm).translation);
  set(Joint::left_knee, bone(Bone::left_lower_leg).translation);
  set(Joint::right_knee, bone(Bone::right_lower_leg).translation);
  set(Joint::left_foot, at(bone(Bone::left_foot), {0.0f, -0.025f, 0.025f}));
  set(Joint::right_foot, at(bone(Bone::right_foot), {0.0f, -0.025f, 0.025f}));
  truth.facing = glm::normalize(bone(Bone::head).rotation * glm::vec3(0.0f, 0.0f, 1.0f));
  truth.facing_confidence = 1.0f;
}

Status ScriptedPerformer::write_bvh(const std::string& path) {
  using body::Bone;
  // The body's bones in hierarchy order (parents first), and the end of each chain.
  const std::vector<Bone> bones = {Bone::hips,
                                   Bone::spine,
                                   Bone::chest,
                                   Bone::upper_chest,
                                   Bone::neck,
                                   Bone::head,
                                   Bone::left_shoulder,
                                   Bone::left_upper_arm,
                                   Bone::left_lower_arm,
                                   Bone::left_hand,
                                   Bone::right_shoulder,
                                   Bone::right_upper_arm,
                                   Bone::right_lower_arm,
                                   Bone::right_hand,
                                   Bone::left_upper_leg,
                                   Bone::left_lower_leg,
                                   Bone::left_foot,
                                   Bone::left_toes,
                                   Bone::right_upper_leg,
                                   Bone::right_lower_leg,
                                   Bone::right_foot,
                                   Bone::right_toes};
  const body::Skeleton& sk = body::Skeleton::default_humanoid();
  std::string text = "HIERARCHY\n";
  // Writes `b` and its children among `bones`, depth-first.
  std::function<void(Bone, int)> write = [&](Bone b, int depth) {
    const std::string pad(static_cast<std::size_t>(depth) * 2, ' ');
    const glm::vec3 o = sk.rest_offset[static_cast<std::size_t>(body::index(b))];
    char line[160];
    text +=
        pad + (b == Bone::hips ? "ROOT " : "JOINT ") + std::string(body::vrm_name(b)) + "\n" + pad + "{\n";
    std::snprintf(line, sizeof line, "%s  OFFSET %.5f %.5f %.5f\n", pad.c_str(), static_cast<double>(o.x),
                  static_cast<double>(o.y), static_cast<double>(o.z));
    text += line;
    text +=
        pad + (b == Bone::hips ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                               : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    bool leaf = true;
    for (Bone c : bones) {
      if (body::parent(c) == b) {
        write(c, depth + 1);
        leaf = false;
      }
    }
    if (leaf) text += pad + "  End Site\n" + pad + "  {\n" + pad + "    OFFSET 0 0.05 0\n" + pad + "  }\n";
    text += pad + "}\n";
  };
  write(Bone::hips, 0);

  // Play the script again from its start.
  auto fresh = game::present::AvatarPresenter::create(presenter_->pack());
  if (!fresh.ok()) return fresh.error();
  *presenter_ = std::move(fresh).value();
  next_ = 0;
  char line[96];
  std::snprintf(line, sizeof line, "MOTION\nFrames: %d\nFrame Time: %.6f\n", frame_count_, 1.0 / spec_.fps);
  text += line;
  body::BodyFrame truth;
  for (int k = 0; k < frame_count_; ++k) {
    pose(k, truth);
    const body::Pose& p = presenter_->pose();
    std::snprintf(line, sizeof line, "%.5f %.5f %.5f", static_cast<double>(p.root_translation.x),
                  static_cast<double>(p.root_translation.y), static_cast<double>(p.root_translation.z));
    text += line;
    for (Bone b : bones) {
      float z = 0.0f, x = 0.0f, y = 0.0f;
      glm::extractEulerAngleZXY(glm::mat4_cast(p[b]), z, x, y);
      std::snprintf(line, sizeof line, " %.4f %.4f %.4f", static_cast<double>(glm::degrees(z)),
                    static_cast<double>(glm::degrees(x)), static_cast<double>(glm::degrees(y)));
      text += line;
    }
    text += "\n";
  }
  next_ = pending_.size();  // the script has been played
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return fail("capture loop: cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) return fail("capture loop: cannot write " + path);
  return {};
}

Expected<ScriptedSession> scripted_session(double fps, int participants) {
  auto models = load_site_models();
  if (!models.ok()) return models.error();
  auto library = load_pack_library(models.value());
  if (!library.ok()) return library.error();
  ScriptedSession session;
  session.models = std::move(models).value();
  session.library = std::make_unique<game::present::PackLibrary>(std::move(library).value());
  CaptureLoopSpec spec;
  spec.script = default_capture_script();
  spec.fps = fps;
  spec.participants = participants;
  auto performer = ScriptedPerformer::create(spec, session.models, *session.library);
  if (!performer.ok()) return performer.error();
  session.performer = std::move(performer).value();
  return session;
}

CaptureLoop::~CaptureLoop() = default;

Expected<std::unique_ptr<CaptureLoop>> CaptureLoop::create(const CaptureLoopSpec& spec,
                                                           const SiteModels& models,
                                                           const game::present::PackLibrary& library,
                                                           const game::render::Context& context) {
  if (spec.cameras < 1 || spec.cameras > 3)
    return fail("capture loop: 1 to 3 cameras, not " + std::to_string(spec.cameras));
  if (context.width() != spec.width || context.height() != spec.height) {
    return fail("capture loop: the render context is " + std::to_string(context.width()) + "x" +
                std::to_string(context.height()) + ", the cameras " + std::to_string(spec.width) + "x" +
                std::to_string(spec.height));
  }
  std::unique_ptr<CaptureLoop> loop(new CaptureLoop());
  loop->spec_ = spec;
  loop->context_ = &context;
  auto performer = ScriptedPerformer::create(spec, models, library);
  if (!performer.ok()) return performer.error();
  loop->performer_ = std::move(performer).value();
  // The person as a camera sees them: their own colours (no display tint) and
  // no drawn outline.
  game::render::RendererOptions ro;
  ro.tint_mix = 0.0f;
  ro.outline_width = 0.0f;
  auto renderer = game::render::Renderer::create(ro);
  if (!renderer.ok()) return renderer.error();
  loop->renderer_ = std::make_unique<game::render::Renderer>(std::move(renderer).value());
  auto gpu = game::render::GpuFigure::create(*library.resolve("human", "", nullptr).figure);
  if (!gpu.ok()) return gpu.error();
  loop->gpu_ = std::make_unique<game::render::GpuFigure>(std::move(gpu).value());

  // Cameras on an arc 3 m in front, looking at the person's middle.
  const double arc[3][2] = {{0.0, 1.5}, {-40.0, 2.0}, {40.0, 1.1}};  // degrees round +Y, height
  for (int c = 0; c < spec.cameras; ++c) {
    const double a = arc[c][0] * std::numbers::pi / 180.0;
    game::render::Camera view;
    view.eye = glm::vec3(static_cast<float>(3.0 * std::sin(a)), static_cast<float>(arc[c][1]),
                         static_cast<float>(3.0 * std::cos(a)));
    view.target = glm::vec3(0.0f, 1.05f, 0.0f);
    view.fov_y_degrees = 52.0f;
    loop->views_.push_back(view);
    loop->cameras_.push_back(acquire::camera_from_look_at(
        "virtual" + std::to_string(c), spec.width, spec.height, view.fov_y_degrees, glm::dvec3(view.eye),
        glm::dvec3(view.target), glm::dvec3(view.up)));
  }
  return loop;
}

Status CaptureLoop::render(int k, std::vector<std::vector<std::uint8_t>>& bgr, body::BodyFrame& truth) {
  performer_->pose(k, truth);
  return draw(performer_->presenter(), bgr);
}

Status CaptureLoop::render_pose(const body::Pose& pose, std::vector<std::vector<std::uint8_t>>& bgr) {
  auto presenter = game::present::AvatarPresenter::create(performer_->presenter().pack());
  if (!presenter.ok()) return presenter.error();
  presenter.value().set_pose(pose);
  return draw(presenter.value(), bgr);
}

Status CaptureLoop::draw(const game::present::AvatarPresenter& presenter,
                         std::vector<std::vector<std::uint8_t>>& bgr) {
  game::render::AvatarDraw draw;
  draw.figure = gpu_.get();
  draw.palette = presenter.palette();
  draw.joint_models = presenter.joint_models();
  draw.placement = glm::mat4(1.0f);
  draw.tint = glm::vec3(1.0f);
  bgr.resize(views_.size());
  for (std::size_t c = 0; c < views_.size(); ++c) {
    game::render::FrameDesc frame;
    frame.camera = views_[c];
    frame.avatars = std::span<const game::render::AvatarDraw>(&draw, 1);
    frame.draw_scenery = spec_.draw_scenery;
    if (!spec_.draw_scenery) frame.background = glm::vec3(0.74f, 0.74f, 0.71f);  // a plain grey backdrop
    frame.draw_name_tags = false;
    if (Status st = renderer_->draw(*context_, frame); !st.ok()) return st;
    const game::render::Image image = context_->read_pixels();
    std::vector<std::uint8_t>& out = bgr[c];
    out.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3);
    for (std::size_t i = 0,
                     n = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
         i < n; ++i) {
      out[i * 3 + 0] = image.rgba[i * 4 + 2];
      out[i * 3 + 1] = image.rgba[i * 4 + 1];
      out[i * 3 + 2] = image.rgba[i * 4 + 0];
    }
  }
  return {};
}

}  // namespace rhp::app
