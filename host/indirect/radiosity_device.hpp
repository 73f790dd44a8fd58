#pragma once
// The radiosity mode's geometry stage on the device (kernels/radiosity.cl): the exchange
// matrix of the patches and the gather operator from patches to points. The device structs
// are defined once, in kernels/luxgrid_types.h, and checked in host/cl/device_types.hpp.
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/indirect/patches.hpp"

namespace luxgrid::detail {

/// The exchange matrix G (n x n, row-major, G_ij = A_i F_ij, G_ii = 0, symmetric) computed on
/// the device by kernels/radiosity.cl. `milliseconds` gets the kernel + readback time.
std::vector<float> device_exchange_matrix(ClRuntime& runtime, const std::vector<RadPatch>& patches,
                                          double* milliseconds = nullptr);

/// A point where the indirect irradiance is gathered: position and unit normal; patches in
/// the plane x[plane_axis] == plane_coord are skipped (plane_axis < 0: none).
struct GatherPoint {
  Vec3 position{0, 0, 0};
  Vec3 normal{0, 0, 1};
  int plane_axis = -1;
  double plane_coord = 0.0;
};

/// KT[j * points + p] = F(point p -> patch j), on the device.
std::vector<float> device_gather_operator(ClRuntime& runtime, const std::vector<GatherPoint>& points,
                                          const std::vector<RadPatch>& patches, double* milliseconds = nullptr);

}  // namespace luxgrid::detail
