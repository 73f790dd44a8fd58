#include "host/cl/embedded_kernels.hpp"

#include <stdexcept>

namespace luxgrid::detail {

std::string embedded_kernel_source(std::string_view path) {
  for (std::size_t i = 0; i < k_embedded_kernel_count; ++i) {
    if (path == k_embedded_kernels[i].path) return k_embedded_kernels[i].source;
  }
  throw std::logic_error("no embedded kernel source named " + std::string(path));
}

}  // namespace luxgrid::detail
