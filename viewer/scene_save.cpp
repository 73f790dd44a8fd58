#include "viewer/scene_save.hpp"

#include <luxgrid/error.hpp>

#include <filesystem>
#include <fstream>
#include <system_error>

namespace luxgrid::viewer {

namespace fs = std::filesystem;

void save_scene(Scene scene, const std::string& path) {
  const fs::path out = fs::absolute(fs::path(path)).lexically_normal();
  const fs::path old_dir = fs::absolute(fs::path(scene.source_file)).parent_path();
  for (LuminaireSpec& l : scene.luminaires) {
    const fs::path written(l.photometry_path);
    if (written.is_absolute()) continue;
    const fs::path resolved = (old_dir / written).lexically_normal();
    const fs::path relative = resolved.lexically_relative(out.parent_path());
    l.photometry_path = (relative.empty() ? resolved : relative).generic_string();
  }
  const std::string text = scene_to_json(scene);
  const fs::path tmp = out.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw RuntimeError("cannot write " + tmp.string());
  }
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw RuntimeError("cannot write " + out.string() + ": " + ec.message());
  }
}

std::string default_save_path(const std::string& scene_path) {
  fs::path p(scene_path);
  return (p.parent_path() / (p.stem().string() + "-edited.json")).string();
}

}  // namespace luxgrid::viewer
