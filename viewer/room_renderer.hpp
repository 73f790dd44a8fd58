#pragma once
// Draws the room's six faces and the working plane from the texel grids of a Results, each as a
// quad whose two R32F textures hold the direct and the indirect illuminance (lux, v-major, one
// texel per grid cell). The fragment shader adds them as asked, maps lux to colour on the
// viewer's scale, and draws the isolux lines and the face outlines.
#include "viewer/color_scale.hpp"
#include "viewer/gl_program.hpp"

#include <luxgrid/results.hpp>

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <vector>

namespace luxgrid::viewer {

enum class Quantity : int { total = 0, direct = 1, indirect = 2 };

struct RoomDrawSettings {
  Quantity quantity = Quantity::total;
  ColorScale scale;
  bool show_workplane = true;
  float workplane_opacity = 0.55f;
  bool contours = false;
  double contour_step_lux = 100.0;
  bool smooth = true;  ///< bilinear between texel centres; off shows the cells as the PNGs do
};

class RoomRenderer {
 public:
  /// Builds the geometry and the textures from the grids of `first` (the grids never change
  /// while the viewer runs: only luminaires move).
  explicit RoomRenderer(const Results& first);
  ~RoomRenderer();
  RoomRenderer(const RoomRenderer&) = delete;
  RoomRenderer& operator=(const RoomRenderer&) = delete;

  /// Replaces every texture's texels. The grids must be those of the constructor.
  void upload(const Results& results);

  /// Every face but the working plane, opaque; a face is drawn only from the side its normal
  /// points to (into the room, out of an obstacle), so from outside the room the near walls
  /// vanish and show the inside (a cutaway view). Absent cells (NaN) are not drawn.
  void draw_faces(const RoomDrawSettings& settings, const glm::mat4& view_projection, const glm::vec3& eye);
  /// The working plane, blended over what is drawn, seen from both sides. Call after the
  /// opaque geometry.
  void draw_workplane(const RoomDrawSettings& settings, const glm::mat4& view_projection);

 private:
  struct FaceGl {
    FaceGrid grid;
    GLuint vao = 0, vbo = 0, direct_texture = 0, indirect_texture = 0;
  };
  void draw_face(const FaceGl& face, const RoomDrawSettings& settings, float alpha);
  void set_frame_uniforms(const RoomDrawSettings& settings, const glm::mat4& view_projection);

  std::unique_ptr<GlProgram> program_;
  std::vector<FaceGl> faces_;  // every face of the results: the box's seven, or a room's of any shape with its obstacles
  std::size_t workplane_ = 0;
};

}  // namespace luxgrid::viewer
