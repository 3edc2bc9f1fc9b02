// game::render — the OpenGL 3.3 core context everything else draws with: a GLFW
// window (visible) or a hidden window whose drawing goes to an offscreen,
// multisampled framebuffer of the requested size (screenshots, tests, headless
// benchmarks). The only place in RHP that opens a window.
#pragma once

#include <memory>
#include <string>

#include "game/render/image.h"
#include "rhp/core/expected.h"

namespace game::render {

inline constexpr int kAutoSamples = -1;

struct ContextOptions {
  int width = 1280;
  int height = 720;
  bool visible = false;  // false: hidden window + offscreen framebuffer
  // MSAA samples (clamped to GL_MAX_SAMPLES); 0 or 1: none. kAutoSamples: 4 on a
  // GPU, none on a software rasteriser (llvmpipe), where 4x costs about 4x a frame.
  int samples = kAutoSamples;
  std::string title = "RHP";
};

// Owns the window, the GL context and (offscreen) the framebuffers. Move-only;
// the destructor releases all of it. One thread only: the thread that created it
// keeps it current. GpuFigure and Renderer objects made while it is current must
// be destroyed before it.
class Context {
 public:
  // Fails (never crashes) without a display, when GLFW cannot initialise, when no
  // 3.3 core context can be made or the driver reports a lower version. The
  // message reads "render: cannot create an OpenGL 3.3 context: <reason>".
  static rhp::Expected<Context> create(const ContextOptions& options = {});

  Context(Context&& other) noexcept;
  Context& operator=(Context&& other) noexcept;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context();

  int width() const;
  int height() const;
  bool offscreen() const;
  int samples() const;  // samples actually used by the offscreen target, 0 when none

  // Binds the draw target (offscreen framebuffer or the window) and sets the viewport.
  void bind_target() const;
  // Reads what the last frame drew: RGBA8, top row first, width() x height().
  // Offscreen, the multisampled target is resolved first.
  Image read_pixels() const;
  // Visible windows: shows the frame and polls events. Offscreen: does nothing.
  void present() const;
  // True when the user asked to close the visible window.
  bool should_close() const;

  // GL_RENDERER / GL_VERSION strings, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& gl_renderer() const;
  const std::string& gl_version() const;

 private:
  struct State;
  explicit Context(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// glFinish on the current context: a benchmark calls it after draw() so a timed
// frame includes the GPU's (or llvmpipe's) work, not only command submission.
void finish();

}  // namespace game::render
