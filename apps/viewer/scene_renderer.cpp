#include "scene_renderer.hpp"

#include <stdexcept>

namespace framesim::viewer {

namespace {

// Two-sided Blinn–Phong with a head light (the light sits at the eye), in world space.
const char* SURFACE_VERTEX = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
out vec3 world_position;
out vec3 world_normal;
out vec3 vertex_colour;
void main() {
  world_position = position;
  world_normal = normal;
  vertex_colour = colour;
  gl_Position = projection * view * vec4(position, 1.0);
}
)";

const char* SURFACE_FRAGMENT = R"(#version 330 core
in vec3 world_position;
in vec3 world_normal;
in vec3 vertex_colour;
uniform vec3 eye;
out vec4 fragment;
void main() {
  vec3 v = normalize(eye - world_position);
  vec3 n = length(world_normal) > 0.0 ? normalize(world_normal) : v;
  if (dot(n, v) < 0.0) n = -n; // back faces (seen through a cut or from inside) are lit too
  float head = max(dot(n, v), 0.0);             // a head light at the eye
  float sky = 0.5 + 0.5 * n.z;                   // and a soft light from above (+z is up)
  float specular = pow(head, 48.0);
  vec3 c = vertex_colour * (0.18 + 0.55 * head + 0.35 * sky) + vec3(0.2) * specular;
  fragment = vec4(c, 1.0);
}
)";

const char* LINE_VERTEX = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 colour;
uniform mat4 view;
uniform mat4 projection;
uniform float point_size;
out vec3 vertex_colour;
void main() {
  vertex_colour = colour;
  gl_Position = projection * view * vec4(position, 1.0);
  gl_PointSize = point_size;
}
)";

const char* LINE_FRAGMENT = R"(#version 330 core
in vec3 vertex_colour;
out vec4 fragment;
void main() { fragment = vec4(vertex_colour, 1.0); }
)";

/// Interleaved (position, colour) floats for a Lines value.
std::vector<float> interleave(const Lines& lines) {
  std::vector<float> data;
  data.reserve(lines.points.size() * 6);
  for (std::size_t i = 0; i < lines.points.size(); ++i) {
    data.insert(data.end(), lines.points[i].data(), lines.points[i].data() + 3);
    data.insert(data.end(), lines.colours[i].data(), lines.colours[i].data() + 3);
  }
  return data;
}

void make_line_buffers(GLuint& vao, GLuint& vbo) {
  glGenVertexArrays(1, &vao);
  glGenBuffers(1, &vbo);
  glBindVertexArray(vao);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                        reinterpret_cast<const void*>(3 * sizeof(float))); // NOLINT: GL offsets are pointers
  glBindVertexArray(0);
}

} // namespace

SceneRenderer::SceneRenderer()
    : m_surface_program(std::make_unique<GlProgram>("surface", SURFACE_VERTEX, SURFACE_FRAGMENT)),
      m_line_program(std::make_unique<GlProgram>("lines", LINE_VERTEX, LINE_FRAGMENT)) {
  glGenVertexArrays(1, &m_surface_vao);
  glGenBuffers(1, &m_surface_vbo);
  glGenBuffers(1, &m_surface_ebo);
  glBindVertexArray(m_surface_vao);
  glBindBuffer(GL_ARRAY_BUFFER, m_surface_vbo);
  for (GLuint attribute = 0; attribute < 3; ++attribute) {
    glEnableVertexAttribArray(attribute);
    glVertexAttribPointer(attribute, 3, GL_FLOAT, GL_FALSE, 9 * sizeof(float),
                          reinterpret_cast<const void*>(3 * attribute * sizeof(float))); // NOLINT
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m_surface_ebo);
  glBindVertexArray(0);
  make_line_buffers(m_line_vao, m_line_vbo);
  make_line_buffers(m_point_vao, m_point_vbo);
}

SceneRenderer::~SceneRenderer() {
  glDeleteVertexArrays(1, &m_surface_vao);
  glDeleteBuffers(1, &m_surface_vbo);
  glDeleteBuffers(1, &m_surface_ebo);
  glDeleteVertexArrays(1, &m_line_vao);
  glDeleteBuffers(1, &m_line_vbo);
  glDeleteVertexArrays(1, &m_point_vao);
  glDeleteBuffers(1, &m_point_vbo);
  if (m_fbo != 0) {
    glDeleteFramebuffers(1, &m_fbo);
    glDeleteRenderbuffers(1, &m_colour);
    glDeleteRenderbuffers(1, &m_depth);
  }
}

