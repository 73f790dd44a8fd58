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

include(cmake/kernels.cmake)

file(GLOB LUXGRID_PHOTOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/photometry/*.cpp)
file(GLOB LUXGRID_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host/*.cpp)

add_library(luxgrid STATIC ${LUXGRID_PHOTOMETRY_SOURCES} ${LUXGRID_HOST_SOURCES} ${LUXGRID_EMBEDDED_KERNELS_CPP})
add_library(luxgrid::luxgrid ALIAS luxgrid)
target_include_directories(luxgrid
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/kernels)
target_compile_definitions(luxgrid PRIVATE
  CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS
  CL_TARGET_OPENCL_VERSION=120)
target_link_libraries(luxgrid
  PRIVATE $<BUILD_INTERFACE:luxgrid_warnings> $<BUILD_INTERFACE:luxgrid_sanitize>
          OpenCL::OpenCL $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> PkgConfig::OIIO Threads::Threads)
if(TARGET OpenCL::HeadersCpp)
  target_link_libraries(luxgrid PRIVATE $<BUILD_INTERFACE:OpenCL::HeadersCpp>)
endif()
set_target_properties(luxgrid PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(LUXGRID_SANITIZE)
  target_link_libraries(luxgrid PUBLIC $<BUILD_INTERFACE:luxgrid_sanitize>)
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
