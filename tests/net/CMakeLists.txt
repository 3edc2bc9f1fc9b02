# Tests of rhp::net, one file per header (helpers add theirs to NET_TEST_SOURCES).
set(NET_TEST_SOURCES)
file(GLOB NET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NET_TEST_SOURCES)
  rhp_test(net_tests SOURCES ${NET_TEST_SOURCES} DEPS rhp::net)
endif()
