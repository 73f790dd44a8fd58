# Every tests/test_*.cpp becomes its own test executable, so one broken test file does not
# stop the others from building. gtest_discover_tests runs at test time (PRE_TEST), which keeps
# the build fast and works under the sanitizers.
find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

add_library(luxgrid_test_support STATIC support/device_fixture.cpp support/temp_dir.cpp)
target_include_directories(luxgrid_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernels)
target_link_libraries(luxgrid_test_support PUBLIC luxgrid luxgrid_io GTest::gtest luxgrid_warnings luxgrid_sanitize)
target_compile_definitions(luxgrid_test_support PUBLIC
  LUXGRID_REAL_PHOTOMETRY_DIR="${LUXGRID_REAL_PHOTOMETRY_DIR}"
  LUXGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LUXGRID_CLI_PATH="$<TARGET_FILE:luxgrid_cli>"
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS CL_TARGET_OPENCL_VERSION=120)

file(GLOB LUXGRID_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(_src IN LISTS LUXGRID_TEST_SOURCES)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE luxgrid_test_support GTest::gtest_main OpenCL::OpenCL
                        nlohmann_json::nlohmann_json PkgConfig::OIIO)
  add_dependencies(${_name} luxgrid_cli)
  gtest_discover_tests(${_name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;LUXGRID_CACHE_DIR=${CMAKE_BINARY_DIR}/luxgrid-cache")
endforeach()

# Shell-level tests of the CLI live in tests/cli/*.sh (each one a ctest).
file(GLOB LUXGRID_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(_sh IN LISTS LUXGRID_CLI_TESTS)
  get_filename_component(_name ${_sh} NAME_WE)
  add_test(NAME cli_${_name} COMMAND bash ${_sh} $<TARGET_FILE:luxgrid_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_${_name})
  # A script that cannot run its check (no viewer built, no xvfb-run) exits 77: ctest then
  # reports it as skipped, never as passed.
  set_tests_properties(cli_${_name} PROPERTIES SKIP_RETURN_CODE 77
    ENVIRONMENT "POCL_CACHE_DIR=${CMAKE_BINARY_DIR}/pocl-cache;LUXGRID_CACHE_DIR=${CMAKE_BINARY_DIR}/luxgrid-cache;LUXGRID_REAL_PHOTOMETRY_DIR=${LUXGRID_REAL_PHOTOMETRY_DIR}")
endforeach()
