// Device exchange matrix and gather operator (host/indirect/radiosity_device.hpp).
#include "host/indirect/radiosity_device.hpp"

#include <chrono>
#include <string>

#include "host/cl/device_types.hpp"

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

cl_float4 f4(const Vec3& v, double w = 0.0) {
  cl_float4 r;
  r.s[0] = static_cast<float>(v[0]);
  r.s[1] = static_cast<float>(v[1]);
  r.s[2] = static_cast<float>(v[2]);
  r.s[3] = static_cast<float>(w);
  return r;
}

std::vector<lg_rad_patch> device_patches(const std::vector<RadPatch>& patches) {
  std::vector<lg_rad_patch> d(patches.size());
  for (std::size_t i = 0; i < patches.size(); ++i) {
    d[i].lo = f4(patches[i].lo);
    d[i].hi = f4(patches[i].hi);
    d[i].axis = patches[i].axis;
    d[i].side = static_cast<float>(patches[i].side);
    d[i].area = static_cast<float>(patches[i].area());
    d[i].pad = 0;
  }
  return d;
}

const std::vector<std::string>& radiosity_program_files() {
  static const std::vector<std::string> files = {"kernels/luxgrid_types.h", "kernels/lg_math.h", "kernels/radiosity.cl"};
  return files;
}

std::size_t round_up(std::size_t n, std::size_t m) { return (n + m - 1) / m * m; }

}  // namespace

std::vector<float> device_exchange_matrix(ClRuntime& runtime, const std::vector<RadPatch>& patches, double* milliseconds) {
  const auto t0 = Clock::now();
  const std::size_t n = patches.size();
  std::vector<float> G(n * n, 0.0f);
  if (n == 0) return G;
  try {
    cl::Program program = runtime.build_program(radiosity_program_files(), "-cl-std=CL1.2");
    cl::Kernel kernel(program, "lg_rad_exchange");
    auto dev = device_patches(patches);
    cl::Buffer pbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dev.size() * sizeof(lg_rad_patch), dev.data());
    cl::Buffer gbuf(runtime.context(), CL_MEM_WRITE_ONLY, G.size() * sizeof(float));
    kernel.setArg(0, pbuf);
    kernel.setArg(1, static_cast<cl_int>(n));
    kernel.setArg(2, gbuf);
    const std::size_t gs = round_up(n, 16);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(gs, gs), cl::NDRange(16, 1));
    runtime.queue().enqueueReadBuffer(gbuf, CL_TRUE, 0, G.size() * sizeof(float), G.data());
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "radiosity exchange matrix");
  }
  if (milliseconds) *milliseconds = ms_since(t0);
  return G;
}

std::vector<float> device_gather_operator(ClRuntime& runtime, const std::vector<GatherPoint>& points,
                                          const std::vector<RadPatch>& patches, double* milliseconds) {
  const auto t0 = Clock::now();
  const std::size_t np = points.size(), nq = patches.size();
  std::vector<float> KT(np * nq, 0.0f);
  if (np == 0 || nq == 0) return KT;
  try {
    cl::Program program = runtime.build_program(radiosity_program_files(), "-cl-std=CL1.2");
    cl::Kernel kernel(program, "lg_rad_gather_operator");
    std::vector<lg_rad_point> dp(np);
    for (std::size_t i = 0; i < np; ++i) {
      dp[i].position = f4(points[i].position, points[i].plane_coord);
      dp[i].normal = f4(points[i].normal);
      dp[i].axis = points[i].plane_axis;
      dp[i].pad0 = dp[i].pad1 = dp[i].pad2 = 0;
    }
    auto dq = device_patches(patches);
    cl::Buffer pbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dp.size() * sizeof(lg_rad_point), dp.data());
    cl::Buffer qbuf(runtime.context(), CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, dq.size() * sizeof(lg_rad_patch), dq.data());
    cl::Buffer kbuf(runtime.context(), CL_MEM_WRITE_ONLY, KT.size() * sizeof(float));
    kernel.setArg(0, pbuf);
    kernel.setArg(1, static_cast<cl_int>(np));
    kernel.setArg(2, qbuf);
    kernel.setArg(3, static_cast<cl_int>(nq));
    kernel.setArg(4, kbuf);
    runtime.queue().enqueueNDRangeKernel(kernel, cl::NullRange, cl::NDRange(round_up(np, 16), nq), cl::NDRange(16, 1));
    runtime.queue().enqueueReadBuffer(kbuf, CL_TRUE, 0, KT.size() * sizeof(float), KT.data());
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, runtime.display_name(), "radiosity gather operator");
  }
  if (milliseconds) *milliseconds = ms_since(t0);
  return KT;
}

}  // namespace luxgrid::detail
