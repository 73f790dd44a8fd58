#include "host/direct/lid_atlas.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace luxgrid::detail {
namespace {

// LUT resolution: at least one cell per smallest interval, so the kernel's three fixed compares
// always reach the right interval. 2^20 cells allow steps down to 0.00035 degrees.
constexpr double k_max_lut_cells = 1048576.0;

// 1 / step when the axis is a uniform grid from 0 (to 1e-9 of a step), else 0.
float uniform_inv_step(const std::vector<double>& a) {
  const double step = (a.back() - a.front()) / static_cast<double>(a.size() - 1);
  if (a.front() != 0.0 || step <= 0.0) return 0.0f;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::fabs(a[i] - step * static_cast<double>(i)) > 1e-9 * step) return 0.0f;
  }
  return static_cast<float>(1.0 / step);
}

void add_axis(const std::vector<double>& angles_deg, double range_deg, LidAtlas& atlas, cl_int& angle_offset,
              cl_int& lut_offset, cl_int& lut_size, cl_float& lut_scale, cl_float& inv_step) {
  const std::size_t n = angles_deg.size();
  inv_step = uniform_inv_step(angles_deg);
  angle_offset = static_cast<cl_int>(atlas.angles.size());
  double min_step = range_deg;
  for (std::size_t i = 0; i + 1 < n; ++i) min_step = std::min(min_step, angles_deg[i + 1] - angles_deg[i]);
  if (range_deg / min_step > k_max_lut_cells - 2) {
    throw InputError("an angle step of " + std::to_string(min_step) + " degrees is below the supported 0.00035 degrees");
  }
  const double cells_per_deg = std::max(1.0 / min_step, 1.0);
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
    atlas.luts.push_back(static_cast<cl_int>(i));  // the interval holding the cell start
  }
  lut_size = size;
  lut_scale = scale;
}

// The model's table as the far rule sees it (docs/direct.md): 0 outside the measured gamma
// range, slopes per degree of the angle, and the signed slope changes (kinks) at the nodes.
// One definition for the atlas's kink channels and the curvature tables.
struct LitTable {
  const Photometry& p;
  std::size_t nc, ng, lit_lo = 0, lit_hi;

  explicit LitTable(const Photometry& photometry)
      : p(photometry), nc(photometry.c_deg.size()), ng(photometry.gamma_deg.size()), lit_hi(ng - 1) {
    for (std::size_t j = 0; j < ng; ++j) {
      if (p.gamma_deg[j] == p.measured_gamma_deg[0]) lit_lo = j;
      if (p.gamma_deg[j] == p.measured_gamma_deg[1]) lit_hi = j;
    }
  }
  double I(std::size_t ic, std::size_t ig) const { return ig < lit_lo || ig > lit_hi ? 0.0 : p.candela[ic * ng + ig]; }
  /// Slope of gamma interval j (nodes j, j+1) in plane ic; 0 across a range end (the step).
  double slope_g(std::size_t ic, std::size_t j) const {
    if (j < lit_lo || j + 1 > lit_hi) return 0.0;
    return (I(ic, j + 1) - I(ic, j)) / (p.gamma_deg[j + 1] - p.gamma_deg[j]);
  }
  /// Slope of C interval ic (planes ic, ic+1) at gamma node j.
  double slope_c(std::size_t ic, std::size_t j) const {
    return (I(ic + 1, j) - I(ic, j)) / (p.c_deg[ic + 1] - p.c_deg[ic]);
  }
  /// Slope change in C at plane ic (360 is C = 0 again) and gamma node j; 0 for one plane.
  double kink_c(std::size_t ic, std::size_t j) const {
    if (nc <= 2) return 0.0;
    const std::size_t plane = ic % (nc - 1);
    return slope_c(plane, j) - slope_c(plane == 0 ? nc - 2 : plane - 1, j);
  }
};

