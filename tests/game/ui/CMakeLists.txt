# The mapper needs no display; the HUD and GlfwInput run under xvfb-run with the
# same launcher as tests/game/render (flock, -noreset, lsan.supp; sanitizer
# builds pin the GL driver in game::render's Context, so leak reports name it).
rhp_test(game_ui_tests SOURCES input_test.cpp hid_input_test.cpp DEPS game::ui)

find_program(RHP_XVFB_RUN xvfb-run REQUIRED DOC "xvfb + xauth (tools/setup installs them)")
find_program(RHP_FLOCK flock REQUIRED)
pkg_check_modules(RHP_UI_TEST_EPOXY REQUIRED IMPORTED_TARGET epoxy)
set(render_tests ${PROJECT_SOURCE_DIR}/tests/game/render)
set(lsan "LSAN_OPTIONS=suppressions=${render_tests}/lsan.supp:print_suppressions=0")

set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env ${lsan} ${RHP_FLOCK} /tmp/rhp-render-xvfb.lock
    ${RHP_XVFB_RUN} -a -s "-screen 0 1280x720x24 -noreset")
rhp_test(game_ui_hud_tests SOURCES hud_test.cpp
  DEPS game::ui game::render PkgConfig::RHP_UI_TEST_EPOXY)

# No X server on purpose: DISPLAY points at one that does not exist.
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env DISPLAY=:999 --unset=WAYLAND_DISPLAY ${lsan})
rhp_test(game_ui_no_display_tests SOURCES no_display_test.cpp DEPS game::ui game::render)
unset(CMAKE_CROSSCOMPILING_EMULATOR)
