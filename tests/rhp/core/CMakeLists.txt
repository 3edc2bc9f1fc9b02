rhp_test(rhp_core_tests
  SOURCES binary_test.cpp expected_test.cpp fixed_test.cpp fixed_vector_test.cpp random_test.cpp ring_buffer_test.cpp
  DEPS rhp::core)
