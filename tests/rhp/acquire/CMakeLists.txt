# One test binary for rhp::acquire; every *_test.cpp here is part of it.
file(GLOB acquire_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(acquire_test_sources)
  rhp_test(rhp_acquire_tests SOURCES ${acquire_test_sources} DEPS rhp::acquire)
endif()
