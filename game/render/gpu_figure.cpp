#include "game/render/gpu_figure.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <cstddef>
#include <glm/geometric.hpp>
#include <limits>
#include <span>
#include <utility>

#include "game/render/gl_program.h"
#include "rhp/figure/palette.h"

namespace game::render {
namespace {

// The vertex layout the figure shader reads (attribute locations 0..3).
struct Vertex {
  glm::vec3 position;
  glm::vec3 normal;
  std::uint16_t joints[4];
  glm::vec4 weights;
};
static_assert(sizeof(Vertex) == 48);

// Joint indices are 16-bit in the vertex and address a block of 2J+1 matrices.
constexpr std::size_t kMaxGpuJoints = (std::numeric_limits<std::uint16_t>::max() - 1) / 2;

// Smooth normals from the triangles when the file has none.
std::vector<glm::vec3> normals_or_computed(std::span<const glm::vec3> positions,
                                           std::span<const glm::vec3> normals,
                                           std::span<const std::uint32_t> indices) {
  if (normals.size() == positions.size()) return {normals.begin(), normals.end()};
  std::vector<glm::vec3> out(positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::vec3& a = positions[indices[t]];
    const glm::vec3& b = positions[indices[t + 1]];
    const glm::vec3& c = positions[indices[t + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);
    for (std::size_t k = 0; k < 3; ++k) out[indices[t + k]] += n;
  }
  for (glm::vec3& n : out) n = glm::length(n) > 1e-12f ? glm::normalize(n) : glm::vec3(0.0f, 1.0f, 0.0f);
  return out;
}

glm::vec4 material_color(const rhp::figure::Figure& figure, std::int32_t material) {
  if (material < 0 || static_cast<std::size_t>(material) >= figure.materials().size()) return glm::vec4(0.8f);
  return figure.materials()[static_cast<std::size_t>(material)].base_color_factor;
}

// One mesh's triangles, offset to where its vertices start in the shared buffer.
void append_submesh(const std::vector<std::uint32_t>& mesh_indices, std::uint32_t base, glm::vec4 color,
                    std::vector<std::uint32_t>& indices, std::vector<GpuSubmesh>& submeshes) {
  GpuSubmesh sub;
  sub.first_index = static_cast<std::uint32_t>(indices.size());
  sub.index_count = static_cast<std::uint32_t>(mesh_indices.size());
  sub.base_color = color;
  for (std::uint32_t i : mesh_indices) indices.push_back(base + i);
  if (sub.index_count > 0) submeshes.push_back(sub);
}

}  // namespace

GpuFigure::GpuFigure(GpuFigure&& other) noexcept
    : vao_(std::exchange(other.vao_, 0)),
      vbo_(std::exchange(other.vbo_, 0)),
      ibo_(std::exchange(other.ibo_, 0)),
      joint_count_(other.joint_count_),
      rest_min_(other.rest_min_),
      rest_max_(other.rest_max_),
      submeshes_(std::move(other.submeshes_)) {}

GpuFigure& GpuFigure::operator=(GpuFigure&& other) noexcept {
  if (this != &other) {
    release();
    vao_ = std::exchange(other.vao_, 0);
    vbo_ = std::exchange(other.vbo_, 0);
    ibo_ = std::exchange(other.ibo_, 0);
    joint_count_ = other.joint_count_;
    rest_min_ = other.rest_min_;
    rest_max_ = other.rest_max_;
    submeshes_ = std::move(other.submeshes_);
  }
  return *this;
}

GpuFigure::~GpuFigure() { release(); }

void GpuFigure::release() {
  if (vao_ != 0) glDeleteVertexArrays(1, &vao_);
  if (vbo_ != 0) glDeleteBuffers(1, &vbo_);
  if (ibo_ != 0) glDeleteBuffers(1, &ibo_);
  vao_ = vbo_ = ibo_ = 0;
}

rhp::Expected<GpuFigure> GpuFigure::create(const rhp::figure::Figure& figure) {
  const std::string who = "render: figure '" + figure.name() + "': ";
  const std::size_t joints = figure.joints().size();
  if (joints == 0) return rhp::fail(who + "has no joints; a figure needs at least a root joint to be placed");
  if (joints > kMaxGpuJoints) {
    return rhp::fail(who + std::to_string(joints) + " joints, more than the " +
                     std::to_string(kMaxGpuJoints) + " the renderer handles");
  }

  std::vector<glm::mat4> models(joints);
  std::vector<glm::mat4> palette(joints);
  rhp::figure::rest_joint_models(figure, models);
  rhp::figure::skinning_palette(figure, models, palette);

  std::vector<Vertex> vertices;
  std::vector<std::uint32_t> indices;
  GpuFigure out;
  out.joint_count_ = joints;
  glm::vec3 lo(std::numeric_limits<float>::max());
  glm::vec3 hi(std::numeric_limits<float>::lowest());

  for (const rhp::figure::SkinnedMesh& mesh : figure.skinned_meshes()) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    const std::vector<glm::vec3> normals = normals_or_computed(mesh.positions, mesh.normals, mesh.indices);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      Vertex vx{};
      vx.position = mesh.positions[v];
      vx.normal = normals[v];
      glm::vec4 w = mesh.weights[v];
      for (std::size_t k = 0; k < 4; ++k) vx.joints[k] = mesh.joints[v][k];
      // All-zero weights (allowed by glTF for unskinned vertices) follow the first joint.
      if (w.x + w.y + w.z + w.w <= 0.0f) w = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
      vx.weights = w;
      glm::mat4 skin(0.0f);
      for (int k = 0; k < 4; ++k) skin += w[k] * palette[vx.joints[k]];
      const glm::vec3 p = glm::vec3(skin * glm::vec4(vx.position, 1.0f));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
      vertices.push_back(vx);
    }
    append_submesh(mesh.indices, base, material_color(figure, mesh.material), indices, out.submeshes_);
  }

