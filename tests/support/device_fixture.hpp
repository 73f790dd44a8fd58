#pragma once
// Gives every kernel test one OpenCL device for the whole test process (default: the
// contract's rule, which picks PoCL's CPU device here; LUXGRID_DEVICE overrides it).
#include <gtest/gtest.h>

#include <memory>

#include "host/cl/cl_runtime.hpp"

namespace luxgrid::test {

class DeviceTest : public ::testing::Test {
 protected:
  /// The shared runtime. A test fails (with the reason) when no device can be opened: the
  /// suite's platform always has PoCL, so a missing device is a defect, never a skip.
  static detail::ClRuntime& runtime();
  void SetUp() override;
};

/// The process-wide runtime, or nullptr with the reason in `why` (for non-fixture tests).
detail::ClRuntime* shared_runtime(std::string* why = nullptr);

}  // namespace luxgrid::test
