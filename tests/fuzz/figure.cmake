rhp_fuzz(figure_glb SOURCES ${CMAKE_CURRENT_LIST_DIR}/figure_glb_fuzz.cpp DEPS rhp::figure)
