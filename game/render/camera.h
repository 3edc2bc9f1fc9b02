// game::render — a look-at camera with a perspective lens, and projecting world
// points to pixels the way read_pixels() lays them out (x right, y down from the
// top row), so tests and tools can ask where something lands on screen.
#pragma once

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <optional>

namespace game::render {

// World frame: metres, +Y up. A figure faces +Z in its own frame.
struct Camera {
  glm::vec3 eye{0.0f, 1.6f, 5.0f};
  glm::vec3 target{0.0f, 1.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 50.0f;
  float near_plane = 0.1f;
  float far_plane = 100.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;  // aspect = width / height
};

// Pixel position (x right, y down from the top row, pixel centres at +0.5) of a
// world point on a width x height image, or nullopt when it is behind the eye.
// Points off screen still get coordinates (outside 0..width / 0..height).
std::optional<glm::vec2> to_pixels(const Camera& camera, int width, int height, glm::vec3 world);

}  // namespace game::render
