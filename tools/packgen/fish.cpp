// The fish: an anemone fish about 0.6 m long facing +Z, its body centre 1 m
// above the ground, one skin over a spine of joints along Z (tail_fin, tail,
// body, body_front, head) with pectoral fins as arms, eyes, brows and a jaw.
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "tools/packgen/figures.h"

namespace rhp::packgen {
namespace {

enum Material { kOrange, kWhite, kBlack, kEyeWhite, kMaterialCount };

constexpr float kTailEnd = -0.24f;  // the body's length along Z (fins reach past it)
constexpr float kNoseEnd = 0.30f;
constexpr float kCentreY = 1.0f;
constexpr float kLipAhead = 0.02f;  // the mouth's centre ahead of the jaw hinge

// Spindle profile in [0, 1]: zero at both ends, fullest a little ahead of the middle.
float body_profile(float z) {
  const float u = std::clamp((z - kTailEnd) / (kNoseEnd - kTailEnd), 0.0f, 1.0f);
  const float w = std::pow(u, 1.2f);
  return std::pow(std::max(0.0f, std::sin(std::numbers::pi_v<float> * w)), 0.55f);
}

class FishBuilder {
 public:
  FishBuilder() {
    spec_.materials = {
        {"orange", {1.0f, 0.42f, 0.05f, 1.0f}, 0.0f, 0.5f},
        {"white", {0.97f, 0.97f, 0.95f, 1.0f}, 0.0f, 0.5f},
        {"black", {0.03f, 0.03f, 0.03f, 1.0f}, 0.0f, 0.4f},
        {"eye_white", {1.0f, 1.0f, 1.0f, 1.0f}, 0.0f, 0.2f},
    };
    for (int m = 0; m < kMaterialCount; ++m) prims_[static_cast<std::size_t>(m)].material = m;
  }

  FigureSpec build() {
    skeleton();
    body();
    fins();
    face();
    spec_.meshes.push_back(MeshSpec{"fish", {prims_.begin(), prims_.end()}});
    spec_.nodes.push_back(NodeSpec{"fish", {}, {}, 0, true});
    spec_.scene_roots = {root_, static_cast<int>(spec_.nodes.size() - 1)};
    return std::move(spec_);
  }

 private:
  int joint(const std::string& name, int parent, const glm::vec3& offset) {
    const int n = static_cast<int>(spec_.nodes.size());
    spec_.nodes.push_back(NodeSpec{name, offset, {}, -1, false});
    spec_.skin_joints.push_back(n);
    if (parent >= 0) spec_.nodes[static_cast<std::size_t>(parent)].children.push_back(n);
    return n;
  }

