#pragma once
/// \file devices.hpp
/// OpenCL device discovery and the contract's `--device SPEC` rule, without OpenCL headers.

#include <cstdint>
#include <string>
#include <vector>

namespace luxgrid {

/// One OpenCL device, as `luxgrid devices` lists it.
struct DeviceInfo {
  int index = 0;                 ///< position in the flat list over all platforms
  std::string name;              ///< CL_DEVICE_NAME
  std::string platform;          ///< CL_PLATFORM_NAME
  std::string vendor;            ///< CL_DEVICE_VENDOR
  std::string type;              ///< "cpu", "gpu", "accelerator" or "other"
  std::string opencl_version;    ///< CL_DEVICE_VERSION
  std::string opencl_c_version;  ///< CL_DEVICE_OPENCL_C_VERSION
  std::string driver_version;    ///< CL_DRIVER_VERSION
  std::string platform_version;  ///< CL_PLATFORM_VERSION
  unsigned compute_units = 0;
  std::uint64_t global_mem_bytes = 0;
  bool image_support = false;
};

/// Every device of every platform. An empty list means no platform is installed. A platform
/// or device whose query fails is left out, and when `warnings` is given, one line saying so
/// is added to it (a platform without devices is not a failure).
std::vector<DeviceInfo> list_devices(std::vector<std::string>* warnings = nullptr);

/// Applies the contract's rule: `spec` is an index, "cpu", "gpu", or a case-insensitive
/// substring of the device name; an empty spec takes $LUXGRID_DEVICE, and when that is unset
/// too, the first GPU, else the first device. Returns the index into `devices`.
/// Throws InputError when the spec matches nothing, RuntimeError when `devices` is empty.
int choose_device(const std::vector<DeviceInfo>& devices, const std::string& spec);

/// Same as choose_device, but never reads the environment (for tests and for callers that
/// resolved the environment themselves).
int choose_device_no_env(const std::vector<DeviceInfo>& devices, const std::string& spec);

}  // namespace luxgrid
