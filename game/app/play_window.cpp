// `rhp play` with a window: the user plays seat 1 with the keyboard or a
// gamepad, bots take the other seats. The sim runs at a fixed 30 ticks per
// second; between ticks each avatar's motion is generated locally and drawn
// interpolated at the display rate, with the HUD on top.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>

#include "game/app/commands.h"
#include "game/app/play_session.h"
#include "game/app/render_scene.h"
#include "game/app/site_assets.h"
#include "game/render/context.h"
#include "game/render/image.h"
#include "game/ui/hud.h"
#include "game/ui/input.h"

namespace rhp::app {

namespace {

constexpr int kGlfwKeyF1 = 290;

// Keys for the scenario's words: A B C for the pointing game, F1.. for longer lists.
game::ui::InputBindings bindings_for(const std::vector<std::string>& words) {
  game::ui::InputBindings b;
  if (words.size() <= 3) return b;
  b.words.clear();
  for (std::size_t i = 0; i < words.size() && i < 12; ++i)
    b.words.push_back({kGlfwKeyF1 + static_cast<int>(i), game::ui::pad::kNone, game::ui::pad::kNone});
  return b;
}

std::string last_line(const std::string& text) {
  const auto nl = text.rfind('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

}  // namespace

int run_play_window(const PlayOptions& o, const SiteModels& models) {
  game::render::ContextOptions copt;
  copt.visible = true;
  copt.title = "RHP — " + o.scenario;
  auto context = game::render::Context::create(copt);
  if (!context.ok()) {
    std::fprintf(stderr, "rhp play: %s; playing headless instead\n", context.error().message.c_str());
    return run_play_headless(o, models);
  }
  const int local = o.bots >= o.players ? -1 : 0;
  auto session = PlaySession::create(o, models, local);
  if (!session.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", session.error().message.c_str());
    return 1;
  }
  PlaySession& s = *session.value();
  const auto& sim = s.sim();
  // Packs' motion models are checked against the behavior model the scenario chose.
  auto scenario_models = s.behavior_model() == models.behavior ? Expected<SiteModels>(models)
                                                               : load_site_models(s.behavior_model());
  if (!scenario_models.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", scenario_models.error().message.c_str());
    return 1;
  }
  auto library = load_pack_library(scenario_models.value());
  if (!library.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", library.error().message.c_str());
    return 1;
  }
  for (const auto& refused : library.value().refused())
    std::fprintf(stderr, "rhp play: pack refused: %s\n", refused.c_str());
  const std::size_t n = sim.participants().size();

  auto renderer = game::render::Renderer::create();
  if (!renderer.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", renderer.error().message.c_str());
    return 1;
  }
  SceneSpec spec;
  spec.scene = o.scenario.rfind("lesson:", 0) == 0 ? game::render::SceneKind::classroom
                                                   : game::render::SceneKind::stage;
  spec.packs.clear();
  for (const auto& p : sim.setup_participants()) {
    spec.packs.push_back(p.pack);
    spec.names.push_back(p.name);
  }
  spec.count = n;
  spec.site_override = o.show_as;
  spec.ticks = 0.0;
  auto scene = RenderScene::create(spec, scenario_models.value(), library.value());
  if (!scene.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", scene.error().message.c_str());
    return 1;
  }
  for (const auto& note : scene.value()->notes()) std::fprintf(stderr, "rhp play: %s\n", note.c_str());
  const game::render::Camera camera = local >= 0
                                          ? game::render::participant_view(scene.value()->placements()[0])
                                          : game::render::overview(spec.scene, n);

  auto hud = game::ui::Hud::create();
  if (!hud.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", hud.error().message.c_str());
    return 1;
  }
  auto mapper = game::ui::InputMapper::create(bindings_for(sim.scenario_info().words));
  if (!mapper.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", mapper.error().message.c_str());
    return 1;
  }
  mapper.value().set_room(static_cast<int>(n), static_cast<rhp::symbol::ParticipantId>(std::max(local, 0)));
  // The stick aims by the direction each other participant appears on screen.
  std::vector<game::ui::AimTarget> aims;
  const int w = context.value().width(), h = context.value().height();
  for (std::size_t p = 0; p < n; ++p) {
    if (static_cast<int>(p) == local) continue;
    const glm::vec3 head(scene.value()->placements()[p] * glm::vec4(0.0f, 1.5f, 0.0f, 1.0f));
    if (auto px = game::render::to_pixels(camera, w, h, head))
      aims.push_back({static_cast<rhp::symbol::ParticipantId>(p),
                      glm::degrees(std::atan2(-(px->y - static_cast<float>(h) * 0.5f),
                                              px->x - static_cast<float>(w) * 0.5f))});
  }
  mapper.value().set_aim_targets(aims);
  auto input = game::ui::GlfwInput::create(std::move(mapper).value());
  if (!input.ok()) {
    std::fprintf(stderr, "rhp play: %s\n", input.error().message.c_str());
    return 1;
  }

  std::printf("rhp play: %s in a window, %zu participants (%s), seed %llu\n",
              sim.scenario_info().name.c_str(), n,
              local >= 0 ? "you are P1, bots play the rest" : "bots play every seat",
              static_cast<unsigned long long>(o.seed));
  s.print_tick(stdout);

  using clock = std::chrono::steady_clock;
  constexpr double kTick = 1.0 / game::sim::kTicksPerSecond;
  const std::int32_t last_tick = o.max_seconds * game::sim::kTicksPerSecond;
  std::vector<game::sim::Command> local_commands;
  std::vector<rhp::symbol::Symbol> symbols;
  std::vector<std::string> last_action(n);
  std::deque<std::string> feedback;
  const std::size_t mental_count = s.behavior().mental_parameters().size();
  std::vector<rhp::Fixed> mental(mental_count);
  game::ui::HudModel model;
  double accumulator = 0.0;
  auto previous = clock::now();
  std::int32_t finished_at = -1;

  while (!context.value().should_close()) {
    const auto now = clock::now();
    accumulator = std::min(accumulator + std::chrono::duration<double>(now - previous).count(), 0.25);
    previous = now;

    symbols.clear();
    input.value().poll(symbols);
    if (local >= 0)
      for (const auto& sym : symbols)
        local_commands.push_back({static_cast<rhp::symbol::ParticipantId>(local), sym});

    while (accumulator >= kTick && sim.tick() < last_tick) {
      accumulator -= kTick;
      s.step(local_commands);
      local_commands.clear();
      s.print_tick(stdout);
      for (std::size_t p = 0; p < n; ++p) {
        for (std::size_t k = 0; k < mental_count; ++k) mental[k] = sim.planner(p).mental(k);
        for (const auto& e : sim.action_events(p)) scene.value()->apply(p, e, mental);
      }
      for (const auto& c : s.last_commands())
        if (c.symbol.edge == rhp::symbol::Edge::start) last_action[c.who] = rhp::symbol::to_string(c.symbol);
      for (const auto& e : sim.events()) {
        if (e.kind != game::sim::SimEvent::Kind::feedback) continue;
        feedback.push_back(e.text);
        if (feedback.size() > game::ui::kHudFeedbackLines) feedback.pop_front();
      }
      if (sim.finished() && finished_at < 0) finished_at = sim.tick();
    }
    // Five seconds after the end (or at the time limit) the window closes itself.
    const bool last_frame = (finished_at >= 0 && sim.tick() - finished_at > 5 * game::sim::kTicksPerSecond) ||
                            sim.tick() >= last_tick;

    scene.value()->set_screen_text(sim.screen_text());
    scene.value()->update(sim.tick() + accumulator / kTick);
    if (auto st = renderer.value().draw(context.value(), scene.value()->frame(camera)); !st.ok())
      std::fprintf(stderr, "rhp play: %s\n", st.error().message.c_str());

    // The HUD's model lives across frames so its strings keep their storage.
    model.title = sim.scenario_info().name;
    model.turn.clear();
    model.participants.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
      const int who = static_cast<int>(p);
      if (!sim.prompt_of(who).empty() && model.turn.empty())
        model.turn = sim.participants()[p].name + "'s turn";
      game::ui::HudParticipant& hp = model.participants[p];
      hp.name = sim.participants()[p].name;
      hp.pack = sim.setup_participants()[p].pack;
      hp.last_action = last_action[p];
      hp.score = static_cast<int>(sim.score(who));
      hp.local = who == local;
    }
    model.prompt = local >= 0 ? sim.prompt_of(local) : std::string();
    model.script_line = last_line(sim.screen_text());
    model.input_source = input.value().source();
    model.feedback.assign(feedback.begin(), feedback.end());
    model.result = sim.finished() ? sim.result() : std::string();
    context.value().bind_target();
    if (auto st = hud.value().draw(model, context.value().width(), context.value().height()); !st.ok())
      std::fprintf(stderr, "rhp play: %s\n", st.error().message.c_str());
    if (last_frame && !o.screenshot.empty()) {
      if (auto st = game::render::write_png(context.value().read_pixels(), o.screenshot); !st.ok())
        std::fprintf(stderr, "rhp play: %s\n", st.error().message.c_str());
      else
        std::printf("rhp play: last frame -> %s\n", o.screenshot.c_str());
    }
    context.value().present();
    if (last_frame) break;
  }
  std::printf("result: %s\n", sim.finished() ? sim.result().c_str() : "not finished");
  std::printf("ticks: %d, checksum: %016llx\n", sim.tick(), static_cast<unsigned long long>(sim.checksum()));
  return 0;
}

}  // namespace rhp::app
