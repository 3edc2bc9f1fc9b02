// Fuzz target: arbitrary bytes as a .glb, from memory, with no pack folder (so
// no file access). Any input must give a figure or a message naming the file,
// never a crash; a figure that loads must keep its promised invariants.
#include <cstddef>
#include <cstdint>
#include <span>

#include "rhp/figure/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto figure =
      rhp::figure::load_figure_from_memory(std::span<const std::uint8_t>(data, size), "fuzz.glb", "");
  if (!figure) {
    if (figure.error().message.rfind("fuzz.glb: ", 0) != 0) __builtin_trap();  // every message names the file
    return 0;
  }
  const auto joints = figure->joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].parent >= static_cast<std::int32_t>(j)) __builtin_trap();  // parent-first order
  }
  for (const auto& mesh : figure->skinned_meshes()) {
    for (std::uint32_t i : mesh.indices) {
      if (i >= mesh.positions.size()) __builtin_trap();
    }
    for (const auto& influences : mesh.joints) {
      for (std::uint16_t j : influences) {
        if (j >= joints.size()) __builtin_trap();
      }
    }
  }
  for (const auto& mesh : figure->rigid_meshes()) {
    for (std::uint32_t i : mesh.indices) {
      if (i >= mesh.positions.size()) __builtin_trap();
    }
  }
  return 0;
}
