rhp_fuzz(sim_state SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_state_fuzz.cpp DEPS game::sim rhp::behavior)
target_compile_definitions(fuzz_sim_state PRIVATE RHP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
rhp_fuzz(scenario_source SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_source_fuzz.cpp DEPS game::sim rhp::behavior
  SEEDS ${PROJECT_SOURCE_DIR}/scripts/pointing_game.lua ${PROJECT_SOURCE_DIR}/scripts/free_play.lua)
target_compile_definitions(fuzz_scenario_source PRIVATE RHP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
