# rhp::voice — the verbal channel: Opus voice frames tagged with the sim tick,
# the adaptive jitter buffer, voice activity, loudness for the mouth, WAV files
# and keyword spotting of spoken words. Opus, libsndfile and PocketSphinx come
# from Debian's packages. Every .cpp here is part of the module.
pkg_check_modules(OPUS REQUIRED IMPORTED_TARGET opus)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
# Not an IMPORTED_TARGET: Debian's sphinxbase.pc names /usr/include/sphinxbase,
# which the package does not ship (its headers are under the multiarch
# include dir), and CMake refuses an imported target with a missing path.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx sphinxbase)
set(pocketsphinx_includes "")
foreach(dir ${POCKETSPHINX_INCLUDE_DIRS})
  if(EXISTS ${dir})
    list(APPEND pocketsphinx_includes ${dir})
  endif()
endforeach()
file(GLOB voice_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
rhp_module(voice
  SOURCES ${voice_sources}
  DEPS rhp::core
  PRIVATE_DEPS PkgConfig::OPUS PkgConfig::SNDFILE ${POCKETSPHINX_LIBRARIES})
target_include_directories(rhp_voice SYSTEM PRIVATE ${pocketsphinx_includes})
# Where Debian's pocketsphinx-en-us puts the US English model.
target_compile_definitions(rhp_voice PRIVATE RHP_POCKETSPHINX_MODEL="/usr/share/pocketsphinx/model/en-us")
