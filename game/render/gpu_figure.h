// game::render — a Figure's meshes on the GPU. Skinned and rigid meshes share one
// vertex buffer (position, normal, 4 joint indices, 4 weights) and are skinned in
// the vertex shader against a per-avatar block of matrices the renderer uploads
// each frame: [palette (J) | joint models (J) | identity]. A rigid mesh's
// vertices point at its joint's model matrix (or the identity when it rides on
// the model root), so both kinds draw with one shader and one pass.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <vector>

#include "rhp/core/expected.h"
#include "rhp/figure/figure.h"

namespace game::render {

// One draw call: a range of the shared index buffer with one material colour.
struct GpuSubmesh {
  std::uint32_t first_index = 0;
  std::uint32_t index_count = 0;
  glm::vec4 base_color{1.0f};
};

// Owns the GL buffers (VAO, VBO, IBO). Move-only; must be destroyed while the
// Context it was made with is alive and current.
class GpuFigure {
 public:
  // Uploads `figure` (not kept). Needs a current Context. Fails, with the figure's
  // name in the message, on a figure with no triangles or too many joints, or
  // when GL reports an error.
  static rhp::Expected<GpuFigure> create(const rhp::figure::Figure& figure);

  GpuFigure(GpuFigure&& other) noexcept;
  GpuFigure& operator=(GpuFigure&& other) noexcept;
  GpuFigure(const GpuFigure&) = delete;
  GpuFigure& operator=(const GpuFigure&) = delete;
  ~GpuFigure();

  std::size_t joint_count() const { return joint_count_; }
  // Axis-aligned bounds of all meshes in the rest pose, in the figure's frame.
  glm::vec3 rest_min() const { return rest_min_; }
  glm::vec3 rest_max() const { return rest_max_; }
  const std::vector<GpuSubmesh>& submeshes() const { return submeshes_; }

  // GL object names, for the renderer.
  unsigned vertex_array() const { return vao_; }

 private:
  GpuFigure() = default;
  void release();

  unsigned vao_ = 0;
  unsigned vbo_ = 0;
  unsigned ibo_ = 0;
  std::size_t joint_count_ = 0;
  glm::vec3 rest_min_{0.0f};
  glm::vec3 rest_max_{0.0f};
  std::vector<GpuSubmesh> submeshes_;
};

// Matrices per avatar in the renderer's block: palette, joint models, identity.
inline std::size_t matrix_block_size(std::size_t joint_count) { return 2 * joint_count + 1; }

}  // namespace game::render
