# rhp::acquire parser of outside data: BVH motion files.
rhp_fuzz(bvh SOURCES ${CMAKE_CURRENT_LIST_DIR}/bvh_fuzz.cpp DEPS rhp::acquire)
