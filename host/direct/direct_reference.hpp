#pragma once
// Host implementations of the direct stage with the kernel's rule (docs/direct.md):
//  - reference_direct_lux: double precision with the model's own bilinear I(C, gamma): a
//    port check of the kernels (the same rule, so it cannot find a flaw of the rule itself;
//    tests/test_cell_mean_reference.cpp integrates the cell means independently);
//  - scalar_direct_lux: a plain single-threaded float loop over the device tables with
//    std::atan2, the baseline that `luxgrid bench --baseline scalar` times.
#include <luxgrid/results.hpp>

#include <vector>

#include "host/cl/device_types.hpp"
#include "host/direct/lid_atlas.hpp"

namespace luxgrid::detail {

struct ReferenceLuminaire {
  const Photometry* photometry = nullptr;
  Vec3 position{0, 0, 0};
  Vec3 rotation_deg{0, 0, 0};
  double candela_scale = 1.0;
};

/// Mean direct illuminance of every texel (flat, Face order, v-major), initial lux.
std::vector<double> reference_direct_lux(const std::array<FaceGrid, k_face_count>& grids,
                                         const std::vector<ReferenceLuminaire>& luminaires);

/// Point illuminance at p with unit normal n.
double reference_point_lux(const Vec3& p, const Vec3& n, const std::vector<ReferenceLuminaire>& luminaires);

/// The kernel's arithmetic on the host, single-threaded, float.
std::vector<float> scalar_direct_lux(const std::vector<lg_face>& faces, const std::vector<lg_luminaire>& luminaires,
                                     const LidAtlas& atlas);

}  // namespace luxgrid::detail
