add_executable(rhp main.cpp alloc_counter.cpp asset_dir.cpp bench_command.cpp demo_command.cpp pack_command.cpp
  site_assets.cpp)
target_compile_options(rhp PRIVATE ${RHP_WARNINGS})
target_include_directories(rhp PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rhp PRIVATE RHP_DEFAULT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(rhp PRIVATE game::present rhp::figure rhp::behavior rhp::motion rhp::symbol rhp::body rhp::core rhp_bench)
