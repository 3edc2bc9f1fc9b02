# rhp::json's syntax and depth pre-check is the first parser every JSON file
# from outside meets (models, rules, avatar packs).
rhp_fuzz(json_reader SOURCES ${CMAKE_CURRENT_LIST_DIR}/json_reader_fuzz.cpp DEPS rhp::json)
