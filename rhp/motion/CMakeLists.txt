rhp_module(motion
  SOURCES aim.cpp avatar_motion.cpp bezier.cpp motion_buffer.cpp motion_model.cpp quaternion_interp.cpp
  DEPS rhp::behavior rhp::body rhp::core
  PRIVATE_DEPS rhp::json)
