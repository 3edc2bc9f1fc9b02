// The robot: rigid parts, each a mesh on its own node (no skin), named in the
// Mixamo convention. Boxy big torso, short thick legs, long arms, a box head
// with a visor and an antenna, two-finger grippers.

#include "tools/packgen/figures.h"

namespace rhp::packgen {
namespace {

enum Material { kMetal, kJoint, kAccent, kVisor, kMaterialCount };

class RobotBuilder {
 public:
  RobotBuilder() {
    spec_.materials = {
        {"metal", {0.62f, 0.64f, 0.68f, 1.0f}, 0.8f, 0.35f},
        {"joint", {0.22f, 0.23f, 0.26f, 1.0f}, 0.6f, 0.5f},
        {"accent", {0.96f, 0.55f, 0.10f, 1.0f}, 0.2f, 0.5f},
        {"visor", {0.10f, 0.78f, 0.90f, 1.0f}, 0.1f, 0.15f},
    };
  }

  FigureSpec build() {
    const int hips = node("Hips", -1, {0.0f, 0.62f, 0.0f});
    box(hips, kMetal, {0.0f, -0.02f, 0.0f}, {0.20f, 0.08f, 0.14f});
    const int spine = node("Spine", hips, {0.0f, 0.10f, 0.0f});
    box(spine, kJoint, {0.0f, 0.10f, 0.0f}, {0.14f, 0.10f, 0.11f});
    const int chest = node("Spine1", spine, {0.0f, 0.20f, 0.0f});
    box(chest, kMetal, {0.0f, 0.19f, 0.0f}, {0.26f, 0.20f, 0.16f});
    box(chest, kAccent, {0.0f, 0.24f, 0.16f}, {0.12f, 0.07f, 0.012f});
    head(chest);
    for (bool left : {true, false}) {
      arm(chest, left);
      leg(hips, left);
    }
    spec_.scene_roots = {hips};
    return std::move(spec_);
  }

 private:
  int node(const std::string& name, int parent, const glm::vec3& offset) {
    const int n = static_cast<int>(spec_.nodes.size());
    spec_.nodes.push_back(NodeSpec{"mixamorig:" + name, offset, {}, -1, false});
    if (parent >= 0) spec_.nodes[static_cast<std::size_t>(parent)].children.push_back(n);
    return n;
  }

  // The primitive of `material` in the mesh of `n`, made on first use.
  Primitive& prim(int n, Material material) {
    NodeSpec& nd = spec_.nodes[static_cast<std::size_t>(n)];
    if (nd.mesh < 0) {
      nd.mesh = static_cast<int>(spec_.meshes.size());
      MeshSpec mesh{nd.name.substr(nd.name.find(':') + 1), {}};
      for (int m = 0; m < kMaterialCount; ++m) mesh.primitives.push_back(Primitive{m, {}, {}, {}, {}});
      spec_.meshes.push_back(std::move(mesh));
    }
    return spec_.meshes[static_cast<std::size_t>(nd.mesh)].primitives[static_cast<std::size_t>(material)];
  }

  static Influence none(const glm::vec3&) { return rigid(0); }
  void box(int n, Material m, const glm::vec3& c, const glm::vec3& half) {
    add_box(prim(n, m), c, half, none);
  }
  void ball(int n, Material m, const glm::vec3& c, float r) {
    add_ellipsoid(prim(n, m), c, glm::vec3(r), 12, none);
  }
  void rod(int n, Material m, const glm::vec3& a, const glm::vec3& b, float r) {
    add_capsule(prim(n, m), Capsule{a, b, glm::vec2(r), glm::vec2(r), {0.0f, 0.0f, 1.0f}, r, 12, 3}, none);
  }

