# rhp::symbol's raw body-part message (rhp/symbol/raw_motion.h): outside bytes from every peer.
rhp_fuzz(raw_motion SOURCES ${CMAKE_CURRENT_LIST_DIR}/raw_motion_fuzz.cpp DEPS rhp::symbol)
