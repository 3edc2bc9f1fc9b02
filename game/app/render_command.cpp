// `rhp render`: draws a scene with the site's avatar packs, acting one action,
// to a PNG (offscreen) or in a window; `rhp bench render` times frames.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "game/app/commands.h"
#include "game/app/render_scene.h"
#include "game/render/context.h"
#include "game/render/image.h"
#include "tools/bench/bench_support.h"

namespace rhp::app {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      if (i > start) out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

struct RenderArgs {
  SceneSpec spec;
  std::string view = "overview";
  int width = 1280;
  int height = 720;
  std::string screenshot;
  bool window = false;
  bool json = false;
  double min_time_s = 2.0;
  float mouth_open = 0.0f;
  std::string bubble;
};

// The command line's options as a scene; false on a bad value (message printed).
bool to_render_args(const RenderOptions& o, RenderArgs& out) {
  out.spec.scene =
      o.scene == "classroom" ? game::render::SceneKind::classroom : game::render::SceneKind::stage;
  out.spec.packs = o.packs;
  out.spec.count = static_cast<std::size_t>(o.count);
  out.spec.action = o.action;
  out.spec.ticks = o.ticks;
  out.spec.site_override = o.show_as;
  out.spec.screen_text = o.screen_text;
  out.view = o.view;
  out.screenshot = o.screenshot;
  out.window = o.window;
  out.json = o.json;
  out.min_time_s = o.min_time_s;
  out.mouth_open = o.mouth_open;
  out.bubble = o.bubble;
  const auto wh = split(o.size, 'x');
  if (wh.size() == 2) {
    out.width = std::atoi(wh[0].c_str());
    out.height = std::atoi(wh[1].c_str());
  }
  if (wh.size() != 2 || out.width < 16 || out.height < 16 || out.width > 8192 || out.height > 8192) {
    std::fprintf(stderr, "rhp render: --size is WxH with each 16..8192, not '%s'\n", o.size.c_str());
    return false;
  }
  return true;
}

Expected<game::render::Camera> camera_for(const RenderArgs& r, const RenderScene& scene) {
  if (r.view == "overview") return game::render::overview(r.spec.scene, scene.size());
  if (r.view.rfind("participant:", 0) == 0) {
    const long k = std::strtol(r.view.c_str() + 12, nullptr, 10);
    if (k < 1 || static_cast<std::size_t>(k) > scene.size())
      return fail("rhp render: --view participant:N wants N from 1 to " + std::to_string(scene.size()));
    return game::render::participant_view(scene.placements()[static_cast<std::size_t>(k - 1)]);
  }
  return fail("rhp render: --view is overview or participant:N, not '" + r.view + "'");
}

// Everything a drawn frame needs, in destruction order (GL objects before the context).
struct Session {
  game::render::Context context;
  SiteModels models;
  game::present::PackLibrary library;
  std::unique_ptr<game::render::Renderer> renderer;
  std::unique_ptr<RenderScene> scene;
  game::render::Camera camera;

  ~Session() {
    scene.reset();
    renderer.reset();
  }
};

Expected<std::unique_ptr<Session>> open_session(const RenderArgs& r, bool visible) {
  game::render::ContextOptions options;
  options.width = r.width;
  options.height = r.height;
  options.visible = visible;
  auto context = game::render::Context::create(options);
  if (!context.ok()) return context.error();
  auto models = load_site_models();
  if (!models.ok()) return models.error();
  auto library = load_pack_library(models.value());
  if (!library.ok()) return library.error();
  std::unique_ptr<Session> s(new Session{std::move(context).value(),
                                         std::move(models).value(),
                                         std::move(library).value(),
                                         nullptr,
                                         nullptr,
                                         {}});
  for (const auto& refused : s->library.refused())
    std::fprintf(stderr, "rhp render: pack refused: %s\n", refused.c_str());
  auto renderer = game::render::Renderer::create();
  if (!renderer.ok()) return renderer.error();
  s->renderer = std::make_unique<game::render::Renderer>(std::move(renderer).value());
  auto scene = RenderScene::create(r.spec, s->models, s->library);
  if (!scene.ok()) return scene.error();
  s->scene = std::move(scene).value();
  // Everyone speaks alike (--mouth, --bubble), so one screenshot shows it.
  if (r.mouth_open > 0.0f || !r.bubble.empty()) {
    for (std::size_t i = 0; i < s->scene->size(); ++i) s->scene->set_speech(i, r.mouth_open, r.bubble);
    s->scene->update(r.spec.ticks);
  }
  for (const auto& note : s->scene->notes()) std::fprintf(stderr, "rhp render: %s\n", note.c_str());
  auto camera = camera_for(r, *s->scene);
  if (!camera.ok()) return camera.error();
  s->camera = camera.value();
  return s;
}

}  // namespace

