#pragma once
// What the viewer's UI shows and edits, shared by the panel and the main loop.
#include "viewer/camera.hpp"
#include "viewer/room_renderer.hpp"

#include <luxgrid/geometry.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <optional>
#include <string>

namespace luxgrid::viewer {

struct UpdateTimings {
  double wall_ms = 0.0;    ///< set pose/flux + engine.compute(), on the worker thread
  double upload_ms = 0.0;  ///< glTexSubImage2D of every face, on the UI thread
};

struct ViewerState {
  Scene scene;              ///< the edited scene (luminaire poses and fluxes follow the UI)
  std::string device_name;
  std::optional<Results> results;  ///< the newest finished update
  UpdateTimings timings;
  std::string compute_error;       ///< of the newest update, empty when it succeeded
  bool busy = false;               ///< an update is pending or being computed
  int updates = 0;

  RoomDrawSettings draw;
  bool lock_scale = false;         ///< keep the colour scale while luminaires move
  bool auto_contour_step = true;   ///< isolux step = the legend's tick step
  OrbitCamera camera;
  int selected = -1;               ///< luminaire index, -1 none
  int selected_observer = 0;       ///< the observer whose UGR the panel shows

  std::string save_path;
  std::string save_message;
};

/// The room's floor plan bounds: [x0, x1] x [y0, y1] (the box, or the outline's bounding box).
struct PlanBounds {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};
inline PlanBounds plan_bounds(const Room& room) {
  PlanBounds b{0.0, 0.0, room.length, room.width};
  if (!room.has_outline()) return b;
  b = {room.outline[0][0], room.outline[0][1], room.outline[0][0], room.outline[0][1]};
  for (const Vec2& v : room.outline) {
    b.x0 = std::min(b.x0, v[0]);
    b.y0 = std::min(b.y0, v[1]);
    b.x1 = std::max(b.x1, v[0]);
    b.y1 = std::max(b.y1, v[1]);
  }
  return b;
}

/// Keeps a luminaire's centre strictly inside the room and above the working plane (contract).
/// In a room of any shape, a point outside the outline or in an obstacle (within 1 cm) is
/// refused: the luminaire stays at `previous`.
inline Vec3 clamp_luminaire_position(const Scene& scene, const Vec3& p, const Vec3& previous) {
  constexpr double margin_m = 0.01;
  const PlanBounds b = plan_bounds(scene.room);
  const Vec3 q{std::clamp(p[0], b.x0 + margin_m, b.x1 - margin_m), std::clamp(p[1], b.y0 + margin_m, b.y1 - margin_m),
               std::clamp(p[2], scene.workplane_height + margin_m, scene.room.height - margin_m)};
  if (scene.room.has_outline() && (!point_in_polygon(scene.room.outline, {q[0], q[1]}) ||
                                   distance_to_polygon_boundary(scene.room.outline, {q[0], q[1]}) < margin_m))
    return previous;
  for (const Obstacle& o : scene.obstacles)
    if (obstacle_signed_distance(o, q) < margin_m) return previous;
  return q;
}

}  // namespace luxgrid::viewer
