// `luxgrid bench SCENE`: warm-up, then N timed full updates (direct kernel, reductions, solve,
// readback of every texel), medians per stage from OpenCL profiling events and the host clock.
// Each update moves luminaire 0 by a millimetre and back, as a drag in the viewer would, so the
// luminaire upload is part of what is timed.
#include "app/bench_command.hpp"

#include <luxgrid/luxgrid.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace luxgrid::cli {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void register_bench_command(CLI::App& app, BenchOptions& opt) {
  auto* b = app.add_subcommand("bench", "Time the full update (kernel, reductions, solve, readback)");
  b->add_option("SCENE", opt.scene, "Scene file (default bench/office8.json)");
  b->add_option("--repeat", opt.repeat, "Timed updates (default 50)")->check(CLI::Range(1, 100000));
  b->add_option("--warmup", opt.warmup, "Untimed updates first (default 5)")->check(CLI::Range(0, 1000));
  b->add_flag("--json", opt.json, "Print one JSON object");
  b->add_option("--device", opt.device, "OpenCL device: index, cpu, gpu or part of the name");
  auto* indirect =
      b->add_option("--indirect", opt.indirect, "Override the scene's indirect mode")->check(CLI::IsMember({"basic", "radiosity"}));
  add_exchange_option(b, opt.exchange);
  b->add_flag("--direct-only", opt.direct_only, "Direct light only (no interreflections)")->excludes(indirect);
  b->add_option("--baseline", opt.baseline, "Also time the single-threaded scalar C++ loop")->check(CLI::IsMember({"scalar"}));
}

