#include "game/render/glyph_atlas.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>

#include "game/render/gl_program.h"

namespace game::render::detail {
namespace {

constexpr int kAtlasWidth = 1024;
constexpr int kPad = 2;
constexpr int kWhite = 4;  // the white block in the top-left corner

// Releases FreeType's library and face on every path out of create().
struct FreeTypeFace {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  FreeTypeFace() = default;
  FreeTypeFace(const FreeTypeFace&) = delete;
  FreeTypeFace& operator=(const FreeTypeFace&) = delete;
  ~FreeTypeFace() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

}  // namespace

GlyphAtlas::GlyphAtlas(GlyphAtlas&& other) noexcept
    : texture_(std::exchange(other.texture_, 0)),
      line_height_(other.line_height_),
      ascender_(other.ascender_),
      white_uv_(other.white_uv_),
      glyphs_(other.glyphs_) {}

GlyphAtlas& GlyphAtlas::operator=(GlyphAtlas&& other) noexcept {
  if (this != &other) {
    if (texture_ != 0) glDeleteTextures(1, &texture_);
    texture_ = std::exchange(other.texture_, 0);
    line_height_ = other.line_height_;
    ascender_ = other.ascender_;
    white_uv_ = other.white_uv_;
    glyphs_ = other.glyphs_;
  }
  return *this;
}

GlyphAtlas::~GlyphAtlas() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

rhp::Expected<GlyphAtlas> GlyphAtlas::create(const std::string& font_path, int pixel_size) {
  const std::string who = "render: font " + font_path + ": ";
  if (pixel_size < 8 || pixel_size > 128) return rhp::fail(who + "pixel size must be 8..128");
  FreeTypeFace ft;
  if (FT_Init_FreeType(&ft.library) != 0) return rhp::fail(who + "FreeType does not initialise");
  if (FT_New_Face(ft.library, font_path.c_str(), 0, &ft.face) != 0) {
    return rhp::fail(who + "cannot be opened as a font (install fonts-dejavu-core or pass another .ttf)");
  }
  if (FT_Set_Pixel_Sizes(ft.face, 0, static_cast<FT_UInt>(pixel_size)) != 0) {
    return rhp::fail(who + "has no size " + std::to_string(pixel_size));
  }

  // Shelf packing, rows of the full glyph height; height grown as needed.
  struct Placed {
    int x, y, w, h;
    std::vector<std::uint8_t> pixels;
  };
  std::array<Placed, 95> placed{};
  GlyphAtlas atlas;
  int x = kWhite + kPad, y = 0, row_h = kWhite;
  for (int c = 32; c <= 126; ++c) {
    if (FT_Load_Char(ft.face, static_cast<FT_ULong>(c), FT_LOAD_RENDER) != 0) {
      return rhp::fail(who + "has no glyph for '" + std::string(1, static_cast<char>(c)) + "'");
    }
    const FT_GlyphSlot g = ft.face->glyph;
    const int w = static_cast<int>(g->bitmap.width);
    const int h = static_cast<int>(g->bitmap.rows);
    if (x + w + kPad > kAtlasWidth) {
      x = 0;
      y += row_h + kPad;
      row_h = 0;
    }
    Placed& p = placed[static_cast<std::size_t>(c - 32)];
    p = Placed{x, y, w, h,
               std::vector<std::uint8_t>(static_cast<std::size_t>(w) * static_cast<std::size_t>(h))};
    for (int r = 0; r < h; ++r) {
      std::memcpy(p.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(w),
                  g->bitmap.buffer + static_cast<std::ptrdiff_t>(r) * g->bitmap.pitch,
                  static_cast<std::size_t>(w));
    }
    Glyph& out = atlas.glyphs_[static_cast<std::size_t>(c - 32)];
    out.size = glm::vec2(static_cast<float>(w), static_cast<float>(h));
    out.bearing = glm::vec2(static_cast<float>(g->bitmap_left), static_cast<float>(g->bitmap_top));
    out.advance = static_cast<float>(g->advance.x) / 64.0f;
    x += w + kPad;
    row_h = std::max(row_h, h);
  }
  int height = 64;
  while (height < y + row_h + kPad) height *= 2;
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(kAtlasWidth) * static_cast<std::size_t>(height),
                                   0);
  for (int r = 0; r < kWhite; ++r) {
    std::memset(pixels.data() + static_cast<std::size_t>(r) * kAtlasWidth, 255, kWhite);
  }
  const float fw = static_cast<float>(kAtlasWidth), fh = static_cast<float>(height);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Placed& p = placed[i];
    for (int r = 0; r < p.h; ++r) {
      std::memcpy(
          pixels.data() + static_cast<std::size_t>(p.y + r) * kAtlasWidth + static_cast<std::size_t>(p.x),
          p.pixels.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(p.w),
          static_cast<std::size_t>(p.w));
    }
    atlas.glyphs_[i].uv_lo = glm::vec2(static_cast<float>(p.x) / fw, static_cast<float>(p.y) / fh);
    atlas.glyphs_[i].uv_hi =
        glm::vec2(static_cast<float>(p.x + p.w) / fw, static_cast<float>(p.y + p.h) / fh);
  }
  atlas.white_uv_ = glm::vec2(0.5f * kWhite / fw, 0.5f * kWhite / fh);
  atlas.line_height_ = static_cast<float>(ft.face->size->metrics.height) / 64.0f;
  atlas.ascender_ = static_cast<float>(ft.face->size->metrics.ascender) / 64.0f;

