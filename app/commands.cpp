#include "app/commands.hpp"

#include "app/bench_command.hpp"
#include "app/view_command.hpp"

#include <luxgrid/io.hpp>
#include <luxgrid/luxgrid.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include <unistd.h>

namespace luxgrid::cli {
namespace {

EngineOptions engine_options(const ComputeOptions& opt) {
  EngineOptions o;
  o.device = opt.device;
  o.direct_only = opt.direct_only;
  if (opt.indirect == "basic") o.indirect = IndirectMode::basic;
  if (opt.indirect == "radiosity") o.indirect = IndirectMode::radiosity;
  o.exchange = exchange_from(opt.exchange);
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
  // Each obstacle's task light: the mean on its top face (a desk's), or its faces' count.
  for (const auto& [name, faces] : r.obstacles) {
    const FaceResult* top = r.find_face(name + ".top");
    if (top) {
      std::printf("  obstacle %-16s top: mean %.1f lx, min %.1f lx, max %.1f lx (%.2f m2)\n", name.c_str(), top->mean_lux,
                  top->min_lux, top->max_lux, top->area_m2);
    } else {
      std::printf("  obstacle %-16s no top face (it reaches the ceiling or another box); %zu faces\n", name.c_str(), faces.size());
    }
  }
  // What the readers found odd in the photometric files, once per file.
  std::vector<std::string> reported;
  for (const LuminaireItem& l : r.luminaire_items) {
    if (l.warnings.empty() || std::find(reported.begin(), reported.end(), l.photometry) != reported.end()) continue;
    reported.push_back(l.photometry);
    for (const std::string& w : l.warnings) std::printf("  photometry warning: %s: %s\n", l.photometry.c_str(), w.c_str());
  }
  const SolverReport& sr = r.solver;
  if (sr.method == "radiosity-pcg") {
    std::printf("  solver: %s, %zu patches, %d iterations, relative residual %.2g%s\n", sr.method.c_str(), sr.patches,
                sr.iterations, sr.relative_residual, sr.converged ? "" : " (NOT converged)");
  } else if (sr.method != "none") {
    std::printf("  solver: %s, relative residual %.2g\n", sr.method.c_str(), sr.relative_residual);
  }
  std::printf("  time: %.1f ms for this first update, which includes the device's kernel JIT (kernels %s in %.0f ms)\n", r.timing.total_ms,
              build.from_cache ? "loaded from cache" : "compiled", build.milliseconds);
  std::printf("  results: %s\n", outdir.c_str());
}

// Areas, observers and the compliance table (contract, "Calculation areas, cylindrical
// illuminance and glare").
void print_design_checks(const Results& r) {
  for (const AreaResult& a : r.areas) {
    std::printf("  area %-14s Em %.1f lx, Emin %.1f, U0 %.2f; Ez %.1f lx, U0z %.2f, Ez/Eh %.2f (%zu points, %d x %d, p %.2f m)\n",
                a.name.c_str(), a.Em, a.Emin, a.U0, a.Ez, a.U0z, a.modelling, a.points.size(), a.nx, a.ny, a.spacing_m);
    if (a.surrounding.present)
      std::printf("       %-14s surrounding: Em %.1f lx, U0 %.2f (%zu points)\n", "", a.surrounding.Em, a.surrounding.U0,
                  a.surrounding.points.size());
  }
  for (const ObserverResult& o : r.observers) {
    if (o.ugr) {
      std::printf("  observer %-10s UGR %.1f at azimuth %.0f deg%s (Lb %.1f cd/m2, %zu luminaires in view)\n", o.name.c_str(),
                  *o.ugr, o.azimuth_deg, o.all_azimuths ? " (worst of 24)" : "", o.background_cd_m2, o.terms.size());
    } else {
      std::printf("  observer %-10s UGR: %s\n", o.name.c_str(),
                  o.terms.empty() ? "no luminaire in the field of view (below any limit)" : "unbounded (no background luminance)");
    }
    for (const std::string& w : o.warnings) std::printf("    warning: %s\n", w.c_str());
  }
  if (r.compliance.empty()) return;
  std::printf("  compliance (EN 12464-1):\n");
  std::printf("    %-28s %10s %10s  %s\n", "item", "required", "achieved", "result");
  for (const ComplianceItem& c : r.compliance) {
    char req[32], got[32];
    std::snprintf(req, sizeof req, "%s %.4g", c.relation.c_str(), c.required);
    if (c.achieved) {
      std::snprintf(got, sizeof got, "%.4g", *c.achieved);
    } else {
      std::snprintf(got, sizeof got, "-");
    }
    std::printf("    %-28s %10s %10s  %s%s%s\n", c.item.c_str(), req, got, c.pass ? "PASS" : "FAIL", c.note.empty() ? "" : "  ",
                c.note.c_str());
  }
  std::printf("  compliance: %s\n", r.compliant() ? "every item passes" : "FAILED");
}

int cmd_compute(const ComputeOptions& opt) {
  Progress progress(!opt.quiet);
  Scene scene = load_scene(opt.scene_file);
  const std::string outdir = opt.outdir.empty() ? "luxgrid-out/" + scene.name : opt.outdir;
  Engine engine(std::move(scene), engine_options(opt));
  const Results results = engine.compute();
  write_results(results, outdir);
  print_table(results, outdir, engine.kernel_build());
  print_design_checks(results);
  for (const std::string& w : results.warnings) std::fprintf(stderr, "luxgrid: warning: %s\n", w.c_str());
  if (opt.check && !results.compliant()) {
    std::fprintf(stderr, "luxgrid: compliance check failed (--check)\n");
    return 3;
  }
  return 0;
}

int cmd_devices() {
  std::vector<std::string> warnings;
  const auto devices = list_devices(&warnings);
  for (const std::string& w : warnings) std::cerr << "luxgrid: warning: " << w << "\n";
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

// --shr takes exactly the two spacings of the CIE tables (docs/glare.md).
double parse_shr(const std::string& text) {
  if (text.empty()) return 1.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0' && (v == 0.25 || v == 1.0)) return v;
  throw InputError("--shr must be 0.25 or 1 (the spacings of the CIE tables), got '" + text + "'");
}

int cmd_photometry(const PhotometryOptions& opt) {
  if (!opt.shr.empty() && !opt.ugr_table) throw InputError("--shr needs --ugr-table");
  const double shr = parse_shr(opt.shr);
  const Photometry p = read_photometry_file(opt.file);
  if (opt.ugr_table) {
    const UgrTable t = ugr_table(p, shr);
    std::cout << (opt.json ? ugr_table_to_json(t) : ugr_table_to_text(t)) << "\n";
    return 0;
  }
  std::cout << (opt.json ? photometry_to_json(p) : photometry_to_text(p)) << "\n";
  return 0;
}

}  // namespace

void register_commands(CommandLine& cl) {
  CLI::App& app = cl.app;
  app.add_subcommand("devices", "List OpenCL platforms and devices");
  auto* photometry = app.add_subcommand("photometry", "Print what an IES or EULUMDAT file holds");
  photometry->add_option("FILE", cl.photometry.file, "IES (.ies) or EULUMDAT (.ldt) file")->required();
  photometry->add_flag("--json", cl.photometry.json, "Print the JSON object of docs/formats.md");
  photometry->add_flag("--ugr-table", cl.photometry.ugr_table,
                       "Print the CIE 190 UGR table (uncorrected, 1000 lm) instead, see docs/glare.md");
  photometry->add_option("--shr", cl.photometry.shr, "Spacing-to-height ratio of the UGR table: 0.25 or 1 (default 1)");

  ComputeOptions& c = cl.compute;
  auto* compute = app.add_subcommand("compute", "Compute a scene and write the result files");
  compute->add_option("SCENE", c.scene_file, "Scene file (luxgrid-scene/1 JSON, see docs/formats.md)")->required();
  compute->add_option("-o,--output", c.outdir, "Output folder (default ./luxgrid-out/<scene name>/)");
  compute->add_option("--device", c.device, "OpenCL device: index, cpu, gpu or part of the name (default $LUXGRID_DEVICE, else first GPU)");
  compute->add_flag("--direct-only", c.direct_only, "Direct illuminance only (every indirect figure 0)");
  compute->add_option("--indirect", c.indirect, "Override the scene's indirect mode")->check(CLI::IsMember({"basic", "radiosity"}));
  add_exchange_option(compute, c.exchange);
  compute->add_flag("-q,--quiet", c.quiet, "No progress indication on stderr");
  compute->add_flag("--check", c.check, "Exit with status 3 when an item of the compliance table fails (EN 12464-1 checks)");

  register_bench_command(app, cl.bench);
  register_sweep_command(app, cl.sweep);
  register_view_command(app, cl.view);
}

int run_selected(CommandLine& cl) {
  const CLI::App& app = cl.app;
  if (app.got_subcommand("devices")) return cmd_devices();
  if (app.got_subcommand("photometry")) return cmd_photometry(cl.photometry);
  if (app.got_subcommand("compute")) return cmd_compute(cl.compute);
  if (app.got_subcommand("bench")) return run_bench_command(cl.bench);
  if (app.got_subcommand("sweep")) return run_sweep_command(cl.sweep);
  if (app.got_subcommand("view")) return run_view_command(cl.view);
  return 2;
}

}  // namespace luxgrid::cli