int run_render(const RenderOptions& o) {
  RenderArgs r;
  if (!to_render_args(o, r)) return 2;
  if (r.screenshot.empty() && !r.window) {
    std::fprintf(stderr, "rhp render: say where the frame goes: --screenshot FILE.png or --window\n");
    return 2;
  }
  auto session = open_session(r, r.window);
  if (!session.ok()) {
    std::fprintf(stderr, "%s\n", session.error().message.c_str());
    return 1;
  }
  Session& s = *session.value();
  if (r.window) {
    double tick = 0.0;
    while (!s.context.should_close()) {
      s.scene->update(r.spec.ticks + tick);
      if (auto st = s.renderer->draw(s.context, s.scene->frame(s.camera)); !st.ok())
        std::fprintf(stderr, "rhp render: %s\n", st.error().message.c_str());
      s.context.present();
      tick += 0.5;
    }
    return 0;
  }
  if (auto st = s.renderer->draw(s.context, s.scene->frame(s.camera)); !st.ok()) {
    std::fprintf(stderr, "rhp render: %s\n", st.error().message.c_str());
    return 1;
  }
  const game::render::Image image = s.context.read_pixels();
  if (auto st = game::render::write_png(image, r.screenshot); !st.ok()) {
    std::fprintf(stderr, "rhp render: %s\n", st.error().message.c_str());
    return 1;
  }
  std::printf("rhp render: %s, %zu avatars, %dx%d on %s -> %s\n",
              r.spec.scene == game::render::SceneKind::classroom ? "classroom" : "stage", s.scene->size(),
              r.width, r.height, s.context.gl_renderer().c_str(), r.screenshot.c_str());
  return 0;
}

int run_render_bench(const RenderOptions& o) {
  RenderArgs r;
  if (!to_render_args(o, r)) return 2;
  auto session = open_session(r, false);
  if (!session.ok()) {
    std::fprintf(stderr, "%s\n", session.error().message.c_str());
    return 1;
  }
  Session& s = *session.value();
  std::int64_t frames = 0;
  std::string error;
  double tick = r.spec.ticks;
  const double seconds = bench::run_one_benchmark("render/frame", r.min_time_s, [&](benchmark::State& state) {
    for (auto _ : state) {
      // Avatars keep moving (new palettes every frame), as in a game.
      s.scene->update(tick);
      tick += 1.0;
      if (auto st = s.renderer->draw(s.context, s.scene->frame(s.camera)); !st.ok())
        error = st.error().message;
      game::render::finish();
    }
    frames = static_cast<std::int64_t>(state.iterations());
  });
  if (!error.empty()) {
    std::fprintf(stderr, "rhp bench render: %s\n", error.c_str());
    return 1;
  }
  if (frames <= 0 || seconds <= 0.0) {
    std::fprintf(stderr, "rhp bench render: the benchmark did not run\n");
    return 1;
  }
  const double fps = static_cast<double>(frames) / seconds;
  const char* scene = r.spec.scene == game::render::SceneKind::classroom ? "classroom" : "stage";
  if (r.json)
    std::printf(
        "{\"benchmark\":\"render\",\"scene\":\"%s\",\"avatars\":%zu,\"width\":%d,\"height\":%d,"
        "\"frames\":%lld,\"fps\":%.2f,\"ms_per_frame\":%.3f,\"renderer\":\"%s\"}\n",
        scene, s.scene->size(), r.width, r.height, static_cast<long long>(frames), fps, 1000.0 / fps,
        s.context.gl_renderer().c_str());
  else
    std::printf(
        "render: %s, %zu avatars, %dx%d on %s: %.1f frames per second (%.2f ms per frame, %lld frames)\n",
        scene, s.scene->size(), r.width, r.height, s.context.gl_renderer().c_str(), fps, 1000.0 / fps,
        static_cast<long long>(frames));
  return 0;
}

}  // namespace rhp::app