int run_bench_command(const BenchOptions& opt) {
  EngineOptions options;
  options.device = opt.device;
  if (opt.indirect == "basic") options.indirect = IndirectMode::basic;
  if (opt.indirect == "radiosity") options.indirect = IndirectMode::radiosity;
  options.exchange = exchange_from(opt.exchange);
  options.direct_only = opt.direct_only;
  const auto t_engine = std::chrono::steady_clock::now();
  Engine engine(load_scene(opt.scene), options);
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_engine).count();
  const Scene& scene = engine.scene();
  const Vec3 p0 = scene.luminaires.front().position;
  const Vec3 r0 = scene.luminaires.front().rotation_deg;

  std::map<std::string, std::vector<double>> stages;
  std::vector<double> totals, refine_ms, iterations;
  std::size_t refined_texels = 0;
  SolverReport solver;
  for (int i = 0; i < opt.warmup + opt.repeat; ++i) {
    Vec3 p = p0;
    p[0] += (i % 2) ? 0.001 : 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    engine.set_luminaire_pose(0, p, r0);
    const Results r = engine.compute();
    const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i < opt.warmup) continue;
    totals.push_back(total);
    const auto& t = r.timing;
    stages["upload"].push_back(t.upload_ms);
    stages["direct_kernel"].push_back(t.direct_kernel_ms);
    refine_ms.push_back(t.direct_refine_ms);
    refined_texels = t.refined_texels;
    stages["reduction"].push_back(t.reduction_ms);
    stages["sensors"].push_back(t.sensors_ms);
    stages["readback"].push_back(t.readback_ms);
    stages["solve"].push_back(t.solve_ms);
    iterations.push_back(r.solver.iterations);
    solver = r.solver;
    stages["indirect"].push_back(t.indirect_ms);
    const double device = t.upload_ms + t.direct_kernel_ms + t.reduction_ms + t.sensors_ms + t.readback_ms;
    stages["host_other"].push_back(std::max(0.0, total - device - t.solve_ms - t.indirect_ms));
  }
  const double total_ms = median(totals);
  const double kernel_ms = median(stages["direct_kernel"]);
  const double texels = static_cast<double>(engine.texel_count());
  const double luminaires = static_cast<double>(scene.luminaires.size());
  const double evals_per_s = kernel_ms > 0 ? texels * luminaires / (kernel_ms * 1e-3) : 0.0;

  bool have_scalar = opt.baseline == "scalar";
  double scalar_ms = 0, scalar_diff = 0;
  if (have_scalar) {
    std::vector<double> runs;
    for (int i = 0; i < 3; ++i) {
      const ScalarBaseline b = engine.run_scalar_baseline();
      runs.push_back(b.milliseconds);
      scalar_diff = std::max(scalar_diff, b.max_rel_diff);
    }
    scalar_ms = median(runs);
  }
  const KernelBuildInfo build = engine.kernel_build();

  if (opt.json) {
    // nlohmann writes a non-finite number as null, never as `nan`.
    nlohmann::ordered_json o;
    o["device"] = engine.device_name();
    o["scene"] = scene.name;
    o["indirect"] = engine.indirect_mode();
    o["luminaires"] = scene.luminaires.size();
    o["texels"] = engine.texel_count();
    o["repeat"] = opt.repeat;
    o["total_ms"] = total_ms;
    o["min_ms"] = *std::min_element(totals.begin(), totals.end());
    o["max_ms"] = *std::max_element(totals.begin(), totals.end());
    nlohmann::ordered_json stage_medians = nlohmann::ordered_json::object();
    for (const auto& [name, values] : stages) stage_medians[name] = median(values);
    o["stages"] = stage_medians;
    o["evaluations_per_s"] = evals_per_s;
    o["direct_refine_ms"] = median(refine_ms);
    o["refined_texels"] = refined_texels;
    o["setup_ms"] = setup_ms;
    if (!solver.exchange.empty()) {
      o["radiosity"] = {{"exchange", solver.exchange},
                        {"patches", solver.patches},
                        {"links", solver.links},
                        {"tolerance", solver.radiosity_tolerance},
                        {"iterations_median", median(iterations)}};
    }
    o["kernel_build_ms"] = build.milliseconds;
    o["kernel_from_cache"] = build.from_cache;
    if (have_scalar) {
      o["scalar_reference_ms"] = scalar_ms;
      o["scalar_max_rel_diff"] = scalar_diff;
      o["speedup_vs_scalar"] = total_ms > 0 ? scalar_ms / total_ms : 0.0;
    }
    std::cout << o.dump() << "\n";
    return 0;
  }
  std::printf("bench %s on %s (indirect: %s)\n", scene.name.c_str(), engine.device_name().c_str(), engine.indirect_mode().c_str());
  std::printf("  %d luminaires x %.0f texels, %d timed updates after %d warm-up\n", static_cast<int>(luminaires), texels,
              opt.repeat, opt.warmup);
  std::printf("  full update: median %.3f ms (min %.3f, max %.3f)\n", total_ms, *std::min_element(totals.begin(), totals.end()),
              *std::max_element(totals.begin(), totals.end()));
  for (const auto& [name, values] : stages) {
    std::vector<double> v = values;
    std::sort(v.begin(), v.end());
    std::printf("    %-14s median %8.3f ms  min %8.3f  max %8.3f\n", name.c_str(), median(values), v.front(), v.back());
  }
  std::printf("  direct kernel: %.1f M luminaire-texel evaluations per second\n", evals_per_s * 1e-6);
  std::printf("  of which %.3f ms (median) recompute %zu texels with sub-cells (near a source or a curved table)\n",
              median(refine_ms), refined_texels);
  if (!solver.exchange.empty())
    std::printf("  radiosity: %s exchange, %zu patches, %zu links, %.0f solver iterations (median)\n", solver.exchange.c_str(),
                solver.patches, solver.links, median(iterations));
  std::printf("  engine setup %.0f ms (kernels %s in %.0f ms)\n", setup_ms, build.from_cache ? "from cache" : "compiled",
              build.milliseconds);
  if (have_scalar) {
    std::printf("  scalar C++ reference (1 thread): %.3f ms, %.2fx slower than the full update; max rel. diff %.2e\n",
                scalar_ms, total_ms > 0 ? scalar_ms / total_ms : 0.0, scalar_diff);
  }
  return 0;
}

}  // namespace luxgrid::cli
