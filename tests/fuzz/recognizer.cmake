# rhp::symbol's recogniser reads BodyFrames from outside (camera, VMC, BVH): any
# stream of frames, however broken, must give valid, balanced symbols.
rhp_fuzz(recognizer SOURCES ${CMAKE_CURRENT_LIST_DIR}/recognizer_fuzz.cpp DEPS rhp::symbol)
