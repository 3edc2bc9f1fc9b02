// A game in a window: the person plays one seat with the keyboard or a
// gamepad (or watches). The lockstep runs the sim at 30 ticks per second;
// between ticks each avatar's motion is generated locally and drawn
// interpolated at the display rate, with the HUD on top.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <thread>

#include "game/app/body_input.h"
#include "game/app/commands.h"
#include "game/app/lockstep_game.h"
#include "game/app/play_session.h"
#include "game/app/presented_tick.h"
#include "game/app/render_scene.h"
#include "game/app/site_assets.h"
#include "game/render/context.h"
#include "game/render/image.h"
#include "game/ui/hid_input.h"
#include "game/ui/hud.h"
#include "game/ui/input.h"
#include "net/transport.h"
#include "rhp/symbol/transfer_rules.h"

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

int run_window(WindowGame& game, const WindowSettings& settings, const SiteModels& models) {
  const char* cmd = settings.command.c_str();
  game::render::ContextOptions copt;
  copt.visible = true;
  copt.title = "RHP";
  auto context = game::render::Context::create(copt);
  if (!context.ok()) {
    std::fprintf(stderr, "%s: %s; playing headless instead\n", cmd, context.error().message.c_str());
    return 2;
  }
  // The game opens when the host welcomes this site (at once for a local game or a replay).
  while (game.world() == nullptr && !game.over()) {
    game.update();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (game.world() == nullptr) {
    std::fprintf(stderr, "%s: %s\n", cmd, game.failure().c_str());
    return 1;
  }
  SimWorld& world = *game.world();
  const PlaySession& s = world.session();
  const auto& sim = s.sim();
  const int local = game.local_seat();
  const int view = game.view_seat();
  // Packs' motion models are checked against the behavior model the scenario chose.
  auto scenario_models = s.behavior_model() == models.behavior ? Expected<SiteModels>(models)
                                                               : load_site_models(s.behavior_model());
  if (!scenario_models.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, scenario_models.error().message.c_str());
    return 1;
  }
  auto library = load_pack_library(scenario_models.value());
  if (!library.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, library.error().message.c_str());
    return 1;
  }
  for (const auto& refused : library.value().refused())
    std::fprintf(stderr, "%s: pack refused: %s\n", cmd, refused.c_str());
  const std::size_t n = sim.participants().size();

  auto renderer = game::render::Renderer::create();
  if (!renderer.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, renderer.error().message.c_str());
    return 1;
  }
  SceneSpec spec;
  spec.scene = s.scenario().rfind("lesson:", 0) == 0 ? game::render::SceneKind::classroom
                                                     : game::render::SceneKind::stage;
  spec.packs.clear();
  for (const auto& p : sim.setup_participants()) {
    spec.packs.push_back(p.pack);
    spec.names.push_back(p.name);
  }
  spec.count = n;
  spec.site_override = settings.show_as;
  spec.ticks = 0.0;
  auto scene = RenderScene::create(spec, scenario_models.value(), library.value());
  if (!scene.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, scene.error().message.c_str());
    return 1;
  }
  for (const auto& note : scene.value()->notes()) std::fprintf(stderr, "%s: %s\n", cmd, note.c_str());
  const game::render::Camera camera =
      view >= 0 && static_cast<std::size_t>(view) < n
          ? game::render::participant_view(scene.value()->placements()[static_cast<std::size_t>(view)])
          : game::render::overview(spec.scene, n);

  auto hud = game::ui::Hud::create();
  if (!hud.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, hud.error().message.c_str());
    return 1;
  }
  auto mapper = game::ui::InputMapper::create(bindings_for(sim.scenario_info().words));
  if (!mapper.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, mapper.error().message.c_str());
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
  // The person's body, where a source is given: each participant is where the
  // window shows them.
  std::vector<std::pair<rhp::symbol::ParticipantId, glm::vec2>> on_screen;
  for (std::size_t p = 0; p < n; ++p) {
    if (static_cast<int>(p) == local) continue;
    const glm::vec3 head(scene.value()->placements()[p] * glm::vec4(0.0f, 1.5f, 0.0f, 1.0f));
    if (auto px = game::render::to_pixels(camera, w, h, head))
      on_screen.emplace_back(static_cast<rhp::symbol::ParticipantId>(p), *px);
  }
  auto rules = rhp::symbol::load_transfer_rules(asset_dir() + "/transfer_rules/default.json");
  const rhp::symbol::Situation* situation =
      rules.ok() ? rules.value().situation(settings.situation) : nullptr;
  if (!settings.inputs.empty() && situation == nullptr)
    std::fprintf(stderr, "%s: no transfer rules situation \"%s\"; sending every symbol\n", cmd,
                 settings.situation.c_str());
  BodyInput body =
      BodyInput::open(settings.inputs, net::steady_clock_us, situation, screen_view(on_screen, w, h));
  auto input = game::ui::GlfwInput::create(std::move(mapper).value());
  if (!input.ok()) {
    std::fprintf(stderr, "%s: %s\n", cmd, input.error().message.c_str());
    return 1;
  }
  // Gamepads GLFW does not know (no evdev access, no mapping) are read raw
  // through hidapi; while GLFW has a gamepad, it is the one in use.
  auto hid = game::ui::HidInput::create(input.value().mapper());
  if (!hid.ok()) std::fprintf(stderr, "%s: no HID gamepads: %s\n", cmd, hid.error().message.c_str());
  std::vector<game::ui::DeviceEvent> devices;
  int glfw_pads = 0;

  using clock = std::chrono::steady_clock;
  std::vector<rhp::symbol::Symbol> symbols;
  std::vector<std::string> last_action(n);
  // Speech bubbles: the words each participant said, shown for a while.
  constexpr double kBubbleSeconds = 2.5;
  std::vector<std::string> bubble(n);
  std::vector<clock::time_point> bubble_until(n);
  bool mute_key_was_down = false;
  std::deque<std::string> feedback;
  const std::size_t mental_count = s.behavior().mental_parameters().size();
  std::vector<rhp::Fixed> mental(mental_count);
  game::ui::HudModel model;
  auto last_tick_at = clock::now();
  std::int32_t finished_at = -1;
  auto over_at = clock::time_point::max();
  // Each tick the lockstep runs is presented as it runs.
  world.present = [&](std::int32_t) {
    last_tick_at = clock::now();
    for (std::size_t p = 0; p < n; ++p) {
      for (std::size_t k = 0; k < mental_count; ++k) mental[k] = sim.planner(p).mental(k);
      for (const auto& e : sim.action_events(p)) scene.value()->apply(p, e, mental);
    }
    const auto& words = sim.scenario_info().words;
    for (const auto& c : s.last_commands()) {
      if (c.symbol.edge != rhp::symbol::Edge::start) continue;
      last_action[c.who] = rhp::symbol::to_string(c.symbol);
      const auto token = static_cast<std::size_t>(static_cast<std::uint16_t>(c.symbol.param[0]));
      if (c.symbol.label == rhp::symbol::Label::say && token < words.size() && c.who < n) {
        bubble[c.who] = words[token];
        bubble_until[c.who] =
            clock::now() + std::chrono::milliseconds(static_cast<int>(kBubbleSeconds * 1000));
      }
    }
    for (const auto& e : sim.events()) {
      if (e.kind != game::sim::SimEvent::Kind::feedback) continue;
      feedback.push_back(e.text);
      if (feedback.size() > game::ui::kHudFeedbackLines) feedback.pop_front();
    }
    if (sim.finished() && finished_at < 0) finished_at = sim.tick();
  };

  while (!context.value().should_close()) {
    symbols.clear();
    devices.clear();
    input.value().poll(symbols, &devices);
    for (const auto& d : devices) glfw_pads += d.kind == game::ui::DeviceEvent::Kind::connected ? 1 : -1;
    if (hid.ok() && glfw_pads <= 0) hid.value().poll(net::steady_clock_us(), symbols);
    body.poll(symbols);
    if (local >= 0)
      for (const auto& sym : symbols) game.submit(sym);
    // Voice: V is push-to-talk (with --voice push-to-talk), M mutes everyone but you.
    game.set_talk_key(input.value().key_down('V'));
    const bool mute_key = input.value().key_down('M');
    if (mute_key && !mute_key_was_down) game.toggle_mute_others();
    mute_key_was_down = mute_key;
    game.update();
    const auto now = clock::now();
    if (game.over() && over_at == clock::time_point::max()) over_at = now;
    // Five seconds after the end the window closes itself.
    const bool last_frame =
        now - over_at > std::chrono::seconds(5) || (game.over() && !game.failure().empty());

    const auto since_us = std::chrono::duration_cast<std::chrono::microseconds>(now - last_tick_at).count();
    scene.value()->set_screen_text(sim.screen_text());
    for (std::size_t p = 0; p < n; ++p) {
      if (now > bubble_until[p]) bubble[p].clear();
      scene.value()->set_speech(p, game.mouth(static_cast<int>(p)), bubble[p]);
    }
    // Held back by the motion delay the voice asks for, so words and gestures arrive together;
    // the voice places its sound by the same function, so picture and voice do not drift apart.
    scene.value()->update(presented_tick(sim.tick(), since_us, game.motion_delay_ticks()));
    if (auto st = renderer.value().draw(context.value(), scene.value()->frame(camera)); !st.ok())
      std::fprintf(stderr, "%s: %s\n", cmd, st.error().message.c_str());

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
    model.input_source = local < 0       ? std::string("watching")
                         : body.active() ? body.source()
                         : hid.ok() && glfw_pads <= 0 && hid.value().source() != "none"
                             ? hid.value().source()
                             : input.value().source();
    model.network = game.network();
    model.feedback.assign(feedback.begin(), feedback.end());
    model.result = sim.finished() ? sim.result() : std::string();
    context.value().bind_target();
    if (auto st = hud.value().draw(model, context.value().width(), context.value().height()); !st.ok())
      std::fprintf(stderr, "%s: %s\n", cmd, st.error().message.c_str());
    if (last_frame && !settings.screenshot.empty()) {
      if (auto st = game::render::write_png(context.value().read_pixels(), settings.screenshot); !st.ok())
        std::fprintf(stderr, "%s: %s\n", cmd, st.error().message.c_str());
      else
        std::printf("%s: last frame -> %s\n", cmd, settings.screenshot.c_str());
    }
    context.value().present();
    if (last_frame) break;
  }
  world.present = nullptr;
  if (!game.failure().empty()) {
    std::fprintf(stderr, "%s: %s\n", cmd, game.failure().c_str());
    return 1;
  }
  (void)finished_at;
  return 0;
}

}  // namespace rhp::app
