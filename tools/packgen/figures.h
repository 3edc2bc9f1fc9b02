// rhp-packgen — the three bundled avatar figures, made procedurally (no
// third-party art): a skinned human with VRM 1.0 bone names, a rigid robot
// with Mixamo names, and a skinned anemone fish. glTF frame: metres, +Y up,
// facing +Z, the figure's left at +X.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"
#include "tools/packgen/glb_writer.h"

namespace rhp::packgen {

enum class Avatar : std::uint8_t { human, robot, fish };
inline constexpr std::array<Avatar, 3> kAvatars = {Avatar::human, Avatar::robot, Avatar::fish};

// "human", "robot", "fish": the pack folder and the file stem.
std::string_view avatar_name(Avatar a);

FigureSpec make_human();
FigureSpec make_robot();
FigureSpec make_fish();
FigureSpec make_figure(Avatar a);

// The GLB bytes of one figure.
Expected<std::vector<std::uint8_t>> figure_glb(Avatar a);

// Writes <out_dir>/<name>/<name>.glb for every avatar, making the folders; an
// error names the file that could not be written.
Status write_figures(const std::string& out_dir);

}  // namespace rhp::packgen
