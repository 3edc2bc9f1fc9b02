# The `rhp` command. Its subcommands are a library so tests can drive them
# (render scenes, site assets) without going through a process; main.cpp only
# dispatches.
add_library(game_app STATIC alloc_counter.cpp asset_dir.cpp bench_command.cpp calibrate_command.cpp cli.cpp demo_command.cpp pack_command.cpp
  lockstep_game.cpp net_bench_command.cpp net_command.cpp play_command.cpp play_session.cpp play_window.cpp
  render_command.cpp render_scene.cpp sim_bench_command.cpp site_assets.cpp
  body_input.cpp capture_bench_command.cpp capture_loop.cpp symbolize_command.cpp vmc_listener.cpp
  audio_device.cpp presented_tick.cpp site_voice.cpp)
add_library(game::app ALIAS game_app)
# The engine build the lockstep's version gate compares: version and commit.
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short=12 HEAD OUTPUT_VARIABLE rhp_git_rev
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rhp_git_rev)
  set(rhp_git_rev "unknown")
endif()
target_compile_options(game_app PRIVATE ${RHP_WARNINGS})
target_include_directories(game_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(game_app PRIVATE RHP_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  RHP_DEFAULT_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts" RHP_BUILD_ID="rhp-${PROJECT_VERSION}-${rhp_git_rev}")
target_link_libraries(game_app PUBLIC game::render game::present rhp::figure rhp::behavior rhp::motion rhp::symbol
  rhp::body rhp::core rhp_bench game::sim game::bots game::ui rhp::net rhp::acquire rhp::voice)
# The microphone and speakers: PortAudio over ALSA (audio_device.cpp quiets ALSA's own messages).
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
target_link_libraries(game_app PRIVATE PkgConfig::PORTAUDIO PkgConfig::ALSA)

add_executable(rhp main.cpp)
target_compile_options(rhp PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp PRIVATE game::app)
