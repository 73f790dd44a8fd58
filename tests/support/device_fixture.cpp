#include "support/device_fixture.hpp"

#include <luxgrid/error.hpp>

namespace luxgrid::test {
namespace {
std::unique_ptr<detail::ClRuntime> g_runtime;
std::string g_failure;
bool g_tried = false;
}  // namespace

detail::ClRuntime* shared_runtime(std::string* why) {
  if (!g_tried) {
    g_tried = true;
    try {
      g_runtime = std::make_unique<detail::ClRuntime>("");
    } catch (const Error& e) {
      g_failure = e.what();
    }
  }
  if (!g_runtime && why) *why = g_failure;
  return g_runtime.get();
}

detail::ClRuntime& DeviceTest::runtime() { return *shared_runtime(); }

void DeviceTest::SetUp() {
  std::string why;
  if (!shared_runtime(&why)) FAIL() << "no OpenCL device: " << why;
}

}  // namespace luxgrid::test
