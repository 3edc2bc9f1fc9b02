# rhp::acquire's per-frame maths fed with arbitrary numbers (as a broken camera
# or a bad calibration would): triangulation, two-bone IK and the 1€ filter must
# stay finite and within their documented bounds.
rhp_fuzz(acquire_geometry SOURCES ${CMAKE_CURRENT_LIST_DIR}/acquire_geometry_fuzz.cpp DEPS rhp::acquire)
