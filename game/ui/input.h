// game::ui — local input that becomes symbols. A player without a camera acts
// with the keyboard or a gamepad: `InputMapper` turns key events and gamepad
// states (plain structs, GLFW's codes and layout, no GLFW types) into
// `rhp::symbol::Symbol`s with start/release edges; `GlfwInput` feeds it from a
// GLFW window and reports gamepad hot-plug.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rhp/acquire/gamepad.h"
#include "rhp/core/expected.h"
#include "rhp/symbol/symbol.h"

namespace game::ui {

// Key codes are GLFW's integer values (GLFW_KEY_A == 'A', GLFW_KEY_1 == '1'), so
// the adapter passes them through unchanged and tests can write 'H'.
namespace key {
inline constexpr int kNone = -1;
inline constexpr int k1 = 49;  // '1' .. '9' are 49 .. 57
inline constexpr int k9 = 57;
inline constexpr int kA = 65, kB = 66, kC = 67, kH = 72, kL = 76, kR = 82, kT = 84;
}  // namespace key

enum class KeyAction : std::uint8_t { press, release, repeat };  // GLFW_PRESS 1, RELEASE 0, REPEAT 2

struct KeyEvent {
  int key = key::kNone;
  KeyAction action = KeyAction::press;
};

// GLFW's standard gamepad layout (GLFWgamepadstate): button and axis indices,
// defined once where the HID gamepads decode into it (rhp/acquire/gamepad.h).
namespace pad {
using namespace rhp::acquire::pad;  // kA kB kX kY (south, east, west, north), ..., kAxisCount
inline constexpr int kNone = -1;
}  // namespace pad

// One poll of a gamepad. Axes in -1..1 (left stick Y is +1 down, as GLFW reports
// it; triggers -1 released .. +1 pressed); buttons true while pressed.
struct GamepadState {
  std::array<float, pad::kAxisCount> axes{};
  std::array<bool, pad::kButtonCount> buttons{};
};

// Which device the last symbol (or stick movement) came from.
enum class InputSource : std::uint8_t { none, keyboard, gamepad };

// One of the game's words: index i in `InputBindings::words` says token i.
struct WordBinding {
  int key = key::kNone;           // GLFW key code, key::kNone for no key
  int button = pad::kNone;        // gamepad button, pad::kNone for none
  int other_button = pad::kNone;  // a second button for the same word
};

inline constexpr int kMaxWords = 16;

struct InputBindings {
  // Default: A B C on the keyboard; on a gamepad the left bumper or d-pad left,
  // d-pad up, the right bumper or d-pad right (left, middle, right).
  std::vector<WordBinding> words = {{key::kA, pad::kLeftBumper, pad::kDpadLeft},
                                    {key::kB, pad::kDpadUp, pad::kNone},
                                    {key::kC, pad::kRightBumper, pad::kDpadRight}};
  // Left-stick magnitude below which the stick does not aim (0 .. 1).
  float deadzone = 0.35f;
  // The hand that L/R do not choose: gamepad X raises this one.
  rhp::symbol::Side pad_raise_side = rhp::symbol::Side::right;
};

// An on-screen direction to a participant, as the caller lays the seats out:
// degrees, 0 = screen right, 90 = screen up, counter-clockwise.
struct AimTarget {
  rhp::symbol::ParticipantId participant = 0;
  float angle_deg = 0.0f;
};

// Turns key events and gamepad polls into symbol edges. Every start is followed
// by exactly one release (key up, button up, retarget, disconnect or
// release_all()); holding a key or button never repeats a start. A gesture held
// by several keys or buttons at once (keyboard and pad, a word's two buttons)
// starts once and is released when the last of them lets go. Symbols are appended to a caller-owned
// vector, so a steady frame with a reserved vector does not allocate.
//
// Key map: 1..9 point at participant 0..8 (while held; pressing another digit
// moves the point), H hands up, L / R raise the left / right hand, T turns the
// head toward the participant last pointed at (or, before any point, the one
// after the local player), word keys (default A B C) say token 0, 1, 2.
// Gamepad: the left stick aims (nearest AimTarget by angle, outside the
// deadzone; the aim stays when the stick is let go), A points at the aimed
// participant while held (moving the stick to another one moves the point),
// Y hands up, X raises `pad_raise_side`, B turns the head toward the aimed
// participant, word buttons (default LB/d-pad left, d-pad up, RB/d-pad right)
// say token 0, 1, 2.
class InputMapper {
 public:
  // Refuses bindings with more than kMaxWords words, a word key that is already
  // a gesture key (1..9, H, L, R, T) or another word's key, a button that is
  // already a gesture button (A, B, X, Y) or another word's, a button index out
  // of range, or a deadzone outside 0..1. The message names the word.
  static rhp::Expected<InputMapper> create(const InputBindings& bindings = {});

  // The room: how many participants there are (digits past it are ignored) and
  // which one is the local player (T's fallback target is the next one).
  void set_room(int participant_count, rhp::symbol::ParticipantId local);
  // The directions the stick chooses among; copied. An aimed participant that
  // is no longer among them is forgotten.
  void set_aim_targets(const std::vector<AimTarget>& targets);

