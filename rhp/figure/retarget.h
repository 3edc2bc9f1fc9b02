// rhp::figure — plays a normalised humanoid Pose on a figure's own skeleton,
// whatever its rest pose (VRM's normalised-rotation method, paper 4.3).
//
// A Pose's rotations are in the normalised frame: with every rotation at
// identity the body is in T-pose, faces +Z, its left is +X, and each bone's
// frame is aligned with the model axes. Let R_b be bone b's model-space
// rotation in that frame (the product of the pose's rotations from hips down)
// and W_j the rest model-space rotation of the joint j that plays b. Then j's
// posed model rotation is
//
//     Q_j = R_b · C_j · W_j
//
// where C_j turns j's rest bone direction onto the T-pose direction of b (for
// a humanoid in A-pose, the arms come up 45° at identity; identity when the
// figure already is in T-pose, and off for creatures, whose motion models are
// authored for their own rest). The joint's local rotation follows from its
// actual parent's posed rotation, so joints the map leaves out keep their rest
// local transform and ride along. A bone the figure lacks (no chest, no neck)
// needs nothing: R of its mapped descendants already contains its rotation,
// so the motion folds into the neighbour. The hips translation is scaled by
// the figure's hip height over the normalised skeleton's. VRM 0.x files face
// −Z: their whole skeleton is turned 180° about Y first.
#pragma once

#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "rhp/body/pose.h"
#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"
#include "rhp/figure/humanoid_map.h"

namespace rhp::figure {

struct RetargetOptions {
  // Turn limbs whose rest direction differs from the T-pose onto it (C_j above).
  bool align_limbs_to_t_pose = true;
  // The skeleton the poses were made for; nullptr: body::Skeleton::default_humanoid().
  const body::Skeleton* normalised = nullptr;
};

class Retargeter {
 public:
  // Needs the hips mapped (the root of every humanoid chain); other bones may
  // be missing. Errors name the figure.
  static Expected<Retargeter> create(const Figure& figure, const HumanoidMap& map,
                                     RetargetOptions options = {});

  std::size_t joint_count() const { return joints_.size(); }
  // The bone playing each joint (kNone for joints no bone drives).
  std::int32_t bone_of_joint(std::size_t joint) const { return joints_[joint].bone; }

  // Each joint's model-space matrix for `pose` (out.size() == joint_count()),
  // ready for skinning_palette(). Allocates nothing. Not thread-safe: one
  // Retargeter per avatar.
  void apply(const body::Pose& pose, std::span<glm::mat4> joint_models);

 private:
  struct JointPlan {
    std::int32_t parent = kNoParent;
    std::int32_t bone = kNone;
    glm::vec3 translation{0.0f};
    glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    glm::vec3 scale{1.0f};
    glm::quat driven_rest{1.0f, 0.0f, 0.0f, 0.0f};  // C_j · W_j (oriented)
  };

  Retargeter() = default;

  std::vector<JointPlan> joints_;
  std::vector<glm::quat> world_rotation_;  // scratch, one per joint
  glm::quat orientation_{1.0f, 0.0f, 0.0f, 0.0f};
  const body::Skeleton* skeleton_ = nullptr;
  std::int32_t hips_joint_ = kNone;
  glm::vec3 hips_rest_position_{0.0f};  // oriented model space
  float root_scale_ = 1.0f;
};

}  // namespace rhp::figure
