# Shared build settings for every RHP target.

set(RHP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
    -Wno-sign-conversion)
if(RHP_WERROR)
  list(APPEND RHP_WARNINGS -Werror)
endif()

# With libFuzzer every target gets coverage hooks (fuzzer-no-link), not only the
# fuzz harness: otherwise the fuzzer is blind to the parsers it is meant to explore.
if(RHP_LIBFUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(RHP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# rhp_module(<name> DETERMINISTIC? SOURCES ... DEPS ...)
# Creates library rhp_<name> with alias <namespace>::<name>. Deterministic targets
# are compiled with -ffp-contract=off so no FMA contraction changes results
# between compilers or machines.
function(rhp_module name)
  cmake_parse_arguments(ARG "DETERMINISTIC" "NAMESPACE" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_NAMESPACE)
    set(ARG_NAMESPACE rhp)
  endif()
  set(target ${ARG_NAMESPACE}_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(${ARG_NAMESPACE}::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(${target} PRIVATE ${RHP_WARNINGS})
  if(ARG_DETERMINISTIC)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

# rhp_test(<name> SOURCES ... DEPS ...): one GoogleTest binary per module.
function(rhp_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${RHP_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE RHP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  include(GoogleTest)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
                       PROPERTIES ENVIRONMENT "RHP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

# rhp_fuzz(<name> SOURCES ... DEPS ... [SEEDS file-or-dir ...]): a libFuzzer
# target. Without libFuzzer it links a small driver that replays every file of
# tests/fuzz/corpus/<name>/ (and SEEDS: real files of the project, such as the
# shipped scripts, used as seeds where they are rather than copied into the
# corpus) so the seeds run in every CTest build and the target never rots.
function(rhp_fuzz name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;SEEDS" ${ARGN})
  set(target fuzz_${name})
  add_executable(${target} ${ARG_SOURCES})
  target_compile_options(${target} PRIVATE ${RHP_WARNINGS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  set(corpus ${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/${name})
  if(RHP_LIBFUZZER)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    # A short coverage-guided run from the seeds; the corpus copy keeps the repo clean.
    list(JOIN ARG_SEEDS " " seeds)
    add_test(NAME fuzz.${name}
             COMMAND sh -c "rm -rf work && mkdir -p work && cp ${corpus}/* work/ 2>/dev/null; for s in ${seeds}; do if [ -d \"$s\" ]; then cp \"$s\"/* work/; else cp \"$s\" work/; fi; done; $<TARGET_FILE:${target}> -max_total_time=20 -max_len=65536 work"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${target}.d)
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${target}.d)
  else()
    target_sources(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/fuzz/replay_main.cpp)
    add_test(NAME fuzz.${name}.replay COMMAND ${target} ${corpus} ${ARG_SEEDS})
  endif()
endfunction()
