#include "game/render/gl_program.h"

#include <cstdio>
#include <vector>

namespace game::render::detail {

std::string gl_error_name(GLenum error) {
  switch (error) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default: {
      char buf[16];
      std::snprintf(buf, sizeof buf, "0x%04x", static_cast<unsigned>(error));
      return buf;
    }
  }
}

rhp::Status check_gl(std::string_view where) {
  const GLenum first = glGetError();
  if (first == GL_NO_ERROR) return {};
  while (glGetError() != GL_NO_ERROR) {
  }
  return rhp::fail("render: GL error " + gl_error_name(first) + " " + std::string(where));
}

namespace {

std::string shader_log(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
  return log.data();
}

std::string program_log(GLuint program) {
  GLint length = 0;
  glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
  return log.data();
}

rhp::Expected<GLuint> compile(std::string_view name, GLenum stage, std::string_view source) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.data();
  const GLint length = static_cast<GLint>(source.size());
  glShaderSource(shader, 1, &text, &length);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = shader_log(shader);
    glDeleteShader(shader);
    return rhp::fail("render: " + std::string(name) + (stage == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                     " shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

Program& Program::operator=(Program&& other) noexcept {
  if (this != &other) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = other.id_;
    other.id_ = 0;
  }
  return *this;
}

Program::~Program() {
  if (id_ != 0) glDeleteProgram(id_);
}

rhp::Expected<Program> Program::build(std::string_view name, std::string_view vertex_source,
                                      std::string_view fragment_source) {
  rhp::Expected<GLuint> vs = compile(name, GL_VERTEX_SHADER, vertex_source);
  if (!vs) return vs.error();
  rhp::Expected<GLuint> fs = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  if (!fs) {
    glDeleteShader(*vs);
    return fs.error();
  }
  const GLuint program = glCreateProgram();
  glAttachShader(program, *vs);
  glAttachShader(program, *fs);
  glLinkProgram(program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = program_log(program);
    glDeleteProgram(program);
    return rhp::fail("render: " + std::string(name) + " program does not link: " + log);
  }
  return Program(program);
}

}  // namespace game::render::detail
