# rhp::acquire parser of outside data: the camera rig file (OpenCV FileStorage YAML).
rhp_fuzz(camera_rig SOURCES ${CMAKE_CURRENT_LIST_DIR}/camera_rig_fuzz.cpp DEPS rhp::acquire)
