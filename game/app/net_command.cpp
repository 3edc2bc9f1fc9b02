// `rhp server`, `rhp host`, `rhp join` and `rhp replay`: games across sites.
#include <cstdio>

#include "game/app/commands.h"
#include "game/app/lockstep_game.h"

namespace rhp::app {}  // namespace rhp::app
