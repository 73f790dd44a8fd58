// Direct stage scaling: luminaires x texels (1, 8, 32 luminaires; 10, 5, 2.5 cm texels) in the
// 6 x 4 x 3 m office, on the default device. Counters: luminaire-texel evaluations per second
// (device time of the direct kernels) and the flux reduction's device time.
#include <benchmark/benchmark.h>

#include <luxgrid/luxgrid.hpp>

#include <cmath>
#include <memory>

#include "host/direct/direct_engine.hpp"
#include "host/direct/direct_reference.hpp"

namespace {

constexpr double k_pi = 3.14159265358979323846;

// A direct/indirect distribution on a 5 x 2.5 degree grid (quadrant symmetry).
const luxgrid::Photometry& office_distribution() {
  static const luxgrid::Photometry p = [] {
    std::vector<double> c, g, cd;
    for (int i = 0; i <= 18; ++i) c.push_back(5.0 * i);
    for (int j = 0; j <= 72; ++j) g.push_back(2.5 * j);
    for (double ci : c)
      for (double gi : g) {
        const double down = gi <= 90 ? 900 * std::pow(std::cos(gi * k_pi / 180), 1.3) * (0.8 + 0.2 * std::sin(ci * k_pi / 180)) : 0.0;
        const double up = gi > 90 ? 250 * std::sin((gi - 90) * k_pi / 90) : 0.0;
        cd.push_back(down + up);
      }
    return luxgrid::photometry_from_table(c, g, cd, "bench-office");
  }();
  return p;
}

luxgrid::detail::ClRuntime& runtime() {
  static luxgrid::detail::ClRuntime rt("");
  return rt;
}

void BM_DirectStage(benchmark::State& state) {
  const int luminaires = static_cast<int>(state.range(0));
  const double texel = static_cast<double>(state.range(1)) / 1000.0;
  const luxgrid::Room room{6.0, 4.0, 3.0};
  const auto grids = luxgrid::make_face_grids(room, 0.85, texel);
  const std::vector<const luxgrid::Photometry*> lids = {&office_distribution()};
  luxgrid::detail::DirectEngine engine(runtime(), grids, 0.85, 2.6, lids, static_cast<std::size_t>(luminaires));
  std::vector<luxgrid::detail::LuminaireInstance> lums;
  const int nx = static_cast<int>(std::ceil(std::sqrt(luminaires * 1.5)));
  for (int k = 0; k < luminaires; ++k) {
    const int ix = k % nx, iy = k / nx;
    const int ny = (luminaires + nx - 1) / nx;
    lums.push_back({{6.0 * (ix + 0.5) / nx, 4.0 * (iy + 0.5) / ny, 2.6}, {0, 0, 90}, 1.0, 0});
  }
  engine.set_luminaires(lums);
  luxgrid::detail::DirectRun out;
  for (int i = 0; i < 3; ++i) engine.run(out, false);  // PoCL compiles per work-group size at first launch
  double kernel_ms = 0, reduction_ms = 0;
  for (auto _ : state) {
    engine.run(out, true);
    kernel_ms += out.kernel_ms;
    reduction_ms += out.reduction_ms;
    benchmark::DoNotOptimize(out.channel_flux_lm);
  }
  const double n = static_cast<double>(state.iterations());
  const double evaluations = static_cast<double>(engine.texel_count()) * luminaires;
  state.counters["texels"] = static_cast<double>(engine.texel_count());
  state.counters["luminaires"] = luminaires;
  state.counters["lum_x_texels"] = evaluations;
  state.counters["kernel_ms"] = kernel_ms / n;
  state.counters["reduction_ms"] = reduction_ms / n;
  state.counters["evals_per_s"] = evaluations / (kernel_ms / n * 1e-3);
}
BENCHMARK(BM_DirectStage)
    ->ArgsProduct({{1, 8, 32}, {100, 50, 25}})
    ->ArgNames({"luminaires", "texel_mm"})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.5);

// The scalar single-threaded C++ loop on the same tables (the bench's baseline).
void BM_ScalarReference(benchmark::State& state) {
  const int luminaires = static_cast<int>(state.range(0));
  const luxgrid::Room room{6.0, 4.0, 3.0};
  const auto grids = luxgrid::make_face_grids(room, 0.85, 0.05);
  const std::vector<const luxgrid::Photometry*> lids = {&office_distribution()};
  luxgrid::detail::DirectEngine engine(runtime(), grids, 0.85, 2.6, lids, static_cast<std::size_t>(luminaires));
  std::vector<luxgrid::detail::LuminaireInstance> lums;
  for (int k = 0; k < luminaires; ++k) lums.push_back({{0.75 + 1.5 * (k % 4), 1.0 + 2.0 * ((k / 4) % 2), 2.6}, {0, 0, 90}, 1.0, 0});
  engine.set_luminaires(lums);
  for (auto _ : state) {
    auto values = luxgrid::detail::scalar_direct_lux(engine.face_table(), engine.device_luminaires(), engine.atlas());
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(engine.texel_count()) * luminaires,
                                                     benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ScalarReference)->Arg(1)->Arg(8)->ArgName("luminaires")->Unit(benchmark::kMillisecond);

}  // namespace
