#pragma once
// The far/near rule of a texel's cell mean (docs/direct.md; constants in kernels/luxgrid_types.h).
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
template <class Real>
bool is_near_field(Real s, Real r2) {
  const Real ratio = static_cast<Real>(LG_NEAR_FIELD_RATIO);
  return s * s >= ratio * ratio * r2;
}

/// The squared distance within which a cell of larger side s is in the near field.
template <class Real>
Real near_field_reach2(Real s) {
  const Real ratio = static_cast<Real>(LG_NEAR_FIELD_RATIO);
  return (s / ratio) * (s / ratio);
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

}  // namespace luxgrid::detail
