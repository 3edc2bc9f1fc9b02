// rhp::figure — from joint poses to what the GPU skins with. A posed figure is
// one model-space matrix per joint (parent-first, as Figure::joints()); the
// skinning palette is that matrix times the joint's inverse bind matrix, so a
// vertex in bind space lands where the posed joints put it. Rigid meshes ride
// on their joint's model matrix directly. Nothing here allocates.
#pragma once

#include <glm/mat4x4.hpp>
#include <span>

#include "rhp/figure/figure.h"

namespace rhp::figure {

// Model-space matrix of every joint in the figure's rest pose.
// `out.size()` must equal `figure.joints().size()`.
void rest_joint_models(const Figure& figure, std::span<glm::mat4> out);

// palette[j] = joint_models[j] * inverse_bind[j]; all three sizes equal.
void skinning_palette(const Figure& figure, std::span<const glm::mat4> joint_models,
                      std::span<glm::mat4> palette);

}  // namespace rhp::figure
