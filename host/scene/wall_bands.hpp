#pragma once
// The Basic Method bands of the walls (contract: "The CIE Basic Method surfaces"): the frieze
// above the luminaire plane, the walls between the two planes, and below the working plane
// the part of the floor cavity. The host's one definition of both band rules; the device copy
// of the area split is lg_flux_partials in kernels/direct.cl.
#include <luxgrid/surfaces.hpp>

#include <algorithm>
#include <limits>

namespace luxgrid::detail {

/// Length of [a0, a1] inside [b0, b1]; 0 when they are disjoint.
inline double interval_overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

struct WallBands {
  double workplane_height = 0.0;
  double luminaire_plane_height = 0.0;

  /// The band whose indirect offset a wall point at height z takes (the band that holds a
  /// texel's centre); below the working plane, the working plane's.
  Surface band_at(double z) const {
    if (z > luminaire_plane_height) return Surface::frieze;
    if (z >= workplane_height) return Surface::walls;
    return Surface::workplane;
  }

  /// Length of the wall row [z0, z1] in the frieze: a straddling row gives its flux to the
  /// bands by the fraction of its area in each.
  double frieze_length(double z0, double z1) const {
    return interval_overlap(z0, z1, luminaire_plane_height, std::numeric_limits<double>::infinity());
  }
  /// Length of the wall row [z0, z1] in the walls band.
  double walls_length(double z0, double z1) const {
    return interval_overlap(z0, z1, workplane_height, luminaire_plane_height);
  }
};

}  // namespace luxgrid::detail
