#include "rhp/figure/palette.h"

#include <glm/gtc/matrix_transform.hpp>

#include "rhp/core/assert.h"

namespace rhp::figure {

void rest_joint_models(const Figure& figure, std::span<glm::mat4> out) {
  const auto joints = figure.joints();
  RHP_ASSERT(out.size() == joints.size(), "rest_joint_models: one matrix per joint");
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    glm::mat4 local = glm::translate(glm::mat4(1.0f), joint.translation) * glm::mat4_cast(joint.rotation);
    local = glm::scale(local, joint.scale);
    out[j] = joint.parent == kNoParent ? local : out[static_cast<std::size_t>(joint.parent)] * local;
  }
}

void skinning_palette(const Figure& figure, std::span<const glm::mat4> joint_models,
                      std::span<glm::mat4> palette) {
  const auto joints = figure.joints();
  RHP_ASSERT(joint_models.size() == joints.size(), "skinning_palette: one joint model per joint");
  RHP_ASSERT(palette.size() == joints.size(), "skinning_palette: one palette entry per joint");
  for (std::size_t j = 0; j < joints.size(); ++j) palette[j] = joint_models[j] * joints[j].inverse_bind;
}

}  // namespace rhp::figure
