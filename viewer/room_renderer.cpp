#include "viewer/room_renderer.hpp"

#include <luxgrid/error.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <string>

namespace luxgrid::viewer {
namespace {

const char* const k_vertex_shader = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec2 a_uv;
uniform mat4 u_view_projection;
out vec2 v_uv;
out vec3 v_world;
void main() {
  v_uv = a_uv;
  v_world = a_position;
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

// Isolux lines: x = lux / step is integer on a line; fwidth(x) is how much x changes across one
// pixel, so dividing the distance to the nearest integer by it gives a line about 1.5 px wide at
// any zoom and any gradient. The face outline uses the same idea on the texture coordinates.
const char* const k_fragment_main = R"(
in vec2 v_uv;
in vec3 v_world;
uniform sampler2D u_direct;
uniform sampler2D u_indirect;
uniform int u_quantity;
uniform float u_scale_min;
uniform float u_scale_max;
uniform float u_contour_step;
uniform float u_alpha;
out vec4 frag_colour;
void main() {
  float direct = texture(u_direct, v_uv).r;
  float indirect = texture(u_indirect, v_uv).r;
  if (isnan(direct) || isnan(indirect)) discard;  // a cell off the face (outline rooms, holes)
  float lux = u_quantity == 1 ? direct : (u_quantity == 2 ? indirect : direct + indirect);
  float span = max(u_scale_max - u_scale_min, 1e-30);
  vec3 colour = lg_viridis((lux - u_scale_min) / span);
  if (u_contour_step > 0.0) {
    float x = lux / u_contour_step;
    float w = max(fwidth(x), 1e-6);
    float line = 1.0 - smoothstep(0.5, 1.5, abs(fract(x + 0.5) - 0.5) / w);
    if (x > 0.5) colour = mix(colour, vec3(0.0), 0.8 * line);
  }
  vec2 edge_px = min(v_uv, 1.0 - v_uv) / max(fwidth(v_uv), vec2(1e-6));
  float edge = 1.0 - smoothstep(0.5, 1.5, min(edge_px.x, edge_px.y));
  colour = mix(colour, vec3(0.92), edge);
  frag_colour = vec4(colour, u_alpha);
}
)";

glm::vec3 to_vec3(const Vec3& v) { return glm::vec3(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])); }

GLuint make_texture(int nu, int nv) {
  GLuint t = 0;
  glGenTextures(1, &t);
  glBindTexture(GL_TEXTURE_2D, t);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R32F, nu, nv, 0, GL_RED, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return t;
}

void set_filter(GLuint texture, bool smooth) {
  glBindTexture(GL_TEXTURE_2D, texture);
  const GLint f = smooth ? GL_LINEAR : GL_NEAREST;
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, f);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, f);
}

}  // namespace

