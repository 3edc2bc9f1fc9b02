# One test binary for rhp::voice; every *_test.cpp here is part of it.
file(GLOB voice_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(voice_test_sources)
  rhp_test(rhp_voice_tests SOURCES ${voice_test_sources} DEPS rhp::voice)
endif()
