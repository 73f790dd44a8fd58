cmake_minimum_required(VERSION 3.25)
project(luxgrid VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "GPU lighting calculation: direct illuminance in OpenCL, CIE Basic Method indirect")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LUXGRID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LUXGRID_BUILD_TESTS "Build the test suite" ON)
option(LUXGRID_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(LUXGRID_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(LUXGRID_BUILD_PYTHON "Build the Python extension (pip install . sets this; needs nanobind)" OFF)
set(LUXGRID_REAL_PHOTOMETRY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/photometry/real"
    CACHE PATH "Folder of real IES/LDT files for the parser tests (skipped when absent)")

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(OpenCL REQUIRED)
find_package(OpenCLHeaders CONFIG QUIET)
find_package(OpenCLHeadersCpp CONFIG QUIET)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
# OpenImageIO's CMake config is broken on Debian 12 (it names tools that are not installed).
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(Threads REQUIRED)

find_package(glfw3 CONFIG QUIET)
if(glfw3_FOUND)
  set(_viewer_default ON)
else()
  set(_viewer_default OFF)
endif()
option(LUXGRID_BUILD_VIEWER "Build the OpenGL viewer (needs GLFW, libepoxy, Dear ImGui)" ${_viewer_default})

# One place for warning flags: every target links this.
add_library(luxgrid_warnings INTERFACE)
target_compile_options(luxgrid_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_library(luxgrid_sanitize INTERFACE)
if(LUXGRID_SANITIZE)
  target_compile_options(luxgrid_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(luxgrid_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# cmake/kernels.cmake (the embedded kernel sources) is included by host/CMakeLists.txt, where
# the generated file is compiled: a custom command output is visible in its own folder only.

add_subdirectory(host)
if(LUXGRID_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# The viewer comes before app/: app/CMakeLists.txt links luxgrid_viewer only if the target exists.
if(LUXGRID_BUILD_VIEWER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()
add_subdirectory(app)
if(LUXGRID_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LUXGRID_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
if(LUXGRID_BUILD_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/CMakeLists.txt)
  add_subdirectory(tests/fuzz)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/install.cmake)
  include(cmake/install.cmake)
endif()
