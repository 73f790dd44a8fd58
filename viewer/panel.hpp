#pragma once
// The ImGui side panel: legend, display toggles, luminaire list and editor, per-stage timings,
// the Basic Method table and saving. Dear ImGui 1.86 (pre-1.87 input API).
#include "viewer/viewer_state.hpp"

namespace luxgrid::viewer {

struct PanelActions {
  bool luminaires_changed = false;  ///< a pose or a flux was edited: request an update
  bool save = false;                ///< write state.scene to state.save_path
  bool reset_camera = false;        ///< switch between the cutaway and the inside view
};

/// Draws the panel as a fixed window at window x = `x`, `width` wide, full `height`.
PanelActions draw_panel(ViewerState& state, float x, float width, float height);

}  // namespace luxgrid::viewer
