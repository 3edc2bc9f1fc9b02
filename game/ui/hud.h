// game::ui — the heads-up display over a frame the renderer drew: scenario,
// turn and prompt, the participants with their scores, the lesson step and
// script line, the input in use, feedback and the result. Drawn with Dear ImGui
// into whatever framebuffer is bound, so it shows in a window and in an
// offscreen screenshot alike. No ImGui, GL or sim type is in this header.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rhp/core/expected.h"

namespace game::ui {

struct HudParticipant {
  std::string name;
  std::string pack;         // the avatar pack
  std::string last_action;  // "pointing(P2)", "" for none yet
  int score = 0;
  bool local = false;  // the player at this site
  bool aimed = false;  // the gamepad's stick aims at them
};

// Plain data the app fills from the sim each frame (game::app owns the wiring).
struct HudModel {
  std::string title;   // scenario name
  std::string turn;    // whose turn, e.g. "Ana's turn"
  std::string prompt;  // the current prompt for the local player
  std::vector<HudParticipant> participants;
  std::string lesson_step;            // "Step 2 of 5: point at the speaker", "" outside a lesson
  std::string script_line;            // the line the script is at
  std::string input_source;           // "keyboard", "gamepad: Xbox Controller"
  std::string network;                // "rtt 52 ms, delay 3 ticks, ...", "" for a local game
  std::vector<std::string> feedback;  // the last feedback lines, oldest first
  std::string result;                 // set when the scenario has finished, else ""
};

inline constexpr int kHudFeedbackLines = 6;  // lines of feedback shown; older ones are cut

// Where the last draw() put its panels, in pixels with y = 0 the top row (as
// game::render::Context::read_pixels lays them out). Empty when not drawn.
struct HudRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};
struct HudLayout {
  HudRect status;  // title, turn, prompt, lesson, input, participants
  HudRect feedback;
  HudRect result;
};

struct HudOptions {
  float font_scale = 1.0f;
  float background_alpha = 0.85f;
};

// Owns an ImGui context and its OpenGL 3 renderer. Made and used while the GL
// context it draws with is current (one thread), destroyed before that context.
// Move-only.
class Hud {
 public:
  // Needs a current OpenGL 3.3 context (a game::render::Context). Without one,
  // or when ImGui's GL backend cannot start, it fails with
  // "ui: cannot create the HUD: <reason>" and leaves nothing behind.
  static rhp::Expected<Hud> create(const HudOptions& options = {});

  Hud(Hud&&) noexcept;
  Hud& operator=(Hud&&) noexcept;
  Hud(const Hud&) = delete;
  Hud& operator=(const Hud&) = delete;
  ~Hud();

  // Draws `model` over the bound framebuffer of `width` x `height` pixels
  // (game::render::Context::bind_target() first); blends over what is there and
  // restores the GL state it changes. A size below 1 is an error.
  rhp::Status draw(const HudModel& model, int width, int height);

  const HudLayout& layout() const;

 private:
  struct State;
  explicit Hud(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace game::ui
