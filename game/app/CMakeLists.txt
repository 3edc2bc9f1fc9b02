# The `rhp` command. Its subcommands are a library so tests can drive them
# (render scenes, site assets) without going through a process; main.cpp only
# dispatches.
add_library(game_app STATIC alloc_counter.cpp asset_dir.cpp bench_command.cpp cli.cpp demo_command.cpp pack_command.cpp
  play_command.cpp play_session.cpp play_window.cpp
  render_command.cpp render_scene.cpp sim_bench_command.cpp site_assets.cpp)
add_library(game::app ALIAS game_app)
target_compile_options(game_app PRIVATE ${RHP_WARNINGS})
target_include_directories(game_app PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(game_app PRIVATE RHP_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets"
  RHP_DEFAULT_SCRIPT_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(game_app PUBLIC game::render game::present rhp::figure rhp::behavior rhp::motion rhp::symbol
  rhp::body rhp::core rhp_bench game::sim game::bots game::ui)

add_executable(rhp main.cpp)
target_compile_options(rhp PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp PRIVATE game::app)
