// game::render — draws one frame of a scene: the set (stage or classroom, with
// the classroom board's text), the avatars skinned on the GPU with a toon look
// (two-step key light over a hemisphere ambient, rim light, inverted-hull
// outline), each avatar's name tag in screen space above its head and, while
// it speaks, a speech bubble with its recognised words above the tag.
//
// World frame: metres, +Y up, floor at y = 0; a figure faces +Z in its own frame
// and `placement` maps that frame into the world (scene_layout.h).
#pragma once

#include <cstddef>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "game/render/camera.h"
#include "game/render/context.h"
#include "game/render/gpu_figure.h"
#include "game/render/scene_layout.h"
#include "rhp/core/expected.h"

namespace game::render {

inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// One avatar this frame. Everything is borrowed for the duration of draw().
struct AvatarDraw {
  const GpuFigure* figure = nullptr;
  std::span<const glm::mat4> palette{};       // skinning_palette(): one per joint
  std::span<const glm::mat4> joint_models{};  // model-space joint matrices: one per joint (rigid meshes)
  glm::mat4 placement{1.0f};                  // figure frame → world
  glm::vec3 tint{1.0f};                       // the participant's display colour
  std::string name_tag{};                     // drawn above the head; empty: none
  // Recognised words, drawn in a speech bubble above the name tag; empty: none.
  // ASCII (other bytes show as '?'), word-wrapped by wrap_bubble_text().
  std::string bubble{};
};

struct FrameDesc {
  SceneKind scene = SceneKind::stage;
  Camera camera{};
  std::span<const AvatarDraw> avatars{};
  std::string_view screen_text{};  // classroom board text, lines split at '\n'; ASCII
  bool draw_scenery = true;        // false: only avatars (and tags) on the background colour
  // The background colour; nullopt: the scene's own. (A capture room's plain
  // backdrop for the camera rig's closed loop.)
  std::optional<glm::vec3> background{};
  bool draw_name_tags = true;
  bool draw_bubbles = true;
};

// A speech bubble holds at most this many lines of about this many characters.
inline constexpr std::size_t kBubbleLineChars = 28;
inline constexpr std::size_t kMaxBubbleLines = 3;

// Word-wraps `text` for a speech bubble into `out` (cleared; its capacity is
// kept, so a reserved string allocates nothing): lines of at most
// kBubbleLineChars split at spaces ('\n' between them; a longer word is cut),
// runs of whitespace collapsed, bytes outside printable ASCII as '?', and past
// kMaxBubbleLines the last line ends in "...". Returns the line count (0 for
// blank text).
std::size_t wrap_bubble_text(std::string_view text, std::string& out);

struct RendererOptions {
  std::string font_path = kDefaultFontPath;
  int font_pixels = 48;           // glyph atlas size; tags and board text are scaled from it
  float tint_mix = 0.2f;          // how much of AvatarDraw::tint goes into the materials
  float outline_width = 0.012f;   // metres; 0 turns the outline off
  float name_tag_pixels = 22.0f;  // tag text height at 720 rows, shrinking with distance
};

class Renderer {
 public:
  // Compiles the shaders and builds the glyph atlas; needs a current Context.
  // A missing font or a shader the driver refuses is an error, not a crash.
  static rhp::Expected<Renderer> create(const RendererOptions& options = {});

  Renderer(Renderer&& other) noexcept;
  Renderer& operator=(Renderer&& other) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Draws `frame` into `target` (clears it first). Cheap to call every frame: the
  // scenery is rebuilt only when the scene kind or avatar count changes, buffers
  // keep their capacity. An avatar whose figure is null or whose spans do not
  // match its joint count is skipped and reported in the returned error (the
  // rest of the frame is still drawn); a GL error is reported the same way.
  rhp::Status draw(const Context& target, const FrameDesc& frame);

  // Where `avatar`'s name tag is anchored (world space, above the rest-pose head).
  static glm::vec3 name_tag_anchor(const AvatarDraw& avatar);

 private:
  struct State;
  explicit Renderer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace game::render