  for (const rhp::figure::RigidMesh& mesh : figure.rigid_meshes()) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    const bool on_root = mesh.joint < 0 || static_cast<std::size_t>(mesh.joint) >= joints;
    // Matrix block: [palette | joint models | identity].
    const auto slot =
        static_cast<std::uint16_t>(on_root ? 2 * joints : joints + static_cast<std::size_t>(mesh.joint));
    const glm::mat4 model = on_root ? glm::mat4(1.0f) : models[static_cast<std::size_t>(mesh.joint)];
    const std::vector<glm::vec3> normals = normals_or_computed(mesh.positions, mesh.normals, mesh.indices);
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      Vertex vx{};
      vx.position = mesh.positions[v];
      vx.normal = normals[v];
      vx.joints[0] = vx.joints[1] = vx.joints[2] = vx.joints[3] = slot;
      vx.weights = glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
      const glm::vec3 p = glm::vec3(model * glm::vec4(vx.position, 1.0f));
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
      vertices.push_back(vx);
    }
    append_submesh(mesh.indices, base, material_color(figure, mesh.material), indices, out.submeshes_);
  }
  if (indices.empty()) return rhp::fail(who + "has no triangles to draw");
  out.rest_min_ = lo;
  out.rest_max_ = hi;

  glGenVertexArrays(1, &out.vao_);
  glGenBuffers(1, &out.vbo_);
  glGenBuffers(1, &out.ibo_);
  glBindVertexArray(out.vao_);
  glBindBuffer(GL_ARRAY_BUFFER, out.vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)), vertices.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, out.ibo_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)),
               indices.data(), GL_STATIC_DRAW);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<void*>(offsetof(Vertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, normal)));
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_SHORT, stride, reinterpret_cast<void*>(offsetof(Vertex, joints)));
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(Vertex, weights)));
  glBindVertexArray(0);
  if (rhp::Status s = detail::check_gl("uploading figure '" + figure.name() + "'"); !s) return s.error();
  return out;
}

}  // namespace game::render
