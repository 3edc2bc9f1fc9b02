// rhp::figure — the plain RawFigure a glTF reader fills in, and the builder that
// checks it once (graph shape, index ranges, weights, counts) and makes the
// immutable Figure. Every refusal names the source file and the reason.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"

namespace rhp::figure {

// Caps on counts read from a file: far above any avatar, far below what would
// let a hostile file make us allocate gigabytes (whole-figure caps matter because
// many nodes may instance one mesh).
inline constexpr std::size_t kMaxNodes = 4096;
inline constexpr std::size_t kMaxJoints = 1024;
inline constexpr std::size_t kMaxMeshes = 1024;
inline constexpr std::size_t kMaxPrimitives = 4096;
inline constexpr std::size_t kMaxMaterials = 1024;
inline constexpr std::size_t kMaxVertices = 1u << 20;       // per primitive
inline constexpr std::size_t kMaxIndices = 3u << 21;        // per primitive
inline constexpr std::size_t kMaxTotalVertices = 1u << 22;  // whole figure
inline constexpr std::size_t kMaxTotalIndices = 3u << 22;   // whole figure
inline constexpr std::size_t kMaxMorphTargets = 256;

struct RawNode {
  std::string name;
  std::vector<std::int32_t> children;
  glm::vec3 translation{0.0f};
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  std::int32_t mesh = kNone;
  std::int32_t skin = kNone;
};

struct RawPrimitive {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  // Skin-relative joint indices (into RawSkin::joints) as the file has them.
  std::vector<std::array<std::uint32_t, kMaxInfluences>> joints;
  std::vector<glm::vec4> weights;
  std::vector<std::uint32_t> indices;  // empty: 0..n-1
  std::int32_t material = kNone;
  std::size_t morph_target_count = 0;
};

struct RawMesh {
  std::string name;
  std::vector<RawPrimitive> primitives;
  std::vector<std::string> morph_target_names;
};

struct RawSkin {
  std::vector<std::int32_t> joints;     // node indices
  std::vector<glm::mat4> inverse_bind;  // empty: identity for every joint
};

struct RawMaterial {
  std::string name;
  glm::vec4 base_color_factor{1.0f};
  std::int32_t base_color_texture = kNone;
};

struct RawFigure {
  std::string source;  // file name, for messages
  std::vector<RawNode> nodes;
  std::vector<RawMesh> meshes;
  std::vector<RawSkin> skins;
  std::vector<RawMaterial> materials;
  std::size_t texture_count = 0;
  VrmVersion vrm_version = VrmVersion::none;
  VrmHumanBones vrm_human_bones;  // empty unless vrm_version != none
};

// Validates `raw` and builds the Figure. The skeleton is the first skin's joints
// (each joint's parent is its nearest ancestor among them) or, without a skin,
// every node. Joints are reordered parent-first and skinned vertices remapped.
// Meshes of a later skin are remapped through node identity and use the first
// skin's inverse bind matrices. Bad input gives an error "<source>: <reason>".
Expected<Figure> build_figure(const RawFigure& raw);

}  // namespace rhp::figure
