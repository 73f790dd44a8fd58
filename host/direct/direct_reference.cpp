#include "host/direct/direct_reference.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <cstdio>
#include <cstdlib>

#include "host/direct/cell_mean_rule.hpp"
#include "host/direct/luminaire_frame.hpp"

namespace luxgrid::detail {
namespace {

template <class Real>
struct V3 {
  Real x, y, z;
  V3 operator+(const V3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  V3 operator-(const V3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  V3 operator*(Real s) const { return {x * s, y * s, z * s}; }
  Real dot(const V3& o) const { return x * o.x + y * o.y + z * o.z; }
};

template <class Real>
Real rectangle_solid_angle(Real x0, Real x1, Real y0, Real y1, Real h) {
  const Real h2 = h * h;
  const Real l00 = std::sqrt(x0 * x0 + y0 * y0 + h2), l10 = std::sqrt(x1 * x1 + y0 * y0 + h2);
  const Real l11 = std::sqrt(x1 * x1 + y1 * y1 + h2), l01 = std::sqrt(x0 * x0 + y1 * y1 + h2);
  const Real num = h * (x1 - x0) * (y1 - y0);
  const Real d00_10 = x0 * x1 + y0 * y0 + h2, d00_11 = x0 * x1 + y0 * y1 + h2, d10_11 = x1 * x1 + y0 * y1 + h2;
  const Real d00_01 = x0 * x0 + y0 * y1 + h2, d11_01 = x1 * x0 + y1 * y1 + h2;
  const Real den1 = l00 * l10 * l11 + d00_10 * l11 + d00_11 * l10 + d10_11 * l00;
  const Real den2 = l00 * l11 * l01 + d00_11 * l01 + d00_01 * l11 + d11_01 * l00;
  return Real(2) * (std::atan2(num, den1) + std::atan2(num, den2));
}

// One luminaire as the host pipeline sees it: position, the rows of R^T, the candela scale, an
// intensity lookup I(c, gamma) and the distribution's curvature tables (lg_lid fields).
template <class Real>
struct LumView {
  V3<Real> position, row0, row1, row2;
  Real scale = 1;
  std::function<Real(Real, Real)> intensity;
  CurvatureTables tables;
  const float* c_axis = nullptr;  // the distribution's C and gamma nodes (atlas angles)
  const float* g_axis = nullptr;

  V3<Real> local(const V3<Real>& d) const { return {row0.dot(d), row1.dot(d), row2.dot(d)}; }
  void angles(const V3<Real>& local_dir, Real& c, Real& gamma) const {
    const Real deg = Real(57.295779513082320876);
    gamma = std::atan2(std::sqrt(local_dir.x * local_dir.x + local_dir.y * local_dir.y), -local_dir.z) * deg;
    c = std::atan2(local_dir.y, local_dir.x) * deg;
    if (c < Real(0)) c += Real(360);
  }
  Real intensity_towards(const V3<Real>& p) const {
    Real c, g;
    angles(local(p - position), c, g);
    return intensity(c, g);
  }
};

template <class Real>
struct FaceView {
  V3<Real> origin, u, v, n;
  Real du, dv;
  int nu, nv;
};

// The far value of one cell (without the candela scale) and its curvature bound (times the
// geometric factor): lg_far_illuminance.
template <class Real>
Real far_value(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& centre, CurvatureBound<Real>& bound) {
  const V3<Real> d = centre - l.position;
  const Real h = std::max(-d.dot(f.n), Real(0));
  const Real r2 = d.dot(d);
  const Real r = std::sqrt(r2);
  const Real geometric = h / (r2 * r) * far_cell_mean_factor(d.dot(f.u), d.dot(f.v), r2, f.du, f.dv);
  const V3<Real> local = l.local(d);
  Real c, g;
  l.angles(local, c, g);
  const Real w[3] = {local.x / r, local.y / r, local.z / r};
  const Real eu[3] = {l.row0.dot(f.u), l.row1.dot(f.u), l.row2.dot(f.u)};
  const Real ev[3] = {l.row0.dot(f.v), l.row1.dot(f.v), l.row2.dot(f.v)};
  // The interval of each angle on the table's axes (by search; the kernel uses its LUTs).
  const auto locate = [](const float* axis, int n, Real a, int& i, Real& t, Real& width) {
    i = static_cast<int>(std::upper_bound(axis, axis + n, static_cast<float>(a)) - axis) - 1;
    i = std::clamp(i, 0, n - 2);
    width = Real(axis[i + 1]) - Real(axis[i]);
    t = std::clamp((a - Real(axis[i])) / width, Real(0), Real(1));
  };
  int ic = 0, ig = 0;
  Real tc = 0, tg = 0, wc = 1, wg = 1;
  locate(l.c_axis, l.tables.n_c, c, ic, tc, wc);
  locate(l.g_axis, l.tables.n_gamma, g, ig, tg, wg);
  bound = curvature_bound<Real>(l.tables, w, eu, ev, f.du / r, f.dv / r, c, g, ic, tc, wc, ig, tg, wg);
  const Real gabs = std::fabs(geometric);
  bound.screen *= gabs;
  bound.kink_u *= gabs;
  bound.kink_v *= gabs;
  bound.step_u *= gabs;
  bound.step_v *= gabs;
  return l.intensity(c, g) * geometric;
}

// n_u x n_v sub-cells weighted by their exact solid angle: lg_subcell_illuminance.
template <class Real>
Real subcell_value(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& corner, int n_u, int n_v) {
  const Real h = (l.position - corner).dot(f.n);
  if (h <= Real(0)) return Real(0);
  const V3<Real> foot = l.position - f.n * h;
  const Real a = (foot - corner).dot(f.u), b = (foot - corner).dot(f.v);
  const Real sx = f.du / Real(n_u), sy = f.dv / Real(n_v);
  Real sum = 0;
  for (int j = 0; j < n_v; ++j) {
    const Real y0 = Real(j) * sy - b;
    for (int i = 0; i < n_u; ++i) {
      const Real x0 = Real(i) * sx - a;
      const Real omega = rectangle_solid_angle(x0, x0 + sx, y0, y0 + sy, h);
      sum += l.intensity_towards(foot + f.u * (x0 + Real(0.5) * sx) + f.v * (y0 + Real(0.5) * sy)) * omega;
    }
  }
  return sum / (f.du * f.dv);
}

// Adaptive mean of one luminaire over a cell to within tol: lg_adaptive_illuminance.
template <class Real>
Real adaptive_value(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& corner, Real tol) {
  struct Part {
    Real x, y, w, h;
    int level;
  };
  std::vector<Part> stack{{Real(0), Real(0), f.du, f.dv, 0}};
  int evaluations = 0;
  Real sum = 0;
  while (!stack.empty()) {
    const Part p = stack.back();
    stack.pop_back();
    ++evaluations;
    FaceView<Real> part = f;
    part.du = p.w;
    part.dv = p.h;
    const V3<Real> part_corner = corner + f.u * p.x + f.v * p.y;
    const V3<Real> centre = part_corner + f.u * (Real(0.5) * p.w) + f.v * (Real(0.5) * p.h);
    const V3<Real> d = centre - l.position;
    const Real r2 = d.dot(d);
    const Real s = std::max(p.w, p.h);
    CurvatureBound<Real> b;
    const Real value = far_value(l, part, centre, b);
    if (is_near_field(s, r2)) {
      const int n_geo = near_subcell_count(s, r2);
      const int n_u = std::max(n_geo, refine_count(b.kink_u, b.step_u, Real(0.5) * tol));
      const int n_v = std::max(n_geo, refine_count(b.kink_v, b.step_v, Real(0.5) * tol));
      sum += subcell_value(l, part, part_corner, n_u, n_v) * (p.w * p.h);
      continue;
    }
    if (!(b.screen > tol) || p.level >= LG_REFINE_DEPTH ||
        evaluations + static_cast<int>(stack.size()) >= LG_REFINE_BUDGET) {
      sum += value * (p.w * p.h);
      continue;
    }
    const Real along_u = b.kink_u + b.step_u, along_v = b.kink_v + b.step_v;
    const int cut_u = along_u >= Real(0.3) * along_v ? 2 : 1;
    const int cut_v = along_v >= Real(0.3) * along_u ? 2 : 1;
    const Real w = p.w / Real(cut_u), h = p.h / Real(cut_v);
    for (int j = 0; j < cut_v; ++j)
      for (int i = 0; i < cut_u; ++i) stack.push_back({p.x + Real(i) * w, p.y + Real(j) * h, w, h, p.level + 1});
  }
  return sum / (f.du * f.dv);
}

// The whole direct rule of kernels/direct.cl on the host: the far pass with its bounds, each
// face's maximum, then the listed texels recomputed with sub-cells (lg_direct_refine).
template <class Real>
std::vector<Real> direct_pipeline(const std::vector<FaceView<Real>>& faces, const std::vector<LumView<Real>>& lums) {
  std::vector<Real> out, bound_sum;
  std::vector<Real> face_max(faces.size(), Real(0));
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const FaceView<Real>& f = faces[fi];
    const Real s = std::max(f.du, f.dv);
    for (int iv = 0; iv < f.nv; ++iv) {
      for (int iu = 0; iu < f.nu; ++iu) {
        const V3<Real> centre = f.origin + f.u * ((Real(iu) + Real(0.5)) * f.du) + f.v * ((Real(iv) + Real(0.5)) * f.dv);
        Real e = 0, err = 0;
        for (const auto& l : lums) {
          CurvatureBound<Real> b;
          const Real value = far_value(l, f, centre, b);
          const V3<Real> d = centre - l.position;
          if (is_near_field(s, d.dot(d))) {
            err = std::numeric_limits<Real>::infinity();
          } else {
            e += l.scale * value;
            err += l.scale * b.screen;
          }
        }
        out.push_back(e);
        bound_sum.push_back(err);
        face_max[fi] = std::max(face_max[fi], e);
      }
    }
  }
  std::size_t t = 0;
  for (std::size_t fi = 0; fi < faces.size(); ++fi) {
    const FaceView<Real>& f = faces[fi];
    const Real s = std::max(f.du, f.dv);
    for (int iv = 0; iv < f.nv; ++iv) {
      for (int iu = 0; iu < f.nu; ++iu, ++t) {
        const Real tol = texel_tolerance(out[t], face_max[fi]);
        if (!(bound_sum[t] > tol)) continue;
        const V3<Real> corner = f.origin + f.u * (Real(iu) * f.du) + f.v * (Real(iv) * f.dv);
        const V3<Real> centre = corner + f.u * (Real(0.5) * f.du) + f.v * (Real(0.5) * f.dv);
        std::vector<CurvatureBound<Real>> bounds(lums.size());
        std::vector<Real> far(lums.size());
        Real root_sum = 0;
        for (std::size_t k = 0; k < lums.size(); ++k) {
          far[k] = far_value(lums[k], f, centre, bounds[k]);
          root_sum += std::sqrt(lums[k].scale * bounds[k].screen);
        }
        Real e = 0;
        for (std::size_t k = 0; k < lums.size(); ++k) {
          const auto& l = lums[k];
          CurvatureBound<Real> b = bounds[k];
          const Real share = root_sum > Real(0) ? tol * std::sqrt(l.scale * b.screen) / root_sum : Real(0);
          const V3<Real> d = centre - l.position;
          const bool refine = is_near_field(s, d.dot(d)) || l.scale * b.screen > share;
          e += l.scale * (refine ? adaptive_value(l, f, corner, l.scale > Real(0) ? share / l.scale : Real(0)) : far[k]);
        }
        out[t] = e;
      }
    }
  }
  return out;
}

V3<double> v3(const Vec3& a) { return {a[0], a[1], a[2]}; }
V3<float> v3f(const lg_float4& a) { return {a.s[0], a.s[1], a.s[2]}; }

double reference_intensity(const ReferenceLuminaire& l, const Mat3& r, const V3<double>& p) {
  const V3<double> d = p - v3(l.position);
  const auto angles = photometric_angles_deg(to_local(r, {d.x, d.y, d.z}));
  return l.candela_scale * l.photometry->intensity_cd(angles[0], angles[1]);
}

template <class Real>
void set_tables(LumView<Real>& view, const LidAtlas& atlas, int lid) {
  const lg_lid& L = atlas.lids[static_cast<std::size_t>(lid)];
  view.tables = {atlas.angles.data() + L.curv, L.n_c, L.n_gamma, L.g_lit_lo, L.g_lit_hi, L.jump_lo, L.jump_hi};
  view.c_axis = atlas.angles.data() + L.c_angles;
  view.g_axis = atlas.angles.data() + L.g_angles;
}

}  // namespace

std::vector<double> reference_direct_lux(const std::array<FaceGrid, k_face_count>& grids,
                                         const std::vector<ReferenceLuminaire>& luminaires) {
  std::vector<const Photometry*> distinct;
  std::vector<int> lid_of;
  for (const auto& l : luminaires) {
    const auto it = std::find(distinct.begin(), distinct.end(), l.photometry);
    lid_of.push_back(static_cast<int>(it - distinct.begin()));
    if (it == distinct.end()) distinct.push_back(l.photometry);
  }
  const LidAtlas atlas = distinct.empty() ? LidAtlas{} : build_lid_atlas(distinct, 1 << 15, 1 << 15);
  std::vector<LumView<double>> lums;
  for (std::size_t k = 0; k < luminaires.size(); ++k) {
    const auto& l = luminaires[k];
    const Mat3 r = rotation_matrix(l.rotation_deg);
    LumView<double> view;
    view.position = v3(l.position);
    view.row0 = {r[0][0], r[1][0], r[2][0]};
    view.row1 = {r[0][1], r[1][1], r[2][1]};
    view.row2 = {r[0][2], r[1][2], r[2][2]};
    view.scale = l.candela_scale;
    const Photometry* p = l.photometry;
    view.intensity = [p](double c, double g) { return p->intensity_cd(c, g); };
    set_tables(view, atlas, lid_of[k]);
    lums.push_back(std::move(view));
  }
  std::vector<FaceView<double>> faces;
  for (const FaceGrid& g : grids) {
    faces.push_back({v3(g.origin), v3(g.u_axis), v3(g.v_axis), v3(g.normal), g.du, g.dv, g.nu, g.nv});
  }
  return direct_pipeline(faces, lums);
}

double reference_point_lux(const Vec3& p, const Vec3& n, const std::vector<ReferenceLuminaire>& luminaires) {
  double e = 0;
  for (const auto& l : luminaires) {
    const V3<double> to_lum = v3(l.position) - v3(p);
    const double r2 = to_lum.dot(to_lum);
    if (r2 <= 0) continue;
    const double r = std::sqrt(r2);
    const double cos_theta = to_lum.dot(v3(n)) / r;
    if (cos_theta <= 0) continue;
    e += reference_intensity(l, rotation_matrix(l.rotation_deg), v3(p)) * cos_theta / r2;
  }
  return e;
}

std::vector<float> scalar_direct_lux(const std::vector<lg_face>& faces, const std::vector<lg_luminaire>& luminaires,
                                     const LidAtlas& atlas) {
  std::vector<LumView<float>> lums;
  for (const lg_luminaire& l : luminaires) {
    LumView<float> view;
    view.position = v3f(l.position);
    view.row0 = v3f(l.to_local0);
    view.row1 = v3f(l.to_local1);
    view.row2 = v3f(l.to_local2);
    view.scale = l.position.s[3];
    const int lid = l.lid;
    view.intensity = [&atlas, lid](float c, float g) { return atlas_intensity(atlas, lid, c, g); };
    set_tables(view, atlas, lid);
    lums.push_back(std::move(view));
  }
  std::vector<FaceView<float>> views;
  for (const lg_face& f : faces) views.push_back({v3f(f.origin), v3f(f.u_axis), v3f(f.v_axis), v3f(f.normal), f.du, f.dv, f.nu, f.nv});
  return direct_pipeline(views, lums);
}

}  // namespace luxgrid::detail
