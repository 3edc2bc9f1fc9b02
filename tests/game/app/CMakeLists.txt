# Scenes as `rhp render` builds them, drawn by Mesa under Xvfb (same launcher and
# lock as tests/game/render: one Xvfb at a time, Mesa's exit-time allocations
# suppressed for LeakSanitizer, leak detection on).
find_program(RHP_XVFB_RUN xvfb-run REQUIRED DOC "xvfb + xauth (tools/setup installs them)")
find_program(RHP_FLOCK flock REQUIRED)
set(lsan "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/game/render/lsan.supp:print_suppressions=0")
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_COMMAND} -E env ${lsan} RHP_ASSETS=${PROJECT_SOURCE_DIR}/assets
    ${RHP_FLOCK} /tmp/rhp-render-xvfb.lock ${RHP_XVFB_RUN} -a -s "-screen 0 1280x720x24 -noreset")
rhp_test(game_app_tests SOURCES render_scene_test.cpp capture_loop_test.cpp vmc_listener_test.cpp body_input_test.cpp
         site_voice_test.cpp lockstep_game_test.cpp presented_tick_test.cpp
         DEPS game::app)
unset(CMAKE_CROSSCOMPILING_EMULATOR)
