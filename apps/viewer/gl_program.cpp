#include "gl_program.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace framesim::viewer {

namespace {

/// The driver's log of a shader or a program (glGetShaderiv / glGetShaderInfoLog or the program pair).
template <typename GetIv, typename GetLog>
std::string info_log(GLuint object, GetIv get_iv, GetLog get_log) {
  GLint length = 0;
  get_iv(object, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)), '\0');
  get_log(object, length, nullptr, log.data());
  return log.data();
}

GLuint compile(const std::string& name, GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok == 0) {
    const std::string log = info_log(shader, glGetShaderiv, glGetShaderInfoLog);
    glDeleteShader(shader);
    throw std::runtime_error(name + (kind == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                             " shader does not compile: " + log);
  }
  return shader;
}

} // namespace

GlProgram::GlProgram(const std::string& name, const char* vertex_source, const char* fragment_source) {
  const GLuint vertex = compile(name, GL_VERTEX_SHADER, vertex_source);
  const GLuint fragment = compile(name, GL_FRAGMENT_SHADER, fragment_source);
  m_program = glCreateProgram();
  glAttachShader(m_program, vertex);
  glAttachShader(m_program, fragment);
  glLinkProgram(m_program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint ok = 0;
  glGetProgramiv(m_program, GL_LINK_STATUS, &ok);
  if (ok == 0) {
    const std::string log = info_log(m_program, glGetProgramiv, glGetProgramInfoLog);
    glDeleteProgram(m_program);
    throw std::runtime_error(name + " program does not link: " + log);
  }
}

GlProgram::~GlProgram() {
  glDeleteProgram(m_program);
}

void GlProgram::set(const char* uniform, const Eigen::Matrix4f& value) const {
  glUniformMatrix4fv(glGetUniformLocation(m_program, uniform), 1, GL_FALSE, value.data());
}
void GlProgram::set(const char* uniform, const Eigen::Vector3f& value) const {
  glUniform3fv(glGetUniformLocation(m_program, uniform), 1, value.data());
}
void GlProgram::set(const char* uniform, float value) const {
  glUniform1f(glGetUniformLocation(m_program, uniform), value);
}

} // namespace framesim::viewer
