#include "game/render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstddef>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <utility>
#include <vector>

#include "game/render/gl_program.h"
#include "game/render/glyph_atlas.h"
#include "game/render/scenery.h"
#include "game/render/shaders.h"

namespace game::render {

using detail::TextVertex;

namespace {

const glm::vec3 kLightTo = glm::normalize(glm::vec3(0.35f, 1.0f, 0.55f));
const glm::vec3 kStageBackground(0.14f, 0.16f, 0.22f);
const glm::vec3 kClassroomBackground(0.20f, 0.22f, 0.26f);

struct FigureUniforms {
  GLint matrices, block, placement, view_proj, outline_width, base_color, tint, tint_mix, eye, light_to,
      outline_color;
};

}  // namespace

struct Renderer::State {
  RendererOptions options;
  detail::Program figure_program, scenery_program, text_program;
  FigureUniforms fu{};
  GLint scenery_view_proj = -1, scenery_light_to = -1;
  GLint text_matrix = -1, text_atlas = -1;
  detail::GlyphAtlas atlas;
  GLint max_texels = 0;

  // Per-frame matrices of every avatar, uploaded once to a texture buffer.
  GLuint matrix_buffer = 0, matrix_texture = 0;
  std::size_t matrix_capacity = 0;  // in matrices
  std::vector<glm::mat4> matrices;
  std::vector<int> blocks;  // first matrix of each avatar's block, -1: skipped

  GLuint scenery_vao = 0, scenery_vbo = 0, scenery_ibo = 0;
  GLsizei scenery_indices = 0;
  bool scenery_built = false;
  SceneKind scenery_kind = SceneKind::stage;
  std::size_t scenery_count = 0;

  GLuint text_vao = 0, text_vbo = 0;
  std::size_t text_capacity = 0;  // in vertices
  std::vector<TextVertex> text;
  std::string bubble_lines;  // scratch for wrap_bubble_text, reserved once

  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  ~State() {
    const GLuint buffers[] = {matrix_buffer, scenery_vbo, scenery_ibo, text_vbo};
    glDeleteBuffers(4, buffers);
    const GLuint arrays[] = {scenery_vao, text_vao};
    glDeleteVertexArrays(2, arrays);
    if (matrix_texture != 0) glDeleteTextures(1, &matrix_texture);
  }

  void build_scenery(SceneKind kind, std::size_t count) {
    const detail::SceneryMesh mesh = detail::build_scenery(kind, count);
    glBindVertexArray(scenery_vao);
    glBindBuffer(GL_ARRAY_BUFFER, scenery_vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(detail::SceneryVertex)),
                 mesh.vertices.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, scenery_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
    scenery_indices = static_cast<GLsizei>(mesh.indices.size());
    scenery_built = true;
    scenery_kind = kind;
    scenery_count = count;
  }
};

Renderer::Renderer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Renderer::Renderer(Renderer&& other) noexcept = default;
Renderer& Renderer::operator=(Renderer&& other) noexcept = default;
Renderer::~Renderer() = default;

rhp::Expected<Renderer> Renderer::create(const RendererOptions& options) {
  auto s = std::make_unique<State>();
  // Wrapped bubble text is at most kMaxBubbleLines lines of kBubbleLineChars and "\n"s.
  s->bubble_lines.reserve(kMaxBubbleLines * (kBubbleLineChars + 1));
  s->options = options;
  auto figure = detail::Program::build("figure", detail::kFigureVertex, detail::kFigureFragment);
  if (!figure) return figure.error();
  auto scenery = detail::Program::build("scenery", detail::kSceneryVertex, detail::kSceneryFragment);
  if (!scenery) return scenery.error();
  auto text = detail::Program::build("text", detail::kTextVertex, detail::kTextFragment);
  if (!text) return text.error();
  s->figure_program = std::move(figure.value());
  s->scenery_program = std::move(scenery.value());
  s->text_program = std::move(text.value());
  auto atlas = detail::GlyphAtlas::create(options.font_path, options.font_pixels);
  if (!atlas) return atlas.error();
  s->atlas = std::move(atlas.value());

  const detail::Program& fp = s->figure_program;
  s->fu = FigureUniforms{fp.uniform("u_matrices"),  fp.uniform("u_block"),         fp.uniform("u_placement"),
                         fp.uniform("u_view_proj"), fp.uniform("u_outline_width"), fp.uniform("u_base_color"),
                         fp.uniform("u_tint"),      fp.uniform("u_tint_mix"),      fp.uniform("u_eye"),
                         fp.uniform("u_light_to"),  fp.uniform("u_outline_color")};
  s->scenery_view_proj = s->scenery_program.uniform("u_view_proj");
  s->scenery_light_to = s->scenery_program.uniform("u_light_to");
  s->text_matrix = s->text_program.uniform("u_matrix");
  s->text_atlas = s->text_program.uniform("u_atlas");
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &s->max_texels);

