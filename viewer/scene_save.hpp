#pragma once
// The panel's "save": the edited scene as luxgrid-scene/1 JSON (scene_to_json), with each
// photometry path rewritten relative to the new file's folder so the saved scene loads from
// wherever it is written.
#include <luxgrid/scene.hpp>

#include <string>

namespace luxgrid::viewer {

/// Writes `scene` to `path` (through a temporary file and a rename, so a failure leaves no
/// half-written file). Throws RuntimeError when it cannot be written.
void save_scene(Scene scene, const std::string& path);

/// Where "save" writes by default: "<stem>-edited.json" next to the scene file.
std::string default_save_path(const std::string& scene_path);

}  // namespace luxgrid::viewer
