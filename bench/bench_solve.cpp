// The Basic Method: exchange factors of a room (once per geometry) and the 4 x 4 solve (per
// update); the radiosity mode at building scale.
#include <benchmark/benchmark.h>

#include <luxgrid/luxgrid.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "host/indirect/basic_method.hpp"

namespace {

void BM_BasicMethodSystem(benchmark::State& state) {
  for (auto _ : state) {
    auto sys = luxgrid::detail::basic_method_system({6.0, 4.0, 3.0, 0.85, 2.6});
    benchmark::DoNotOptimize(sys.exchange);
  }
}
BENCHMARK(BM_BasicMethodSystem)->Unit(benchmark::kMicrosecond);

void BM_BasicMethodSolve(benchmark::State& state) {
  const auto sys = luxgrid::detail::basic_method_system({6.0, 4.0, 3.0, 0.85, 2.6});
  const std::array<double, 4> rho = {0.8, 0.55, 0.55, 0.4};
  const std::array<double, 4> F = {2200.0, 90.0, 3100.0, 5900.0};
  for (auto _ : state) {
    auto sol = luxgrid::detail::solve_basic_method(sys, rho, F);
    benchmark::DoNotOptimize(sol.total_flux_lm);
  }
}
BENCHMARK(BM_BasicMethodSolve)->Unit(benchmark::kMicrosecond);

}  // namespace

// The radiosity mode at building scale (issue 15; docs/performance.md, "Building scale"): an
// empty L x W x 3 m office with one isotropic 3000 lm source per 12.5 m2 at 2.95 m, 12.5 cm
// texels, 0.25 m patches, the hierarchical exchange. One iteration is a full update after a
// 1 mm move of luminaire 0 (direct stage of that luminaire, solve, gather, results); the
// engine's setup (links and their form factors) is a counter.
namespace {

luxgrid::Scene open_plan(double length, double width) {
  luxgrid::Scene s;
  s.name = "bench-open-plan";
  s.room = {length, width, 3.0};
  s.workplane_height = 0.75;
  s.reflectance.ceiling = 0.8;
  s.reflectance.walls = 0.5;
  s.reflectance.floor = 0.2;
  s.indirect = luxgrid::IndirectMode::radiosity;
  s.texel_size = 0.125;
  s.patch_size = 0.25;
  static const auto iso = std::make_shared<const luxgrid::Photometry>(
      luxgrid::photometry_from_table({0.0}, {0.0, 90.0, 180.0}, {238.73, 238.73, 238.73}, "isotropic-3000lm"));
  const int nx = std::max(1, static_cast<int>(std::lround(std::sqrt(length * width / 12.5 * length / width))));
  const int ny = std::max(1, static_cast<int>(std::lround(length * width / 12.5 / nx)));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      luxgrid::LuminaireSpec l;
      l.photometry_path = "isotropic";
      l.photometry = iso;
      l.position = {(i + 0.5) * length / nx, (j + 0.5) * width / ny, 2.95};
      s.luminaires.push_back(l);
    }
  return s;
}

void BM_RadiosityBuildingScale(benchmark::State& state) {
  const double length = static_cast<double>(state.range(0)), width = static_cast<double>(state.range(1));
  luxgrid::EngineOptions options;
  options.exchange = luxgrid::RadiosityExchange::hierarchical;
  const auto t0 = std::chrono::steady_clock::now();
  luxgrid::Engine engine(open_plan(length, width), options);
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  luxgrid::Results r = engine.compute();
  const luxgrid::Vec3 p0 = engine.scene().luminaires.front().position;
  int i = 0;
  for (auto _ : state) {
    luxgrid::Vec3 p = p0;
    p[0] += (++i % 2) ? 0.001 : 0.0;
    engine.set_luminaire_pose(0, p, {0, 0, 0});
    r = engine.compute();
    benchmark::DoNotOptimize(r.workplane.mean_lux);
  }
  state.counters["floor_m2"] = length * width;
  state.counters["setup_ms"] = setup_ms;
  state.counters["patches"] = static_cast<double>(r.solver.patches);
  state.counters["links"] = static_cast<double>(r.solver.links);
}
BENCHMARK(BM_RadiosityBuildingScale)
    ->Args({10, 10})
    ->Args({30, 20})
    ->ArgNames({"length_m", "width_m"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(10);

}  // namespace
