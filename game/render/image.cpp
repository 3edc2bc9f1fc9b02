// The one translation unit that compiles stb_image_write (Debian's libstb-dev
// ships it header-only).
#include "game/render/image.h"

#include <limits>

#include "rhp/core/assert.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#endif
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace game::render {

Rgba Image::at(int x, int y) const {
  RHP_ASSERT(x >= 0 && y >= 0 && x < width && y < height, "Image::at outside the image");
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + x) * 4;
  return Rgba{rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
}

rhp::Status write_png(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0)
    return rhp::fail("render: cannot write " + path + ": empty image");
  if (image.width > std::numeric_limits<int>::max() / 4 / image.height ||
      image.rgba.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 4) {
    return rhp::fail("render: cannot write " + path + ": pixel bytes do not match " +
                     std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  if (stbi_write_png(path.c_str(), image.width, image.height, 4, image.rgba.data(), image.width * 4) == 0) {
    return rhp::fail("render: cannot write " + path +
                     ": the file could not be written (check the folder exists)");
  }
  return {};
}

}  // namespace game::render
