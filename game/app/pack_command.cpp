// `rhp pack check PATH`: validates an avatar pack folder (or a bare .glb /
// .vrm / .gltf) and prints every problem with its file and place, then what
// was found. Exit 0 when the pack would load, 1 when it would be refused.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "game/app/commands.h"
#include "game/app/site_assets.h"
#include "game/present/avatar_pack.h"

namespace rhp::app {

int run_pack_check(const PackCheckOptions& o) {
  const std::string& path = o.path;
  namespace fs = std::filesystem;
  std::error_code ec;
  game::present::PackReport report;
  if (fs::is_directory(path, ec)) {
    auto models = load_site_models();
    if (!models.ok()) {
      std::fprintf(stderr, "rhp pack check: %s\n", models.error().message.c_str());
      return 1;
    }
    report = game::present::check_pack(path, models.value().pack_context());
  } else {
    report = game::present::check_figure_file(path);
  }
  for (const auto& note : report.notes) std::printf("%s\n", note.c_str());
  for (const auto& problem : report.problems) std::printf("error: %s\n", problem.c_str());
  if (report.pack) {
    std::printf("ok: %s\n", path.c_str());
    return 0;
  }
  std::printf("refused: %s (%zu problem%s)\n", path.c_str(), report.problems.size(),
              report.problems.size() == 1 ? "" : "s");
  return 1;
}

}  // namespace rhp::app
