// rhp::body — postures and the skeleton they pose. A Pose is a local rotation
// per humanoid bone plus the root (hips) translation; a Skeleton holds each
// bone's rest offset from its parent. Rotations are in VRM's normalised frame:
// identity for every bone is the T-pose, the figure faces +Z, its left is +X.
#pragma once

#include <array>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <span>

#include "rhp/body/humanoid.h"

namespace rhp::body {

struct Pose {
  // Default: the T-pose at the origin (glm leaves a quat uninitialised otherwise).
  std::array<glm::quat, kBoneCount> rotation = identity_rotations();
  glm::vec3 root_translation{0.0f};

  // T-pose at the origin.
  static Pose identity() { return Pose(); }
  static std::array<glm::quat, kBoneCount> identity_rotations() {
    std::array<glm::quat, kBoneCount> r{};
    r.fill(glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
    return r;
  }
  glm::quat& operator[](Bone b) { return rotation[index(b)]; }
  const glm::quat& operator[](Bone b) const { return rotation[index(b)]; }
};

// Rest offsets of each bone's origin from its parent's, in the parent's frame
// (for hips: from the model origin). Immutable runtime data.
struct Skeleton {
  std::array<glm::vec3, kBoneCount> rest_offset{};

  // A 1.7 m human in T-pose, used by the default avatar and the benchmarks.
  static const Skeleton& default_humanoid();
};

// Rigid transform (rotation + translation) of a bone in model space.
struct ModelTransform {
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 translation{0.0f};
};

// Local-to-model for every bone in one forward pass (parents precede children).
// Writes `out` (caller-owned, kBoneCount entries); allocates nothing.
void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<ModelTransform, kBoneCount> out);
// The same, as column-major 4x4 matrices (what a skinning palette wants).
void local_to_model(const Skeleton& skeleton, const Pose& pose, std::span<glm::mat4, kBoneCount> out);

// Local-to-model that recomputes only what changed since the last call: bones
// whose local rotation differs bit for bit from the previous pose, and their
// descendants (a root translation change dirties everything). An avatar that
// is pointing leaves its legs, head and other hand alone, so most frames
// redo a third of the skeleton. Results are identical to local_to_model().
class IncrementalLocalToModel {
 public:
  // The first update() computes every bone.
  IncrementalLocalToModel() = default;

  // Updates and returns the model transforms for `pose`. `skeleton` must be
  // the same on every call (call reset() to change it). No allocation.
  std::span<const ModelTransform, kBoneCount> update(const Skeleton& skeleton, const Pose& pose);
  // Forgets the previous pose: the next update() computes every bone.
  void reset() { valid_ = false; }
  // Bones the last update() recomputed.
  BoneMask last_recomputed() const { return last_recomputed_; }
  std::span<const ModelTransform, kBoneCount> model() const { return model_; }

 private:
  Pose previous_{};
  std::array<ModelTransform, kBoneCount> model_{};
  BoneMask last_recomputed_ = 0;
  bool valid_ = false;
};

}  // namespace rhp::body
