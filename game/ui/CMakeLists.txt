# game::ui — local input (keyboard, gamepads → symbols) and the ImGui HUD.
# GLFW and ImGui stay private: no GLFW or ImGui type is in a public header.
# Debian's libimgui-dev ships a static libimgui.a with the GLFW and OpenGL 3
# backends compiled in, and an imgui.pc; the HUD uses only the OpenGL 3 one
# (it sets the display size itself, so it installs no GLFW callbacks).
pkg_check_modules(RHP_UI_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(RHP_IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(RHP_IMGUI_BACKENDS_DIR imgui_impl_opengl3.h PATHS ${RHP_IMGUI_INCLUDE_DIRS}
          PATH_SUFFIXES backends REQUIRED DOC "libimgui-dev (tools/setup installs it)")
rhp_module(ui NAMESPACE game
  SOURCES input.cpp glfw_input.cpp hud.cpp hid_input.cpp
  DEPS rhp::symbol rhp::acquire rhp::core
  PRIVATE_DEPS PkgConfig::RHP_UI_GLFW PkgConfig::RHP_IMGUI ${CMAKE_DL_LIBS})
target_include_directories(game_ui SYSTEM PRIVATE ${RHP_IMGUI_BACKENDS_DIR} ${RHP_IMGUI_INCLUDE_DIRS})
