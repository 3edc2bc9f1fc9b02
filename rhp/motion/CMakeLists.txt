rhp_module(motion
  SOURCES motion_model.cpp
  DEPS rhp::behavior rhp::body rhp::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
