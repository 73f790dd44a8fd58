// Foundation tests: device selection (the contract's --device rule), the program binary cache
// (hit, miss on an option change, corrupt entries rebuilt), and build errors that name the
// kernel file and line.
#include <gtest/gtest.h>

#include <luxgrid/devices.hpp>
#include <luxgrid/error.hpp>

#include <cstdlib>
#include <fstream>

#include "host/direct/direct_engine.hpp"
#include "host/cl/program_cache.hpp"
#include "support/device_fixture.hpp"
#include "support/temp_dir.hpp"

namespace luxgrid {
namespace {

std::vector<DeviceInfo> fake_devices() {
  std::vector<DeviceInfo> d(3);
  d[0].index = 0;
  d[0].name = "pthread-skylake-avx512-AMD EPYC";
  d[0].type = "cpu";
  d[1].index = 1;
  d[1].name = "NVIDIA H100 80GB HBM3";
  d[1].type = "gpu";
  d[2].index = 2;
  d[2].name = "Intel(R) UHD Graphics 770";
  d[2].type = "gpu";
  return d;
}

TEST(DeviceSelection, DefaultIsFirstGpuElseFirstDevice) {
  auto d = fake_devices();
  EXPECT_EQ(choose_device_no_env(d, ""), 1);
  d.erase(d.begin() + 1, d.end());
  EXPECT_EQ(choose_device_no_env(d, ""), 0);
}

TEST(DeviceSelection, IndexTypeAndCaseInsensitiveSubstring) {
  const auto d = fake_devices();
  EXPECT_EQ(choose_device_no_env(d, "2"), 2);
  EXPECT_EQ(choose_device_no_env(d, "cpu"), 0);
  EXPECT_EQ(choose_device_no_env(d, "GPU"), 1);
  EXPECT_EQ(choose_device_no_env(d, "uhd"), 2);
  EXPECT_EQ(choose_device_no_env(d, "h100"), 1);
  EXPECT_EQ(choose_device_no_env(d, " epyc "), 0);
}

TEST(DeviceSelection, UnknownSpecsAreInputErrors) {
  const auto d = fake_devices();
  EXPECT_THROW(choose_device_no_env(d, "7"), InputError);
  EXPECT_THROW(choose_device_no_env(d, "99999999999999999999"), InputError);
  EXPECT_THROW(choose_device_no_env(d, "radeon"), InputError);
  EXPECT_THROW(choose_device_no_env({}, ""), RuntimeError);
  try {
    choose_device_no_env(d, "radeon");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("radeon"), std::string::npos);
    EXPECT_EQ(e.exit_code(), 2);
  }
}

TEST(DeviceSelection, EnvironmentGivesTheDefault) {
  const auto d = fake_devices();
  setenv("LUXGRID_DEVICE", "intel", 1);
  EXPECT_EQ(choose_device(d, ""), 2);
  EXPECT_EQ(choose_device(d, "cpu"), 0);  // an explicit spec wins
  setenv("LUXGRID_DEVICE", "nonexistent", 1);
  EXPECT_THROW(choose_device(d, ""), InputError);
  unsetenv("LUXGRID_DEVICE");
  EXPECT_EQ(choose_device(d, ""), 1);
}

TEST(ProgramCacheFile, RoundTripCollisionAndCorruption) {
  test::TempDir dir;
  detail::ProgramCache cache(dir.path(), true);
  const std::vector<unsigned char> binary = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_EQ(cache.load("key A").status, detail::ProgramCache::LoadStatus::miss);
  cache.store("key A", binary);
  auto hit = cache.load("key A");
  ASSERT_EQ(hit.status, detail::ProgramCache::LoadStatus::hit);
  EXPECT_EQ(hit.binary, binary);
  EXPECT_EQ(cache.load("key B").status, detail::ProgramCache::LoadStatus::miss);
  // Flip one byte of the binary: the checksum must catch it.
  const auto path = cache.entry_path("key A");
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(8 + 8 + 5 + 8 + 2);
    f.put(static_cast<char>(99));
  }
  EXPECT_EQ(cache.load("key A").status, detail::ProgramCache::LoadStatus::corrupt);
  // A truncated file too.
  std::filesystem::resize_file(path, 12);
  EXPECT_EQ(cache.load("key A").status, detail::ProgramCache::LoadStatus::corrupt);
  detail::ProgramCache disabled(dir.path(), false);
  cache.store("key C", binary);
  EXPECT_EQ(disabled.load("key C").status, detail::ProgramCache::LoadStatus::miss);
}

