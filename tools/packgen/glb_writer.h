// rhp-packgen — a figure as plain data (materials, meshes, a node tree, an
// optional skin) and its serialisation to GLB bytes with tinygltf's writer.
// The same spec always gives the same bytes: nothing depends on time or on
// hash order (tinygltf's JSON objects are std::map, so keys come out sorted).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <vector>

#include "rhp/core/expected.h"
#include "tools/packgen/mesh_builder.h"

namespace rhp::packgen {

struct MaterialSpec {
  std::string name;
  glm::vec4 base_color{1.0f};
  float metallic = 0.0f;
  float roughness = 0.8f;
};

struct MeshSpec {
  std::string name;
  std::vector<Primitive> primitives;  // empty primitives are left out
};

struct NodeSpec {
  std::string name;
  glm::vec3 translation{0.0f};  // rest offset from the parent; no rotation or scale
  std::vector<int> children;
  int mesh = -1;
  bool skinned = false;  // the mesh is deformed by the figure's skin
};

struct FigureSpec {
  std::vector<MaterialSpec> materials;
  std::vector<MeshSpec> meshes;
  std::vector<NodeSpec> nodes;
  std::vector<int> scene_roots;
  // Joint nodes of the one skin (empty: no skin). Influence joint k is
  // skin_joints[k]; inverse bind matrices come from the node tree.
  std::vector<int> skin_joints;
};

// GLB bytes of `spec`; an error when tinygltf refuses to write it.
Expected<std::vector<std::uint8_t>> write_glb(const FigureSpec& spec);

// Rest position of node `node` in model space (the sum of its ancestors' translations).
glm::vec3 rest_position(const FigureSpec& spec, int node);

}  // namespace rhp::packgen
