rhp_test(rhp_json_tests
  SOURCES json_reader_test.cpp
  DEPS rhp::json)
