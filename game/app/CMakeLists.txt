add_executable(rhp main.cpp)
target_compile_options(rhp PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp PRIVATE rhp::core)
