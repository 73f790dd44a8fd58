#pragma once
// The scene's occluders on the device (kernels/occlusion.h): uploaded once, then bound to any
// kernel that tests visibility.
#include <array>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/cl/device_types.hpp"
#include "host/scene/occluders.hpp"

namespace luxgrid::detail {

class DeviceOccluders {
 public:
  DeviceOccluders(ClRuntime& runtime, const Occluders& occluders);
  /// Binds the grid header and its four buffers to arguments first .. first + 4 of `kernel`
  /// (the order of lg_segment_blocked's parameters).
  void bind(cl::Kernel& kernel, cl_uint first) const;

 private:
  lg_occlusion header_{};
  cl::Buffer boxes_, walls_, cell_start_, cell_items_;
};

/// The device's answer for each segment (1: blocked), through kernels/visibility.cl.
std::vector<int> device_segments_blocked(ClRuntime& runtime, const Occluders& occluders,
                                         const std::vector<std::array<Vec3, 2>>& segments);

}  // namespace luxgrid::detail
