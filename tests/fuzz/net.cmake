# rhp::net parsers of outside data: lockstep messages from peers and replay files from disk.
rhp_fuzz(net_message SOURCES ${CMAKE_CURRENT_LIST_DIR}/net_message_fuzz.cpp DEPS rhp::net)
rhp_fuzz(replay_file SOURCES ${CMAKE_CURRENT_LIST_DIR}/replay_file_fuzz.cpp DEPS rhp::net)
