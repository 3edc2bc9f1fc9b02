rhp_fuzz(motion_model SOURCES ${CMAKE_CURRENT_LIST_DIR}/motion_model_fuzz.cpp DEPS rhp::motion)
