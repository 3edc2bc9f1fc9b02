# RHP — Real-time Human Proxy. One library target per folder; see ARCHITECTURE.md
# for who may depend on whom.
cmake_minimum_required(VERSION 3.25)
project(rhp VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RHP_WERROR "Treat warnings as errors (CI)" OFF)
option(RHP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(RHP_LIBFUZZER "Link fuzz targets against libFuzzer (needs clang)" OFF)
option(RHP_BUILD_TESTS "Build the tests" ON)

include(cmake/rhp.cmake)

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(benchmark REQUIRED)
if(RHP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

add_subdirectory(rhp)
add_subdirectory(net)
add_subdirectory(tools)
add_subdirectory(game)
if(RHP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
