#pragma once
/// An OpenGL 3.3 core shader program compiled from vertex and fragment sources (epoxy entry points).
#include <string>

#include <Eigen/Core>
#include <epoxy/gl.h>

namespace framesim::viewer {

class GlProgram {
public:
  /// Compiles and links; throws std::runtime_error with the driver's log naming `name` on failure.
  GlProgram(const std::string& name, const char* vertex_source, const char* fragment_source);
  ~GlProgram();
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;

  void use() const { glUseProgram(m_program); }
  void set(const char* uniform, const Eigen::Matrix4f& value) const;
  void set(const char* uniform, const Eigen::Vector3f& value) const;
  void set(const char* uniform, float value) const;

private:
  GLuint m_program = 0;
};

} // namespace framesim::viewer