// The curvature tables of one distribution (kernels/luxgrid_types.h, LG_CURV_*), appended to
// the angle buffer. Slopes are per degree of the angle; outside the measured gamma range the
// intensity is 0 (slope 0), and the step at each end of that range is kept apart (jump_lo/hi).
void add_curvature_tables(const Photometry& p, LidAtlas& atlas, lg_lid& L) {
  const LitTable table(p);
  const std::size_t nc = table.nc, ng = table.ng, lit_lo = table.lit_lo, lit_hi = table.lit_hi;
  const auto& g = p.gamma_deg;
  const auto& c = p.c_deg;
  constexpr double k_deg = 3.14159265358979323846 / 180.0;
  const auto I = [&](std::size_t ic, std::size_t ig) { return table.I(ic, ig); };
  const auto slope_g = [&](std::size_t ic, std::size_t j) { return table.slope_g(ic, j); };
  L.curv = static_cast<cl_int>(atlas.angles.size());
  atlas.angles.resize(atlas.angles.size() + static_cast<std::size_t>(LG_CURV_SIZE(nc, ng)), 0.0f);
  float* t = atlas.angles.data() + L.curv;
  double g_step = 180.0, c_step = 360.0;
  for (std::size_t j = 0; j + 1 < ng; ++j) g_step = std::min(g_step, g[j + 1] - g[j]);
  for (std::size_t i = 0; i + 1 < nc; ++i) c_step = std::min(c_step, c[i + 1] - c[i]);
  t[LG_CURV_MIN_STEP] = static_cast<float>(g_step);
  t[LG_CURV_MIN_STEP + 1] = static_cast<float>(c_step);

  std::vector<double> kink_bin(LG_CURV_G_BINS, 0.0), slope_bin(LG_CURV_G_BINS, 0.0);
  const auto bin_g = [](double a) { return std::clamp(static_cast<int>(a * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1); };
  for (std::size_t j = 0; j < ng; ++j) {
    double k = 0.0;
    for (std::size_t ic = 0; ic + 1 < nc; ++ic) {
      // At a pole the line through it continues on the opposite plane: a cone, whose kink is
      // at most twice the slope beside the pole.
      const double left = j == 0 ? -slope_g(ic, 0) : slope_g(ic, j - 1);
      const double right = j + 1 == ng ? -slope_g(ic, ng - 2) : slope_g(ic, j);
      k = std::max(k, std::fabs(right - left));
    }
    kink_bin[static_cast<std::size_t>(bin_g(g[j]))] += k;
    t[LG_CURV_NODES + j] = static_cast<float>(k);
  }
  for (std::size_t j = 0; j + 1 < ng; ++j) {
    double s = 0.0;
    for (std::size_t ic = 0; ic + 1 < nc; ++ic) s = std::max(s, std::fabs(slope_g(ic, j)));
    for (int b = bin_g(g[j]); b <= bin_g(g[j + 1]); ++b) {
      auto& slot = slope_bin[static_cast<std::size_t>(b)];
      slot = std::max(slot, s);
    }
  }
  double sum = 0.0;
  for (int b = 0; b < LG_CURV_G_BINS; ++b) {
    t[LG_CURV_KINK_G + b] = static_cast<float>(sum);
    sum += kink_bin[static_cast<std::size_t>(b)];
    t[LG_CURV_SLOPE_G + b] = static_cast<float>(slope_bin[static_cast<std::size_t>(b)]);
  }
  t[LG_CURV_KINK_G + LG_CURV_G_BINS] = static_cast<float>(sum);

  // C kinks at C node ic (360 is C = 0 again) and gamma node j, per degree of arc. Between
  // gamma nodes the slope change is linear in gamma, so over the interval [g_j, g_j+1] it is at
  // most the larger end, and sin(gamma) at least the smaller end (sin is concave); an interval
  // at a pole where the change vanishes grows linearly from it, so its ratio is the other end's.
  const auto kink_c = [&](std::size_t ic, std::size_t j) { return std::fabs(table.kink_c(ic, j)); };
  const double min_sin = std::sin(0.25 * k_deg);
  const auto interval_kink_c = [&](std::size_t ic, std::size_t j) {  // interval j..j+1
    const double k0 = kink_c(ic, j), k1 = kink_c(ic, j + 1);
    const double s0 = std::sin(g[j] * k_deg), s1 = std::sin(g[j + 1] * k_deg);
    if (s0 < min_sin && k0 < 1e-12 * (1.0 + k1)) return k1 / std::max(s1, min_sin);
    if (s1 < min_sin && k1 < 1e-12 * (1.0 + k0)) return k0 / std::max(s0, min_sin);
    return std::max(k0, k1) / std::max(std::min(s0, s1), min_sin);
  };
  for (int band = 0; band < LG_CURV_BANDS; ++band) {
    const double g_from = band + 1 == LG_CURV_BANDS ? -1.0 : 10.0 * band - 10.0;
    const double g_to = band + 1 == LG_CURV_BANDS ? 181.0 : 10.0 * band + 20.0;
    std::vector<double> kc(LG_CURV_C_BINS, 0.0);
    float* node_k = t + LG_CURV_NODES + ng + static_cast<std::size_t>(band) * nc;
    if (nc > 2) {
      for (std::size_t ic = 0; ic + 1 < nc; ++ic) {
        double k = 0.0;
        for (std::size_t j = 0; j + 1 < ng; ++j) {
          if (g[j + 1] < g_from || g[j] > g_to) continue;
          k = std::max(k, interval_kink_c(ic, j));
        }
        kc[static_cast<std::size_t>(std::clamp(static_cast<int>(c[ic]), 0, LG_CURV_C_BINS - 1))] += k;
        node_k[ic] = static_cast<float>(k);
      }
      node_k[nc - 1] = node_k[0];
    }
    float* pc = t + LG_CURV_KINK_C + band * (LG_CURV_C_BINS + 1);
    double acc = 0.0;
    for (int b = 0; b < LG_CURV_C_BINS; ++b) {
      pc[b] = static_cast<float>(acc);
      acc += kc[static_cast<std::size_t>(b)];
    }
    pc[LG_CURV_C_BINS] = static_cast<float>(acc);
  }
  double j_lo = 0.0, j_hi = 0.0;
  for (std::size_t ic = 0; ic + 1 < nc; ++ic) {
    if (g[lit_lo] > 0.0) j_lo = std::max(j_lo, std::fabs(I(ic, lit_lo)));
    if (g[lit_hi] < 180.0) j_hi = std::max(j_hi, std::fabs(I(ic, lit_hi)));
  }
  L.jump_lo = static_cast<float>(j_lo);
  L.jump_hi = static_cast<float>(j_hi);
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
      throw AtlasTooLarge(p->file + ": " + std::to_string(nc) + " x " + std::to_string(ng) +
                          " angles exceed the atlas size (" + std::to_string(max_width) + " x " +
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
    add_axis(p->c_deg, 360.0, atlas, L.c_angles, L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step);
    add_axis(p->gamma_deg, 180.0, atlas, L.g_angles, L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step);
    // Both ends are nodes of gamma_deg, so their floats equal the float grid angles exactly. An
    // end at 0 or 180 cuts nothing (the model clamps gamma there), and it is moved out of reach
    // so that the kernel's float gamma, which can round a hair past 180, is never cut.
    L.g_lit_lo = p->measured_gamma_deg[0] > 0.0 ? static_cast<float>(p->measured_gamma_deg[0]) : -1.0f;
    L.g_lit_hi = p->measured_gamma_deg[1] < 180.0 ? static_cast<float>(p->measured_gamma_deg[1]) : 181.0f;
    add_curvature_tables(*p, atlas, L);
    atlas.lids.push_back(L);
    shelf_x += nc;
    shelf_h = std::max(shelf_h, ng);
    width = std::max(width, shelf_x);
  }
  const int height = std::max(1, shelf_y + shelf_h);
  if (height > max_height) {
    throw AtlasTooLarge("the scene's " + std::to_string(distributions.size()) +
                        " intensity distributions do not fit the atlas size (" + std::to_string(max_width) + " x " +
                        std::to_string(max_height) + ")");
  }
  atlas.width = width;
  atlas.height = height;
  atlas.texels.assign(4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
  for (std::size_t k = 0; k < distributions.size(); ++k) {
    const Photometry* p = distributions[k];
    const lg_lid& L = atlas.lids[k];
    const LitTable table(*p);
    const std::size_t ng = table.ng, nc = table.nc;
    for (std::size_t ic = 0; ic < nc; ++ic) {
      for (std::size_t ig = 0; ig < ng; ++ig) {
        float* t = atlas.texels.data() + 4 * ((static_cast<std::size_t>(L.atlas_y) + ig) * static_cast<std::size_t>(width) +
                                              static_cast<std::size_t>(L.atlas_x) + ic);
        t[0] = static_cast<float>(p->candela[ic * ng + ig]);
        // Slope changes at the node (0 at the poles, where the far rule does not use them).
        const std::size_t plane = ic % (nc - 1);
        t[1] = ig == 0 || ig + 1 == ng ? 0.0f : static_cast<float>(table.slope_g(plane, ig) - table.slope_g(plane, ig - 1));
        t[2] = static_cast<float>(table.kink_c(ic, ig));
      }
    }
  }
  return atlas;
}

namespace {
// Mirrors lg_locate in kernels/photometric.h.
void locate(const float* ang, int n, const cl_int* lut, int lut_size, float scale, float inv_step, float a, int& i,
            float& t) {
  if (inv_step > 0.0f) {
    const float f = a * inv_step;
    i = std::min(static_cast<int>(f), n - 2);
    t = std::clamp(f - static_cast<float>(i), 0.0f, 1.0f);
    return;
  }
  i = lut[std::clamp(static_cast<int>(a * scale), 0, lut_size - 1)];
  i -= (i > 0 && a < ang[i]) ? 1 : 0;
  i += (i < n - 2 && a >= ang[i + 1]) ? 1 : 0;
  i += (i < n - 2 && a >= ang[i + 1]) ? 1 : 0;
  t = std::clamp((a - ang[i]) / (ang[i + 1] - ang[i]), 0.0f, 1.0f);
}
}  // namespace

float atlas_intensity(const LidAtlas& atlas, int lid, float c, float gamma) {
  const lg_lid& L = atlas.lids[static_cast<std::size_t>(lid)];
  const float* ca = atlas.angles.data() + L.c_angles;
  const float* ga = atlas.angles.data() + L.g_angles;
  int ic = 0, ig = 0;
  float tc = 0.0f, tg = 0.0f;
  locate(ca, L.n_c, atlas.luts.data() + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, ic, tc);
  locate(ga, L.n_gamma, atlas.luts.data() + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, ig, tg);
  auto at = [&](int x, int y) { return atlas_texel(atlas, L.atlas_x + x, L.atlas_y + y)[0]; };
  const float i00 = at(ic, ig), i10 = at(ic + 1, ig), i01 = at(ic, ig + 1), i11 = at(ic + 1, ig + 1);
  const float low = i00 + (i10 - i00) * tc;
  const float high = i01 + (i11 - i01) * tc;
  const float value = low + (high - low) * tg;
  return (gamma < L.g_lit_lo || gamma > L.g_lit_hi) ? 0.0f : value;
}

}  // namespace luxgrid::detail
