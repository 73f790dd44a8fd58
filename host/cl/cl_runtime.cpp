#include "host/cl/cl_runtime.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>

#include "host/cl/embedded_kernels.hpp"
#include "host/cl/program_cache.hpp"

namespace luxgrid {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\0' || std::isspace(static_cast<unsigned char>(s.back())))) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  return s.substr(b);
}

std::string type_name(cl_device_type t) {
  if (t & CL_DEVICE_TYPE_GPU) return "gpu";
  if (t & CL_DEVICE_TYPE_CPU) return "cpu";
  if (t & CL_DEVICE_TYPE_ACCELERATOR) return "accelerator";
  return "other";
}

struct FoundDevice {
  DeviceInfo info;
  cl::Device device;
};

// Every device of every platform. A platform or device whose query fails is skipped with a
// warning (one line naming it and the OpenCL status), never silently.
std::vector<FoundDevice> enumerate(std::vector<std::string>* warnings) {
  std::vector<FoundDevice> found;
  std::vector<cl::Platform> platforms;
  try {
    cl::Platform::get(&platforms);
  } catch (const cl::Error&) {
    return found;  // CL_PLATFORM_NOT_FOUND_KHR: no ICD installed
  }
  const auto warn = [&](const std::string& text) {
    if (warnings) warnings->push_back(text);
  };
  for (std::size_t pi = 0; pi < platforms.size(); ++pi) {
    cl::Platform& platform = platforms[pi];
    std::string platform_name = "platform " + std::to_string(pi);
    std::vector<cl::Device> devices;
    try {
      platform_name = trim(platform.getInfo<CL_PLATFORM_NAME>());
      platform.getDevices(CL_DEVICE_TYPE_ALL, &devices);
    } catch (const cl::Error& e) {
      // CL_DEVICE_NOT_FOUND is a platform without devices (an ICD left installed), not a failure.
      if (e.err() != CL_DEVICE_NOT_FOUND) {
        warn("OpenCL " + platform_name + ": listing its devices failed with " + detail::cl_status_name(e.err()) +
             "; skipped");
      }
      continue;
    }
    for (std::size_t di = 0; di < devices.size(); ++di) {
      cl::Device& d = devices[di];
      try {
        FoundDevice f;
        f.device = d;
        f.info.index = static_cast<int>(found.size());
        f.info.name = trim(d.getInfo<CL_DEVICE_NAME>());
        f.info.platform = platform_name;
        f.info.vendor = trim(d.getInfo<CL_DEVICE_VENDOR>());
        f.info.type = type_name(d.getInfo<CL_DEVICE_TYPE>());
        f.info.opencl_version = trim(d.getInfo<CL_DEVICE_VERSION>());
        f.info.opencl_c_version = trim(d.getInfo<CL_DEVICE_OPENCL_C_VERSION>());
        f.info.driver_version = trim(d.getInfo<CL_DRIVER_VERSION>());
        f.info.platform_version = trim(platform.getInfo<CL_PLATFORM_VERSION>());
        f.info.compute_units = d.getInfo<CL_DEVICE_MAX_COMPUTE_UNITS>();
        f.info.global_mem_bytes = d.getInfo<CL_DEVICE_GLOBAL_MEM_SIZE>();
        f.info.image_support = d.getInfo<CL_DEVICE_IMAGE_SUPPORT>() == CL_TRUE;
        found.push_back(std::move(f));
      } catch (const cl::Error& e) {
        warn("OpenCL " + platform_name + ", device " + std::to_string(di) + ": querying it failed with " +
             detail::cl_status_name(e.err()) + "; skipped");
      }
    }
  }
  return found;
}

}  // namespace

std::vector<DeviceInfo> list_devices(std::vector<std::string>* warnings) {
  std::vector<DeviceInfo> out;
  for (auto& f : enumerate(warnings)) out.push_back(f.info);
  return out;
}

