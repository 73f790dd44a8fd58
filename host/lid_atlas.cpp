#include "host/lid_atlas.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace luxgrid::detail {
namespace {

// LUT resolution: at least one cell per smallest interval (so the kernel's search takes at most
// a step or two), at most 8192 cells per axis.
constexpr double k_max_lut_cells = 8192.0;

void add_axis(const std::vector<double>& angles_deg, double range_deg, LidAtlas& atlas, cl_int& angle_offset,
              cl_int& lut_offset, cl_int& lut_size, cl_float& lut_scale) {
  const std::size_t n = angles_deg.size();
  angle_offset = static_cast<cl_int>(atlas.angles.size());
  double min_step = range_deg;
  for (std::size_t i = 0; i + 1 < n; ++i) min_step = std::min(min_step, angles_deg[i + 1] - angles_deg[i]);
  const double cells_per_deg = std::min(std::max(1.0 / min_step, 1.0), k_max_lut_cells / range_deg);
  const auto scale = static_cast<float>(cells_per_deg);
  const int size = static_cast<int>(std::floor(range_deg * cells_per_deg)) + 1;
  std::vector<float> fa(n);
  for (std::size_t i = 0; i < n; ++i) fa[i] = static_cast<float>(angles_deg[i]);
  atlas.angles.insert(atlas.angles.end(), fa.begin(), fa.end());
  lut_offset = static_cast<cl_int>(atlas.luts.size());
  std::size_t i = 0;
  for (int k = 0; k < size; ++k) {
    const float start = static_cast<float>(k) / scale;
    while (i + 2 < n && fa[i + 1] <= start) ++i;
    // One interval below the one holding the cell start: the kernel's float k may round up.
    atlas.luts.push_back(static_cast<cl_int>(i > 0 ? i - 1 : 0));
  }
  lut_size = size;
  lut_scale = scale;
}

}  // namespace

LidAtlas build_lid_atlas(const std::vector<const Photometry*>& distributions, int max_width, int max_height) {
  LidAtlas atlas;
  int shelf_x = 0, shelf_y = 0, shelf_h = 0, width = 1;
  for (const Photometry* p : distributions) {
    const int nc = static_cast<int>(p->c_deg.size());
    const int ng = static_cast<int>(p->gamma_deg.size());
    if (nc < 2 || ng < 2 || p->candela.size() != static_cast<std::size_t>(nc) * static_cast<std::size_t>(ng)) {
      throw InputError(p->file + ": intensity table is not a complete C x gamma grid");
    }
    if (nc > max_width || ng > max_height) {
      throw InputError(p->file + ": " + std::to_string(nc) + " x " + std::to_string(ng) +
                       " angles exceed the device's image size (" + std::to_string(max_width) + " x " +
                       std::to_string(max_height) + ")");
    }
    if (shelf_x + nc > max_width) {
      shelf_y += shelf_h;
      shelf_x = 0;
      shelf_h = 0;
    }
    lg_lid L{};
    L.atlas_x = shelf_x;
    L.atlas_y = shelf_y;
    L.n_c = nc;
    L.n_gamma = ng;
    add_axis(p->c_deg, 360.0, atlas, L.c_angles, L.c_lut, L.c_lut_size, L.c_lut_scale);
    add_axis(p->gamma_deg, 180.0, atlas, L.g_angles, L.g_lut, L.g_lut_size, L.g_lut_scale);
    atlas.lids.push_back(L);
    shelf_x += nc;
    shelf_h = std::max(shelf_h, ng);
    width = std::max(width, shelf_x);
  }
  const int height = std::max(1, shelf_y + shelf_h);
  if (height > max_height) {
    throw InputError("the scene's " + std::to_string(distributions.size()) +
                     " intensity distributions do not fit the device's image size (" + std::to_string(max_width) +
                     " x " + std::to_string(max_height) + ")");
  }
  atlas.width = width;
  atlas.height = height;
  atlas.texels.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
  for (std::size_t k = 0; k < distributions.size(); ++k) {
    const Photometry* p = distributions[k];
    const lg_lid& L = atlas.lids[k];
    for (int ic = 0; ic < L.n_c; ++ic)
      for (int ig = 0; ig < L.n_gamma; ++ig)
        atlas.texels[static_cast<std::size_t>(L.atlas_y + ig) * static_cast<std::size_t>(width) +
                     static_cast<std::size_t>(L.atlas_x + ic)] =
            static_cast<float>(p->candela[static_cast<std::size_t>(ic) * static_cast<std::size_t>(L.n_gamma) +
                                          static_cast<std::size_t>(ig)]);
  }
  return atlas;
}

namespace {
int find_interval(const float* ang, int n, const cl_int* lut, int lut_size, float scale, float a) {
  int k = static_cast<int>(a * scale);
  k = std::clamp(k, 0, lut_size - 1);
  int i = lut[k];
  while (i < n - 2 && a >= ang[i + 1]) ++i;
  return i;
}
}  // namespace

float atlas_intensity(const LidAtlas& atlas, int lid, float c, float gamma) {
  const lg_lid& L = atlas.lids[static_cast<std::size_t>(lid)];
  const float* ca = atlas.angles.data() + L.c_angles;
  const float* ga = atlas.angles.data() + L.g_angles;
  const int ic = find_interval(ca, L.n_c, atlas.luts.data() + L.c_lut, L.c_lut_size, L.c_lut_scale, c);
  const int ig = find_interval(ga, L.n_gamma, atlas.luts.data() + L.g_lut, L.g_lut_size, L.g_lut_scale, gamma);
  const float tc = std::clamp((c - ca[ic]) / (ca[ic + 1] - ca[ic]), 0.0f, 1.0f);
  const float tg = std::clamp((gamma - ga[ig]) / (ga[ig + 1] - ga[ig]), 0.0f, 1.0f);
  auto at = [&](int x, int y) {
    return atlas.texels[static_cast<std::size_t>(L.atlas_y + y) * static_cast<std::size_t>(atlas.width) +
                        static_cast<std::size_t>(L.atlas_x + x)];
  };
  const float i00 = at(ic, ig), i10 = at(ic + 1, ig), i01 = at(ic, ig + 1), i11 = at(ic + 1, ig + 1);
  const float low = i00 + (i10 - i00) * tc;
  const float high = i01 + (i11 - i01) * tc;
  return low + (high - low) * tg;
}

}  // namespace luxgrid::detail
