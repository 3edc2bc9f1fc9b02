# rhp::net room security: handshake messages and sealed messages arrive from anyone on the network.
rhp_fuzz(net_handshake SOURCES ${CMAKE_CURRENT_LIST_DIR}/net_handshake_fuzz.cpp DEPS rhp::net)
