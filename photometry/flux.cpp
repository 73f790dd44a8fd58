// Flux of the bilinear model, integrated exactly.
//
// In one cell [C0, C1] x [g0, g1] the model is bilinear in (C, gamma). Integrating over C first
// gives dC/2 * (left(g) + right(g)), a function linear in gamma, so the cell's flux is
//   dC/2 * integral_{g0}^{g1} (u0 + (u1 - u0) t) sin(g) dg,  t = (g - g0) / dg,
// with u0, u1 the sums of the two corner values at g0 and g1. With
//   S = cos g0 - cos g1  and  B = (sin g1 - sin g0 - dg cos g1) / dg  (= integral of t sin g),
// that is dC/2 * (u0 (S - B) + u1 B). A cell that crosses gamma = 90 is split there, so the
// downward and upward parts are exact as well.
//
// Only cells inside the measured gamma range count: the model is 0 outside it (the cell from
// the last measured row to the row of 0 at 180 is not lit at all, not a ramp), and both ends
// of that range are grid nodes, so no cell is cut.
#include <cmath>

#include "luxgrid/photometry.hpp"

namespace luxgrid {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

/// integral over [ga, gb] (radians) of the linear function through (ga, va), (gb, vb) times sin g.
double linear_times_sin(double ga, double gb, double va, double vb) {
  const double dg = gb - ga;
  if (dg <= 0.0) return 0.0;
  const double s = std::cos(ga) - std::cos(gb);
  const double b = (std::sin(gb) - std::sin(ga) - dg * std::cos(gb)) / dg;
  return va * (s - b) + vb * b;
}
}  // namespace

FluxSummary integrate_flux(const Photometry& p) {
  FluxSummary flux;
  const std::size_t nc = p.c_deg.size();
  const std::size_t ng = p.gamma_deg.size();
  if (nc < 2 || ng < 2 || p.candela.size() != nc * ng) return flux;
  const double half_pi = 90.0 * kDegToRad;
  for (std::size_t ic = 0; ic + 1 < nc; ++ic) {
    const double dc = (p.c_deg[ic + 1] - p.c_deg[ic]) * kDegToRad;
    for (std::size_t ig = 0; ig + 1 < ng; ++ig) {
      if (p.gamma_deg[ig] < p.measured_gamma_deg[0] || p.gamma_deg[ig + 1] > p.measured_gamma_deg[1]) continue;
      const double g0 = p.gamma_deg[ig] * kDegToRad;
      const double g1 = p.gamma_deg[ig + 1] * kDegToRad;
      const double u0 = p.candela[ic * ng + ig] + p.candela[(ic + 1) * ng + ig];
      const double u1 = p.candela[ic * ng + ig + 1] + p.candela[(ic + 1) * ng + ig + 1];
      if (g1 <= half_pi) {
        flux.downward_lm += 0.5 * dc * linear_times_sin(g0, g1, u0, u1);
      } else if (g0 >= half_pi) {
        flux.upward_lm += 0.5 * dc * linear_times_sin(g0, g1, u0, u1);
      } else {
        const double t = (half_pi - g0) / (g1 - g0);
        const double um = u0 + (u1 - u0) * t;
        flux.downward_lm += 0.5 * dc * linear_times_sin(g0, half_pi, u0, um);
        flux.upward_lm += 0.5 * dc * linear_times_sin(half_pi, g1, um, u1);
      }
    }
  }
  flux.total_lm = flux.downward_lm + flux.upward_lm;
  return flux;
}

}  // namespace luxgrid
