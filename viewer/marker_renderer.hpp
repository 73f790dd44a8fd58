#pragma once
// Luminaires as small octahedra at their photometric centres, with a line along the gamma = 0
// axis (the aiming direction) and a short tick along C = 0; the outline of the luminaire plane
// while one is dragged.
#include "viewer/gl_program.hpp"
#include "viewer/viewer_state.hpp"

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace luxgrid::viewer {

struct LuminaireMarker {
  glm::dvec3 position{0.0};
  std::array<double, 3> rotation_deg{0.0, 0.0, 0.0};
  bool selected = false;
};

class MarkerRenderer {
 public:
  static constexpr double k_marker_radius_m = 0.08;  ///< also the picking radius
  static constexpr double k_aim_length_m = 0.6;
  static constexpr double k_c0_length_m = 0.2;

  MarkerRenderer();
  ~MarkerRenderer();
  MarkerRenderer(const MarkerRenderer&) = delete;
  MarkerRenderer& operator=(const MarkerRenderer&) = delete;

  /// `plane_z`: draw the outline of the horizontal plane at that height over the room.
  void draw(const std::vector<LuminaireMarker>& markers, std::optional<double> plane_z, const PlanBounds& plan,
            const glm::mat4& view_projection);

 private:
  std::unique_ptr<GlProgram> program_;
  GLuint vao_ = 0, vbo_ = 0;
  std::vector<float> vertices_;
};

}  // namespace luxgrid::viewer
