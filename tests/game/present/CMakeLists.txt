rhp_test(game_present_tests
  SOURCES avatar_pack_test.cpp
  DEPS game::present nlohmann_json::nlohmann_json)
