# The deterministic world: participants, one action planner each, the Lua
# scenario, advanced in fixed ticks from commands. Lua 5.4 from Debian.
pkg_check_modules(RHP_LUA REQUIRED IMPORTED_TARGET lua5.4)
rhp_module(sim NAMESPACE game DETERMINISTIC
  SOURCES scenario.cpp sim.cpp
  DEPS rhp::behavior rhp::symbol rhp::core
  PRIVATE_DEPS PkgConfig::RHP_LUA)
