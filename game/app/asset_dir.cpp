#include <cstdlib>
#include <string>

#include "game/app/commands.h"

namespace rhp::app {

std::string asset_dir() {
  if (const char* env = std::getenv("RHP_ASSETS"); env != nullptr && *env != '\0') return env;
  return RHP_DEFAULT_ASSET_DIR;
}

}  // namespace rhp::app
