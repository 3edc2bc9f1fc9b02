#include "rhp/figure/figure_builder.h"

#include <cmath>
#include <set>
#include <string>
#include <utility>

#include "rhp/body/humanoid.h"

namespace rhp::figure {

std::int32_t Figure::find_joint(std::string_view joint_name) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (joints_[j].name == joint_name) return static_cast<std::int32_t>(j);
  }
  return kNone;
}

std::int32_t Figure::joint_of_node(std::int32_t node) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (joints_[j].node == node) return static_cast<std::int32_t>(j);
  }
  return kNone;
}

namespace {

std::string num(std::size_t v) { return std::to_string(v); }

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::vec4& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w);
}
bool finite(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}
bool finite(const glm::mat4& m) { return finite(m[0]) && finite(m[1]) && finite(m[2]) && finite(m[3]); }

bool in_range(std::int32_t index, std::size_t size) {
  return index >= 0 && static_cast<std::size_t>(index) < size;
}

}  // namespace

class FigureBuilder {
 public:
  explicit FigureBuilder(const RawFigure& raw) : raw_(raw), at_(raw.source + ": ") {}

  Expected<Figure> build() {
    if (Status s = check_counts(); !s) return s.error();
    if (Status s = order_nodes(); !s) return s.error();
    if (Status s = check_skins(); !s) return s.error();
    if (Status s = make_skeleton(); !s) return s.error();
    if (Status s = make_materials(); !s) return s.error();
    if (Status s = make_meshes(); !s) return s.error();
    if (Status s = check_vrm(); !s) return s.error();
    figure_.name_ = raw_.source;
    return std::move(figure_);
  }

 private:
  Error refuse(const std::string& reason) const { return fail(at_ + reason); }

  // The loader checks this too, with file locations; a hand-made RawFigure
  // gets the same guarantees here.
  Status check_vrm() {
    if (raw_.vrm_version == VrmVersion::none && !raw_.vrm_human_bones.empty())
      return refuse("VRM humanoid bones given without a VRM version");
    if (raw_.vrm_human_bones.size() > static_cast<std::size_t>(body::kBoneCount))
      return refuse("more VRM humanoid bones than there are humanoid bones");
    std::set<std::string> bones;
    std::set<std::int32_t> nodes;
    for (const auto& [name, node] : raw_.vrm_human_bones) {
      if (!body::bone_from_vrm_name(name)) return refuse("unknown VRM humanoid bone \"" + name + "\"");
      if (!in_range(node, raw_.nodes.size())) {
        return refuse("VRM humanoid bone " + name + " is node " + std::to_string(node) + ", but there are " +
                      num(raw_.nodes.size()) + " nodes");
      }
      if (!bones.insert(name).second) return refuse("VRM humanoid bone " + name + " is given twice");
      if (!nodes.insert(node).second)
        return refuse("node " + std::to_string(node) + " is given for two VRM humanoid bones");
    }
    figure_.vrm_version_ = raw_.vrm_version;
    figure_.vrm_human_bones_ = raw_.vrm_human_bones;
    return {};
  }

  Status check_counts() const {
    if (raw_.nodes.size() > kMaxNodes) {
      return refuse(num(raw_.nodes.size()) + " nodes, more than the " + num(kMaxNodes) +
                    " a figure may have");
    }
    if (raw_.meshes.size() > kMaxMeshes) {
      return refuse(num(raw_.meshes.size()) + " meshes, more than the " + num(kMaxMeshes) +
                    " a figure may have");
    }
    if (raw_.materials.size() > kMaxMaterials) {
      return refuse(num(raw_.materials.size()) + " materials, more than the " + num(kMaxMaterials) +
                    " a figure may have");
    }
    if (raw_.skins.size() > kMaxNodes)
      return refuse(num(raw_.skins.size()) + " skins, more than there may be nodes");
    if (raw_.nodes.empty()) return refuse("the file has no nodes, so no skeleton");
    return {};
  }

