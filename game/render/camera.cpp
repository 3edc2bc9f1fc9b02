#include "game/render/camera.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>

namespace game::render {

glm::mat4 Camera::view() const { return glm::lookAt(eye, target, up); }

glm::mat4 Camera::projection(float aspect) const {
  return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane);
}

std::optional<glm::vec2> to_pixels(const Camera& camera, int width, int height, glm::vec3 world) {
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  const glm::vec4 clip = camera.projection(aspect) * camera.view() * glm::vec4(world, 1.0f);
  if (clip.w <= 1e-6f) return std::nullopt;
  const float nx = clip.x / clip.w;
  const float ny = clip.y / clip.w;
  return glm::vec2((nx * 0.5f + 0.5f) * static_cast<float>(width),
                   (0.5f - ny * 0.5f) * static_cast<float>(height));
}

}  // namespace game::render
