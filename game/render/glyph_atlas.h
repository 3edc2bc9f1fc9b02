// game::render (private) — printable ASCII rasterised once with FreeType into a
// single-channel texture, and laying strings out as textured quads. Bytes
// outside 32..126 are drawn as '?'.
#pragma once

#include <epoxy/gl.h>

#include <array>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"

namespace game::render::detail {

// What the text shader reads: position in text units (pixels of the atlas'
// font size, x right, y down), atlas uv, colour.
struct TextVertex {
  glm::vec2 position;
  glm::vec2 uv;
  glm::vec4 color;
};

class GlyphAtlas {
 public:
  // Reads the font at `font_path` and rasterises it at `pixel_size`.
  static rhp::Expected<GlyphAtlas> create(const std::string& font_path, int pixel_size);
  GlyphAtlas() = default;
  GlyphAtlas(GlyphAtlas&& other) noexcept;
  GlyphAtlas& operator=(GlyphAtlas&& other) noexcept;
  GlyphAtlas(const GlyphAtlas&) = delete;
  GlyphAtlas& operator=(const GlyphAtlas&) = delete;
  ~GlyphAtlas();

  GLuint texture() const { return texture_; }
  float line_height() const { return line_height_; }
  float ascender() const { return ascender_; }
  // Width of one line in text units (stops at '\n').
  float line_width(std::string_view line) const;

  // Appends quads for `text` (lines split at '\n') with its top-left corner at
  // `origin`, scaled by `scale`.
  void layout(std::string_view text, glm::vec2 origin, float scale, glm::vec4 color,
              std::vector<TextVertex>& out) const;
  // Appends a solid quad (uses the atlas' white texel block).
  void solid_quad(glm::vec2 lo, glm::vec2 hi, glm::vec4 color, std::vector<TextVertex>& out) const;

 private:
  struct Glyph {
    glm::vec2 uv_lo{0.0f}, uv_hi{0.0f};
    glm::vec2 size{0.0f};     // bitmap size
    glm::vec2 bearing{0.0f};  // left, top (from the baseline, up)
    float advance = 0.0f;
  };
  const Glyph& glyph(char c) const;

  GLuint texture_ = 0;
  float line_height_ = 0.0f;
  float ascender_ = 0.0f;
  glm::vec2 white_uv_{0.0f};
  std::array<Glyph, 95> glyphs_{};  // ' ' .. '~'
};

}  // namespace game::render::detail
