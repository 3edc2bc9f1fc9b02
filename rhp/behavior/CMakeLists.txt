rhp_module(behavior DETERMINISTIC
  SOURCES behavior_model.cpp action_event.cpp action_planner.cpp
  DEPS rhp::symbol rhp::body rhp::core
  PRIVATE_DEPS rhp::json)
