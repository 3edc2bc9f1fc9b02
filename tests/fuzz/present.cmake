rhp_fuzz(avatar_manifest SOURCES ${CMAKE_CURRENT_LIST_DIR}/avatar_manifest_fuzz.cpp DEPS game::present)
