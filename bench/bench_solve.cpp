// The Basic Method: exchange factors of a room (once per geometry) and the 4 x 4 solve (per
// update).
#include <benchmark/benchmark.h>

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
