// rhp::figure — reading an avatar's .glb / .vrm / .gltf into a Figure. Avatar
// files come from users and the network, so they are untrusted: every size,
// offset, index and URI is checked before it is used, and a bad file gives a
// message "<file>: <reason>", never a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"
#include "rhp/figure/figure_builder.h"

namespace rhp::figure {

// A VRM with 4K textures is ~30 MB; anything past this is refused before reading.
inline constexpr std::size_t kMaxFigureFileBytes = 64u << 20;

// Reads `path` (at most kMaxFigureFileBytes) and loads it; external buffers and
// images of a .gltf may only come from the file's own folder.
Expected<Figure> load_figure(const std::string& path);

// Loads a figure from bytes the caller owns (not kept). `name` is used in
// messages and chooses the format: a name ending in ".gltf" is glTF JSON,
// anything else (.glb, .vrm) must be a GLB container. External URIs resolve only
// inside `base_dir`; with an empty `base_dir` every external URI is refused.
// `data:` URIs are always allowed. Images are not decoded here.
Expected<Figure> load_figure_from_memory(std::span<const std::uint8_t> bytes, std::string_view name,
                                         const std::string& base_dir);

// The glTF → RawFigure step alone (for tests and `rhp pack check`).
Expected<RawFigure> read_raw_figure(std::span<const std::uint8_t> bytes, std::string_view name,
                                    const std::string& base_dir);

}  // namespace rhp::figure
