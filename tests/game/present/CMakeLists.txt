rhp_test(game_present_tests
  SOURCES avatar_pack_test.cpp avatar_presenter_test.cpp
  DEPS game::present nlohmann_json::nlohmann_json)
