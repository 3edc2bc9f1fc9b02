// The human: one skinned mesh on the 55 VRM 1.0 bones of the default humanoid
// skeleton, at rhp::body::Skeleton::default_humanoid()'s rest offsets (the jaw
// at its own hinge, so a speaking avatar's chin swings open).
#include <optional>

#include "rhp/body/humanoid.h"
#include "rhp/body/pose.h"
#include "tools/packgen/figures.h"

namespace rhp::packgen {
namespace {

using body::Bone;

enum Material { kSkin, kShirt, kTrousers, kShoes, kEyeWhite, kPupil, kMaterialCount };

// The jaw joint's offset from the head joint (1.54 m): the hinge, level with the
// head's lower third and at its centre plane.
constexpr glm::vec3 kJawHinge{0.0f, 0.055f, 0.0f};

class HumanBuilder {
 public:
  HumanBuilder() {
    spec_.materials = {
        {"skin", {0.93f, 0.75f, 0.61f, 1.0f}, 0.0f, 0.7f},
        {"shirt", {0.20f, 0.40f, 0.75f, 1.0f}, 0.0f, 0.8f},
        {"trousers", {0.17f, 0.19f, 0.25f, 1.0f}, 0.0f, 0.9f},
        {"shoes", {0.30f, 0.18f, 0.10f, 1.0f}, 0.0f, 0.6f},
        {"eye_white", {0.97f, 0.97f, 0.97f, 1.0f}, 0.0f, 0.3f},
        {"pupil", {0.05f, 0.04f, 0.04f, 1.0f}, 0.0f, 0.3f},
    };
    for (int m = 0; m < kMaterialCount; ++m) prims_[static_cast<std::size_t>(m)].material = m;
    make_skeleton();
  }

  FigureSpec build() {
    torso_and_head();
    for (bool left : {true, false}) {
      arm(left);
      hand(left);
      leg(left);
    }
    MeshSpec mesh{"human", {prims_.begin(), prims_.end()}};
    spec_.meshes.push_back(std::move(mesh));
    NodeSpec node{"human", {}, {}, 0, true};
    spec_.nodes.push_back(node);
    spec_.scene_roots = {joint(Bone::hips), static_cast<int>(spec_.nodes.size() - 1)};
    return std::move(spec_);
  }

 private:
  // Nodes 0..54 are the joints in bone order, so a node index is also its skin joint index.
  void make_skeleton() {
    const body::Skeleton& skeleton = body::Skeleton::default_humanoid();
    for (int b = 0; b < body::kBoneCount; ++b) {
      const auto bone = static_cast<Bone>(b);
      // The default skeleton's jaw sits at the chin; a jaw turns about a hinge
      // below the ears, so the chin swings down and a little back.
      const glm::vec3 offset = bone == Bone::jaw ? kJawHinge : skeleton.rest_offset[b];
      node_[static_cast<std::size_t>(b)] = static_cast<int>(spec_.nodes.size());
      spec_.skin_joints.push_back(static_cast<int>(spec_.nodes.size()));
      spec_.nodes.push_back(NodeSpec{std::string(body::vrm_name(bone)), offset, {}, -1, false});
      if (std::optional<Bone> p = body::parent(bone)) {
        spec_.nodes[static_cast<std::size_t>(joint(*p))].children.push_back(joint(bone));
      }
    }
  }

  int joint(Bone b) const { return node_[static_cast<std::size_t>(body::index(b))]; }
  glm::vec3 at(Bone b) const { return rest_position(spec_, joint(b)); }
  Primitive& prim(Material m) { return prims_[static_cast<std::size_t>(m)]; }
  int parent_joint(Bone b) const {
    const std::optional<Bone> p = body::parent(b);
    return p ? joint(*p) : -1;
  }

  // A capsule over bone `self`, weighted along self's joint → `end`, blending
  // toward the parent and (when given) `child`.
  void segment(Material m, Bone self, std::optional<Bone> child, Capsule c, float blend = 0.3f) {
    BoneSpan span{parent_joint(self), joint(self), child ? joint(*child) : -1, at(self), c.b, blend};
    if (child) span.b = at(*child);
    add_capsule(prim(m), c, along(span));
  }

  void torso_and_head() {
    const glm::vec3 x(1.0f, 0.0f, 0.0f);
    auto column = [&](float y0, float y1, glm::vec2 r0, glm::vec2 r1, float cap) {
      return Capsule{{0.0f, y0, 0.0f}, {0.0f, y1, 0.0f}, r0, r1, x, cap, 16, 4};
    };
    segment(kTrousers, Bone::hips, Bone::spine, column(0.90f, 1.02f, {0.155f, 0.10f}, {0.15f, 0.095f}, 0.07f),
            0.25f);
    segment(kShirt, Bone::spine, Bone::chest, column(1.05f, 1.17f, {0.145f, 0.095f}, {0.155f, 0.10f}, 0.05f));
    segment(kShirt, Bone::chest, Bone::upper_chest,
            column(1.17f, 1.29f, {0.155f, 0.10f}, {0.165f, 0.105f}, 0.05f));
    segment(kShirt, Bone::upper_chest, Bone::neck,
            column(1.29f, 1.40f, {0.165f, 0.105f}, {0.17f, 0.10f}, 0.06f), 0.2f);
    segment(kSkin, Bone::neck, Bone::head, column(1.42f, 1.54f, {0.045f, 0.045f}, {0.045f, 0.045f}, 0.03f));
    const BoneSpan head{joint(Bone::neck),
                        joint(Bone::head),
                        -1,
                        at(Bone::head),
                        at(Bone::head) + glm::vec3(0.0f, 0.2f, 0.0f),
                        0.15f};
    add_ellipsoid(prim(kSkin), {0.0f, 1.63f, 0.005f}, {0.085f, 0.11f, 0.09f}, 24, along(head));
    add_ellipsoid(prim(kSkin), {0.0f, 1.595f, 0.092f}, {0.012f, 0.02f, 0.015f}, 8, along(head));  // nose
    // The mouth: a dark cavity on the head, its top edge showing above the chin
    // as a lip line; the chin (rigid on the jaw) hides the rest until it swings open.
    add_ellipsoid(prim(kPupil), {0.0f, 1.575f, 0.07f}, {0.032f, 0.018f, 0.02f}, 12, along(head));
    add_ellipsoid(prim(kSkin), {0.0f, 1.555f, 0.055f}, {0.06f, 0.035f, 0.045f}, 16,
                  on_joint(joint(Bone::jaw)));
    for (Bone eye : {Bone::left_eye, Bone::right_eye}) {
      const glm::vec3 c = at(eye);
      const WeightFn w = on_joint(joint(eye));
      add_ellipsoid(prim(kEyeWhite), c, glm::vec3(0.017f), 12, w);
      add_ellipsoid(prim(kPupil), c + glm::vec3(0.0f, 0.0f, 0.014f), {0.008f, 0.008f, 0.005f}, 8, w);
    }
  }

