# rhp::acquire's parser of outside data: VMC (OSC over UDP) datagrams.
rhp_fuzz(osc SOURCES ${CMAKE_CURRENT_LIST_DIR}/osc_fuzz.cpp DEPS rhp::acquire)
