#pragma once
// The OpenCL C sources of kernels/, embedded at build time by cmake/embed_kernels.cmake.
// Each source starts with `#line 1 "kernels/<file>"` so compiler messages name the real file.
#include <cstddef>
#include <string>
#include <string_view>

namespace luxgrid::detail {

struct EmbeddedKernel {
  const char* path;    // e.g. "kernels/direct.cl"
  const char* source;  // full text, starting with its #line directive
};

extern const EmbeddedKernel k_embedded_kernels[];
extern const std::size_t k_embedded_kernel_count;

/// The embedded text of `path` ("kernels/direct.cl"); throws std::logic_error if absent.
std::string embedded_kernel_source(std::string_view path);

}  // namespace luxgrid::detail
