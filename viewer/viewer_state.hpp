#pragma once
// What the viewer's UI shows and edits, shared by the panel and the main loop.
#include "viewer/camera.hpp"
#include "viewer/room_renderer.hpp"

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

  std::string save_path;
  std::string save_message;
};

/// Keeps a luminaire's centre strictly inside the room and above the working plane (contract).
inline Vec3 clamp_luminaire_position(const Scene& scene, const Vec3& p) {
  constexpr double margin_m = 0.01;
  return {std::clamp(p[0], margin_m, scene.room.length - margin_m), std::clamp(p[1], margin_m, scene.room.width - margin_m),
          std::clamp(p[2], scene.workplane_height + margin_m, scene.room.height - margin_m)};
}

}  // namespace luxgrid::viewer
