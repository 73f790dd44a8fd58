#pragma once
// The one place that includes the OpenCL C++ bindings, with the target version fixed to 1.2
// so that NVIDIA, AMD, Intel and PoCL all accept what we build.
#ifndef CL_HPP_TARGET_OPENCL_VERSION
#define CL_HPP_TARGET_OPENCL_VERSION 120
#endif
#ifndef CL_HPP_MINIMUM_OPENCL_VERSION
#define CL_HPP_MINIMUM_OPENCL_VERSION 120
#endif
#ifndef CL_HPP_ENABLE_EXCEPTIONS
#define CL_HPP_ENABLE_EXCEPTIONS
#endif
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wignored-attributes"
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
#endif
#include <CL/opencl.hpp>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include <string>

namespace luxgrid::detail {
/// "CL_OUT_OF_RESOURCES (-5)" for an OpenCL status code.
std::string cl_status_name(cl_int status);
}  // namespace luxgrid::detail
