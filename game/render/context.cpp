#include "game/render/context.h"

#include <epoxy/gl.h>
// epoxy's header must come first: GLFW then leaves GL declarations to it.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "game/render/gl_program.h"
#include "rhp/core/log.h"

namespace game::render {
namespace {

// GLFW reports errors through a callback; the last text is kept so a failed call
// can say why. Contexts are single-threaded, so one thread_local slot suffices.
thread_local std::string g_glfw_error;
// GLFW is process-wide: initialised by the first Context, terminated by the last.
int g_glfw_users = 0;

void on_glfw_error(int code, const char* description) {
  g_glfw_error = description != nullptr ? description : ("GLFW error " + std::to_string(code));
}

// Sanitizer builds only: keep the GL driver's shared objects mapped until exit.
// GLFW and Mesa dlclose the driver (llvmpipe, LLVM) when the last context goes;
// LeakSanitizer runs after that, cannot name the library of a driver-internal
// allocation any more, and so reports it as ours. Pinning what one context
// loaded (RTLD_NOLOAD | RTLD_NODELETE: nothing new is loaded) keeps library
// names in the reports, so tests/game/render/lsan.supp can match them; leak
// detection itself is untouched. Release builds unload the driver as usual.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kPinDriver = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kPinDriver = true;
#else
constexpr bool kPinDriver = false;
#endif
#else
constexpr bool kPinDriver = false;
#endif

void pin_loaded_libraries() {
  static bool pinned = false;
  if (pinned) return;
  pinned = true;
  std::vector<std::string> loaded;
  dl_iterate_phdr(
      [](dl_phdr_info* info, size_t, void* data) {
        if (info->dlpi_name != nullptr && info->dlpi_name[0] != '\0')
          static_cast<std::vector<std::string>*>(data)->emplace_back(info->dlpi_name);
        return 0;
      },
      &loaded);
  for (const std::string& path : loaded) dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
}

rhp::Error context_error(const std::string& reason) {
  return rhp::fail("render: cannot create an OpenGL 3.3 context: " + reason);
}

std::string glfw_reason(const char* fallback) { return g_glfw_error.empty() ? fallback : g_glfw_error; }

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

// Mesa's CPU rasterisers: multisampling multiplies their fill cost.
bool software_rasteriser(const std::string& renderer) {
  return renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos ||
         renderer.find("swrast") != std::string::npos;
}

}  // namespace

struct Context::State {
  GLFWwindow* window = nullptr;
  int width = 0;
  int height = 0;
  bool offscreen = false;
  int samples = 0;
  GLuint msaa_fbo = 0;  // drawn into when samples > 1
  GLuint msaa_color = 0;
  GLuint msaa_depth = 0;
  GLuint resolve_fbo = 0;  // drawn into when samples <= 1, read back always
  GLuint resolve_color = 0;
  GLuint resolve_depth = 0;
  std::string renderer;
  std::string version;

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  ~State() {
    if (window != nullptr) {
      glfwMakeContextCurrent(window);
      const GLuint fbos[] = {msaa_fbo, resolve_fbo};
      const GLuint rbs[] = {msaa_color, msaa_depth, resolve_color, resolve_depth};
      glDeleteFramebuffers(2, fbos);
      glDeleteRenderbuffers(4, rbs);
      glfwMakeContextCurrent(nullptr);
      glfwDestroyWindow(window);
    }
    if (--g_glfw_users == 0) glfwTerminate();
  }

  GLuint draw_fbo() const { return samples > 1 ? msaa_fbo : resolve_fbo; }
};

namespace {

rhp::Status make_target(GLsizei samples, GLsizei w, GLsizei h, GLuint& fbo, GLuint& color, GLuint& depth) {
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &color);
  glBindRenderbuffer(GL_RENDERBUFFER, color);
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  }
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  if (samples > 1) {
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, w, h);
  } else {
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
  }
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    return rhp::fail("render: offscreen framebuffer of " + std::to_string(w) + "x" + std::to_string(h) +
                     " with " + std::to_string(samples) + " samples is incomplete (status " +
                     detail::gl_error_name(status) + ")");
  }
  return {};
}

}  // namespace

Context::Context(std::unique_ptr<State> state) : state_(std::move(state)) {}
Context::Context(Context&& other) noexcept = default;
Context& Context::operator=(Context&& other) noexcept = default;
Context::~Context() = default;

