# Benchmarks behind `rhp bench`.
add_library(rhp_bench_runtime STATIC bench/runtime_bench.cpp)
target_include_directories(rhp_bench_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rhp_bench_runtime PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp_bench_runtime PUBLIC rhp::behavior rhp::motion rhp::body benchmark::benchmark)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/packgen/CMakeLists.txt)
  add_subdirectory(packgen)
endif()
