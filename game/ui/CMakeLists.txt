# game::ui — local input (keyboard, gamepads → symbols).
# GLFW stays private: no GLFW type is in a public header.
pkg_check_modules(RHP_UI_GLFW REQUIRED IMPORTED_TARGET glfw3)
rhp_module(ui NAMESPACE game
  SOURCES input.cpp glfw_input.cpp
  DEPS rhp::symbol rhp::core
  PRIVATE_DEPS PkgConfig::RHP_UI_GLFW)
