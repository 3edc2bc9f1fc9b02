# rhp::symbol parsers of outside data: the per-tick symbol message and the transfer rules file.
rhp_fuzz(symbol_codec SOURCES ${CMAKE_CURRENT_LIST_DIR}/symbol_codec_fuzz.cpp DEPS rhp::symbol)
rhp_fuzz(transfer_rules SOURCES ${CMAKE_CURRENT_LIST_DIR}/transfer_rules_fuzz.cpp DEPS rhp::symbol)
