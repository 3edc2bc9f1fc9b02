// `rhp play` with a window: filled in when the HUD and local input land.
#include <cstdio>

#include "game/app/commands.h"
#include "game/app/site_assets.h"

namespace rhp::app {

int run_play_window(const PlayOptions&, const SiteModels&) {
  std::fprintf(stderr, "rhp play: the windowed game is not built yet; use --headless\n");
  return 1;
}

}  // namespace rhp::app