  void skeleton() {
    root_ = joint("root", -1, {0.0f, 0.0f, 0.0f});
    body_ = joint("body", root_, {0.0f, kCentreY, 0.0f});
    front_ = joint("body_front", body_, {0.0f, 0.0f, 0.10f});
    head_ = joint("head", front_, {0.0f, 0.0f, 0.10f});
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? 1.0f : -1.0f;
      eye_[side] = joint(side == 0 ? "eye_L" : "eye_R", head_, {0.040f * sx, 0.030f, 0.015f});
    }
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? 1.0f : -1.0f;
      brow_[side] = joint(side == 0 ? "brow_L" : "brow_R", head_, {0.036f * sx, 0.066f, 0.018f});
    }
    // The hinge sits behind the lower lip, so the lip swings down when the jaw opens.
    jaw_ = joint("jaw", head_, {0.0f, -0.03f, 0.05f});
    tail_ = joint("tail", body_, {0.0f, 0.0f, -0.12f});
    tail_fin_ = joint("tail_fin", tail_, {0.0f, 0.0f, -0.11f});
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? 1.0f : -1.0f;
      fin_[side] = joint(side == 0 ? "fin_L" : "fin_R", body_, {0.055f * sx, -0.03f, 0.06f});
      fin_tip_[side] =
          joint(side == 0 ? "fin_L_tip" : "fin_R_tip", fin_[side], {0.075f * sx, -0.02f, -0.03f});
    }
  }

  glm::vec3 at(int j) const { return rest_position(spec_, j); }
  Primitive& prim(Material m) { return prims_[static_cast<std::size_t>(m)]; }

  // Along the spine: linear between neighbouring spine joints by z, so the
  // body bends like one flexible rod.
  WeightFn spine_weights() const {
    const std::array<int, 5> chain = {tail_fin_, tail_, body_, front_, head_};
    std::array<float, 5> z{};
    for (std::size_t k = 0; k < chain.size(); ++k) z[k] = at(chain[k]).z;
    return [chain, z](const glm::vec3& p) {
      if (p.z <= z.front()) return rigid(chain.front());
      for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
        if (p.z <= z[k + 1]) return blend(chain[k], chain[k + 1], (p.z - z[k]) / (z[k + 1] - z[k]));
      }
      return rigid(chain.back());
    };
  }

  // The body in pieces along Z: orange, with three white bands edged in black.
  void body() {
    struct Piece {
      float z0, z1;
      Material m;
    };
    std::vector<Piece> pieces;
    float z = kTailEnd;
    auto to = [&](float z1, Material m) {
      pieces.push_back({z, z1, m});
      z = z1;
    };
    const float edge = 0.006f;
    const float bands[3][2] = {{-0.175f, -0.145f}, {-0.02f, 0.035f}, {0.135f, 0.17f}};
    for (const auto& band : bands) {
      to(band[0] - edge, kOrange);
      to(band[0], kBlack);
      to(band[1], kWhite);
      to(band[1] + edge, kBlack);
    }
    to(kNoseEnd, kOrange);
    const WeightFn weights = spine_weights();
    for (const Piece& p : pieces) {
      const int rings = std::max(1, static_cast<int>(std::lround((p.z1 - p.z0) / 0.015f)));
      add_lathe(prim(p.m), Lathe{{0.0f, kCentreY}, {0.062f, 0.12f}, p.z0, p.z1, body_profile, rings, 24},
                weights);
    }
  }

  void fins() {
    const WeightFn weights = spine_weights();
    add_ellipsoid(prim(kOrange), {0.0f, kCentreY, -0.29f}, {0.008f, 0.075f, 0.06f}, 16, weights);  // tail
    add_ellipsoid(prim(kBlack), {0.0f, kCentreY, -0.305f}, {0.006f, 0.07f, 0.048f}, 16, weights);  // its edge
    add_ellipsoid(prim(kOrange), {0.0f, kCentreY + 0.085f, -0.03f}, {0.008f, 0.05f, 0.13f}, 16,
                  weights);  // dorsal
    add_ellipsoid(prim(kOrange), {0.0f, kCentreY - 0.09f, -0.09f}, {0.008f, 0.035f, 0.06f}, 16,
                  weights);  // anal
    for (int side = 0; side < 2; ++side) {
      const glm::vec3 a = at(fin_[side]), b = at(fin_tip_[side]);
      const glm::vec3 end = b + glm::normalize(b - a) * 0.03f;
      const glm::vec3 across(0.0f, 0.0f, 1.0f);
      add_capsule(prim(kOrange), Capsule{a, b, {0.022f, 0.005f}, {0.035f, 0.004f}, across, 0.01f, 12, 2},
                  along(BoneSpan{body_, fin_[side], fin_tip_[side], a, b, 0.3f}));
      add_capsule(prim(kOrange), Capsule{b, end, {0.035f, 0.004f}, {0.02f, 0.003f}, across, 0.015f, 12, 2},
                  along(BoneSpan{fin_[side], fin_tip_[side], -1, b, end, 0.3f}));
    }
  }

  void face() {
    for (int side = 0; side < 2; ++side) {
      const float sx = side == 0 ? 1.0f : -1.0f;
      const glm::vec3 eye = at(eye_[side]);
      const WeightFn on_eye = on_joint(eye_[side]);
      add_ellipsoid(prim(kEyeWhite), eye, glm::vec3(0.024f), 16, on_eye);
      // The pupil looks ahead and a little outward, so gaze reads from the front and the side.
      const glm::vec3 look = glm::normalize(glm::vec3(0.55f * sx, 0.05f, 0.83f));
      add_ellipsoid(prim(kBlack), eye + look * 0.017f, {0.012f, 0.012f, 0.012f}, 12, on_eye);
      const WeightFn on_brow = on_joint(brow_[side]);
      add_ellipsoid(prim(kBlack), at(brow_[side]), {0.014f, 0.006f, 0.024f}, 12, on_brow);
    }
    add_ellipsoid(prim(kBlack), at(jaw_) + glm::vec3(0.0f, 0.0f, kLipAhead), {0.024f, 0.011f, 0.028f}, 12,
                  on_joint(jaw_));
  }

  FigureSpec spec_;
  std::array<Primitive, kMaterialCount> prims_{};
  int root_ = 0, body_ = 0, front_ = 0, head_ = 0, jaw_ = 0, tail_ = 0, tail_fin_ = 0;
  std::array<int, 2> eye_{}, brow_{}, fin_{}, fin_tip_{};
};

}  // namespace

FigureSpec make_fish() { return FishBuilder().build(); }

}  // namespace rhp::packgen
