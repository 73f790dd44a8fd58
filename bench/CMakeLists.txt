# Google Benchmark targets (not part of the test suite: benchmarks are not timed tests).
find_package(benchmark CONFIG REQUIRED)
add_executable(luxgrid_benchmarks bench_direct.cpp bench_solve.cpp bench_photometry.cpp)
target_include_directories(luxgrid_benchmarks PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernels)
target_compile_definitions(luxgrid_benchmarks PRIVATE
  LUXGRID_REAL_PHOTOMETRY_DIR="${LUXGRID_REAL_PHOTOMETRY_DIR}"
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(luxgrid_benchmarks PRIVATE luxgrid benchmark::benchmark_main OpenCL::OpenCL luxgrid_warnings)
