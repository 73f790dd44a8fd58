// `luxgrid bench SCENE`: warm-up, then N timed full updates (direct kernel, reductions, solve,
// readback of every texel), medians per stage from OpenCL profiling events and the host clock.
// Each update moves luminaire 0 by a millimetre and back, as a drag in the viewer would, so the
// luminaire upload is part of what is timed.
#include "app/bench_command.hpp"

#include <luxgrid/luxgrid.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace luxgrid::cli {
namespace {

struct BenchOptions {
  std::string scene = "bench/office8.json";
  int repeat = 50;
  int warmup = 5;
  bool json = false;
  std::string device;
  std::string indirect;
  std::string baseline;
} g_bench;

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string json_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

void register_bench_command(CLI::App& app) {
  auto* b = app.add_subcommand("bench", "Time the full update (kernel, reductions, solve, readback)");
  b->add_option("SCENE", g_bench.scene, "Scene file (default bench/office8.json)");
  b->add_option("--repeat", g_bench.repeat, "Timed updates (default 50)")->check(CLI::Range(1, 100000));
  b->add_option("--warmup", g_bench.warmup, "Untimed updates first (default 5)")->check(CLI::Range(0, 1000));
  b->add_flag("--json", g_bench.json, "Print one JSON object");
  b->add_option("--device", g_bench.device, "OpenCL device: index, cpu, gpu or part of the name");
  b->add_option("--indirect", g_bench.indirect, "Override the scene's indirect mode")->check(CLI::IsMember({"basic", "radiosity"}));
  b->add_option("--baseline", g_bench.baseline, "Also time the single-threaded scalar C++ loop")->check(CLI::IsMember({"scalar"}));
}

int run_bench_command() {
  EngineOptions options;
  options.device = g_bench.device;
  if (g_bench.indirect == "basic") options.indirect = IndirectMode::basic;
  if (g_bench.indirect == "radiosity") options.indirect = IndirectMode::radiosity;
  const auto t_engine = std::chrono::steady_clock::now();
  Engine engine(load_scene(g_bench.scene), options);
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_engine).count();
  const Scene& scene = engine.scene();
  const Vec3 p0 = scene.luminaires.front().position;
  const Vec3 r0 = scene.luminaires.front().rotation_deg;

  std::map<std::string, std::vector<double>> stages;
  std::vector<double> totals;
  for (int i = 0; i < g_bench.warmup + g_bench.repeat; ++i) {
    Vec3 p = p0;
    p[0] += (i % 2) ? 0.001 : 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    engine.set_luminaire_pose(0, p, r0);
    const Results r = engine.compute();
    const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (i < g_bench.warmup) continue;
    totals.push_back(total);
    const auto& t = r.timing;
    stages["upload"].push_back(t.upload_ms);
    stages["direct_kernel"].push_back(t.direct_kernel_ms);
    stages["reduction"].push_back(t.reduction_ms);
    stages["sensors"].push_back(t.sensors_ms);
    stages["readback"].push_back(t.readback_ms);
    stages["solve"].push_back(t.solve_ms);
    stages["indirect"].push_back(t.indirect_ms);
    const double device = t.upload_ms + t.direct_kernel_ms + t.reduction_ms + t.sensors_ms + t.readback_ms;
    stages["host_other"].push_back(std::max(0.0, total - device - t.solve_ms - t.indirect_ms));
  }
  const double total_ms = median(totals);
  const double kernel_ms = median(stages["direct_kernel"]);
  const double texels = static_cast<double>(engine.texel_count());
  const double luminaires = static_cast<double>(scene.luminaires.size());
  const double evals_per_s = kernel_ms > 0 ? texels * luminaires / (kernel_ms * 1e-3) : 0.0;

  bool have_scalar = g_bench.baseline == "scalar";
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

  if (g_bench.json) {
    std::ostringstream o;
    o << "{\"device\": " << json_string(engine.device_name()) << ", \"scene\": " << json_string(scene.name)
      << ", \"indirect\": " << json_string(engine.indirect_mode()) << ", \"luminaires\": " << scene.luminaires.size()
      << ", \"texels\": " << engine.texel_count() << ", \"repeat\": " << g_bench.repeat
      << ", \"total_ms\": " << json_number(total_ms)
      << ", \"min_ms\": " << json_number(*std::min_element(totals.begin(), totals.end()))
      << ", \"max_ms\": " << json_number(*std::max_element(totals.begin(), totals.end())) << ", \"stages\": {";
    bool first = true;
    for (const auto& [name, values] : stages) {
      o << (first ? "" : ", ") << json_string(name) << ": " << json_number(median(values));
      first = false;
    }
    o << "}, \"evaluations_per_s\": " << json_number(evals_per_s) << ", \"setup_ms\": " << json_number(setup_ms)
      << ", \"kernel_build_ms\": " << json_number(build.milliseconds)
      << ", \"kernel_from_cache\": " << (build.from_cache ? "true" : "false");
    if (have_scalar) {
      o << ", \"scalar_reference_ms\": " << json_number(scalar_ms) << ", \"scalar_max_rel_diff\": " << json_number(scalar_diff)
        << ", \"speedup_vs_scalar\": " << json_number(total_ms > 0 ? scalar_ms / total_ms : 0.0);
    }
    o << "}";
    std::cout << o.str() << "\n";
    return 0;
  }
  std::printf("bench %s on %s (indirect: %s)\n", scene.name.c_str(), engine.device_name().c_str(), engine.indirect_mode().c_str());
  std::printf("  %d luminaires x %.0f texels, %d timed updates after %d warm-up\n", static_cast<int>(luminaires), texels,
              g_bench.repeat, g_bench.warmup);
  std::printf("  full update: median %.3f ms (min %.3f, max %.3f)\n", total_ms, *std::min_element(totals.begin(), totals.end()),
              *std::max_element(totals.begin(), totals.end()));
  for (const auto& [name, values] : stages) {
    std::vector<double> v = values;
    std::sort(v.begin(), v.end());
    std::printf("    %-14s median %8.3f ms  min %8.3f  max %8.3f\n", name.c_str(), median(values), v.front(), v.back());
  }
  std::printf("  direct kernel: %.1f M luminaire-texel evaluations per second\n", evals_per_s * 1e-6);
  std::printf("  engine setup %.0f ms (kernels %s in %.0f ms)\n", setup_ms, build.from_cache ? "from cache" : "compiled",
              build.milliseconds);
  if (have_scalar) {
    std::printf("  scalar C++ reference (1 thread): %.3f ms, %.2fx slower than the full update; max rel. diff %.2e\n",
                scalar_ms, total_ms > 0 ? scalar_ms / total_ms : 0.0, scalar_diff);
  }
  return 0;
}

}  // namespace luxgrid::cli
