# tinygltf is compiled here from Debian's header (tiny_gltf_impl.cpp, images not
# decoded so no stb) with Debian's nlohmann-json; it stays private: no tinygltf
# type is in a public header.
find_path(RHP_TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED DOC "libtinygltf-dev (tools/setup installs it)")
rhp_module(figure
  SOURCES figure_builder.cpp gltf_loader.cpp humanoid_map.cpp palette.cpp retarget.cpp tiny_gltf_impl.cpp
  DEPS rhp::body rhp::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_include_directories(rhp_figure SYSTEM PRIVATE ${RHP_TINYGLTF_INCLUDE_DIR})
