#include "app/view_command.hpp"

#include <luxgrid/error.hpp>

#include <charconv>
#include <string>
#include <system_error>

#ifdef LUXGRID_HAVE_VIEWER
#include "viewer/viewer.hpp"
#endif

namespace luxgrid::cli {
namespace {


#ifdef LUXGRID_HAVE_VIEWER
constexpr int k_min_size = 64;
constexpr int k_max_size = 16384;

/// "WxH" with both in [k_min_size, k_max_size]; throws InputError otherwise.
void parse_size(const std::string& text, int& width, int& height) {
  const auto fail = [&] {
    throw InputError("--size: expected WxH with W and H whole numbers from " + std::to_string(k_min_size) + " to " +
                     std::to_string(k_max_size) + " (e.g. 1280x800), got '" + text + "'");
  };
  const std::size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 >= text.size()) fail();
  const auto number = [&](const char* first, const char* last, int& out) {
    const auto r = std::from_chars(first, last, out);
    if (r.ec != std::errc() || r.ptr != last || out < k_min_size || out > k_max_size) fail();
  };
  number(text.data(), text.data() + x, width);
  number(text.data() + x + 1, text.data() + text.size(), height);
}
#endif

}  // namespace

void register_view_command(CLI::App& app, ViewOptions& opt) {
  auto* view = app.add_subcommand("view", "Open the interactive viewer (drag luminaires, live recompute)");
  view->add_option("SCENE", opt.scene_file, "Scene file (luxgrid-scene/1 JSON)")->required();
  view->add_option("--device", opt.device, "OpenCL device: index, cpu, gpu or part of the name (default $LUXGRID_DEVICE, else first GPU)");
  view->add_option("--screenshot", opt.screenshot, "Render one frame after one compute, write it to this PNG and exit");
  view->add_option("--size", opt.size, "Window size WxH in pixels (default 1280x800)");
  // Hidden: for the screenshot test and for measuring the drag update time.
  view->add_option("--screenshot-probes", opt.probes, "")->group("");
  view->add_option("--benchmark-drag", opt.benchmark_drag, "")->group("")->check(CLI::Range(1, 1000000));
  view->add_flag("--inside", opt.inside, "Start with the view from inside the room (the panel's 'switch view')");
  view->add_flag("--isolux", opt.isolux, "Start with the isolux lines shown");
}

int run_view_command([[maybe_unused]] const ViewOptions& opt) {
#ifdef LUXGRID_HAVE_VIEWER
  viewer::ViewerOptions o;
  parse_size(opt.size, o.width, o.height);
  o.scene_path = opt.scene_file;
  o.device = opt.device;
  o.screenshot_path = opt.screenshot;
  o.probes_path = opt.probes;
  o.benchmark_drag = opt.benchmark_drag;
  o.inside_view = opt.inside;
  o.isolux = opt.isolux;
  return viewer::run_viewer(o);
#else
  throw RuntimeError("this build has no viewer (configure with -DLUXGRID_BUILD_VIEWER=ON)");
#endif
}

}  // namespace luxgrid::cli
