#pragma once
// Owner of one OpenCL device, its context and its profiling-enabled in-order queue, plus the
// program builder (embedded sources, binary cache, build log in the exception).
#include <luxgrid/devices.hpp>

#include <string>
#include <vector>

#include "host/cl/opencl.hpp"

namespace luxgrid::detail {

/// How the last build_program call got its binary (for tests and the bench).
struct BuildReport {
  enum class Source { compiled, cache_hit } source = Source::compiled;
  bool cache_entry_was_corrupt = false;
  double milliseconds = 0.0;
};

class ClRuntime {
 public:
  /// Opens the device chosen by `spec` (contract rule; empty = $LUXGRID_DEVICE or default).
  explicit ClRuntime(const std::string& spec = "");
  ClRuntime(const ClRuntime&) = delete;
  ClRuntime& operator=(const ClRuntime&) = delete;
  ClRuntime(ClRuntime&&) noexcept = default;
  ClRuntime& operator=(ClRuntime&&) noexcept = default;
  ~ClRuntime() = default;  // cl:: wrappers release without throwing

  const DeviceInfo& info() const { return info_; }
  /// "name (platform)", the device string used in results and messages.
  std::string display_name() const;
  cl::Context& context() { return context_; }
  cl::CommandQueue& queue() { return queue_; }
  cl::Device& device() { return device_; }
  /// Platforms or devices skipped while looking for this one (see list_devices).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// Builds a program from embedded kernel files (concatenated in order, e.g. the shared
  /// header then the kernel). Uses the binary cache unless disabled. Throws DeviceError with
  /// the device name and the full build log on failure.
  cl::Program build_program(const std::vector<std::string>& kernel_files, const std::string& options,
                            BuildReport* report = nullptr);
  /// Same, from literal source text (used by tests with deliberately broken kernels).
  cl::Program build_program_from_source(const std::string& source, const std::string& options,
                                        BuildReport* report = nullptr);

 private:
  DeviceInfo info_;
  cl::Device device_;
  cl::Context context_;
  cl::CommandQueue queue_;
  std::vector<std::string> warnings_;
};

/// Wraps a cl::Error into a DeviceError whose message names the device and the call.
[[noreturn]] void rethrow_cl_error(const cl::Error& e, const std::string& device_name, const std::string& what);

}  // namespace luxgrid::detail
