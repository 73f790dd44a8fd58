#include "viewer/marker_renderer.hpp"

#include "viewer/camera.hpp"

#include <glm/gtc/type_ptr.hpp>

namespace luxgrid::viewer {
namespace {

const char* const k_vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_colour;
uniform mat4 u_view_projection;
out vec3 v_colour;
void main() {
  v_colour = a_colour;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

const char* const k_fragment_shader = R"(#version 330 core
in vec3 v_colour;
out vec4 frag_colour;
void main() { frag_colour = vec4(v_colour, 1.0); }
)";

void push(std::vector<float>& out, const glm::dvec3& p, const glm::vec3& c) {
  out.insert(out.end(), {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), c.r, c.g, c.b});
}

}  // namespace

MarkerRenderer::MarkerRenderer() {
  program_ = std::make_unique<GlProgram>("luminaire markers", k_vertex_shader, k_fragment_shader);
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vbo_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
  glBindVertexArray(0);
}

MarkerRenderer::~MarkerRenderer() {
  glDeleteBuffers(1, &vbo_);
  glDeleteVertexArrays(1, &vao_);
}

void MarkerRenderer::draw(const std::vector<LuminaireMarker>& markers, std::optional<double> plane_z, const PlanBounds& b,
                          const glm::mat4& view_projection) {
  vertices_.clear();
  // Triangles first: an octahedron per luminaire, each face shaded by a fixed light so that
  // its shape reads, orange when selected.
  const glm::dvec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const glm::dvec3 light = glm::normalize(glm::dvec3(0.3, -0.5, 0.8));
  for (const LuminaireMarker& m : markers) {
    const glm::vec3 base = m.selected ? glm::vec3(1.0f, 0.55f, 0.1f) : glm::vec3(0.95f, 0.95f, 0.95f);
    for (int sx = 0; sx < 2; ++sx) {
      for (int sy = 2; sy < 4; ++sy) {
        for (int sz = 4; sz < 6; ++sz) {
          const glm::dvec3 n = glm::normalize(axes[sx] + axes[sy] + axes[sz]);
          const float shade = static_cast<float>(0.45 + 0.55 * std::max(0.0, glm::dot(n, light)));
          for (int k : {sx, sy, sz}) push(vertices_, m.position + k_marker_radius_m * axes[k], base * shade);
        }
      }
    }
  }
  const auto triangle_vertices = static_cast<GLsizei>(vertices_.size() / 6);
  for (const LuminaireMarker& m : markers) {
    push(vertices_, m.position, glm::vec3(1.0f, 1.0f, 0.4f));
    push(vertices_, m.position + k_aim_length_m * aiming_direction(m.rotation_deg), glm::vec3(1.0f, 1.0f, 0.4f));
    push(vertices_, m.position, glm::vec3(1.0f, 0.2f, 0.2f));
    push(vertices_, m.position + k_c0_length_m * c0_direction(m.rotation_deg), glm::vec3(1.0f, 0.2f, 0.2f));
  }
  if (plane_z) {
    const glm::dvec3 c[4] = {{b.x0, b.y0, *plane_z}, {b.x1, b.y0, *plane_z}, {b.x1, b.y1, *plane_z}, {b.x0, b.y1, *plane_z}};
    for (int k = 0; k < 4; ++k) {
      push(vertices_, c[k], glm::vec3(0.3f, 0.9f, 1.0f));
      push(vertices_, c[(k + 1) % 4], glm::vec3(0.3f, 0.9f, 1.0f));
    }
  }
  const auto all_vertices = static_cast<GLsizei>(vertices_.size() / 6);

  glUseProgram(program_->id());
  glUniformMatrix4fv(program_->uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
  glBindVertexArray(vao_);
  glBindBuffer(GL_ARRAY_BUFFER, vbo_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(float)), vertices_.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, triangle_vertices);
  glDrawArrays(GL_LINES, triangle_vertices, all_vertices - triangle_vertices);
  glBindVertexArray(0);
}

}  // namespace luxgrid::viewer
