rhp_test(rhp_behavior_tests
  SOURCES behavior_model_test.cpp action_event_test.cpp action_planner_test.cpp
  DEPS rhp::behavior)