class ProgramBuild : public test::DeviceTest {};

const char* k_good_kernel =
    "#line 1 \"kernels/cache_probe.cl\"\n"
    "__kernel void probe(__global float* x) { x[get_global_id(0)] *= 2.0f; }\n";

TEST_F(ProgramBuild, SecondBuildComesFromTheCacheAndOptionsChangeTheKey) {
  test::TempDir dir;
  setenv("LUXGRID_CACHE_DIR", dir.path().c_str(), 1);
  unsetenv("LUXGRID_NO_CACHE");
  detail::BuildReport first, second, other_options, disabled;
  runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2", &first);
  runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2", &second);
  runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2 -DX=1", &other_options);
  EXPECT_EQ(first.source, detail::BuildReport::Source::compiled);
  EXPECT_EQ(second.source, detail::BuildReport::Source::cache_hit);
  EXPECT_EQ(other_options.source, detail::BuildReport::Source::compiled);
  setenv("LUXGRID_NO_CACHE", "1", 1);
  runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2", &disabled);
  EXPECT_EQ(disabled.source, detail::BuildReport::Source::compiled);
  unsetenv("LUXGRID_NO_CACHE");
  unsetenv("LUXGRID_CACHE_DIR");
}

TEST_F(ProgramBuild, CorruptEntryIsRebuiltNotTrusted) {
  test::TempDir dir;
  setenv("LUXGRID_CACHE_DIR", dir.path().c_str(), 1);
  detail::BuildReport report;
  runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2", &report);
  ASSERT_EQ(report.source, detail::BuildReport::Source::compiled);
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    std::ofstream f(entry.path(), std::ios::binary | std::ios::trunc);
    f << "LGKCACH1 garbage that is not a program binary";
  }
  cl::Program p = runtime().build_program_from_source(k_good_kernel, "-cl-std=CL1.2", &report);
  EXPECT_EQ(report.source, detail::BuildReport::Source::compiled);
  EXPECT_TRUE(report.cache_entry_was_corrupt);
  // The rebuilt program works: it doubles a value.
  cl::Buffer buf(runtime().context(), CL_MEM_READ_WRITE, sizeof(float));
  float value = 21.0f;
  runtime().queue().enqueueWriteBuffer(buf, CL_TRUE, 0, sizeof(float), &value);
  cl::Kernel k(p, "probe");
  k.setArg(0, buf);
  runtime().queue().enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange(1));
  runtime().queue().enqueueReadBuffer(buf, CL_TRUE, 0, sizeof(float), &value);
  EXPECT_EQ(value, 42.0f);
  unsetenv("LUXGRID_CACHE_DIR");
}

TEST_F(ProgramBuild, BrokenKernelErrorNamesFileLineAndDevice) {
  setenv("LUXGRID_NO_CACHE", "1", 1);
  const std::string broken =
      "#line 1 \"kernels/broken_example.cl\"\n"
      "__kernel void f(__global float* x) {\n"
      "  x[0] = undeclared_name;\n"
      "}\n";
  try {
    runtime().build_program_from_source(broken, "-cl-std=CL1.2");
    FAIL() << "a broken kernel must not build";
  } catch (const DeviceError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("kernels/broken_example.cl:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("undeclared_name"), std::string::npos) << msg;
    EXPECT_NE(msg.find(runtime().info().name), std::string::npos) << msg;
  }
  unsetenv("LUXGRID_NO_CACHE");
}

TEST_F(ProgramBuild, EmbeddedEngineSourcesBuildWithEveryOptionSet) {
  // The real kernels, built from the embedded text with each option set the engine may use.
  for (bool constant : {false, true})
    for (bool image : {false, true}) {
      detail::BuildReport report;
      EXPECT_NO_THROW(runtime().build_program(detail::direct_program_files(),
                                              detail::direct_program_options(constant, image), &report))
          << detail::direct_program_options(constant, image);
    }
  // A GPU builds the occlusion variant without the vector refine (LG_VECTOR_PARTS goes with the
  // vector kernels of CPU devices), which no other test on a CPU device builds.
  detail::BuildReport report;
  const std::string options = detail::direct_program_options(false, false) + " -DLG_OCCLUSION";
  EXPECT_NO_THROW(runtime().build_program(detail::direct_program_files(), options, &report)) << options;
}

}  // namespace
}  // namespace luxgrid