int choose_device_no_env(const std::vector<DeviceInfo>& devices, const std::string& spec_in) {
  if (devices.empty()) {
    throw RuntimeError("no OpenCL device found (is an OpenCL driver installed? scripts/setup installs PoCL)");
  }
  const std::string spec = lower(trim(spec_in));
  if (spec.empty()) {
    for (const auto& d : devices)
      if (d.type == "gpu") return d.index;
    return devices.front().index;
  }
  if (std::all_of(spec.begin(), spec.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
    if (spec.size() > 6) throw InputError("--device " + spec_in + ": no such device index (0.." + std::to_string(devices.size() - 1) + ")");
    const int index = std::stoi(spec);
    if (index < 0 || index >= static_cast<int>(devices.size())) {
      throw InputError("--device " + spec_in + ": no such device index (there " +
                       (devices.size() == 1 ? std::string("is 1 device, index 0") : "are " + std::to_string(devices.size()) + " devices, 0.." + std::to_string(devices.size() - 1)) + ")");
    }
    return index;
  }
  if (spec == "cpu" || spec == "gpu") {
    for (const auto& d : devices)
      if (d.type == spec) return d.index;
    throw InputError("--device " + spec_in + ": no " + spec + " device (see `luxgrid devices`)");
  }
  for (const auto& d : devices)
    if (lower(d.name).find(spec) != std::string::npos) return d.index;
  throw InputError("--device " + spec_in + ": no device name contains \"" + spec_in + "\" (see `luxgrid devices`)");
}

int choose_device(const std::vector<DeviceInfo>& devices, const std::string& spec) {
  if (!trim(spec).empty()) return choose_device_no_env(devices, spec);
  const char* env = std::getenv("LUXGRID_DEVICE");
  if (env && *env) {
    try {
      return choose_device_no_env(devices, env);
    } catch (const InputError& e) {
      throw InputError(std::string("LUXGRID_DEVICE: ") + e.what());
    }
  }
  return choose_device_no_env(devices, "");
}

namespace detail {

std::string cl_status_name(cl_int status) {
  switch (status) {
#define LG_CASE(x) \
  case x:          \
    return #x " (" + std::to_string(x) + ")";
    LG_CASE(CL_DEVICE_NOT_FOUND)
    LG_CASE(CL_DEVICE_NOT_AVAILABLE)
    LG_CASE(CL_COMPILER_NOT_AVAILABLE)
    LG_CASE(CL_MEM_OBJECT_ALLOCATION_FAILURE)
    LG_CASE(CL_OUT_OF_RESOURCES)
    LG_CASE(CL_OUT_OF_HOST_MEMORY)
    LG_CASE(CL_BUILD_PROGRAM_FAILURE)
    LG_CASE(CL_INVALID_VALUE)
    LG_CASE(CL_INVALID_BINARY)
    LG_CASE(CL_INVALID_BUILD_OPTIONS)
    LG_CASE(CL_INVALID_KERNEL_ARGS)
    LG_CASE(CL_INVALID_WORK_GROUP_SIZE)
    LG_CASE(CL_INVALID_WORK_ITEM_SIZE)
    LG_CASE(CL_INVALID_GLOBAL_WORK_SIZE)
    LG_CASE(CL_INVALID_BUFFER_SIZE)
    LG_CASE(CL_INVALID_IMAGE_SIZE)
    LG_CASE(CL_IMAGE_FORMAT_NOT_SUPPORTED)
    LG_CASE(CL_INVALID_MEM_OBJECT)
    LG_CASE(CL_INVALID_KERNEL_NAME)
#undef LG_CASE
    default:
      return "OpenCL error " + std::to_string(status);
  }
}

void rethrow_cl_error(const cl::Error& e, const std::string& device_name, const std::string& what) {
  throw DeviceError(what + " failed on " + device_name + ": " + e.what() + " returned " + cl_status_name(e.err()));
}

ClRuntime::ClRuntime(const std::string& spec) {
  auto found = enumerate(&warnings_);
  std::vector<DeviceInfo> infos;
  for (auto& f : found) infos.push_back(f.info);
  const int index = choose_device(infos, spec);
  info_ = infos[static_cast<std::size_t>(index)];
  device_ = found[static_cast<std::size_t>(index)].device;
  try {
    context_ = cl::Context(device_);
    queue_ = cl::CommandQueue(context_, device_, CL_QUEUE_PROFILING_ENABLE);
  } catch (const cl::Error& e) {
    rethrow_cl_error(e, display_name(), "creating the OpenCL context");
  }
}

std::string ClRuntime::display_name() const { return info_.name + " (" + info_.platform + ")"; }

cl::Program ClRuntime::build_program(const std::vector<std::string>& kernel_files, const std::string& options,
                                     BuildReport* report) {
  std::string source;
  for (const auto& f : kernel_files) {
    source += embedded_kernel_source(f);
    source += "\n";
  }
  return build_program_from_source(source, options, report);
}

cl::Program ClRuntime::build_program_from_source(const std::string& source, const std::string& options,
                                                 BuildReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  BuildReport local;
  const ProgramCache cache = ProgramCache::from_environment();
  const std::string key = "luxgrid-program/1\ndevice=" + info_.name + "\ndriver=" + info_.driver_version +
                          "\nplatform=" + info_.platform + " " + info_.platform_version + "\noptions=" + options +
                          "\nsource=\n" + source;
  auto finish = [&](cl::Program p) {
    local.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (report) *report = local;
    return p;
  };
  if (cache.enabled()) {
    auto loaded = cache.load(key);
    if (loaded.status == ProgramCache::LoadStatus::hit) {
      try {
        cl::Program::Binaries binaries{loaded.binary};
        std::vector<cl_int> status;
        cl::Program program(context_, {device_}, binaries, &status);
        program.build({device_}, options.c_str());
        local.source = BuildReport::Source::cache_hit;
        return finish(program);
      } catch (const cl::Error&) {
        local.cache_entry_was_corrupt = true;  // the driver refused it: rebuild from source
      }
    } else if (loaded.status == ProgramCache::LoadStatus::corrupt) {
      local.cache_entry_was_corrupt = true;
    }
  }
  cl::Program program;
  try {
    program = cl::Program(context_, source);
    program.build({device_}, options.c_str());
  } catch (const cl::Error& e) {
    std::string log;
    try {
      log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device_);
    } catch (const cl::Error&) {
    }
    if (e.err() == CL_BUILD_PROGRAM_FAILURE || !log.empty()) {
      throw DeviceError("OpenCL program build failed on " + display_name() + " (options \"" + options +
                        "\"); build log:\n" + trim(log));
    }
    rethrow_cl_error(e, display_name(), "building the OpenCL program");
  }
  if (cache.enabled()) {
    try {
      auto binaries = program.getInfo<CL_PROGRAM_BINARIES>();
      if (binaries.size() == 1) cache.store(key, binaries.front());
    } catch (const cl::Error&) {
      // A driver that cannot return binaries only loses the cache.
    }
  }
  return finish(program);
}

}  // namespace detail
}  // namespace luxgrid
