# Render tests need an X server: the binaries run under xvfb-run (Mesa llvmpipe
# draws), serialised by flock because xvfb-run -a picks display numbers racily
# when CTest starts two at once. The emulator also carries LSAN_OPTIONS, since
# rhp_test() fixes each test's ENVIRONMENT property: suppressions for Mesa/X/GLFW
# allocations that live until exit (lsan.supp), leak detection stays on.
find_program(RHP_XVFB_RUN xvfb-run REQUIRED DOC "xvfb + xauth (tools/setup installs them)")
find_program(RHP_FLOCK flock REQUIRED)
set(lsan "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env ${lsan} ${RHP_FLOCK} /tmp/rhp-render-xvfb.lock
    ${RHP_XVFB_RUN} -a -s "-screen 0 1280x720x24 -noreset")
rhp_test(game_render_tests
  SOURCES context_test.cpp gpu_figure_test.cpp image_test.cpp renderer_test.cpp scene_layout_test.cpp
  DEPS game::render rhp::figure nlohmann_json::nlohmann_json)
target_include_directories(game_render_tests SYSTEM PRIVATE ${RHP_STB_INCLUDE_DIR})

# No X server on purpose: DISPLAY points at one that does not exist.
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env DISPLAY=:999 --unset=WAYLAND_DISPLAY ${lsan})
rhp_test(game_render_no_display_tests SOURCES no_display_test.cpp DEPS game::render)
unset(CMAKE_CROSSCOMPILING_EMULATOR)