  glGenTextures(1, &atlas.texture_);
  glBindTexture(GL_TEXTURE_2D, atlas.texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, kAtlasWidth, height, 0, GL_RED, GL_UNSIGNED_BYTE, pixels.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  if (rhp::Status s = check_gl("uploading the glyph atlas"); !s) return s.error();
  return atlas;
}

const GlyphAtlas::Glyph& GlyphAtlas::glyph(char c) const {
  const auto u = static_cast<unsigned char>(c);
  return glyphs_[u >= 32 && u <= 126 ? u - 32 : '?' - 32];
}

float GlyphAtlas::line_width(std::string_view line) const {
  float w = 0.0f;
  for (char c : line) {
    if (c == '\n') break;
    w += glyph(c).advance;
  }
  return w;
}

void GlyphAtlas::layout(std::string_view text, glm::vec2 origin, float scale, glm::vec4 color,
                        std::vector<TextVertex>& out) const {
  float pen_x = origin.x;
  float baseline = origin.y + ascender_ * scale;
  for (char c : text) {
    if (c == '\n') {
      pen_x = origin.x;
      baseline += line_height_ * scale;
      continue;
    }
    if (c == '\r') continue;
    const Glyph& g = glyph(c);
    if (g.size.x > 0.0f && g.size.y > 0.0f) {
      const glm::vec2 lo(pen_x + g.bearing.x * scale, baseline - g.bearing.y * scale);
      const glm::vec2 hi = lo + g.size * scale;
      out.push_back({lo, g.uv_lo, color});
      out.push_back({{hi.x, lo.y}, {g.uv_hi.x, g.uv_lo.y}, color});
      out.push_back({hi, g.uv_hi, color});
      out.push_back({lo, g.uv_lo, color});
      out.push_back({hi, g.uv_hi, color});
      out.push_back({{lo.x, hi.y}, {g.uv_lo.x, g.uv_hi.y}, color});
    }
    pen_x += g.advance * scale;
  }
}

void GlyphAtlas::solid_quad(glm::vec2 lo, glm::vec2 hi, glm::vec4 color, std::vector<TextVertex>& out) const {
  const glm::vec2 uv = white_uv_;
  out.push_back({lo, uv, color});
  out.push_back({{hi.x, lo.y}, uv, color});
  out.push_back({hi, uv, color});
  out.push_back({lo, uv, color});
  out.push_back({hi, uv, color});
  out.push_back({{lo.x, hi.y}, uv, color});
}

}  // namespace game::render::detail