void SceneRenderer::set_triangles(const std::vector<std::array<std::int32_t, 3>>& triangles) {
  glBindVertexArray(m_surface_vao);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m_surface_ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size() * sizeof(triangles[0])),
               triangles.data(), GL_STATIC_DRAW);
  glBindVertexArray(0);
  m_index_count = static_cast<GLsizei>(3 * triangles.size());
}

void SceneRenderer::set_surface(const std::vector<Eigen::Vector3d>& positions,
                                const std::vector<Eigen::Vector3d>& normals,
                                const std::vector<Eigen::Vector3f>& colours) {
  std::vector<float> data;
  data.reserve(positions.size() * 9);
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Eigen::Vector3f p = positions[v].cast<float>();
    data.insert(data.end(), p.data(), p.data() + 3);
    const Eigen::Vector3f n = normals[v].cast<float>();
    data.insert(data.end(), n.data(), n.data() + 3);
    data.insert(data.end(), colours[v].data(), colours[v].data() + 3);
  }
  glBindBuffer(GL_ARRAY_BUFFER, m_surface_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
}

void SceneRenderer::set_lines(const Lines& lines) {
  const std::vector<float> data = interleave(lines);
  glBindBuffer(GL_ARRAY_BUFFER, m_line_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
  m_line_count = static_cast<GLsizei>(lines.points.size());
}

void SceneRenderer::set_points(const Lines& points) {
  const std::vector<float> data = interleave(points);
  glBindBuffer(GL_ARRAY_BUFFER, m_point_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_DYNAMIC_DRAW);
  m_point_count = static_cast<GLsizei>(points.points.size());
}

void SceneRenderer::begin(int width, int height) {
  if (m_fbo == 0 || width != m_width || height != m_height) {
    if (m_fbo == 0) {
      glGenFramebuffers(1, &m_fbo);
      glGenRenderbuffers(1, &m_colour);
      glGenRenderbuffers(1, &m_depth);
    }
    glBindRenderbuffer(GL_RENDERBUFFER, m_colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    glBindRenderbuffer(GL_RENDERBUFFER, m_depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m_colour);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m_depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("the off-screen framebuffer is incomplete");
    m_width = width;
    m_height = height;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, m_fbo);
  glViewport(0, 0, width, height);
  glClearColor(0.93F, 0.94F, 0.96F, 1.0F);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void SceneRenderer::draw(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, const Eigen::Vector3f& eye,
                         bool wireframe_surface) {
  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_PROGRAM_POINT_SIZE);
  m_surface_program->use();
  m_surface_program->set("view", view);
  m_surface_program->set("projection", projection);
  m_surface_program->set("eye", eye);
  glBindVertexArray(m_surface_vao);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0F, 1.0F); // lines on the surface stay visible
  glPolygonMode(GL_FRONT_AND_BACK, wireframe_surface ? GL_LINE : GL_FILL);
  glDrawElements(GL_TRIANGLES, m_index_count, GL_UNSIGNED_INT, nullptr);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glDisable(GL_POLYGON_OFFSET_FILL);
  // Lines and points on top of the surface: frames sit inside the object, the drag target may be behind it.
  glDisable(GL_DEPTH_TEST);
  m_line_program->use();
  m_line_program->set("view", view);
  m_line_program->set("projection", projection);
  m_line_program->set("point_size", 5.0F);
  glBindVertexArray(m_line_vao);
  glDrawArrays(GL_LINES, 0, m_line_count);
  glBindVertexArray(m_point_vao);
  glDrawArrays(GL_POINTS, 0, m_point_count);
  glBindVertexArray(0);
  glDisable(GL_DEPTH_TEST);
}

void SceneRenderer::present(int window_width, int window_height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, m_width, m_height, 0, 0, window_width, window_height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

io::RasterImage SceneRenderer::read_pixels() const {
  io::RasterImage image;
  image.width = m_width;
  image.height = m_height;
  image.channels = 3;
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(m_width) * static_cast<std::size_t>(m_height) * 3);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, m_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, m_width, m_height, GL_RGB, GL_UNSIGNED_BYTE, rows.data());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  // OpenGL's rows run bottom to top.
  image.pixels.resize(rows.size());
  const std::size_t stride = static_cast<std::size_t>(m_width) * 3;
  for (int y = 0; y < m_height; ++y)
    std::copy_n(rows.data() + static_cast<std::size_t>(m_height - 1 - y) * stride, stride,
                image.pixels.data() + static_cast<std::size_t>(y) * stride);
  return image;
}

} // namespace framesim::viewer