  glGenBuffers(1, &s->matrix_buffer);
  glGenTextures(1, &s->matrix_texture);

  glGenVertexArrays(1, &s->scenery_vao);
  glGenBuffers(1, &s->scenery_vbo);
  glGenBuffers(1, &s->scenery_ibo);
  glBindVertexArray(s->scenery_vao);
  glBindBuffer(GL_ARRAY_BUFFER, s->scenery_vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, s->scenery_ibo);
  const auto sstride = static_cast<GLsizei>(sizeof(detail::SceneryVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sstride,
                        reinterpret_cast<void*>(offsetof(detail::SceneryVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sstride,
                        reinterpret_cast<void*>(offsetof(detail::SceneryVertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 3, GL_FLOAT, GL_FALSE, sstride,
                        reinterpret_cast<void*>(offsetof(detail::SceneryVertex, color)));

  glGenVertexArrays(1, &s->text_vao);
  glGenBuffers(1, &s->text_vbo);
  glBindVertexArray(s->text_vao);
  glBindBuffer(GL_ARRAY_BUFFER, s->text_vbo);
  const auto tstride = static_cast<GLsizei>(sizeof(TextVertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, tstride,
                        reinterpret_cast<void*>(offsetof(TextVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, tstride, reinterpret_cast<void*>(offsetof(TextVertex, uv)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, tstride,
                        reinterpret_cast<void*>(offsetof(TextVertex, color)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  if (rhp::Status st = detail::check_gl("creating the renderer"); !st) return st.error();
  return Renderer(std::move(s));
}

std::size_t wrap_bubble_text(std::string_view text, std::string& out) {
  out.clear();
  std::size_t lines = 0, column = 0;
  std::size_t i = 0;
  auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    if (i == text.size()) break;
    std::size_t end = i;
    while (end < text.size() && !is_space(text[end])) ++end;
    std::string_view word = text.substr(i, end - i);
    i = end;
    while (!word.empty()) {
      const std::size_t need = column == 0 ? word.size() : column + 1 + word.size();
      if (lines == 0 || need > kBubbleLineChars) {
        if (lines == kMaxBubbleLines) {
          // No room: the last line says there was more.
          while (column + 3 > kBubbleLineChars) {
            out.pop_back();
            --column;
          }
          out += "...";
          return lines;
        }
        if (lines > 0) out += '\n';
        ++lines;
        column = 0;
      } else {
        out += ' ';
        ++column;
      }
      // A word longer than a line is cut at the line's end.
      const std::size_t take = std::min(word.size(), kBubbleLineChars - column);
      for (std::size_t k = 0; k < take; ++k) {
        const char c = word[k];
        out += (c >= 32 && c <= 126) ? c : '?';
      }
      column += take;
      word.remove_prefix(take);
    }
  }
  return lines;
}

glm::vec3 Renderer::name_tag_anchor(const AvatarDraw& avatar) {
  if (avatar.figure == nullptr) return glm::vec3(avatar.placement[3]);
  const glm::vec3 lo = avatar.figure->rest_min(), hi = avatar.figure->rest_max();
  return glm::vec3(avatar.placement *
                   glm::vec4(0.5f * (lo.x + hi.x), hi.y + 0.12f, 0.5f * (lo.z + hi.z), 1.0f));
}

namespace {

// A speech bubble whose tail's tip is at `tail_tip` (pixels, y down): a light
// box with cut corners and a dark rim, a tail narrowing toward the head in
// steps, dark text. Appends to `out`; `lines_scratch` holds the wrapped text.
void draw_bubble(const detail::GlyphAtlas& atlas, std::string& lines_scratch, std::vector<TextVertex>& out,
                 std::string_view text, glm::vec2 tail_tip, float text_px) {
  const std::size_t lines = wrap_bubble_text(text, lines_scratch);
  if (lines == 0) return;
  const float scale = text_px / atlas.line_height();
  float widest = 0.0f;
  std::string_view rest = lines_scratch;
  while (true) {
    widest = std::max(widest, atlas.line_width(rest));
    const std::size_t nl = rest.find('\n');
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
  const float pad = 0.4f * text_px;
  const float tail = 0.6f * text_px;
  const float w = widest * scale + 2.0f * pad;
  const float h = static_cast<float>(lines) * atlas.line_height() * scale + 2.0f * pad;
  const glm::vec2 lo(tail_tip.x - 0.5f * w, tail_tip.y - tail - h);
  const glm::vec2 hi(tail_tip.x + 0.5f * w, tail_tip.y - tail);
  const glm::vec4 rim(0.15f, 0.15f, 0.18f, 0.9f), fill(0.98f, 0.98f, 0.95f, 0.95f);
  const float r = std::min(0.3f * text_px, 0.25f * h);  // the corner cut
  const float b = std::max(1.0f, 0.08f * text_px);      // rim width
  // Box with cut corners: a wide and a tall quad, rim first, fill over it.
  for (int layer = 0; layer < 2; ++layer) {
    const float g = layer == 0 ? 0.0f : b;
    const glm::vec4 c = layer == 0 ? rim : fill;
    atlas.solid_quad(lo + glm::vec2(g, r), hi - glm::vec2(g, r), c, out);
    atlas.solid_quad(lo + glm::vec2(r, g), hi - glm::vec2(r, g), c, out);
  }
  // The tail: rows narrowing toward the tip.
  constexpr int kTailSteps = 4;
  for (int k = 0; k < kTailSteps; ++k) {
    const float t0 = static_cast<float>(k) / kTailSteps, t1 = static_cast<float>(k + 1) / kTailSteps;
    const float half = 0.35f * text_px * (1.0f - t0);
    atlas.solid_quad(glm::vec2(tail_tip.x - half, hi.y - b + t0 * (tail + b)),
                     glm::vec2(tail_tip.x + half, hi.y + t1 * tail), fill, out);
  }
  atlas.layout(lines_scratch, lo + glm::vec2(pad), scale, glm::vec4(0.08f, 0.08f, 0.1f, 1.0f), out);
}

}  // namespace

rhp::Status Renderer::draw(const Context& target, const FrameDesc& frame) {
  State& s = *state_;
  const int width = target.width();
  const int height = target.height();
  std::string problems;

  target.bind_target();
  const glm::vec3 bg = frame.background                  ? *frame.background
                       : frame.scene == SceneKind::stage ? kStageBackground
                                                         : kClassroomBackground;
  glClearColor(bg.r, bg.g, bg.b, 1.0f);
  glClearDepth(1.0);
  glDepthMask(GL_TRUE);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  const float aspect = static_cast<float>(width) / static_cast<float>(std::max(height, 1));
  const glm::mat4 view_proj = frame.camera.projection(aspect) * frame.camera.view();

  if (frame.draw_scenery) {
    if (!s.scenery_built || s.scenery_kind != frame.scene || s.scenery_count != frame.avatars.size()) {
      s.build_scenery(frame.scene, frame.avatars.size());
    }
    glUseProgram(s.scenery_program.id());
    glUniformMatrix4fv(s.scenery_view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(s.scenery_light_to, 1, glm::value_ptr(kLightTo));
    glBindVertexArray(s.scenery_vao);
    glDrawElements(GL_TRIANGLES, s.scenery_indices, GL_UNSIGNED_INT, nullptr);
  }

  // Gather every avatar's [palette | joint models | identity] block.
  s.matrices.clear();
  s.blocks.clear();
  for (std::size_t i = 0; i < frame.avatars.size(); ++i) {
    const AvatarDraw& a = frame.avatars[i];
    // Only a skipped avatar pays for its message: a steady frame allocates nothing.
    auto who = [&] { return "avatar " + std::to_string(i) + " ('" + a.name_tag + "')"; };
    if (a.figure == nullptr) {
      problems += "; " + who() + " has no figure";
      s.blocks.push_back(-1);
      continue;
    }
    const std::size_t j = a.figure->joint_count();
    if (a.palette.size() != j || a.joint_models.size() != j) {
      problems += "; " + who() + " has " + std::to_string(a.palette.size()) + " palette and " +
                  std::to_string(a.joint_models.size()) + " joint matrices for a figure of " +
                  std::to_string(j) + " joints";
      s.blocks.push_back(-1);
      continue;
    }
    if ((s.matrices.size() + matrix_block_size(j)) * 4 > static_cast<std::size_t>(s.max_texels)) {
      problems +=
          "; " + who() + " does not fit the texture buffer (" + std::to_string(s.max_texels) + " texels)";
      s.blocks.push_back(-1);
      continue;
    }
    s.blocks.push_back(static_cast<int>(s.matrices.size()));
    s.matrices.insert(s.matrices.end(), a.palette.begin(), a.palette.end());
    s.matrices.insert(s.matrices.end(), a.joint_models.begin(), a.joint_models.end());
    s.matrices.push_back(glm::mat4(1.0f));
  }

  if (!s.matrices.empty()) {
    glBindBuffer(GL_TEXTURE_BUFFER, s.matrix_buffer);
    if (s.matrices.size() > s.matrix_capacity) {
      s.matrix_capacity = std::max(s.matrices.size(), 2 * s.matrix_capacity);
      glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(s.matrix_capacity * sizeof(glm::mat4)), nullptr,
                   GL_STREAM_DRAW);
      glBindTexture(GL_TEXTURE_BUFFER, s.matrix_texture);
      glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, s.matrix_buffer);
    }
    glBufferSubData(GL_TEXTURE_BUFFER, 0, static_cast<GLsizeiptr>(s.matrices.size() * sizeof(glm::mat4)),
                    s.matrices.data());
    glBindBuffer(GL_TEXTURE_BUFFER, 0);

    const FigureUniforms& u = s.fu;
    glUseProgram(s.figure_program.id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_BUFFER, s.matrix_texture);
    glUniform1i(u.matrices, 0);
    glUniformMatrix4fv(u.view_proj, 1, GL_FALSE, glm::value_ptr(view_proj));
    glUniform3fv(u.eye, 1, glm::value_ptr(frame.camera.eye));
    glUniform3fv(u.light_to, 1, glm::value_ptr(kLightTo));
    glUniform1f(u.tint_mix, s.options.tint_mix);
    for (std::size_t i = 0; i < frame.avatars.size(); ++i) {
      if (s.blocks[i] < 0) continue;
      const AvatarDraw& a = frame.avatars[i];
      glUniform1i(u.block, s.blocks[i]);
      glUniformMatrix4fv(u.placement, 1, GL_FALSE, glm::value_ptr(a.placement));
      glUniform3fv(u.tint, 1, glm::value_ptr(a.tint));
      glBindVertexArray(a.figure->vertex_array());
      glUniform1f(u.outline_width, 0.0f);
      for (const GpuSubmesh& m : a.figure->submeshes()) {
        glUniform4fv(u.base_color, 1, glm::value_ptr(m.base_color));
        glDrawElements(
            GL_TRIANGLES, static_cast<GLsizei>(m.index_count), GL_UNSIGNED_INT,
            reinterpret_cast<void*>(static_cast<std::uintptr_t>(m.first_index) * sizeof(std::uint32_t)));
      }
      if (s.options.outline_width > 0.0f) {
        // Inverted hull: only the back faces of the pushed-out copy survive, as a rim round the silhouette.
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        glUniform1f(u.outline_width, s.options.outline_width);
        const glm::vec3 outline = 0.18f * a.tint;
        glUniform3fv(u.outline_color, 1, glm::value_ptr(outline));
        for (const GpuSubmesh& m : a.figure->submeshes()) {
          glDrawElements(
              GL_TRIANGLES, static_cast<GLsizei>(m.index_count), GL_UNSIGNED_INT,
              reinterpret_cast<void*>(static_cast<std::uintptr_t>(m.first_index) * sizeof(std::uint32_t)));
        }
        glDisable(GL_CULL_FACE);
      }
    }
  }

  // Text: the board (world space) first, then the name tags (screen space).
  s.text.clear();
  const detail::GlyphAtlas& atlas = s.atlas;
  glm::mat4 board_matrix(1.0f);
  std::size_t board_vertices = 0;
  if (frame.scene == SceneKind::classroom && frame.draw_scenery && !frame.screen_text.empty()) {
    float widest = 0.0f;
    std::size_t lines = 1;
    std::string_view rest = frame.screen_text;
    while (true) {
      widest = std::max(widest, atlas.line_width(rest));
      const std::size_t nl = rest.find('\n');
      if (nl == std::string_view::npos) break;
      rest.remove_prefix(nl + 1);
      ++lines;
    }
    const float text_h = static_cast<float>(lines) * atlas.line_height();
    // Metres per text unit: fill 90% of the board's width or 85% of its height,
    // with lines at most 0.32 m tall.
    float scale = 0.32f / atlas.line_height();
    if (widest > 0.0f) scale = std::min(scale, 0.9f * kBoardWidth / widest);
    scale = std::min(scale, 0.85f * kBoardHeight / text_h);
    const float x0 = -0.5f * widest * scale;
    const float y_top = kBoardBottom + 0.5f * kBoardHeight + 0.5f * text_h * scale;
    board_matrix = view_proj * glm::translate(glm::mat4(1.0f), glm::vec3(x0, y_top, detail::kBoardFaceZ)) *
                   glm::scale(glm::mat4(1.0f), glm::vec3(scale, -scale, 1.0f));
    atlas.layout(frame.screen_text, glm::vec2(0.0f), 1.0f, glm::vec4(0.95f, 0.95f, 0.88f, 1.0f), s.text);
    board_vertices = s.text.size();
  }
  if (frame.draw_name_tags || frame.draw_bubbles) {
    const float rows = static_cast<float>(height) / 720.0f;
    for (std::size_t i = 0; i < frame.avatars.size(); ++i) {
      const AvatarDraw& a = frame.avatars[i];
      const bool tag = frame.draw_name_tags && !a.name_tag.empty();
      const bool bubble = frame.draw_bubbles && !a.bubble.empty();
      if (s.blocks[i] < 0 || (!tag && !bubble)) continue;
      const glm::vec3 anchor = name_tag_anchor(a);
      const std::optional<glm::vec2> px = to_pixels(frame.camera, width, height, anchor);
      if (!px) continue;
      const float d = glm::length(anchor - frame.camera.eye);
      const float text_px =
          s.options.name_tag_pixels * rows * std::clamp(6.0f / std::max(d, 0.1f), 0.45f, 1.0f);
      const float scale = text_px / atlas.line_height();
      const float pad = 0.25f * text_px;
      float top = px->y;  // the bubble's tail ends here: on the tag, else at the anchor
      if (tag) {
        const float w = atlas.line_width(a.name_tag) * scale;
        const glm::vec2 lo(px->x - 0.5f * w - pad, px->y - text_px - 2.0f * pad);
        const glm::vec2 hi(px->x + 0.5f * w + pad, px->y);
        atlas.solid_quad(lo, hi, glm::vec4(0.45f * a.tint, 0.8f), s.text);
        atlas.layout(a.name_tag, glm::vec2(lo.x + pad, lo.y + pad), scale,
                     glm::vec4(glm::mix(a.tint, glm::vec3(1.0f), 0.75f), 1.0f), s.text);
        top = lo.y - 0.3f * pad;
      }
      if (bubble) draw_bubble(atlas, s.bubble_lines, s.text, a.bubble, glm::vec2(px->x, top), text_px);
    }
  }
  if (!s.text.empty()) {
    glBindVertexArray(s.text_vao);
    glBindBuffer(GL_ARRAY_BUFFER, s.text_vbo);
    if (s.text.size() > s.text_capacity) {
      s.text_capacity = std::max(s.text.size(), 2 * s.text_capacity);
      glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(s.text_capacity * sizeof(TextVertex)), nullptr,
                   GL_STREAM_DRAW);
    }
    glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(s.text.size() * sizeof(TextVertex)),
                    s.text.data());
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    glUseProgram(s.text_program.id());
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, atlas.texture());
    glUniform1i(s.text_atlas, 0);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    if (board_vertices > 0) {
      glUniformMatrix4fv(s.text_matrix, 1, GL_FALSE, glm::value_ptr(board_matrix));
      glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(board_vertices));
    }
    if (s.text.size() > board_vertices) {
      glDisable(GL_DEPTH_TEST);
      const glm::mat4 pixels = glm::ortho(0.0f, static_cast<float>(width), static_cast<float>(height), 0.0f);
      glUniformMatrix4fv(s.text_matrix, 1, GL_FALSE, glm::value_ptr(pixels));
      glDrawArrays(GL_TRIANGLES, static_cast<GLint>(board_vertices),
                   static_cast<GLsizei>(s.text.size() - board_vertices));
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
  }
  glBindVertexArray(0);
  glUseProgram(0);

  if (rhp::Status st = detail::check_gl("drawing a frame"); !st) problems += "; " + st.error().message;
  if (!problems.empty()) return rhp::fail("render: frame drawn with problems: " + problems.substr(2));
  return {};
}

}  // namespace game::render
