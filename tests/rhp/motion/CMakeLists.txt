rhp_test(rhp_motion_tests
  SOURCES aim_test.cpp avatar_motion_test.cpp bezier_test.cpp motion_buffer_test.cpp motion_model_test.cpp
          quaternion_interp_test.cpp
  DEPS rhp::motion)
