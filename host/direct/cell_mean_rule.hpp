#pragma once
// The far/near rule of a texel's cell mean (docs/direct.md; constants in kernels/luxgrid_types.h).
// The curvature refinement (curvature_bound, refine_count, texel_tolerance) decides where the
// far rule's centre intensity is not close enough to the cell's mean intensity.
// Let s be the larger side of a cell and r the distance from the source to the cell centre.
//   - Far (s / r < LG_NEAR_FIELD_RATIO): the centre value I cos(theta) / r^2 times the
//     second-order mean factor of the geometric term over the cell.
//   - Near: n x n sub-cells weighted by their exact solid angle, n from the ratio s / r.
// The host's one definition, for any Real: the scalar reference (host/direct/direct_reference.cpp)
// and the direct engine's near-texel list use it. The device copy is lg_is_near,
// lg_cell_mean_factor and the sub-cell count of lg_near_illuminance in kernels/direct.cl.
#include <algorithm>
#include <cmath>

#include "luxgrid_types.h"

namespace luxgrid::detail {

/// True when a cell of larger side s is in the near field of a source at squared distance r2.
/// ratio: LG_NEAR_FIELD_RATIO, or LG_OPENING_NEAR_RATIO for a quadrature point of an opening.
template <class Real>
bool is_near_field(Real s, Real r2, Real ratio = static_cast<Real>(LG_NEAR_FIELD_RATIO)) {
  return s * s >= ratio * ratio * r2;
}

/// Second-order mean of the geometric term h / r^3 over a du x dv cell whose centre is offset
/// (a, b) in-plane from the source's foot point, relative to its centre value.
template <class Real>
Real far_cell_mean_factor(Real a, Real b, Real r2, Real du, Real dv) {
  return Real(1) + (du * du * (Real(5) * a * a - r2) + dv * dv * (Real(5) * b * b - r2)) / (Real(8) * r2 * r2);
}

/// Sub-cells per side of a near cell.
template <class Real>
int near_subcell_count(Real s, Real r2) {
  return std::min(static_cast<int>(std::ceil(static_cast<Real>(LG_SUBCELLS_PER_RATIO) * s / std::sqrt(r2))),
                  LG_MAX_SUBCELLS);
}

/// Bound of the error of a cell's centre intensity against its mean (in the file's candela):
/// `screen` for the cell as it is, each kink at its place; the worst case per axis for
/// sub-cells in kink_u/v (falling as 1/n^2 with n sub-cells along the axis) and step_u/v
/// (falling as 1/n). Host twin of lg_curvature_bound in kernels/direct.cl, with the same
/// arguments: the distribution's LG_CURV_* tables, the unit direction w to the cell centre and
/// the cell axes eu, ev in the luminaire's frame, the sides over the distance, and c, gamma with
/// their interval, fraction and interval width on the table's axes.
template <class Real>
struct CurvatureBound {
  Real screen = 0;
  bool modelled = false;  ///< the far rule's corrections hold (set by the caller's far value)
  Real kink_u = 0, kink_v = 0, step_u = 0, step_v = 0;
};

template <class Real>
Real curvature_c_sum(const float* pc, Real lo, Real hi) {
  const auto bin = [](Real a) { return std::clamp(static_cast<int>(a), 0, LG_CURV_C_BINS - 1); };
  if (hi - lo >= Real(360)) return pc[LG_CURV_C_BINS];
  Real extra = 0;
  if (lo < Real(0)) {
    extra = pc[LG_CURV_C_BINS] - pc[bin(lo + Real(360))];
    lo = 0;
  }
  if (hi >= Real(360)) {
    extra = pc[bin(hi - Real(360)) + 1];
    hi = Real(359.999);
  }
  return extra + pc[bin(hi) + 1] - pc[bin(lo)];
}

template <class Real>
Real kink_at(Real x, Real delta) {
  const Real m = std::max(Real(0.5) * delta - x, Real(0));
  return delta > Real(0) ? m * m / (Real(2) * delta) : Real(0);
}

struct CurvatureTables {
  const float* t = nullptr;  // LG_CURV_* tables of the distribution
  int n_c = 0, n_gamma = 0;
  float lit_lo = -1, lit_hi = 181, jump_lo = 0, jump_hi = 0;
};

template <class Real>
CurvatureBound<Real> curvature_bound(const CurvatureTables& T, const Real w[3], const Real eu[3], const Real ev[3], Real qu,
                                     Real qv, Real c, Real gamma, int ic, Real tc, Real wc, int ig, Real tg, Real wg) {
  const float* t = T.t;
  const Real deg = Real(57.295779513082320876);
  const Real sin2 = w[0] * w[0] + w[1] * w[1];
  const Real sin_g = std::max(std::sqrt(sin2), Real(1e-6));
  const auto wdot = [&](const Real e[3]) { return w[0] * e[0] + w[1] * e[1] + w[2] * e[2]; };
  const Real gu = std::min(std::fabs(eu[2] - w[2] * wdot(eu)) / sin_g, Real(1)) * qu * deg;
  const Real gv = std::min(std::fabs(ev[2] - w[2] * wdot(ev)) / sin_g, Real(1)) * qv * deg;
  const Real span_g = gu + gv;
  const Real lo = std::max(gamma - Real(0.5) * span_g, Real(0)), hi = std::min(gamma + Real(0.5) * span_g, Real(180));
  const auto bin_g = [](Real a) {
    return std::clamp(static_cast<int>(a * static_cast<Real>(LG_CURV_G_PER_DEG)), 0, LG_CURV_G_BINS - 1);
  };
  const Real kg = t[LG_CURV_KINK_G + bin_g(hi) + 1] - t[LG_CURV_KINK_G + bin_g(lo)];
  const Real eg = Real(0.5) * span_g < t[LG_CURV_MIN_STEP]
                      ? t[LG_CURV_NODES + ig] * kink_at(tg * wg, span_g) + t[LG_CURV_NODES + ig + 1] * kink_at((Real(1) - tg) * wg, span_g)
                      : Real(0.125) * kg * span_g;
  const Real map = t[LG_CURV_SLOPE_G + bin_g(gamma)] * deg / Real(12);
  Real kc = 0, au = 0, av = 0, ec = 0;
  if (T.n_c > 2) {
    au = std::min(std::fabs(w[0] * eu[1] - w[1] * eu[0]) / sin_g, Real(1)) * qu * deg;
    av = std::min(std::fabs(w[0] * ev[1] - w[1] * ev[0]) / sin_g, Real(1)) * qv * deg;
    const Real span_a = au + av;
    const Real span_c = std::min(span_a / sin_g, Real(360));
    const int band = Real(0.5) * span_g > Real(10) ? LG_CURV_BANDS - 1 : std::min(static_cast<int>(gamma * Real(0.1)), LG_CURV_BANDS - 2);
    kc = curvature_c_sum(t + LG_CURV_KINK_C + band * (LG_CURV_C_BINS + 1), c - Real(0.5) * span_c, c + Real(0.5) * span_c);
    const float* kn = t + LG_CURV_NODES + T.n_gamma + band * T.n_c;
    ec = Real(0.5) * span_c < t[LG_CURV_MIN_STEP + 1]
             ? kn[ic] * kink_at(tc * wc * sin_g, span_a) + kn[ic + 1] * kink_at((Real(1) - tc) * wc * sin_g, span_a)
             : Real(0.125) * kc * span_a;
  }
  Real jump = 0, step = 0;
  if (lo < T.lit_lo && hi > T.lit_lo) {
    jump += T.jump_lo;
    step += T.jump_lo * std::max(Real(0.5) * span_g - std::fabs(T.lit_lo - gamma), Real(0)) / span_g;
  }
  if (lo < T.lit_hi && hi > T.lit_hi) {
    jump += T.jump_hi;
    step += T.jump_hi * std::max(Real(0.5) * span_g - std::fabs(T.lit_hi - gamma), Real(0)) / span_g;
  }
  const Real share = span_g > Real(0) ? Real(0.5) * jump / span_g : Real(0);
  CurvatureBound<Real> b;
  b.kink_u = Real(0.125) * (kg * gu + kc * au) + map * qu * qu;
  b.kink_v = Real(0.125) * (kg * gv + kc * av) + map * qv * qv;
  b.step_u = gu * share;
  b.step_v = gv * share;
  b.screen = eg + ec + map * (qu * qu + qv * qv) + step;
  return b;
}

/// Sub-cells along one axis for a share `tol` of the texel's tolerance (lg_refine_count).
template <class Real>
int refine_count(Real kink, Real step, Real tol) {
  if (!(tol > Real(0))) return 1;
  const Real n = std::max(std::sqrt(Real(4) * kink / tol), Real(4) * step / tol);
  return static_cast<int>(std::clamp(std::ceil(n), Real(1), static_cast<Real>(LG_MAX_REFINE)));
}

/// A texel's tolerance: LG_CURV_TOL of its value, never of less than LG_CURV_RELEVANT of its
/// face's maximum (lg_texel_tolerance).
template <class Real>
Real texel_tolerance(Real value, Real face_max) {
  return static_cast<Real>(LG_CURV_TOL) * std::max(value, static_cast<Real>(LG_CURV_RELEVANT) * face_max);
}

}  // namespace luxgrid::detail
