// rhp::acquire — a borrowed view of an image's pixels, so callers hand frames
// to the camera code without including OpenCV. 8-bit, row-major, interleaved.
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
namespace rhp::acquire {
struct ImageView {
  int width = 0, height = 0;
  int channels = 0;                        // 1 gray, 3 BGR (OpenCV's order)
  std::size_t stride = 0;                  // bytes per row
  std::span<const std::uint8_t> pixels{};  // height * stride bytes
};
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};
}  // namespace rhp::acquire
