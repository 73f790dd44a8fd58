#pragma once
// Entry point of the interactive viewer (`luxgrid view`, docs/viewer.md).
#include <string>

namespace luxgrid::viewer {

struct ViewerOptions {
  std::string scene_path;
  std::string device;           ///< `--device` spec (empty: the contract's default rule)
  std::string screenshot_path;  ///< non-empty: render one frame after one compute, write it, exit
  std::string probes_path;      ///< with a screenshot: JSON of where named room points appear
  int width = 1280;
  int height = 800;
  int benchmark_drag = 0;       ///< > 0: drag luminaire 0 over that many updates, print timings, exit
  bool inside_view = false;     ///< start with the inside view instead of the cutaway
  bool isolux = false;          ///< start with the isolux lines on
};

/// Runs the viewer; returns the exit status. Throws luxgrid::Error (InputError for a bad scene,
/// RuntimeError when no window can be opened or the device fails).
int run_viewer(const ViewerOptions& options);

}  // namespace luxgrid::viewer
