rhp_test(rhp_symbol_tests
  SOURCES symbol_test.cpp codec_test.cpp transfer_rules_test.cpp recognizer_test.cpp raw_motion_test.cpp
  DEPS rhp::symbol)
