#pragma once
// An isotropic point source of the given lumens (I = Phi / 4 pi on a one-plane table), for
// tests that build scenes in code.
#include <luxgrid/photometry.hpp>

#include <memory>

namespace luxgrid::test {

inline std::shared_ptr<const Photometry> isotropic(double lumens) {
  const double cd = lumens / (4.0 * 3.14159265358979323846);
  return std::make_shared<const Photometry>(photometry_from_table({0.0}, {0.0, 90.0, 180.0}, {cd, cd, cd}, "isotropic"));
}

}  // namespace luxgrid::test