  // Parents from the children lists; a node with two parents or a cycle would
  // make "the" transform of a joint meaningless, so both are refused. The
  // breadth-first walk from the roots yields a parent-first order.
  Status order_nodes() {
    const std::size_t n = raw_.nodes.size();
    parent_.assign(n, kNoParent);
    for (std::size_t p = 0; p < n; ++p) {
      const RawNode& node = raw_.nodes[p];
      if (!finite(node.translation) || !finite(node.rotation) || !finite(node.scale)) {
        return refuse("node " + num(p) + " has a non-finite rest transform");
      }
      if (node.mesh != kNone && !in_range(node.mesh, raw_.meshes.size())) {
        return refuse("node " + num(p) + " refers to mesh " + std::to_string(node.mesh) + " of " +
                      num(raw_.meshes.size()));
      }
      if (node.skin != kNone && !in_range(node.skin, raw_.skins.size())) {
        return refuse("node " + num(p) + " refers to skin " + std::to_string(node.skin) + " of " +
                      num(raw_.skins.size()));
      }
      for (std::int32_t c : node.children) {
        if (!in_range(c, n))
          return refuse("node " + num(p) + " has child " + std::to_string(c) + " of " + num(n));
        if (static_cast<std::size_t>(c) == p) return refuse("node " + num(p) + " is its own child (a cycle)");
        if (parent_[c] != kNoParent) {
          return refuse("node " + std::to_string(c) + " has two parents (node " + std::to_string(parent_[c]) +
                        " and node " + num(p) + ")");
        }
        parent_[c] = static_cast<std::int32_t>(p);
      }
    }
    order_.clear();
    order_.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (parent_[i] == kNoParent) order_.push_back(static_cast<std::int32_t>(i));
    }
    for (std::size_t k = 0; k < order_.size(); ++k) {
      for (std::int32_t c : raw_.nodes[order_[k]].children) order_.push_back(c);
    }
    if (order_.size() != n) {
      std::vector<bool> seen(n, false);
      for (std::int32_t i : order_) seen[i] = true;
      std::size_t first = 0;
      while (first < n && seen[first]) ++first;
      return refuse("the node graph has a cycle (through node " + num(first) + ")");
    }
    return {};
  }

  Status check_skins() const {
    for (std::size_t s = 0; s < raw_.skins.size(); ++s) {
      const RawSkin& skin = raw_.skins[s];
      const std::string where = "skin " + num(s);
      if (skin.joints.empty()) return refuse(where + " has no joints");
      if (skin.joints.size() > kMaxJoints) {
        return refuse(where + " has " + num(skin.joints.size()) + " joints, more than the " +
                      num(kMaxJoints) + " a figure may have");
      }
      std::vector<bool> used(raw_.nodes.size(), false);
      for (std::size_t k = 0; k < skin.joints.size(); ++k) {
        const std::int32_t node = skin.joints[k];
        if (!in_range(node, raw_.nodes.size())) {
          return refuse(where + " joint " + num(k) + " is node " + std::to_string(node) + " of " +
                        num(raw_.nodes.size()));
        }
        if (used[node]) return refuse(where + " lists node " + std::to_string(node) + " twice");
        used[node] = true;
      }
      if (!skin.inverse_bind.empty() && skin.inverse_bind.size() < skin.joints.size()) {
        return refuse(where + " has " + num(skin.inverse_bind.size()) + " inverse bind matrices for " +
                      num(skin.joints.size()) + " joints");
      }
      for (const glm::mat4& m : skin.inverse_bind) {
        if (!finite(m)) return refuse(where + " has a non-finite inverse bind matrix");
      }
    }
    return {};
  }

  Status make_skeleton() {
    const std::size_t n = raw_.nodes.size();
    // skin_slot[node]: the node's position in the first skin, or kNone.
    std::vector<std::int32_t> skin_slot(n, kNone);
    if (!raw_.skins.empty()) {
      const RawSkin& skin = raw_.skins[0];
      for (std::size_t k = 0; k < skin.joints.size(); ++k)
        skin_slot[skin.joints[k]] = static_cast<std::int32_t>(k);
    } else {
      if (n > kMaxJoints) {
        return refuse(num(n) + " nodes and no skin: more joints than the " + num(kMaxJoints) +
                      " a figure may have");
      }
      for (std::size_t i = 0; i < n; ++i) skin_slot[i] = static_cast<std::int32_t>(i);
    }
    joint_of_node_.assign(n, kNone);
    for (std::int32_t node : order_) {
      if (skin_slot[node] == kNone) continue;
      const RawNode& raw_node = raw_.nodes[node];
      Joint joint;
      joint.name = raw_node.name;
      joint.node = node;
      joint.translation = raw_node.translation;
      joint.rotation = raw_node.rotation;
      joint.scale = raw_node.scale;
      joint.parent = nearest_joint(parent_[node]);
      if (!raw_.skins.empty() && !raw_.skins[0].inverse_bind.empty()) {
        joint.inverse_bind = raw_.skins[0].inverse_bind[skin_slot[node]];
      }
      joint_of_node_[node] = static_cast<std::int32_t>(figure_.joints_.size());
      figure_.joints_.push_back(std::move(joint));
    }
    return {};
  }

  // The joint at `node` or above it; kNoParent when none is.
  std::int32_t nearest_joint(std::int32_t node) const {
    // The graph is a forest by now, so this walk ends within kMaxNodes steps.
    while (node != kNoParent) {
      if (joint_of_node_[node] != kNone) return joint_of_node_[node];
      node = parent_[node];
    }
    return kNoParent;
  }

  Status make_materials() {
    for (std::size_t m = 0; m < raw_.materials.size(); ++m) {
      const RawMaterial& raw = raw_.materials[m];
      if (!finite(raw.base_color_factor))
        return refuse("material " + num(m) + " has a non-finite base colour");
      if (raw.base_color_texture != kNone && !in_range(raw.base_color_texture, raw_.texture_count)) {
        return refuse("material " + num(m) + " uses texture " + std::to_string(raw.base_color_texture) +
                      " of " + num(raw_.texture_count));
      }
      figure_.materials_.push_back(Material{raw.name, raw.base_color_factor, raw.base_color_texture});
    }
    return {};
  }

  Status check_common(const RawPrimitive& p, const std::string& where, std::vector<std::uint32_t>& indices) {
    const std::size_t n = p.positions.size();
    if (n == 0) return refuse(where + " has no vertices");
    if (n > kMaxVertices) {
      return refuse(where + " has " + num(n) + " vertices, more than the " + num(kMaxVertices) + " allowed");
    }
    total_vertices_ += n;
    if (total_vertices_ > kMaxTotalVertices) {
      return refuse("more than " + num(kMaxTotalVertices) + " vertices in all meshes");
    }
    if (!p.normals.empty() && p.normals.size() != n) {
      return refuse(where + " has " + num(p.normals.size()) + " normals for " + num(n) + " positions");
    }
    for (const glm::vec3& v : p.positions) {
      if (!finite(v)) return refuse(where + " has a non-finite position");
    }
    for (const glm::vec3& v : p.normals) {
      if (!finite(v)) return refuse(where + " has a non-finite normal");
    }
    if (p.material != kNone && !in_range(p.material, raw_.materials.size())) {
      return refuse(where + " uses material " + std::to_string(p.material) + " of " +
                    num(raw_.materials.size()));
    }
    if (p.morph_target_count > kMaxMorphTargets) {
      return refuse(where + " has " + num(p.morph_target_count) + " morph targets, more than the " +
                    num(kMaxMorphTargets) + " allowed");
    }
    if (p.indices.size() > kMaxIndices) {
      return refuse(where + " has " + num(p.indices.size()) + " indices, more than the " + num(kMaxIndices) +
                    " allowed");
    }
    if (p.indices.empty()) {
      indices.resize(n);
      for (std::size_t i = 0; i < n; ++i) indices[i] = static_cast<std::uint32_t>(i);
    } else {
      for (std::size_t i = 0; i < p.indices.size(); ++i) {
        if (p.indices[i] >= n) {
          return refuse(where + " index " + num(i) + " is " + std::to_string(p.indices[i]) + ", past its " +
                        num(n) + " vertices");
        }
      }
      indices = p.indices;
    }
    total_indices_ += indices.size();
    if (total_indices_ > kMaxTotalIndices)
      return refuse("more than " + num(kMaxTotalIndices) + " indices in all meshes");
    if (indices.size() % 3 != 0)
      return refuse(where + " has " + num(indices.size()) + " indices, not whole triangles");
    return {};
  }

  Status make_meshes() {
    for (std::int32_t node : order_) {
      const RawNode& raw_node = raw_.nodes[node];
      if (raw_node.mesh == kNone) continue;
      const RawMesh& mesh = raw_.meshes[raw_node.mesh];
      primitive_count_ += mesh.primitives.size();
      if (primitive_count_ > kMaxPrimitives) {
        return refuse("more than " + num(kMaxPrimitives) + " mesh primitives in all");
      }
      MorphTargets morphs;
      morphs.names = mesh.morph_target_names;
      for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const RawPrimitive& p = mesh.primitives[pi];
        const std::string where = "mesh " + std::to_string(raw_node.mesh) + " primitive " + num(pi);
        std::vector<std::uint32_t> indices;
        if (Status s = check_common(p, where, indices); !s) return s;
        morphs.count = p.morph_target_count;
        if (raw_node.skin == kNone) {
          RigidMesh out;
          out.name = mesh.name;
          out.joint = nearest_joint(node);
          out.positions = p.positions;
          out.normals = p.normals;
          out.indices = std::move(indices);
          out.material = p.material;
          out.morph_targets = morphs;
          figure_.rigid_.push_back(std::move(out));
          continue;
        }
        SkinnedMesh out;
        if (Status s = skin_vertices(p, raw_.skins[raw_node.skin], raw_node.skin, where, out); !s) return s;
        out.name = mesh.name;
        out.positions = p.positions;
        out.normals = p.normals;
        out.indices = std::move(indices);
        out.material = p.material;
        out.morph_targets = morphs;
        figure_.skinned_.push_back(std::move(out));
      }
    }
    return {};
  }

  Status skin_vertices(const RawPrimitive& p, const RawSkin& skin, std::int32_t skin_index,
                       const std::string& where, SkinnedMesh& out) const {
    const std::size_t n = p.positions.size();
    if (p.joints.size() != n || p.weights.size() != n) {
      return refuse(where + " is skinned but has " + num(p.joints.size()) + " JOINTS_0 and " +
                    num(p.weights.size()) + " WEIGHTS_0 for " + num(n) + " vertices");
    }
    out.joints.resize(n);
    out.weights.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
      glm::vec4 w = p.weights[v];
      for (std::size_t k = 0; k < kMaxInfluences; ++k) {
        const float wk = w[static_cast<glm::length_t>(k)];
        if (!std::isfinite(wk) || wk < 0.0f) {
          return refuse(where + " vertex " + num(v) + " has weight " + std::to_string(wk) +
                        " (weights must be finite and not negative)");
        }
        const std::uint32_t slot = p.joints[v][k];
        if (slot >= skin.joints.size()) {
          return refuse(where + " vertex " + num(v) + " uses joint " + std::to_string(slot) +
                        ", outside its skin of " + num(skin.joints.size()) + " joints");
        }
        const std::int32_t joint = joint_of_node_[skin.joints[slot]];
        if (joint == kNone) {
          return refuse("skin " + std::to_string(skin_index) + " joint " + std::to_string(slot) + " (node " +
                        std::to_string(skin.joints[slot]) + ") is not a joint of the first skin");
        }
        out.joints[v][k] = static_cast<std::uint16_t>(joint);
      }
      const float sum = w.x + w.y + w.z + w.w;
      // Exporters round weights; renormalising keeps the skinned vertex where the
      // artist put it. All-zero stays zero rather than inventing a joint.
      if (sum > 0.0f) w /= sum;
      out.weights[v] = w;
    }
    return {};
  }

  const RawFigure& raw_;
  std::string at_;
  Figure figure_;
  std::vector<std::int32_t> parent_;
  std::vector<std::int32_t> order_;
  std::vector<std::int32_t> joint_of_node_;
  std::size_t total_vertices_ = 0;
  std::size_t total_indices_ = 0;
  std::size_t primitive_count_ = 0;
};

Expected<Figure> build_figure(const RawFigure& raw) { return FigureBuilder(raw).build(); }

}  // namespace rhp::figure
