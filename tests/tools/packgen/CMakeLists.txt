# The avatar-pack generator: byte-for-byte against the committed figures, the
# figures through rhp::figure's loader, and the Khronos glTF-Validator.
rhp_test(rhp_packgen_tests
  SOURCES mesh_builder_test.cpp figures_test.cpp
  DEPS rhp_packgen_lib rhp::figure)

# Validator over the committed .glb files. Skipped (77) when node or npm is not
# installed; `npm ci` runs in a copy under the build tree, so the source tree
# never gets a node_modules.
add_test(NAME packgen.gltf_validator
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/gltf_validate.sh ${PROJECT_SOURCE_DIR}/tools/gltf-validate
                 ${CMAKE_CURRENT_BINARY_DIR}/gltf-validate
                 ${PROJECT_SOURCE_DIR}/assets/avatars/human/human.glb
                 ${PROJECT_SOURCE_DIR}/assets/avatars/robot/robot.glb
                 ${PROJECT_SOURCE_DIR}/assets/avatars/fish/fish.glb)
set_tests_properties(packgen.gltf_validator PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
