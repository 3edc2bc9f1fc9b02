// game::render (private) — compiling and linking GLSL programs with their logs
// turned into errors, and GL error codes turned into names.
#pragma once

#include <epoxy/gl.h>

#include <string>
#include <string_view>

#include "rhp/core/expected.h"

namespace game::render::detail {

// "GL_INVALID_OPERATION" and so on; hex for codes it does not know.
std::string gl_error_name(GLenum error);
// Error "render: GL error <name> <where>" when glGetError reports one.
rhp::Status check_gl(std::string_view where);

// A linked program, owned. Move-only.
class Program {
 public:
  // Compiles and links; the error names `name` and carries the driver's log.
  static rhp::Expected<Program> build(std::string_view name, std::string_view vertex_source,
                                      std::string_view fragment_source);
  Program() = default;
  Program(Program&& other) noexcept : id_(other.id_) { other.id_ = 0; }
  Program& operator=(Program&& other) noexcept;
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;
  ~Program();

  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  explicit Program(GLuint id) : id_(id) {}
  GLuint id_ = 0;
};

}  // namespace game::render::detail