rhp::Expected<Context> Context::create(const ContextOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width > 16384 || options.height > 16384) {
    return context_error("size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                         " is outside 1..16384");
  }
  glfwSetErrorCallback(on_glfw_error);
  g_glfw_error.clear();
  if (g_glfw_users == 0 && glfwInit() == GLFW_FALSE) {
    return context_error(glfw_reason("glfwInit failed") +
                         " (is DISPLAY set to a running X server? run headless "
                         "under xvfb-run)");
  }
  // From here on the State's destructor balances glfwInit and releases what was made.
  auto state = std::make_unique<State>();
  ++g_glfw_users;
  state->width = options.width;
  state->height = options.height;
  state->offscreen = !options.visible;

  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  // A visible window's own framebuffer is multisampled only on request: the
  // renderer is not known before the context exists.
  glfwWindowHint(GLFW_SAMPLES, options.visible ? std::max(options.samples, 0) : 0);
  // Offscreen drawing goes to our framebuffer, so the hidden window stays tiny.
  const int win_w = options.visible ? options.width : 16;
  const int win_h = options.visible ? options.height : 16;
  state->window = glfwCreateWindow(win_w, win_h, options.title.c_str(), nullptr, nullptr);
  if (state->window == nullptr) return context_error(glfw_reason("glfwCreateWindow failed"));
  glfwMakeContextCurrent(state->window);

  const int version = epoxy_gl_version();
  if (!epoxy_is_desktop_gl() || version < 33) {
    return context_error("the driver offers OpenGL " + std::to_string(version / 10) + "." +
                         std::to_string(version % 10) + " (" + gl_string(GL_RENDERER) +
                         "), 3.3 core is needed");
  }
  state->renderer = gl_string(GL_RENDERER);
  state->version = gl_string(GL_VERSION);
  if (kPinDriver) pin_loaded_libraries();
  glfwSwapInterval(0);  // never wait for vsync: the caller paces frames

  if (state->offscreen) {
    GLint max_samples = 0;
    glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
    int wanted = options.samples;
    if (wanted == kAutoSamples) wanted = software_rasteriser(state->renderer) ? 0 : 4;
    state->samples = std::min(wanted, static_cast<int>(max_samples));
    if (state->samples <= 1) state->samples = 0;
    if (state->samples > 1) {
      if (rhp::Status s = make_target(state->samples, options.width, options.height, state->msaa_fbo,
                                      state->msaa_color, state->msaa_depth);
          !s) {
        return context_error(s.error().message);
      }
    }
    if (rhp::Status s = make_target(0, options.width, options.height, state->resolve_fbo,
                                    state->resolve_color, state->resolve_depth);
        !s) {
      return context_error(s.error().message);
    }
  }
  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    return context_error("GL error " + detail::gl_error_name(err) + " while setting up the draw target");
  }
  return Context(std::move(state));
}

int Context::width() const {
  if (!state_->offscreen) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(state_->window, &w, &h);
    return w;
  }
  return state_->width;
}

int Context::height() const {
  if (!state_->offscreen) {
    int w = 0, h = 0;
    glfwGetFramebufferSize(state_->window, &w, &h);
    return h;
  }
  return state_->height;
}

bool Context::offscreen() const { return state_->offscreen; }
int Context::samples() const { return state_->samples; }
const std::string& Context::gl_renderer() const { return state_->renderer; }
const std::string& Context::gl_version() const { return state_->version; }

void Context::bind_target() const {
  glBindFramebuffer(GL_FRAMEBUFFER, state_->offscreen ? state_->draw_fbo() : 0);
  glViewport(0, 0, width(), height());
}

Image Context::read_pixels() const {
  Image image;
  image.width = width();
  image.height = height();
  image.rgba.resize(static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4);
  if (state_->offscreen) {
    if (state_->samples > 1) {
      glBindFramebuffer(GL_READ_FRAMEBUFFER, state_->msaa_fbo);
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, state_->resolve_fbo);
      glBlitFramebuffer(0, 0, image.width, image.height, 0, 0, image.width, image.height, GL_COLOR_BUFFER_BIT,
                        GL_NEAREST);
    }
    glBindFramebuffer(GL_READ_FRAMEBUFFER, state_->resolve_fbo);
    glReadBuffer(GL_COLOR_ATTACHMENT0);
  } else {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    glReadBuffer(GL_BACK);
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  // GL's row 0 is the bottom row; images are stored top row first.
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  std::vector<std::uint8_t> tmp(row);
  for (int y = 0; y < image.height / 2; ++y) {
    std::uint8_t* a = image.rgba.data() + static_cast<std::size_t>(y) * row;
    std::uint8_t* b = image.rgba.data() + static_cast<std::size_t>(image.height - 1 - y) * row;
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  return image;
}

void Context::present() const {
  if (state_->offscreen) return;
  glfwSwapBuffers(state_->window);
  glfwPollEvents();
}

bool Context::should_close() const { return glfwWindowShouldClose(state_->window) == GLFW_TRUE; }

void finish() { glFinish(); }

}  // namespace game::render
