#pragma once
/// Draws the viewer's scene with OpenGL 3.3 core: the lit, colour-mapped surface, lines (rest wireframe, frame
/// axes, the drag spring) and points (samples), into an off-screen framebuffer that screenshots read back.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <epoxy/gl.h>

#include "framesim/io/raster_image.hpp"
#include "gl_program.hpp"

namespace framesim::viewer {

/// A coloured line segment list or point list in world coordinates.
struct Lines {
  std::vector<Eigen::Vector3f> points; ///< pairs for lines
  std::vector<Eigen::Vector3f> colours;
};

class SceneRenderer {
public:
  /// Needs a current OpenGL 3.3 core context; throws std::runtime_error when a shader or the framebuffer fails.
  SceneRenderer();
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// The triangles of the surface (once; vertex count fixed from then on).
  void set_triangles(const std::vector<std::array<std::int32_t, 3>>& triangles);
  /// Per-vertex positions (metres), unit normals and sRGB colours in [0, 1].
  void set_surface(const std::vector<Eigen::Vector3d>& positions, const std::vector<Eigen::Vector3d>& normals,
                   const std::vector<Eigen::Vector3f>& colours);
  void set_lines(const Lines& lines);
  void set_points(const Lines& points);

  /// Binds the off-screen framebuffer of `width` × `height` pixels (resized when needed) and clears it.
  void begin(int width, int height);
  /// Draws surface, lines and points with the camera matrices; `eye` (metres) for the specular highlight.
  void draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const Eigen::Vector3f& eye,
            bool wireframe_surface);
  /// Copies the off-screen picture to the window's framebuffer.
  void present(int window_width, int window_height) const;
  /// The off-screen picture, top row first, RGB.
  [[nodiscard]] io::RasterImage read_pixels() const;

private:
  std::unique_ptr<GlProgram> m_surface_program;
  std::unique_ptr<GlProgram> m_line_program;
  GLuint m_surface_vao = 0, m_surface_vbo = 0, m_surface_ebo = 0;
  GLuint m_line_vao = 0, m_line_vbo = 0;
  GLuint m_point_vao = 0, m_point_vbo = 0;
  GLsizei m_index_count = 0, m_line_count = 0, m_point_count = 0;
  GLuint m_fbo = 0, m_colour = 0, m_depth = 0;
  int m_width = 0, m_height = 0;
};

} // namespace framesim::viewer
