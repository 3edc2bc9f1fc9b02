rhp_test(rhp_body_tests
  SOURCES humanoid_test.cpp pose_test.cpp
  DEPS rhp::body)