  void on_key(const KeyEvent& event, std::vector<rhp::symbol::Symbol>& out);
  // One poll of the gamepad in use; edges are found against the previous poll.
  void on_gamepad(const GamepadState& state, std::vector<rhp::symbol::Symbol>& out);
  // The gamepad went away: everything it held is released and its state forgotten.
  void on_gamepad_disconnected(std::vector<rhp::symbol::Symbol>& out);
  // Releases everything held by any source (focus lost, scene change).
  void release_all(std::vector<rhp::symbol::Symbol>& out);

  std::optional<rhp::symbol::ParticipantId> aimed() const { return aimed_; }
  std::optional<rhp::symbol::ParticipantId> last_pointed() const { return last_pointed_; }
  InputSource last_source() const { return last_source_; }
  int held_count() const { return held_count_; }

 private:
  struct Held {
    rhp::symbol::Symbol start;  // the start edge that is held
    std::uint8_t holds = 0;     // key and button slots holding it (two buttons of a word, key + pad)
  };
  static constexpr int kMaxHeld = 32;  // distinct held symbols: 2 points, 2 head turns, 3 hands, 16 words

  explicit InputMapper(const InputBindings& bindings);
  void start(const rhp::symbol::Symbol& s, std::vector<rhp::symbol::Symbol>& out);
  void release(const rhp::symbol::Symbol& s, std::vector<rhp::symbol::Symbol>& out);
  void release_source(bool keyboard, std::vector<rhp::symbol::Symbol>& out);
  // Moves what `slot` holds to `next` (release the old, start the new); nullopt releases.
  void hold(std::optional<rhp::symbol::Symbol>& slot, std::optional<rhp::symbol::Symbol> next,
            std::vector<rhp::symbol::Symbol>& out);
  std::optional<rhp::symbol::ParticipantId> head_turn_target() const;
  std::optional<rhp::symbol::Symbol> key_gesture(int key) const;
  void update_aim(const GamepadState& state);

  InputBindings bindings_;
  int participant_count_ = 0;
  rhp::symbol::ParticipantId local_ = 0;
  std::vector<AimTarget> targets_;
  std::array<Held, kMaxHeld> held_{};
  int held_count_ = 0;
  // What each source holds, so its release edge matches its start even if the
  // aim or the last-pointed participant changed in between.
  static constexpr int kKeyCodes = 349;  // GLFW_KEY_LAST + 1
  std::array<std::optional<rhp::symbol::Symbol>, kKeyCodes> key_held_{};
  std::array<std::optional<rhp::symbol::Symbol>, pad::kButtonCount> pad_held_{};
  GamepadState pad_prev_{};
  bool pad_point_live_ = false;
  std::optional<rhp::symbol::ParticipantId> aimed_, last_pointed_;
  InputSource last_source_ = InputSource::none;
};

// A gamepad joining or leaving, as GlfwInput saw it between two polls.
struct DeviceEvent {
  enum class Kind : std::uint8_t { connected, disconnected };
  Kind kind = Kind::connected;
  int joystick = 0;  // GLFW joystick id 0..3
  std::string name;  // GLFW's gamepad name ("Xbox Controller")
};

// Reads a GLFW window's keys (a key callback into a bounded queue) and the
// gamepads 0..3 (glfwGetGamepadState each poll) into an InputMapper. The first
// connected gamepad is the one in use; when it goes, its held gestures are
// released and the next connected one takes over. Events arrive when GLFW
// polls them (game::render::Context::present() does, for a visible window).
// Must be destroyed before the window's Context; one per window; main thread only.
class GlfwInput {
 public:
  // `glfw_window` is a GLFWwindow*; nullptr takes the current context's window.
  // Fails with "ui: no GLFW window for input: ..." when there is none.
  static rhp::Expected<GlfwInput> create(InputMapper mapper, void* glfw_window = nullptr);

  GlfwInput(GlfwInput&&) noexcept;
  GlfwInput& operator=(GlfwInput&&) noexcept;
  GlfwInput(const GlfwInput&) = delete;
  GlfwInput& operator=(const GlfwInput&) = delete;
  ~GlfwInput();

  // Feeds queued key events and the gamepad in use to the mapper; appends the
  // symbols to `out` and gamepad connects/disconnects to `devices` (if given).
  void poll(std::vector<rhp::symbol::Symbol>& out, std::vector<DeviceEvent>* devices = nullptr);

  InputMapper& mapper();
  const InputMapper& mapper() const;
  // "keyboard", "gamepad: <name>", or "none" before any input.
  std::string source() const;
  // Key events lost because the queue was full between two polls.
  int dropped_keys() const;
  // Whether `key` (a GLFW key code) is held now: for keys that are states, not
  // gestures (push-to-talk).
  bool key_down(int key) const;

  struct State;  // opaque; public only so the key callback in the .cpp can name it

 private:
  explicit GlfwInput(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace game::ui
