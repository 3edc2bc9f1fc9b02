#include "tools/packgen/figures.h"

#include <filesystem>
#include <fstream>
#include <system_error>

namespace rhp::packgen {

std::string_view avatar_name(Avatar a) {
  switch (a) {
    case Avatar::human:
      return "human";
    case Avatar::robot:
      return "robot";
    case Avatar::fish:
      return "fish";
  }
  return "?";
}

FigureSpec make_figure(Avatar a) {
  switch (a) {
    case Avatar::human:
      return make_human();
    case Avatar::robot:
      return make_robot();
    case Avatar::fish:
      return make_fish();
  }
  return {};
}

Expected<std::vector<std::uint8_t>> figure_glb(Avatar a) { return write_glb(make_figure(a)); }

Status write_figures(const std::string& out_dir) {
  for (Avatar a : kAvatars) {
    const std::string name(avatar_name(a));
    const std::filesystem::path dir = std::filesystem::path(out_dir) / name;
    const std::filesystem::path file = dir / (name + ".glb");
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return fail(dir.string() + ": cannot make the folder: " + ec.message());
    Expected<std::vector<std::uint8_t>> bytes = figure_glb(a);
    if (!bytes) return fail(file.string() + ": " + bytes.error().message);
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes->data()), static_cast<std::streamsize>(bytes->size()));
    out.close();
    if (!out) return fail(file.string() + ": cannot write the file");
  }
  return {};
}

}  // namespace rhp::packgen
