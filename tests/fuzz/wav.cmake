# rhp::voice's parser of outside data: WAV bytes (libsndfile), then the per-frame voice analysis.
rhp_fuzz(wav SOURCES ${CMAKE_CURRENT_LIST_DIR}/wav_fuzz.cpp DEPS rhp::voice)
