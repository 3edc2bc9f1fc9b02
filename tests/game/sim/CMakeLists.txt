rhp_test(game_sim_tests
  SOURCES scenario_test.cpp pointing_game_test.cpp lesson_test.cpp
  DEPS game::sim game::bots rhp::behavior)
