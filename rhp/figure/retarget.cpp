#include "rhp/figure/retarget.h"

#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>
#include <optional>

#include "rhp/core/assert.h"
#include "rhp/figure/palette.h"

namespace rhp::figure {

namespace {

using body::Bone;

// The bone a limb bone points at: its first child in the humanoid hierarchy,
// except that a hand points along its middle finger, not its thumb.
std::optional<Bone> tail_of(Bone b) {
  if (b == Bone::left_hand) return Bone::left_middle_proximal;
  if (b == Bone::right_hand) return Bone::right_middle_proximal;
  for (int c = body::index(b) + 1; c < body::kBoneCount; ++c) {
    if (body::parent(static_cast<Bone>(c)) == b) return static_cast<Bone>(c);
  }
  return std::nullopt;
}

bool is_limb(Bone b) {
  switch (body::part_of(b)) {
    case body::BodyPart::left_arm:
    case body::BodyPart::right_arm:
    case body::BodyPart::left_hand:
    case body::BodyPart::right_hand:
    case body::BodyPart::left_leg:
    case body::BodyPart::right_leg:
      return true;
    default:
      return false;
  }
}

// The rotation taking unit direction `from` onto `to` by the shortest arc.
glm::quat arc(glm::vec3 from, glm::vec3 to) {
  return glm::rotation(glm::normalize(from), glm::normalize(to));
}

constexpr float kMinBoneLength = 1e-5f;

// translate(t) · rotate(q) · scale(s), written out (no matrix products).
glm::mat4 trs(glm::vec3 t, glm::quat q, glm::vec3 s) {
  const glm::mat3 r = glm::mat3_cast(q);
  return glm::mat4(glm::vec4(r[0] * s.x, 0.0f), glm::vec4(r[1] * s.y, 0.0f), glm::vec4(r[2] * s.z, 0.0f),
                   glm::vec4(t, 1.0f));
}

}  // namespace

Expected<Retargeter> Retargeter::create(const Figure& figure, const HumanoidMap& map,
                                        RetargetOptions options) {
  const auto joints = figure.joints();
  if (map[Bone::hips] == kNone) return fail(figure.name() + ": cannot retarget: no joint plays the hips");
  for (int b = 0; b < body::kBoneCount; ++b) {
    const std::int32_t j = map.joint[static_cast<std::size_t>(b)];
    if (j != kNone && (j < 0 || static_cast<std::size_t>(j) >= joints.size()))
      return fail(figure.name() + ": cannot retarget: bone " +
                  std::string(body::vrm_name(static_cast<Bone>(b))) + " maps to joint " + std::to_string(j) +
                  ", outside the skeleton's " + std::to_string(joints.size()) + " joints");
  }

  Retargeter r;
  r.skeleton_ = options.normalised != nullptr ? options.normalised : &body::Skeleton::default_humanoid();
  r.orientation_ = map.vrm0_facing_minus_z ? glm::angleAxis(glm::pi<float>(), glm::vec3(0.0f, 1.0f, 0.0f))
                                           : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  r.joints_.resize(joints.size());
  r.world_rotation_.resize(joints.size());

  // Rest model space of the figure, turned to face +Z.
  std::vector<glm::mat4> rest(joints.size());
  rest_joint_models(figure, rest);
  std::vector<glm::quat> rest_world(joints.size());
  std::vector<glm::vec3> rest_position(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const glm::quat parent_world =
        joint.parent == kNoParent ? r.orientation_ : rest_world[static_cast<std::size_t>(joint.parent)];
    rest_world[j] = glm::normalize(parent_world * joint.rotation);
    rest_position[j] = r.orientation_ * glm::vec3(rest[j][3]);
    JointPlan& plan = r.joints_[j];
    plan.parent = joint.parent;
    plan.translation = joint.translation;
    plan.rotation = joint.rotation;
    plan.scale = joint.scale;
  }

  // The normalised skeleton's T-pose positions, for bone directions and height.
  std::array<body::ModelTransform, body::kBoneCount> t_pose{};
  body::local_to_model(*r.skeleton_, body::Pose::identity(), t_pose);

  // Corrections compose down each limb: a child is first turned with its
  // parent's correction and then by whatever arc is left, so an arm that is
  // rigidly lowered is raised as one piece, without twisting the hand.
  std::array<glm::quat, body::kBoneCount> correction{};
  correction.fill(glm::quat(1.0f, 0.0f, 0.0f, 0.0f));
  for (int b = 0; b < body::kBoneCount; ++b) {
    const Bone bone = static_cast<Bone>(b);
    const std::optional<Bone> parent = body::parent(bone);
    if (parent)
      correction[static_cast<std::size_t>(b)] = correction[static_cast<std::size_t>(body::index(*parent))];
    const std::int32_t j = map[bone];
    if (j == kNone) continue;
    JointPlan& plan = r.joints_[static_cast<std::size_t>(j)];
    plan.bone = b;
    glm::quat& c = correction[static_cast<std::size_t>(b)];
    if (options.align_limbs_to_t_pose && is_limb(bone)) {
      // Follow the chain to the first bone the figure has (a missing lower arm: aim at the hand).
      std::optional<Bone> tail = tail_of(bone);
      while (tail && map[*tail] == kNone) tail = tail_of(*tail);
      if (tail) {
        const glm::vec3 figure_dir = c * (rest_position[static_cast<std::size_t>(map[*tail])] -
                                          rest_position[static_cast<std::size_t>(j)]);
        const glm::vec3 t_pose_dir = t_pose[static_cast<std::size_t>(body::index(*tail))].translation -
                                     t_pose[static_cast<std::size_t>(b)].translation;
        if (glm::length(figure_dir) > kMinBoneLength && glm::length(t_pose_dir) > kMinBoneLength)
          c = glm::normalize(arc(figure_dir, t_pose_dir) * c);
      }
    }
    plan.driven_rest = glm::normalize(c * rest_world[static_cast<std::size_t>(j)]);
  }

  r.hips_joint_ = map[Bone::hips];
  r.hips_rest_position_ = rest_position[static_cast<std::size_t>(r.hips_joint_)];
  const float normalised_height = t_pose[static_cast<std::size_t>(body::index(Bone::hips))].translation.y;
  if (normalised_height > kMinBoneLength && r.hips_rest_position_.y > kMinBoneLength)
    r.root_scale_ = r.hips_rest_position_.y / normalised_height;
  return r;
}

void Retargeter::apply(const body::Pose& pose, std::span<glm::mat4> joint_models) {
  RHP_ASSERT(joint_models.size() == joints_.size(), "Retargeter::apply: one matrix per joint");
  std::array<body::ModelTransform, body::kBoneCount> bones{};
  body::local_to_model(*skeleton_, pose, bones);
  const glm::mat4 root_frame = glm::mat4_cast(orientation_);

  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const JointPlan& plan = joints_[j];
    const bool root = plan.parent == kNoParent;
    const std::size_t p = root ? 0 : static_cast<std::size_t>(plan.parent);
    const glm::quat parent_rotation = root ? orientation_ : world_rotation_[p];
    const glm::mat4& parent_model = root ? root_frame : joint_models[p];

    glm::quat local_rotation = plan.rotation;
    glm::vec3 local_translation = plan.translation;
    if (plan.bone != kNone) {
      const glm::quat target = bones[static_cast<std::size_t>(plan.bone)].rotation * plan.driven_rest;
      local_rotation = glm::normalize(glm::inverse(parent_rotation) * target);
      if (static_cast<std::int32_t>(j) == hips_joint_) {
        const glm::vec3 target_position = hips_rest_position_ + pose.root_translation * root_scale_;
        local_translation = glm::vec3(glm::inverse(parent_model) * glm::vec4(target_position, 1.0f));
      }
    }
    world_rotation_[j] = glm::normalize(parent_rotation * local_rotation);
    joint_models[j] = parent_model * trs(local_translation, local_rotation, plan.scale);
  }
}

}  // namespace rhp::figure
