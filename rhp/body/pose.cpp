#include "rhp/body/pose.h"

#include <glm/gtc/matrix_transform.hpp>

namespace rhp::body {

Pose Pose::identity() {
  Pose p;
  p.rotation.fill(glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  return p;
}

namespace {

Skeleton make_default_humanoid() {
  Skeleton s;
  auto set = [&](Bone b, float x, float y, float z) { s.rest_offset[index(b)] = glm::vec3(x, y, z); };
  set(Bone::hips, 0.0f, 0.95f, 0.0f);
  set(Bone::spine, 0.0f, 0.10f, 0.0f);
  set(Bone::chest, 0.0f, 0.12f, 0.0f);
  set(Bone::upper_chest, 0.0f, 0.12f, 0.0f);
  set(Bone::neck, 0.0f, 0.16f, 0.0f);
  set(Bone::head, 0.0f, 0.09f, 0.0f);
  set(Bone::left_eye, 0.03f, 0.07f, 0.08f);
  set(Bone::right_eye, -0.03f, 0.07f, 0.08f);
  set(Bone::jaw, 0.0f, 0.0f, 0.05f);
  for (int side = 0; side < 2; ++side) {
    const float sx = side == 0 ? 1.0f : -1.0f;  // left is +X
    const int leg = side == 0 ? index(Bone::left_upper_leg) : index(Bone::right_upper_leg);
    s.rest_offset[leg + 0] = {0.09f * sx, -0.05f, 0.0f};
    s.rest_offset[leg + 1] = {0.0f, -0.42f, 0.0f};
    s.rest_offset[leg + 2] = {0.0f, -0.41f, 0.0f};
    s.rest_offset[leg + 3] = {0.0f, -0.07f, 0.12f};
    const int arm = side == 0 ? index(Bone::left_shoulder) : index(Bone::right_shoulder);
    s.rest_offset[arm + 0] = {0.03f * sx, 0.10f, 0.0f};
    s.rest_offset[arm + 1] = {0.12f * sx, 0.0f, 0.0f};
    s.rest_offset[arm + 2] = {0.28f * sx, 0.0f, 0.0f};
    s.rest_offset[arm + 3] = {0.25f * sx, 0.0f, 0.0f};
    // Fingers: thumb (metacarpal, proximal, distal) then index, middle, ring, little.
    const int hand = arm + 4;
    s.rest_offset[hand + 0] = {0.02f * sx, -0.01f, 0.03f};
    s.rest_offset[hand + 1] = {0.03f * sx, 0.0f, 0.01f};
    s.rest_offset[hand + 2] = {0.03f * sx, 0.0f, 0.0f};
    const float z[4] = {0.025f, 0.008f, -0.008f, -0.025f};
    for (int finger = 0; finger < 4; ++finger) {
      const int base = hand + 3 + finger * 3;
      s.rest_offset[base + 0] = {0.08f * sx, 0.0f, z[finger]};
      s.rest_offset[base + 1] = {0.035f * sx, 0.0f, 0.0f};
      s.rest_offset[base + 2] = {0.025f * sx, 0.0f, 0.0f};
    }
  }
  return s;
}

}  // namespace

const Skeleton& Skeleton::default_humanoid() {
  static const Skeleton skeleton = make_default_humanoid();
  return skeleton;
}

void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<ModelTransform, kBoneCount> out) {
  out[0].rotation = pose.rotation[0];
  out[0].translation = pose.root_translation + skeleton.rest_offset[0];
  for (int i = 1; i < kBoneCount; ++i) {
    const ModelTransform& p = out[index(*parent(static_cast<Bone>(i)))];
    out[i].rotation = p.rotation * pose.rotation[i];
    out[i].translation = p.translation + p.rotation * skeleton.rest_offset[i];
  }
}

void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<glm::mat4, kBoneCount> out) {
  std::array<ModelTransform, kBoneCount> model;
  local_to_model(skeleton, pose, model);
  for (int i = 0; i < kBoneCount; ++i) {
    out[i] = glm::mat4_cast(model[i].rotation);
    out[i][3] = glm::vec4(model[i].translation, 1.0f);
  }
}

}  // namespace rhp::body
