// game::render — a screenshot in memory (RGBA8, top row first, as a PNG stores
// it) and writing it as a PNG. No GL here: tests and tools can make and compare
// images without a context.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rhp/core/expected.h"

namespace game::render {

struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 0;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes, row 0 is the top row

  // Pixel (x, y) with y = 0 the top row; both must be in range (asserted).
  Rgba at(int x, int y) const;
};

// Writes `image` as an 8-bit RGBA PNG at `path`. An empty image, a size that does
// not match the pixel bytes, or a file that cannot be written gives an error
// naming the path.
rhp::Status write_png(const Image& image, const std::string& path);

}  // namespace game::render