  void arm(bool left) {
    const Bone shoulder = left ? Bone::left_shoulder : Bone::right_shoulder;
    const Bone upper = left ? Bone::left_upper_arm : Bone::right_upper_arm;
    const Bone lower = left ? Bone::left_lower_arm : Bone::right_lower_arm;
    const Bone hand = left ? Bone::left_hand : Bone::right_hand;
    const glm::vec3 z(0.0f, 0.0f, 1.0f);
    auto tube = [&](Bone a, Bone b, float r0, float r1, float cap) {
      return Capsule{at(a), at(b), glm::vec2(r0), glm::vec2(r1), z, cap, 12, 3};
    };
    segment(kShirt, shoulder, upper, tube(shoulder, upper, 0.05f, 0.05f, 0.04f));
    segment(kShirt, upper, lower, tube(upper, lower, 0.048f, 0.04f, 0.04f));
    segment(kShirt, lower, hand, tube(lower, hand, 0.04f, 0.032f, 0.03f), 0.25f);
  }

  void hand(bool left) {
    const float sx = left ? 1.0f : -1.0f;
    const Bone hand = left ? Bone::left_hand : Bone::right_hand;
    const Bone middle = left ? Bone::left_middle_proximal : Bone::right_middle_proximal;
    const glm::vec3 palm_end = at(middle) - glm::vec3(0.005f * sx, 0.0f, 0.0f);
    segment(kSkin, hand, std::nullopt,
            Capsule{at(hand), palm_end, {0.04f, 0.013f}, {0.042f, 0.012f}, {0.0f, 0.0f, 1.0f}, 0.015f, 12, 2},
            0.2f);
    const Bone first = left ? Bone::left_thumb_metacarpal : Bone::right_thumb_metacarpal;
    for (int finger = 0; finger < 5; ++finger) {
      const float r = finger == 0 ? 0.011f : (finger == 4 ? 0.0075f : 0.009f);
      for (int seg = 0; seg < 3; ++seg) {
        const auto self = static_cast<Bone>(body::index(first) + finger * 3 + seg);
        const std::optional<Bone> child =
            seg < 2 ? std::optional<Bone>(static_cast<Bone>(body::index(self) + 1)) : std::nullopt;
        const glm::vec3 a = at(self);
        const glm::vec3 b =
            child ? at(*child) : a + glm::vec3((finger == 0 ? 0.025f : 0.02f) * sx, 0.0f, 0.0f);
        const float ra = r * (1.0f - 0.08f * static_cast<float>(seg));
        segment(kSkin, self, child,
                Capsule{a, b, glm::vec2(ra), glm::vec2(ra * 0.92f), {0.0f, 0.0f, 1.0f}, ra, 6, 2}, 0.25f);
      }
    }
  }

  void leg(bool left) {
    const Bone upper = left ? Bone::left_upper_leg : Bone::right_upper_leg;
    const Bone lower = left ? Bone::left_lower_leg : Bone::right_lower_leg;
    const Bone foot = left ? Bone::left_foot : Bone::right_foot;
    const Bone toes = left ? Bone::left_toes : Bone::right_toes;
    const glm::vec3 x(1.0f, 0.0f, 0.0f);
    segment(kTrousers, upper, lower,
            Capsule{at(upper), at(lower), glm::vec2(0.075f), glm::vec2(0.055f), x, 0.05f, 14, 3}, 0.2f);
    segment(kTrousers, lower, foot,
            Capsule{at(lower), at(foot) + glm::vec3(0.0f, 0.02f, 0.0f), glm::vec2(0.053f), glm::vec2(0.042f),
                    x, 0.03f, 14, 3},
            0.2f);
    const float fx = at(foot).x;
    add_box(prim(kShoes), {fx, 0.045f, 0.025f}, {0.05f, 0.045f, 0.09f}, on_joint(joint(foot)));
    add_box(prim(kShoes), {fx, 0.025f, 0.15f}, {0.048f, 0.025f, 0.035f}, on_joint(joint(toes)));
  }

  FigureSpec spec_;
  std::array<int, body::kBoneCount> node_{};
  std::array<Primitive, kMaterialCount> prims_{};
};

}  // namespace

FigureSpec make_human() { return HumanBuilder().build(); }

}  // namespace rhp::packgen