  void head(int chest) {
    const int neck = node("Neck", chest, {0.0f, 0.38f, 0.0f});
    rod(neck, kJoint, {0.0f, 0.0f, 0.0f}, {0.0f, 0.06f, 0.0f}, 0.045f);
    const int head = node("Head", neck, {0.0f, 0.07f, 0.0f});
    box(head, kMetal, {0.0f, 0.14f, 0.0f}, {0.13f, 0.12f, 0.12f});
    box(head, kVisor, {0.0f, 0.16f, 0.12f}, {0.10f, 0.035f, 0.008f});
    box(head, kJoint, {0.0f, 0.07f, 0.12f}, {0.06f, 0.012f, 0.006f});  // mouth grille
    for (float sx : {1.0f, -1.0f}) box(head, kAccent, {0.135f * sx, 0.14f, 0.0f}, {0.01f, 0.04f, 0.04f});
    rod(head, kJoint, {0.0f, 0.27f, 0.0f}, {0.0f, 0.36f, 0.0f}, 0.008f);
    ball(head, kAccent, {0.0f, 0.38f, 0.0f}, 0.02f);
  }

  void arm(int chest, bool left) {
    const float sx = left ? 1.0f : -1.0f;
    const std::string side = left ? "Left" : "Right";
    auto x = [sx](float v, float y = 0.0f, float z = 0.0f) { return glm::vec3(v * sx, y, z); };
    const int shoulder = node(side + "Shoulder", chest, x(0.12f, 0.30f));
    box(shoulder, kAccent, x(0.12f), {0.09f, 0.08f, 0.09f});
    const int upper = node(side + "Arm", shoulder, x(0.22f));
    ball(upper, kJoint, x(0.0f), 0.06f);
    rod(upper, kMetal, x(0.06f), x(0.27f), 0.05f);
    const int fore = node(side + "ForeArm", upper, x(0.32f));
    ball(fore, kJoint, x(0.0f), 0.055f);
    box(fore, kMetal, x(0.165f), {0.115f, 0.045f, 0.045f});
    box(fore, kAccent, x(0.165f, 0.046f), {0.08f, 0.004f, 0.02f});
    const int hand = node(side + "Hand", fore, x(0.30f));
    ball(hand, kJoint, x(0.0f), 0.04f);
    box(hand, kMetal, x(0.06f), {0.04f, 0.03f, 0.055f});
    gripper_finger(hand, side + "HandIndex", sx, -0.03f);
    gripper_finger(hand, side + "HandThumb", sx, 0.03f);
  }

  // One jaw of the gripper: three short boxes along ±X at depth z.
  void gripper_finger(int hand, const std::string& name, float sx, float z) {
    const float lengths[3] = {0.04f, 0.03f, 0.03f};
    int parent = hand;
    glm::vec3 offset(0.10f * sx, 0.0f, z);
    for (int k = 0; k < 3; ++k) {
      const int n = node(name + std::to_string(k + 1), parent, offset);
      const float len = lengths[k];
      box(n, k == 2 ? kAccent : kJoint, {0.5f * len * sx, 0.0f, 0.0f}, {0.5f * len, 0.014f, 0.011f});
      parent = n;
      offset = glm::vec3(len * sx, 0.0f, 0.0f);
    }
  }

  void leg(int hips, bool left) {
    const float sx = left ? 1.0f : -1.0f;
    const std::string side = left ? "Left" : "Right";
    const int upper = node(side + "UpLeg", hips, {0.15f * sx, -0.04f, 0.0f});
    ball(upper, kJoint, {0.0f, 0.0f, 0.0f}, 0.075f);
    box(upper, kMetal, {0.0f, -0.12f, 0.0f}, {0.075f, 0.09f, 0.075f});
    const int lower = node(side + "Leg", upper, {0.0f, -0.24f, 0.0f});
    ball(lower, kJoint, {0.0f, 0.0f, 0.0f}, 0.07f);
    box(lower, kMetal, {0.0f, -0.12f, 0.0f}, {0.085f, 0.10f, 0.085f});
    const int foot = node(side + "Foot", lower, {0.0f, -0.24f, 0.0f});
    box(foot, kJoint, {0.0f, -0.05f, 0.03f}, {0.095f, 0.05f, 0.13f});
    const int toes = node(side + "ToeBase", foot, {0.0f, -0.07f, 0.14f});
    box(toes, kAccent, {0.0f, 0.0f, 0.06f}, {0.09f, 0.03f, 0.04f});
  }

  FigureSpec spec_;
};

}  // namespace

FigureSpec make_robot() { return RobotBuilder().build(); }

}  // namespace rhp::packgen
