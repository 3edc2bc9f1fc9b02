# rhp-packgen: the procedural generator of the bundled avatar figures
# (assets/avatars/{human,robot,fish}/*.glb). The library is shared with the
# test that checks the committed files never drift from the generator.
# tinygltf's implementation is compiled once, in rhp::figure; this links it.
add_library(rhp_packgen_lib STATIC mesh_builder.cpp glb_writer.cpp human.cpp robot.cpp fish.cpp figures.cpp)
target_include_directories(rhp_packgen_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(rhp_packgen_lib SYSTEM PRIVATE ${RHP_TINYGLTF_INCLUDE_DIR})
# No FMA contraction, so the bytes do not depend on the compiler's choices.
target_compile_options(rhp_packgen_lib PRIVATE ${RHP_WARNINGS} -ffp-contract=off)
target_link_libraries(rhp_packgen_lib PUBLIC rhp::body rhp::core PRIVATE rhp::figure nlohmann_json::nlohmann_json)

add_executable(rhp_packgen main.cpp)
set_target_properties(rhp_packgen PROPERTIES OUTPUT_NAME rhp-packgen)
target_compile_options(rhp_packgen PRIVATE ${RHP_WARNINGS})
target_link_libraries(rhp_packgen PRIVATE rhp_packgen_lib)
