rhp_test(rhp_figure_tests
  SOURCES figure_builder_test.cpp gltf_loader_test.cpp humanoid_map_test.cpp retarget_test.cpp
  DEPS rhp::figure nlohmann_json::nlohmann_json)
