// Upload of the occluders and the batch visibility kernel (host/direct/occlusion_device.hpp).
#include "host/direct/occlusion_device.hpp"

#include <string>

namespace luxgrid::detail {
namespace {

static_assert(static_cast<double>(LG_OCCLUSION_EPS) == static_cast<double>(static_cast<float>(k_occlusion_eps_m)),
              "the host and the device must block segments by the same margin");

// OpenCL refuses zero-sized buffers: an empty list is one unused element.
template <class T>
cl::Buffer upload(ClRuntime& runtime, std::vector<T> items) {
  if (items.empty()) items.resize(1);
  return cl::Buffer(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, items.size() * sizeof(T), items.data());
}

}  // namespace

DeviceOccluders::DeviceOccluders(ClRuntime& runtime, const Occluders& o) {
  std::vector<lg_box> boxes;
  boxes.reserve(o.boxes.size());
  for (const Occluders::Box& b : o.boxes) {
    lg_box d;
    d.centre = to_float4(b.centre[0], b.centre[1], b.centre[2], b.cos_z);
    d.halves = to_float4(b.half[0], b.half[1], b.half[2], b.sin_z);
    boxes.push_back(d);
  }
  std::vector<lg_wall> walls;
  for (const auto& w : o.walls) {
    lg_wall d;
    d.ends = to_float4(w[0][0], w[0][1], w[1][0], w[1][1]);
    walls.push_back(d);
  }
  header_.origin = to_float4(o.x0, o.y0, o.cell, 1.0 / o.cell);
  header_.nx = o.nx;
  header_.ny = o.ny;
  header_.boxes = static_cast<cl_int>(o.boxes.size());
  header_.walls = static_cast<cl_int>(o.walls.size());
  boxes_ = upload(runtime, std::move(boxes));
  walls_ = upload(runtime, std::move(walls));
  cell_start_ = upload(runtime, o.cell_start);
  cell_items_ = upload(runtime, o.cell_items);
}

void DeviceOccluders::bind(cl::Kernel& kernel, cl_uint first) const {
  kernel.setArg(first, header_);
  kernel.setArg(first + 1, boxes_);
  kernel.setArg(first + 2, walls_);
  kernel.setArg(first + 3, cell_start_);
  kernel.setArg(first + 4, cell_items_);
}

std::vector<int> device_segments_blocked(ClRuntime& runtime, const Occluders& occluders,
                                         const std::vector<std::array<Vec3, 2>>& segments) {
  std::vector<int> out(segments.size(), 0);
  if (segments.empty()) return out;
  static const std::vector<std::string> files = {"kernels/luxgrid_types.h", "kernels/occlusion.h", "kernels/visibility.cl"};
  // -DLG_VISIBILITY: the segment test alone, without the direct kernels' occlusion variant.
  try {
    cl::Program program = runtime.build_program(files, "-cl-std=CL1.2 -DLG_VISIBILITY");
    cl::Kernel kernel(program, "lg_segments_blocked");
    std::vector<lg_float4> a, b;
    for (const auto& s : segments) {
      a.push_back(to_float4(s[0][0], s[0][1], s[0][2]));
      b.push_back(to_float4(s[1][0], s[1][1], s[1][2]));
    }
    const DeviceOccluders device(runtime, occluders);
    cl::Buffer abuf = upload(runtime, std::move(a)), bbuf = upload(runtime, std::move(b));
    cl::Buffer obuf(runtime.context(), CL_MEM_WRITE_ONLY, out.size() * sizeof(cl_int));
    kernel.setArg(0, abuf);
    kernel.setArg(1, bbuf);
    kernel.setArg(2, static_cast<cl_int>(segments.size()));
    device.bind(kernel, 3);
    kernel.setArg(8, obuf);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(segments.size()), cl::NullRange);
    runtime.queue().enqueueReadBuffer(obuf, CL_TRUE, 0, out.size() * sizeof(cl_int), out.data());
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "segment visibility");
  }
  return out;
}

}  // namespace luxgrid::detail
