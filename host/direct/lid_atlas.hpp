#pragma once
// Device encoding of intensity distributions (docs/lid-encoding.md): every distribution is a
// block of one float image (the LID atlas), with its exact angles and per-axis lookup tables
// in two small buffers. No OpenCL here: the engine uploads these arrays as they are, and the
// scalar reference reads them with the same arithmetic as the kernel.
#include <luxgrid/error.hpp>
#include <luxgrid/photometry.hpp>

#include <vector>

#include "host/cl/device_types.hpp"

namespace luxgrid::detail {

struct LidAtlas {
  int width = 1;
  int height = 1;
  /// 4 floats per texel, texel (x, y) at 4 * (y * width + x): the candela value, the signed
  /// slope change in gamma at that node (cd/deg), the signed slope change in C (cd per degree
  /// of C), 0 (kernels/photometric.h, lg_lid_texel).
  std::vector<float> texels;
  std::vector<float> angles;  // all C and gamma angle lists (degrees)
  std::vector<cl_int> luts;   // all lookup tables
  std::vector<lg_lid> lids;   // one per distribution, in input order
};

/// The distributions do not fit an atlas of the given size: a device limit (RuntimeError,
/// exit 1), not bad input. The direct engine falls back from the image to the buffer path.
class AtlasTooLarge : public RuntimeError {
 public:
  using RuntimeError::RuntimeError;
};

/// Packs the distributions into shelves of an atlas no wider than max_width and no taller than
/// max_height (the device's image2d limits). Throws AtlasTooLarge when they do not fit, and
/// InputError for a table that is not a complete grid or whose angle steps are too fine.
LidAtlas build_lid_atlas(const std::vector<const Photometry*>& distributions, int max_width, int max_height);

/// The kernel's lookup (kernels/photometric.h, lg_intensity after the angles) in the same float
/// arithmetic: I(c, gamma) of distribution `lid`, c in [0, 360], gamma in [0, 180] degrees.
float atlas_intensity(const LidAtlas& atlas, int lid, float c_deg, float gamma_deg);

/// Texel (x, y) of the atlas: {I, gamma kink, C kink, 0}.
inline const float* atlas_texel(const LidAtlas& atlas, int x, int y) {
  return atlas.texels.data() + 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(atlas.width) + static_cast<std::size_t>(x));
}

}  // namespace luxgrid::detail
