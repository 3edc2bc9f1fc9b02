// rhp::figure — an avatar's body as the renderer and the retargeter see it: a
// skeleton (joints in parent-first order, rest pose, inverse bind matrices),
// skinned and rigid meshes, materials and morph target names (paper 4.3).
// glTF/VRM → RawFigure (figure_builder.h) → build_figure() → immutable Figure.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rhp::figure {

// Up to four influences per vertex, as glTF's JOINTS_0/WEIGHTS_0 carry them.
inline constexpr std::size_t kMaxInfluences = 4;
inline constexpr std::int32_t kNoParent = -1;
inline constexpr std::int32_t kNone = -1;

struct Joint {
  std::string name;
  std::int32_t parent = kNoParent;  // index into Figure::joints(), always < own index
  std::int32_t node = kNone;        // the glTF node it came from, for messages and body mapping
  // Rest local transform relative to the parent joint.
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  glm::mat4 inverse_bind{1.0f};
};

struct Material {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  std::int32_t base_color_texture = kNone;  // glTF texture index, kNone without one
};

struct MorphTargets {
  std::size_t count = 0;
  std::vector<std::string> names;  // from mesh.extras.targetNames when present, else empty
};

// Which VRM humanoid extension the file carried: 0.x faces -Z, 1.0 faces +Z.
enum class VrmVersion : std::uint8_t { none, vrm0, vrm1 };

// (VRM 1.0 bone name, glTF node index) pairs from the file's humanoid extension.
// 0.x names are stored translated to 1.0 (0.x thumbProximal is 1.0 thumbMetacarpal).
using VrmHumanBones = std::vector<std::pair<std::string, std::int32_t>>;

// One triangle list; vertex attributes are parallel arrays of the same length.
struct SkinnedMesh {
  std::string name;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;                                 // empty when the file has none
  std::vector<std::array<std::uint16_t, kMaxInfluences>> joints;  // indices into Figure::joints()
  std::vector<glm::vec4> weights;                                 // non-negative, summing to 1 (or all zero)
  std::vector<std::uint32_t> indices;  // three per triangle, each < positions.size()
  std::int32_t material = kNone;
  MorphTargets morph_targets;
};

// A mesh that moves with one joint (a robot's plate, a helmet).
struct RigidMesh {
  std::string name;
  std::int32_t joint = kNone;  // kNone: rides on the model root
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;
  std::int32_t material = kNone;
  MorphTargets morph_targets;
};

// Immutable once built; only build_figure() makes one.
class Figure {
 public:
  const std::string& name() const { return name_; }
  std::span<const Joint> joints() const { return joints_; }
  std::span<const SkinnedMesh> skinned_meshes() const { return skinned_; }
  std::span<const RigidMesh> rigid_meshes() const { return rigid_; }
  std::span<const Material> materials() const { return materials_; }
  // Index of the joint with this name, kNone when there is none.
  std::int32_t find_joint(std::string_view joint_name) const;
  // Index of the joint made from glTF node `node`, kNone when that node is no joint.
  std::int32_t joint_of_node(std::int32_t node) const;
  VrmVersion vrm_version() const { return vrm_version_; }
  // Validated by the builder: known names, nodes in range, no bone or node twice.
  const VrmHumanBones& vrm_human_bones() const { return vrm_human_bones_; }

 private:
  friend class FigureBuilder;
  std::string name_;
  std::vector<Joint> joints_;
  std::vector<SkinnedMesh> skinned_;
  std::vector<RigidMesh> rigid_;
  std::vector<Material> materials_;
  VrmVersion vrm_version_ = VrmVersion::none;
  VrmHumanBones vrm_human_bones_;
};

}  // namespace rhp::figure
