#include "app/commands.hpp"

#include "app/bench_command.hpp"
#include "app/view_command.hpp"

#include <luxgrid/io.hpp>
#include <luxgrid/luxgrid.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

namespace luxgrid::cli {
namespace {

struct Options {
  std::string device;
  std::string photometry_file;
  bool json = false;
  std::string scene_file;
  std::string outdir;
  bool direct_only = false;
  std::string indirect;
  bool quiet = false;
};
Options g_opt;

EngineOptions engine_options() {
  EngineOptions o;
  o.device = g_opt.device;
  o.direct_only = g_opt.direct_only;
  if (g_opt.indirect == "basic") o.indirect = IndirectMode::basic;
  if (g_opt.indirect == "radiosity") o.indirect = IndirectMode::radiosity;
  return o;
}

// Shows "luxgrid: working (N s)" on stderr while a run takes longer than a second, only when
// stderr is a terminal and --quiet is not given; erased when done.
class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {
    if (!enabled_) return;
    thread_ = std::thread([this] {
      std::unique_lock<std::mutex> lock(mutex_);
      int seconds = 0;
      while (!cv_.wait_for(lock, std::chrono::seconds(1), [this] { return done_; })) {
        ++seconds;
        std::fprintf(stderr, "\rluxgrid: working (%d s)", seconds);
        std::fflush(stderr);
        shown_ = true;
      }
      if (shown_) std::fprintf(stderr, "\r%*s\r", 30, "");
    });
  }
  ~Progress() {
    if (!enabled_) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  bool enabled_;
  bool done_ = false;
  bool shown_ = false;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::thread thread_;
};

void print_table(const Results& r, const std::string& outdir, const KernelBuildInfo& build) {
  std::printf("%s on %s (indirect: %s)\n", r.scene_name.c_str(), r.device.c_str(), r.indirect_mode.c_str());
  std::printf("  %-10s %9s %11s %12s %10s\n", "surface", "area m2", "direct lx", "indirect lx", "mean lx");
  for (Surface s : k_all_surfaces) {
    const SurfaceResult& v = r.surface(s);
    std::printf("  %-10s %9.2f %11.1f %12.1f %10.1f\n", std::string(surface_name(s)).c_str(), v.area_m2, v.direct_lux,
                v.indirect_lux, v.mean_lux);
  }
  const WorkplaneMetrics& w = r.workplane;
  std::printf("  workplane: Em = %.1f lx, Emin = %.1f lx, Emax = %.1f lx, U0 = %.3f, Ud = %.3f (%d x %d texels)\n",
              w.mean_lux, w.min_lux, w.max_lux, w.uniformity_u0, w.diversity_ud, w.nu, w.nv);
  std::printf("  luminaires: %d, %.1f lm; utilance %.3f; maintenance factor %.2f\n", r.luminaire_count, r.luminaire_lumens,
              r.utilance, r.maintenance_factor);
  std::printf("  time: %.1f ms for this first update, which includes the device's kernel JIT (kernels %s in %.0f ms)\n", r.timing.total_ms,
              build.from_cache ? "loaded from cache" : "compiled", build.milliseconds);
  std::printf("  results: %s\n", outdir.c_str());
}

int cmd_compute() {
  Progress progress(!g_opt.quiet);
  Scene scene = load_scene(g_opt.scene_file);
  const std::string outdir = g_opt.outdir.empty() ? "luxgrid-out/" + scene.name : g_opt.outdir;
  Engine engine(std::move(scene), engine_options());
  const Results results = engine.compute();
  write_results(results, outdir);
  print_table(results, outdir, engine.kernel_build());
  return 0;
}

int cmd_devices() {
  const auto devices = list_devices();
  if (devices.empty()) {
    std::cerr << "luxgrid: error: no OpenCL platform is installed (run scripts/setup, which installs PoCL, the CPU OpenCL driver)\n";
    return 1;
  }
  for (const auto& d : devices) {
    std::ostringstream mem;
    mem << std::fixed << std::setprecision(1) << static_cast<double>(d.global_mem_bytes) / (1024.0 * 1024.0 * 1024.0) << " GiB";
    std::cout << "[" << d.index << "] " << d.name << "\n"
              << "    platform: " << d.platform << " (" << d.platform_version << ")\n"
              << "    type: " << d.type << ", " << d.opencl_version << ", " << d.opencl_c_version << ", driver " << d.driver_version << "\n"
              << "    compute units: " << d.compute_units << ", global memory: " << mem.str()
              << ", images: " << (d.image_support ? "yes" : "no") << "\n";
  }
  const int chosen = choose_device(devices, "");
  std::cout << "default device: [" << chosen << "] " << devices[static_cast<std::size_t>(chosen)].name << "\n";
  return 0;
}

int cmd_photometry() {
  const Photometry p = read_photometry_file(g_opt.photometry_file);
  std::cout << (g_opt.json ? photometry_to_json(p) : photometry_to_text(p)) << "\n";
  return 0;
}

}  // namespace

void register_commands(CLI::App& app) {
  app.add_subcommand("devices", "List OpenCL platforms and devices");
  auto* photometry = app.add_subcommand("photometry", "Print what an IES or EULUMDAT file holds");
  photometry->add_option("FILE", g_opt.photometry_file, "IES (.ies) or EULUMDAT (.ldt) file")->required();
  photometry->add_flag("--json", g_opt.json, "Print the contract's JSON object");

  auto* compute = app.add_subcommand("compute", "Compute a scene and write the result files");
  compute->add_option("SCENE", g_opt.scene_file, "Scene file (luxgrid-scene/1 JSON)")->required();
  compute->add_option("-o,--output", g_opt.outdir, "Output folder (default ./luxgrid-out/<scene name>/)");
  compute->add_option("--device", g_opt.device, "OpenCL device: index, cpu, gpu or part of the name (default $LUXGRID_DEVICE, else first GPU)");
  compute->add_flag("--direct-only", g_opt.direct_only, "Direct illuminance only (every indirect figure 0)");
  compute->add_option("--indirect", g_opt.indirect, "Override the scene's indirect mode")->check(CLI::IsMember({"basic", "radiosity"}));
  compute->add_flag("-q,--quiet", g_opt.quiet, "No progress indication on stderr");

  register_bench_command(app);
  register_view_command(app);
}

int run_selected(CLI::App& app) {
  if (app.got_subcommand("devices")) return cmd_devices();
  if (app.got_subcommand("photometry")) return cmd_photometry();
  if (app.got_subcommand("compute")) return cmd_compute();
  if (app.got_subcommand("bench")) return run_bench_command();
  if (app.got_subcommand("view")) return run_view_command();
  return 2;
}

}  // namespace luxgrid::cli
