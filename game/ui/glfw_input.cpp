// The GLFW side of game::ui's input: a key callback into a bounded queue and
// gamepad polling with hot-plug. The only file of game::ui that sees GLFW's
// input API.
#include <GLFW/glfw3.h>

#include <array>
#include <string>
#include <utility>

#include "game/ui/input.h"

namespace game::ui {

namespace {

constexpr int kMaxJoysticks = 4;       // GLFW_JOYSTICK_1 .. 4: the pads a site plugs in
constexpr int kKeyQueueCapacity = 64;  // key events between two polls (a frame)
constexpr int kMaxWindows = 4;

}  // namespace

struct GlfwInput::State {
  InputMapper mapper;
  GLFWwindow* window = nullptr;
  GLFWkeyfun previous = nullptr;  // chained: the key callback the window had before
  std::array<KeyEvent, kKeyQueueCapacity> keys{};
  int key_count = 0;
  int dropped = 0;
  std::array<bool, kMaxJoysticks> connected{};
  std::array<std::string, kMaxJoysticks> names;
  int active = -1;  // joystick in use, -1 none

  explicit State(InputMapper m) : mapper(std::move(m)) {}
};

namespace {

// GLFW's key callback carries no user pointer of ours (the window user pointer
// may belong to someone else), so windows are looked up here.
struct Registration {
  GLFWwindow* window = nullptr;
  GlfwInput::State* state = nullptr;
};
std::array<Registration, kMaxWindows> g_registered{};

GlfwInput::State* state_of(GLFWwindow* window) {
  for (const Registration& r : g_registered) {
    if (r.window == window) return r.state;
  }
  return nullptr;
}

void on_key(GLFWwindow* window, int key_code, int scancode, int action, int mods) {
  GlfwInput::State* s = state_of(window);
  if (s == nullptr) return;
  if (s->previous != nullptr) s->previous(window, key_code, scancode, action, mods);
  if (key_code == GLFW_KEY_UNKNOWN) return;
  if (s->key_count == kKeyQueueCapacity) {
    ++s->dropped;
    return;
  }
  const KeyAction a = action == GLFW_PRESS    ? KeyAction::press
                      : action == GLFW_REPEAT ? KeyAction::repeat
                                              : KeyAction::release;
  s->keys[static_cast<std::size_t>(s->key_count++)] = KeyEvent{key_code, a};
}

}  // namespace

rhp::Expected<GlfwInput> GlfwInput::create(InputMapper mapper, void* glfw_window) {
  GLFWwindow* window =
      glfw_window != nullptr ? static_cast<GLFWwindow*>(glfw_window) : glfwGetCurrentContext();
  if (window == nullptr) {
    return rhp::fail(
        "ui: no GLFW window for input: pass one, or make a game::render::Context current before "
        "GlfwInput::create");
  }
  if (state_of(window) != nullptr) {
    return rhp::fail("ui: this GLFW window already has a GlfwInput; make one per window");
  }
  Registration* free_slot = nullptr;
  for (Registration& r : g_registered) {
    if (r.window == nullptr) {
      free_slot = &r;
      break;
    }
  }
  if (free_slot == nullptr) {
    return rhp::fail("ui: more than " + std::to_string(kMaxWindows) + " windows with GlfwInput at once");
  }
  auto state = std::make_unique<State>(std::move(mapper));
  state->window = window;
  *free_slot = Registration{window, state.get()};
  state->previous = glfwSetKeyCallback(window, on_key);
  return GlfwInput(std::move(state));
}

GlfwInput::GlfwInput(std::unique_ptr<State> state) : state_(std::move(state)) {}
GlfwInput::GlfwInput(GlfwInput&&) noexcept = default;
GlfwInput& GlfwInput::operator=(GlfwInput&& other) noexcept {
  if (this != &other) {
    GlfwInput gone(std::move(*this));  // unregisters what this held
    state_ = std::move(other.state_);
  }
  return *this;
}

GlfwInput::~GlfwInput() {
  if (!state_) return;
  for (Registration& r : g_registered) {
    if (r.state == state_.get()) r = Registration{};
  }
  glfwSetKeyCallback(state_->window, state_->previous);
}

bool GlfwInput::key_down(int key) const { return glfwGetKey(state_->window, key) == GLFW_PRESS; }

void GlfwInput::poll(std::vector<rhp::symbol::Symbol>& out, std::vector<DeviceEvent>* devices) {
  State& s = *state_;
  for (int i = 0; i < s.key_count; ++i) s.mapper.on_key(s.keys[static_cast<std::size_t>(i)], out);
  s.key_count = 0;

  for (int j = 0; j < kMaxJoysticks; ++j) {
    const auto ju = static_cast<std::size_t>(j);
    const bool now = glfwJoystickIsGamepad(GLFW_JOYSTICK_1 + j) == GLFW_TRUE;
    if (now == s.connected[ju]) continue;
    s.connected[ju] = now;
    if (now) {
      const char* name = glfwGetGamepadName(GLFW_JOYSTICK_1 + j);
      s.names[ju] = name != nullptr ? name : "gamepad " + std::to_string(j);
    }
    if (devices != nullptr) {
      devices->push_back(
          DeviceEvent{now ? DeviceEvent::Kind::connected : DeviceEvent::Kind::disconnected, j, s.names[ju]});
    }
    if (!now && s.active == j) {
      s.mapper.on_gamepad_disconnected(out);
      s.active = -1;
    }
  }
  if (s.active < 0) {
    for (int j = 0; j < kMaxJoysticks; ++j) {
      if (s.connected[static_cast<std::size_t>(j)]) {
        s.active = j;
        break;
      }
    }
  }
  if (s.active >= 0) {
    GLFWgamepadstate raw{};
    if (glfwGetGamepadState(GLFW_JOYSTICK_1 + s.active, &raw) == GLFW_TRUE) {
      GamepadState g;
      for (int a = 0; a < pad::kAxisCount; ++a) g.axes[static_cast<std::size_t>(a)] = raw.axes[a];
      for (int b = 0; b < pad::kButtonCount; ++b)
        g.buttons[static_cast<std::size_t>(b)] = raw.buttons[b] == GLFW_PRESS;
      s.mapper.on_gamepad(g, out);
    } else {
      // Gone between the check and the read: the next poll reports it.
      s.mapper.on_gamepad_disconnected(out);
    }
  }
}

InputMapper& GlfwInput::mapper() { return state_->mapper; }
const InputMapper& GlfwInput::mapper() const { return state_->mapper; }
int GlfwInput::dropped_keys() const { return state_->dropped; }

std::string GlfwInput::source() const {
  switch (state_->mapper.last_source()) {
    case InputSource::keyboard:
      return "keyboard";
    case InputSource::gamepad:
      return "gamepad: " + (state_->active >= 0 ? state_->names[static_cast<std::size_t>(state_->active)]
                                                : std::string("(disconnected)"));
    case InputSource::none:
      break;
  }
  return "none";
}

}  // namespace game::ui
