# Benchmarks behind `rhp bench`.
add_library(rhp_bench STATIC bench/bench_support.cpp bench/runtime_bench.cpp bench/figure_bench.cpp)
target_include_directories(rhp_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(rhp_bench PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp_bench PUBLIC game::present rhp::behavior rhp::motion rhp::body benchmark::benchmark)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/packgen/CMakeLists.txt)
  add_subdirectory(packgen)
endif()
add_subdirectory(netcond)
