# game::render — the OpenGL 3.3 renderer. GLFW (window/context), epoxy (GL entry
# points), FreeType (glyph atlas) and stb_image_write (PNG) stay private: no GL,
# GLFW or FreeType type is in a public header.
pkg_check_modules(RHP_GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(RHP_EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(RHP_FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_path(RHP_STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED DOC "libstb-dev (tools/setup installs it)")
rhp_module(render NAMESPACE game
  SOURCES camera.cpp context.cpp glyph_atlas.cpp gl_program.cpp gpu_figure.cpp image.cpp renderer.cpp
          scene_layout.cpp scenery.cpp shaders.cpp
  DEPS rhp::figure rhp::core glm::glm
  PRIVATE_DEPS PkgConfig::RHP_GLFW PkgConfig::RHP_EPOXY PkgConfig::RHP_FREETYPE)
target_include_directories(game_render SYSTEM PRIVATE ${RHP_STB_INCLUDE_DIR})
