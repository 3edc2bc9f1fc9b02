# One libFuzzer target per parser of outside data; corpus seeds live in corpus/<name>/.
file(GLOB fuzz_lists ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(list ${fuzz_lists})
  include(${list})
endforeach()
