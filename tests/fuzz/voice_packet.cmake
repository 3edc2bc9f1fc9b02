# rhp::voice parser of outside data: the voice packet, its Opus payload and the jitter buffer behind it.
rhp_fuzz(voice_packet SOURCES ${CMAKE_CURRENT_LIST_DIR}/voice_packet_fuzz.cpp DEPS rhp::voice)