RoomRenderer::RoomRenderer(const Results& first) {
  program_ = std::make_unique<GlProgram>("room faces", k_vertex_shader,
                                         "#version 330 core\n" + viridis_glsl() + k_fragment_main);
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  faces_.resize(first.faces.size());
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    FaceGl& f = faces_[i];
    f.grid = first.faces[i].grid;
    if (f.grid.name == face_name(Face::workplane)) workplane_ = i;
    if (f.grid.nu > max_size || f.grid.nv > max_size) {
      throw RuntimeError("viewer: face " + f.grid.name + " has " + std::to_string(f.grid.nu) + " x " +
                         std::to_string(f.grid.nv) + " texels, more than this OpenGL's texture limit of " +
                         std::to_string(max_size) + " (use a larger texel_size)");
    }
    const glm::vec3 o = to_vec3(f.grid.origin);
    const glm::vec3 u = to_vec3(f.grid.u_axis) * static_cast<float>(f.grid.du * f.grid.nu);
    const glm::vec3 v = to_vec3(f.grid.v_axis) * static_cast<float>(f.grid.dv * f.grid.nv);
    const glm::vec3 corners[4] = {o, o + u, o + u + v, o + v};
    const glm::vec2 uvs[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    const int order[6] = {0, 1, 2, 0, 2, 3};
    float vertices[6 * 5];
    for (int k = 0; k < 6; ++k) {
      const int c = order[k];
      vertices[k * 5 + 0] = corners[c].x;
      vertices[k * 5 + 1] = corners[c].y;
      vertices[k * 5 + 2] = corners[c].z;
      vertices[k * 5 + 3] = uvs[c].x;
      vertices[k * 5 + 4] = uvs[c].y;
    }
    glGenVertexArrays(1, &f.vao);
    glBindVertexArray(f.vao);
    glGenBuffers(1, &f.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, f.vbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof vertices, vertices, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
    f.direct_texture = make_texture(f.grid.nu, f.grid.nv);
    f.indirect_texture = make_texture(f.grid.nu, f.grid.nv);
  }
  glBindVertexArray(0);
  upload(first);
}

RoomRenderer::~RoomRenderer() {
  for (FaceGl& f : faces_) {
    glDeleteTextures(1, &f.direct_texture);
    glDeleteTextures(1, &f.indirect_texture);
    glDeleteBuffers(1, &f.vbo);
    glDeleteVertexArrays(1, &f.vao);
  }
}

void RoomRenderer::upload(const Results& results) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (results.faces.size() != faces_.size()) throw RuntimeError("viewer: the results do not hold the faces of the scene");
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const FaceGl& f = faces_[i];
    const FaceResult& r = results.faces[i];
    if (r.grid.nu != f.grid.nu || r.grid.nv != f.grid.nv || r.direct_lux.size() != f.grid.texel_count() ||
        r.indirect_lux.size() != f.grid.texel_count()) {
      throw RuntimeError("viewer: the results of face " + f.grid.name + " do not match its grid");
    }
    glBindTexture(GL_TEXTURE_2D, f.direct_texture);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, f.grid.nu, f.grid.nv, GL_RED, GL_FLOAT, r.direct_lux.data());
    glBindTexture(GL_TEXTURE_2D, f.indirect_texture);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, f.grid.nu, f.grid.nv, GL_RED, GL_FLOAT, r.indirect_lux.data());
  }
  glBindTexture(GL_TEXTURE_2D, 0);
}

void RoomRenderer::set_frame_uniforms(const RoomDrawSettings& s, const glm::mat4& view_projection) {
  glUseProgram(program_->id());
  glUniformMatrix4fv(program_->uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(view_projection));
  glUniform1i(program_->uniform("u_direct"), 0);
  glUniform1i(program_->uniform("u_indirect"), 1);
  glUniform1i(program_->uniform("u_quantity"), static_cast<int>(s.quantity));
  glUniform1f(program_->uniform("u_scale_min"), static_cast<float>(s.scale.min_lux));
  glUniform1f(program_->uniform("u_scale_max"), static_cast<float>(s.scale.max_lux));
  glUniform1f(program_->uniform("u_contour_step"), s.contours ? static_cast<float>(s.contour_step_lux) : 0.0f);
}

void RoomRenderer::draw_face(const FaceGl& f, const RoomDrawSettings& s, float alpha) {
  glUniform1f(program_->uniform("u_alpha"), alpha);
  glActiveTexture(GL_TEXTURE0);
  set_filter(f.direct_texture, s.smooth);
  glActiveTexture(GL_TEXTURE1);
  set_filter(f.indirect_texture, s.smooth);
  glBindVertexArray(f.vao);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glBindVertexArray(0);
  glActiveTexture(GL_TEXTURE0);
}

void RoomRenderer::draw_faces(const RoomDrawSettings& s, const glm::mat4& view_projection, const glm::vec3& eye) {
  set_frame_uniforms(s, view_projection);
  glDisable(GL_BLEND);
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const FaceGl& f = faces_[i];
    // Seen from behind its plane (from outside the room, or inside a box), a face is not drawn.
    const bool from_front = glm::dot(eye - to_vec3(f.grid.origin), to_vec3(f.grid.normal)) >= 0.0f;
    if (i != workplane_ && from_front) draw_face(f, s, 1.0f);
  }
}

void RoomRenderer::draw_workplane(const RoomDrawSettings& s, const glm::mat4& view_projection) {
  if (!s.show_workplane) return;
  set_frame_uniforms(s, view_projection);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glDepthMask(GL_FALSE);
  draw_face(faces_[workplane_], s, s.workplane_opacity);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
}

}  // namespace luxgrid::viewer
