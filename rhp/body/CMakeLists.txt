rhp_module(body
  SOURCES body_frame.cpp humanoid.cpp pose.cpp
  DEPS rhp::core glm::glm)
