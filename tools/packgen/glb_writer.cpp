#include "tools/packgen/glb_writer.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <glm/common.hpp>
#include <iterator>
#include <sstream>

#include "rhp/figure/tiny_gltf_config.h"

namespace rhp::packgen {
namespace {

// Appends bufferViews and accessors to one binary buffer, each view 4-byte aligned.
class BufferPacker {
 public:
  explicit BufferPacker(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  template <typename T>
  int add(const std::vector<T>& items, int component_type, int type, std::size_t components, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    while (data.size() % 4 != 0) data.push_back(0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = items.size() * sizeof(T);
    view.target = target;
    const std::size_t at = data.size();
    data.resize(at + view.byteLength);
    if (!items.empty()) std::memcpy(data.data() + at, items.data(), view.byteLength);
    model_.bufferViews.push_back(view);
    tinygltf::Accessor accessor;
    accessor.bufferView = static_cast<int>(model_.bufferViews.size() - 1);
    accessor.componentType = component_type;
    accessor.type = type;
    accessor.count = items.size() * sizeof(T) / (components * component_size(component_type));
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  void set_bounds(int accessor, const std::vector<glm::vec3>& points) {
    glm::vec3 lo = points.front(), hi = points.front();
    for (const glm::vec3& p : points) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    tinygltf::Accessor& a = model_.accessors[static_cast<std::size_t>(accessor)];
    a.minValues = {lo.x, lo.y, lo.z};
    a.maxValues = {hi.x, hi.y, hi.z};
  }

 private:
  static std::size_t component_size(int component_type) {
    switch (component_type) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
      default:
        return 4;
    }
  }
  tinygltf::Model& model_;
};

// The float as the double its shortest decimal form reads back as, so the JSON
// says 0.42, not 0.41999998688697815; reading it as a float gives `f` again.
double tidy(float f) {
  char text[32];
  const std::to_chars_result r = std::to_chars(std::begin(text), std::end(text), f);
  return std::strtod(std::string(text, r.ptr).c_str(), nullptr);
}

tinygltf::Material make_material(const MaterialSpec& m) {
  tinygltf::Material out;
  out.name = m.name;
  out.pbrMetallicRoughness.baseColorFactor = {tidy(m.base_color.r), tidy(m.base_color.g),
                                              tidy(m.base_color.b), tidy(m.base_color.a)};
  out.pbrMetallicRoughness.metallicFactor = tidy(m.metallic);
  out.pbrMetallicRoughness.roughnessFactor = tidy(m.roughness);
  return out;
}

tinygltf::Primitive make_primitive(BufferPacker& packer, const Primitive& p, bool skinned) {
  tinygltf::Primitive out;
  out.mode = TINYGLTF_MODE_TRIANGLES;
  out.material = p.material;
  const int position = packer.add(p.positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3,
                                  TINYGLTF_TARGET_ARRAY_BUFFER);
  packer.set_bounds(position, p.positions);
  out.attributes["POSITION"] = position;
  out.attributes["NORMAL"] = packer.add(p.normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 3,
                                        TINYGLTF_TARGET_ARRAY_BUFFER);
  if (skinned) {
    std::vector<std::array<std::uint8_t, 4>> joints;
    std::vector<glm::vec4> weights;
    for (const Influence& i : p.influences) {
      joints.push_back(i.joint);
      weights.push_back(i.weight);
    }
    out.attributes["JOINTS_0"] = packer.add(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4,
                                            4, TINYGLTF_TARGET_ARRAY_BUFFER);
    out.attributes["WEIGHTS_0"] = packer.add(weights, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4,
                                             TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  if (p.positions.size() <= 0xFFFFu) {
    std::vector<std::uint16_t> small(p.indices.begin(), p.indices.end());
    out.indices = packer.add(small, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, 1,
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  } else {
    out.indices = packer.add(p.indices, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, 1,
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  }
  return out;
}

std::vector<int> parents_of(const FigureSpec& spec) {
  std::vector<int> parent(spec.nodes.size(), -1);
  for (std::size_t n = 0; n < spec.nodes.size(); ++n) {
    for (int c : spec.nodes[n].children) parent[static_cast<std::size_t>(c)] = static_cast<int>(n);
  }
  return parent;
}

}  // namespace

glm::vec3 rest_position(const FigureSpec& spec, int node) {
  const std::vector<int> parent = parents_of(spec);
  glm::vec3 p(0.0f);
  for (int n = node; n >= 0; n = parent[static_cast<std::size_t>(n)])
    p += spec.nodes[static_cast<std::size_t>(n)].translation;
  return p;
}

Expected<std::vector<std::uint8_t>> write_glb(const FigureSpec& spec) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "rhp-packgen";
  BufferPacker packer(model);
  for (const MaterialSpec& m : spec.materials) model.materials.push_back(make_material(m));
  // Which meshes are skinned, from the nodes that use them.
  std::vector<bool> skinned(spec.meshes.size(), false);
  for (const NodeSpec& n : spec.nodes) {
    if (n.mesh >= 0) skinned[static_cast<std::size_t>(n.mesh)] = n.skinned;
  }
  for (std::size_t m = 0; m < spec.meshes.size(); ++m) {
    tinygltf::Mesh mesh;
    mesh.name = spec.meshes[m].name;
    for (const Primitive& p : spec.meshes[m].primitives) {
      if (!p.indices.empty()) mesh.primitives.push_back(make_primitive(packer, p, skinned[m]));
    }
    model.meshes.push_back(std::move(mesh));
  }
  for (const NodeSpec& n : spec.nodes) {
    tinygltf::Node node;
    node.name = n.name;
    if (n.translation != glm::vec3(0.0f))
      node.translation = {tidy(n.translation.x), tidy(n.translation.y), tidy(n.translation.z)};
    node.children = n.children;
    node.mesh = n.mesh;
    node.skin = n.skinned ? 0 : -1;
    model.nodes.push_back(std::move(node));
  }
  if (!spec.skin_joints.empty()) {
    // Rest transforms are translations only, so each inverse bind matrix is a
    // translation by minus the joint's model-space rest position.
    std::vector<float> matrices;
    for (int j : spec.skin_joints) {
      const glm::vec3 p = rest_position(spec, j);
      const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p.x, -p.y, -p.z, 1};
      matrices.insert(matrices.end(), std::begin(m), std::end(m));
    }
    tinygltf::Skin skin;
    skin.joints = spec.skin_joints;
    skin.skeleton = spec.skin_joints.front();
    skin.inverseBindMatrices = packer.add(matrices, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, 16, 0);
    model.skins.push_back(std::move(skin));
  }
  tinygltf::Scene scene;
  scene.nodes = spec.scene_roots;
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  std::ostringstream stream;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, stream, false, true))
    return fail("tinygltf could not write the GLB");
  const std::string bytes = stream.str();
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

}  // namespace rhp::packgen
