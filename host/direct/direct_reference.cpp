#include "host/direct/direct_reference.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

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
  const LidAtlas* atlas = nullptr;  // its texels (slope changes at the nodes)
  int atlas_x = 0, atlas_y = 0;
  // The band of an opening's point (lg_in_band, lg_faces_away); a point source: always used.
  V3<Real> centre{0, 0, 0}, half_extent{0, 0, 0}, facing{0, 0, 0};
  Real e_lo = 0, e_hi = std::numeric_limits<Real>::infinity();
  int share_kind = LG_SHARE_ALL;
  Real sides[4] = {0, 0, 0, 0};  // a box's luminous side heights (+x, +y, -x, -y)

  // The part's share toward the local direction ld: lg_part_share.
  Real share(const V3<Real>& ld) const {
    if (share_kind == LG_SHARE_ALL) return Real(1);
    const V3<Real> n = local(facing);
    const Real c = n.dot(ld);
    if (c <= Real(0)) return Real(0);
    const V3<Real>& h = half_extent;
    const V3<Real> a{std::fabs(ld.x), std::fabs(ld.y), std::fabs(ld.z)};
    if (share_kind == LG_SHARE_BOX) {
      const Real top = Real(2) * h.x * h.y;
      const Real proj = top * a.z + h.y * (sides[0] * std::max(ld.x, Real(0)) + sides[2] * std::max(-ld.x, Real(0))) +
                        h.x * (sides[1] * std::max(ld.y, Real(0)) + sides[3] * std::max(-ld.y, Real(0)));
      const Real mine = std::fabs(n.z) > Real(0.5) ? top
                        : n.x > Real(0.5)          ? h.y * sides[0]
                        : n.x < Real(-0.5)         ? h.y * sides[2]
                        : n.y > Real(0.5)          ? h.x * sides[1]
                                                   : h.x * sides[3];
      return mine * c / proj;
    }
    const Real pi = Real(3.14159265358979323846), step = Real(2) * pi / Real(LG_CYLINDER_FACETS);
    const Real cap = pi * h.x * h.x, facet = step * h.x * Real(2) * h.z;
    Real ring = 0;
    for (int k = 0; k < LG_CYLINDER_FACETS; ++k) {
      ring += std::max(std::cos(step * Real(k)) * ld.x + std::sin(step * Real(k)) * ld.y, Real(0));
    }
    return (std::fabs(n.z) > Real(0.5) ? cap : facet) * c / (cap * a.z + facet * ring);
  }

  V3<Real> local(const V3<Real>& d) const { return {row0.dot(d), row1.dot(d), row2.dot(d)}; }
  bool is_opening_point() const { return !(e_lo <= Real(0) && e_hi == std::numeric_limits<Real>::infinity()); }
  Real near_ratio() const {
    return static_cast<Real>(is_opening_point() ? LG_OPENING_NEAR_RATIO : LG_NEAR_FIELD_RATIO);
  }
  bool used_at(const V3<Real>& p, Real reach) const {
    if (facing.dot(p - position) < -reach) return false;
    if (!is_opening_point()) return true;
    const V3<Real> l = local(p - centre);
    const Real x = std::max(std::fabs(l.x) - half_extent.x, Real(0)), y = std::max(std::fabs(l.y) - half_extent.y, Real(0)),
               z = std::max(std::fabs(l.z) - half_extent.z, Real(0));
    const Real e = std::sqrt(x * x + y * y + z * z);
    return e >= e_lo && e < e_hi;
  }
  void angles(const V3<Real>& local_dir, Real& c, Real& gamma) const {
    const Real deg = Real(57.295779513082320876);
    gamma = std::atan2(std::sqrt(local_dir.x * local_dir.x + local_dir.y * local_dir.y), -local_dir.z) * deg;
    c = std::atan2(local_dir.y, local_dir.x) * deg;
    if (c < Real(0)) c += Real(360);
  }
  Real intensity_towards(const V3<Real>& p) const {
    Real c, g;
    const V3<Real> ld = local(p - position);
    angles(ld, c, g);
    return intensity(c, g) * share(ld);
  }
};

template <class Real>
struct FaceView {
  V3<Real> origin, u, v, n;
  Real du, dv;
  int nu, nv;
};

// phi = E[(Y - z)+], surv = P(Y > z), psi = E[((Y - z)+)^2] of the trapezoidal Y at z >= 0
// (lg_trap_moments).
template <class Real>
struct TrapMoments {
  Real phi = 0, surv = 0, psi = 0;
};

template <class Real>
TrapMoments<Real> trap_moments(Real z, Real a, Real b) {
  const Real hi = std::max(a, b), lo = std::min(a, b);
  const Real c1 = Real(0.5) * (hi - lo), c2 = Real(0.5) * (hi + lo);
  if (!(hi > Real(0)) || z >= c2) return {};
  if (z > c1) {
    const Real m = c2 - z, inv_hilo = Real(1) / (hi * lo);
    return {m * m * m * inv_hilo / Real(6), Real(0.5) * m * m * inv_hilo, m * m * m * m * inv_hilo / Real(12)};
  }
  return {Real(0.5) * (c1 - z) - (c1 * c1 - z * z) / (Real(2) * hi) + lo * lo / (Real(6) * hi), Real(0.5) - z / hi,
          Real(0.5) * (c1 - z) * (c1 - z) - (Real(2) * c1 * c1 * c1 / Real(3) - c1 * c1 * z + z * z * z / Real(3)) / hi +
              lo * lo * (c1 - z) / (Real(3) * hi) + lo * lo * lo / (Real(12) * hi)};
}

// The signed moments: lg_phi_signed, lg_survival_signed, lg_ramp_moment, lg_step_moment.
template <class Real>
Real phi_signed(Real z, Real a, Real b) {
  return trap_moments(std::fabs(z), a, b).phi + std::max(-z, Real(0));
}
template <class Real>
Real survival_signed(Real z, Real a, Real b) {
  const Real s = trap_moments(std::fabs(z), a, b).surv;
  return z >= Real(0) ? s : Real(1) - s;
}
template <class Real>
Real ramp_moment(Real z, Real a, Real b) {
  const TrapMoments<Real> m = trap_moments(std::fabs(z), a, b);
  const Real psi = z >= Real(0) ? m.psi : (a * a + b * b) / Real(12) + z * z - m.psi;
  return psi + z * (m.phi + std::max(-z, Real(0)));
}
template <class Real>
Real step_moment(Real z, Real a, Real b) {
  const TrapMoments<Real> m = trap_moments(std::fabs(z), a, b);
  return m.phi + std::max(-z, Real(0)) + z * (z >= Real(0) ? m.surv : Real(1) - m.surv);
}
template <class Real>
Real regression(Real ma, Real mb, Real la, Real lb) {
  const Real v = la * la + lb * lb;
  return v > Real(0) ? (ma * la + mb * lb) / v : Real(0);
}

// Mixed derivatives of gamma and C along eu, ev (lg_angle_mixed).
template <class Real>
void angle_mixed(const V3<Real>& ld, const V3<Real>& w, Real r, Real sin_g, const V3<Real>& eu, const V3<Real>& ev, Real& guv,
                 Real& cuv) {
  const Real du = ld.dot(eu), dv = ld.dot(ev);
  const Real inv_r3 = Real(1) / (r * r * r);
  const Real fu = -eu.z / r + ld.z * du * inv_r3, fv = -ev.z / r + ld.z * dv * inv_r3;
  const Real fuv = (eu.z * dv + ev.z * du - Real(3) * ld.z * du * dv / (r * r)) * inv_r3;
  guv = -fuv / sin_g + fu * fv * w.z / (sin_g * sin_g * sin_g);
  const Real rho2 = ld.x * ld.x + ld.y * ld.y;
  const Real cru = ld.x * eu.y - ld.y * eu.x;
  cuv = (ev.x * eu.y - ev.y * eu.x) / rho2 - Real(2) * cru * (ld.x * ev.x + ld.y * ev.y) / (rho2 * rho2);
}

// Derivatives of gamma and C along e (lg_angle_derivatives).
template <class Real>
void angle_derivatives(const V3<Real>& ld, const V3<Real>& w, Real r, Real sin_g, const V3<Real>& e, Real& g1, Real& g2,
                       Real& c1, Real& c2) {
  const Real de = ld.dot(e);
  const Real inv_r3 = Real(1) / (r * r * r);
  const Real f1 = -e.z / r + ld.z * de * inv_r3;
  const Real f2 = (Real(2) * e.z * de + ld.z - Real(3) * ld.z * de * de / (r * r)) * inv_r3;
  g1 = (e.z - w.z * w.dot(e)) / (r * sin_g);
  g2 = -f2 / sin_g + f1 * f1 * w.z / (sin_g * sin_g * sin_g);
  const Real rho2 = ld.x * ld.x + ld.y * ld.y;
  const Real cr = ld.x * e.y - ld.y * e.x;
  c1 = cr / rho2;
  c2 = Real(-2) * cr * (ld.x * e.x + ld.y * e.y) / (rho2 * rho2);
}

// The far value of one cell (without the candela scale and the part's share) with its bounds
// (times the geometric factor): lg_far_table_illuminance.
template <class Real>
Real far_table_value(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& centre, CurvatureBound<Real>& bound) {
  const Real deg = Real(57.295779513082320876);
  const V3<Real> d = centre - l.position;
  const Real h = std::max(-d.dot(f.n), Real(0));
  const Real r2 = d.dot(d);
  const Real r = std::sqrt(r2);
  const Real mean = far_cell_mean_factor(d.dot(f.u), d.dot(f.v), r2, f.du, f.dv);
  const Real geometric = h / (r2 * r);
  const V3<Real> ld = l.local(d);
  Real c, g;
  l.angles(ld, c, g);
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
  if (g == Real(l.tables.lit_hi) && ig > 0 && tg <= Real(0)) {  // the end of the range: the last lit interval
    ig -= 1;
    tg = 1;
    wg = Real(l.g_axis[ig + 1]) - Real(l.g_axis[ig]);
  }
  const V3<Real> w = ld * (Real(1) / r);
  const V3<Real> eu{l.row0.dot(f.u), l.row1.dot(f.u), l.row2.dot(f.u)};
  const V3<Real> ev{l.row0.dot(f.v), l.row1.dot(f.v), l.row2.dot(f.v)};
  const Real wa[3] = {w.x, w.y, w.z}, eua[3] = {eu.x, eu.y, eu.z}, eva[3] = {ev.x, ev.y, ev.z};
  const Real qu = f.du / r, qv = f.dv / r;
  bound = curvature_bound<Real>(l.tables, wa, eua, eva, qu, qv, c, g, ic, tc, wc, ig, tg, wg);
  const Real gm = std::fabs(geometric * mean);
  bound.kink_u *= gm;
  bound.kink_v *= gm;
  bound.step_u *= gm;
  bound.step_v *= gm;
  const Real centre_i = l.intensity(c, g);
  const bool lit = !(g < Real(l.tables.lit_lo) || g > Real(l.tables.lit_hi));

  const float* t = l.tables.t;
  const Real sin_raw = std::sqrt(w.x * w.x + w.y * w.y);
  const Real sin_g = std::max(sin_raw, Real(1e-6));
  Real gu1, gu2, cu1, cu2, gv1, gv2, cv1, cv2, guv, cuv;
  angle_derivatives(ld, w, r, sin_g, eu, gu1, gu2, cu1, cu2);
  angle_derivatives(ld, w, r, sin_g, ev, gv1, gv2, cv1, cv2);
  angle_mixed(ld, w, r, sin_g, eu, ev, guv, cuv);
  const Real du = f.du, dv = f.dv;
  const Real Gu = gu1 * du * deg, Gv = gv1 * dv * deg, Cu = cu1 * du * deg, Cv = cv1 * dv * deg;
  const Real aGu = std::fabs(Gu), aGv = std::fabs(Gv), aCu = std::fabs(Cu), aCv = std::fabs(Cv);
  const Real span_g = aGu + aGv, span_c = aCu + aCv;
  const Real lo = g - Real(0.5) * span_g, hi = g + Real(0.5) * span_g;
  const Real eps_g = deg * ((std::fabs(gu2) * du * du + std::fabs(gv2) * dv * dv) / Real(12) + Real(0.25) * std::fabs(guv) * du * dv);
  const Real eps_c = deg * ((std::fabs(cu2) * du * du + std::fabs(cv2) * dv * dv) / Real(12) + Real(0.25) * std::fabs(cuv) * du * dv);
  const Real lit_lo = l.tables.lit_lo, lit_hi = l.tables.lit_hi;
  const Real node0 = g - tg * wg, node1 = node0 + wg, tie = Real(1e-4) * wg;
  const bool hi_at1 = l.tables.jump_hi > 0 && std::fabs(node1 - lit_hi) < tie, hi_at0 = l.tables.jump_hi > 0 && std::fabs(node0 - lit_hi) < tie;
  const bool lo_at0 = l.tables.jump_lo > 0 && std::fabs(node0 - lit_lo) < tie, lo_at1 = l.tables.jump_lo > 0 && std::fabs(node1 - lit_lo) < tie;
  const bool valid = sin_raw > Real(1e-6) && lo > Real(0) && hi < Real(180) && Real(0.5) * span_g + eps_g < t[LG_CURV_MIN_STEP] &&
                     (l.tables.n_c <= 2 || Real(0.5) * span_c + eps_c < t[LG_CURV_MIN_STEP + 1]) &&
                     (lit || (g > lit_hi && hi_at0) || (g < lit_lo && lo_at1));
  if (!lit && (hi < lit_lo || lo > lit_hi)) {
    bound.screen = 0;
    bound.modelled = true;
    return Real(0);
  }
  bound.modelled = valid;
  if (!valid) {
    bound.screen *= gm;
    return centre_i * geometric * mean;
  }
  const auto tex = [&](int dx, int dy) { return atlas_texel(*l.atlas, l.atlas_x + ic + dx, l.atlas_y + ig + dy); };
  const float *t00 = tex(0, 0), *t10 = tex(1, 0), *t01 = tex(0, 1), *t11 = tex(1, 1);
  const Real low = t00[0] + (Real(t10[0]) - t00[0]) * tc, high = t01[0] + (Real(t11[0]) - t01[0]) * tc;
  const Real slope_g = (high - low) / wg;
  const Real slope_c = ((Real(t10[0]) - t00[0]) * (Real(1) - tg) + (Real(t11[0]) - t01[0]) * tg) / wc;
  const Real twist = ((Real(t11[0]) - t01[0]) - (Real(t10[0]) - t00[0])) / (wc * wg);
  const Real kg0 = t00[1] + (Real(t10[1]) - t00[1]) * tc, kg1 = t01[1] + (Real(t11[1]) - t01[1]) * tc;
  const Real kc0 = t00[2] + (Real(t01[2]) - t00[2]) * tg, kc1 = t10[2] + (Real(t11[2]) - t10[2]) * tg;
  const Real z0 = tg * wg, z1 = (Real(1) - tg) * wg;
  const Real shift_g = deg * (du * du * gu2 + dv * dv * gv2) / Real(24);
  const Real shift_c = deg * (du * du * cu2 + dv * dv * cv2) / Real(24);
  const Real pg0 = phi_signed(z0 + shift_g, aGu, aGv), pg1 = phi_signed(z1 - shift_g, aGu, aGv);
  const Real pc0 = phi_signed(tc * wc + shift_c, aCu, aCv), pc1 = phi_signed((Real(1) - tc) * wc - shift_c, aCu, aCv);
  Real mean_i, step = 0, step_z = 0;
  const bool hi_step = lit ? hi_at1 : hi_at0;
  const bool planar = std::fabs((hi_step ? lit_hi : lit_lo) - Real(90)) < Real(1e-4);
  const Real az = std::fabs(eu.z) * du, bz = std::fabs(ev.z) * dv;
  const Real beyond_plane = hi_step ? survival_signed(-ld.z, az, bz) : survival_signed(ld.z, az, bz);
  Real part;
  if (lit) {
    mean_i = centre_i + slope_g * shift_g + slope_c * shift_c + twist * (Gu * Cu + Gv * Cv) / Real(12) + kg0 * pg0 + kg1 * pg1 +
             kc0 * pc0 + kc1 * pc1;
    if (hi_at1) step = high, step_z = z1 - shift_g;
    if (lo_at0) step = low, step_z = z0 + shift_g;
    part = planar ? beyond_plane : survival_signed(step_z, aGu, aGv);
    mean_i -= step * part;
  } else {
    step = hi_at0 ? low : high;
    step_z = hi_at0 ? z0 + shift_g : z1 - shift_g;
    part = planar ? Real(1) - beyond_plane : survival_signed(step_z, aGu, aGv);
    mean_i = step * part + (hi_at0 ? kg0 * pg0 : kg1 * pg1);
  }
  const Real mu = Real(-3) * d.dot(f.u) * du / r2, mv = Real(-3) * d.dot(f.v) * dv / r2;
  const Real k_g = regression(mu, mv, Gu, Gv), k_c = regression(mu, mv, Cu, Cv);
  Real cov = ((slope_g * Gu + slope_c * Cu) * mu + (slope_g * Gv + slope_c * Cv) * mv) / Real(12);
  const Real rg0 = ramp_moment(z0 + shift_g, aGu, aGv), rg1 = ramp_moment(z1 - shift_g, aGu, aGv);
  if (lit) {
    cov += k_g * (kg1 * rg1 - kg0 * rg0) +
           k_c * (kc1 * ramp_moment((Real(1) - tc) * wc - shift_c, aCu, aCv) - kc0 * ramp_moment(tc * wc + shift_c, aCu, aCv));
  } else {
    cov = hi_at0 ? -k_g * kg0 * rg0 : k_g * kg1 * rg1;
  }
  Real region;
  if (planar) {
    const Real k_p = regression(mu, mv, Real(eu.z) * du, Real(ev.z) * dv);
    const Real beyond = hi_step ? k_p * step_moment(-ld.z, az, bz) : -k_p * step_moment(ld.z, az, bz);
    region = lit ? beyond : -beyond;
  } else {
    const Real side = lit ? (hi_at1 ? Real(1) : Real(-1)) : (hi_at0 ? Real(-1) : Real(1));
    region = side * k_g * step_moment(step_z, aGu, aGv);
  }
  cov += (lit ? -step : step) * region;
  const Real q = qu + qv;
  const Real half_g = Real(0.5) * span_g + eps_g + std::fabs(shift_g), half_c = Real(0.5) * span_c + eps_c + std::fabs(shift_c);
  const Real kinks_g = (z0 < half_g ? std::fabs(kg0) : Real(0)) + (z1 < half_g ? std::fabs(kg1) : Real(0));
  const Real kinks_c = (tc * wc < half_c ? std::fabs(kc0) : Real(0)) + ((Real(1) - tc) * wc < half_c ? std::fabs(kc1) : Real(0));
  const Real hi_g = std::max(aGu, aGv);
  const Real step_left = !planar && std::fabs(step_z) < half_g ? std::fabs(step) * (hi_g > Real(0) ? std::min(eps_g / hi_g, Real(1)) : Real(1)) : Real(0);
  const Real curv_g = deg * (std::fabs(gu2) * du * du + std::fabs(gv2) * dv * dv + std::fabs(guv) * du * dv);
  const Real curv_c = deg * (std::fabs(cu2) * du * du + std::fabs(cv2) * dv * dv + std::fabs(cuv) * du * dv);
  const Real left = Real(0.02) * (kinks_g * curv_g + kinks_c * curv_c) + step_left +
                    Real(0.25) * q *
                        (std::fabs(kg0) * pg0 + std::fabs(kg1) * pg1 + std::fabs(kc0) * pc0 + std::fabs(kc1) * pc1 +
                         std::fabs(step) * part) +
                    q * q * (std::fabs(slope_g) * eps_g + std::fabs(slope_c) * eps_c);
  bound.screen = gm * left;
  return geometric * (mean * mean_i + cov);
}

// The part's share over a cell: lg_cell_share.
template <class Real>
Real cell_share(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& centre) {
  if (l.share_kind == LG_SHARE_ALL) return Real(1);
  const Real k = l.share(l.local(centre - l.position));
  const Real ahead = l.facing.dot(centre - l.position);
  const Real a = std::fabs(l.facing.dot(f.u)) * f.du, b = std::fabs(l.facing.dot(f.v)) * f.dv;
  const Real reach = Real(0.5) * (a + b);
  if (!(std::fabs(ahead) < reach)) return k;
  const Real s1 = l.share(l.local(centre + l.facing * (reach - ahead) - l.position)) / reach;
  return s1 * phi_signed(-ahead, a, b);
}

// far_table_value times the part's share over the cell: lg_far_illuminance.
template <class Real>
Real far_value(const LumView<Real>& l, const FaceView<Real>& f, const V3<Real>& centre, CurvatureBound<Real>& bound) {
  const Real k = cell_share(l, f, centre);
  if (k <= Real(0)) {
    bound = CurvatureBound<Real>{};
    bound.modelled = true;
    return Real(0);
  }
  const Real value = far_table_value(l, f, centre, bound);
  bound.screen *= k;
  bound.kink_u *= k;
  bound.kink_v *= k;
  bound.step_u *= k;
  bound.step_v *= k;
  return k * value;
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
    int level, budget;
    Real value, allow;
    CurvatureBound<Real> b;
    Real area() const { return w * h; }
  };
  const auto evaluate = [&](Real x, Real y, Real w, Real h, int level, int budget) {
    Part p{x, y, w, h, level, budget, Real(0), Real(0), {}};
    FaceView<Real> part = f;
    part.du = w;
    part.dv = h;
    const V3<Real> centre = corner + f.u * (x + Real(0.5) * w) + f.v * (y + Real(0.5) * h);
    p.value = far_value(l, part, centre, p.b);
    return p;
  };
  // lg_part_nearness: 0 far, 1 near (to be halved), 2 very near (the near rule); r2 its distance.
  const auto nearness = [&](const Part& p, Real& r2) {
    const V3<Real> d = corner + f.u * (p.x + Real(0.5) * p.w) + f.v * (p.y + Real(0.5) * p.h) - l.position;
    r2 = d.dot(d);
    const Real s = std::max(p.w, p.h);
    return is_near_field(s, Real(16) * r2) ? 2 : is_near_field(s, r2) ? 1 : 0;
  };
  // lg_part_children: empty when the part may not be halved.
  const auto children = [&](const Part& p, bool near) {
    std::vector<Part> out;
    const Real along_u = p.b.kink_u + p.b.step_u, along_v = p.b.kink_v + p.b.step_v;
    const int cut_u = near || along_u >= Real(0.3) * along_v ? 2 : 1;
    const int cut_v = near || along_v >= Real(0.3) * along_u ? 2 : 1;
    const int m = cut_u * cut_v, parts = p.budget - 1;
    if (p.level >= LG_REFINE_DEPTH || parts < m) return out;
    const Real w = p.w / Real(cut_u), h = p.h / Real(cut_v);
    for (int j = 0; j < cut_v; ++j)
      for (int i = 0; i < cut_u; ++i) out.push_back(evaluate(p.x + Real(i) * w, p.y + Real(j) * h, w, h, p.level + 1, parts / m));
    return out;
  };
  const auto near_rule = [&](const Part& p, Real r2, Real part_tol) {
    const int n_geo = near_subcell_count(std::max(p.w, p.h), r2);
    const int n_u = std::max(refine_count(p.b.kink_u, p.b.step_u, part_tol), n_geo);
    const int n_v = std::max(refine_count(p.b.kink_v, p.b.step_v, part_tol), n_geo);
    FaceView<Real> part = f;
    part.du = p.w;
    part.dv = p.h;
    return subcell_value(l, part, corner + f.u * p.x + f.v * p.y, n_u, n_v) * p.area();
  };
  // lg_adaptive_part: depth first, each part within its allowance.
  std::vector<Part> stack{evaluate(Real(0), Real(0), f.du, f.dv, 0, LG_REFINE_BUDGET)};
  stack.back().allow = Real(LG_REFINE_SPEND) * tol * (f.du * f.dv);
  Real sum = 0;
  while (!stack.empty()) {
    const Part p = stack.back();
    stack.pop_back();
    Real r2;
    const int at = nearness(p, r2);
    if (at == 0 && !(p.b.screen * p.area() > p.allow)) {
      sum += p.value * p.area();
      continue;
    }
    std::vector<Part> child = at == 2 ? std::vector<Part>{} : children(p, at == 1);
    if (child.empty()) {
      sum += at > 0 ? near_rule(p, r2, Real(0.5) * p.allow / p.area()) : p.value * p.area();
      continue;
    }
    std::vector<bool> open(child.size(), true);
    Real left = p.allow;
    auto open_count = static_cast<int>(child.size());
    for (int round = 0; round < 2 && open_count > 0; ++round) {
      const Real share = left / Real(open_count);
      for (std::size_t k = 0; k < child.size(); ++k) {
        Real r2c;
        if (!open[k] || nearness(child[k], r2c) > 0) continue;
        const Real cost = child[k].b.screen * child[k].area();
        if (cost <= share) {
          sum += child[k].value * child[k].area();
          left -= cost;
          open[k] = false;
          --open_count;
        }
      }
    }
    const Real share = open_count > 0 ? left / Real(open_count) : Real(0);
    for (std::size_t k = 0; k < child.size(); ++k) {
      if (!open[k]) continue;
      child[k].allow = share;
      stack.push_back(child[k]);
    }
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
    const Real reach = Real(0.5) * (f.du + f.dv);
    for (int iv = 0; iv < f.nv; ++iv) {
      for (int iu = 0; iu < f.nu; ++iu) {
        const V3<Real> centre = f.origin + f.u * ((Real(iu) + Real(0.5)) * f.du) + f.v * ((Real(iv) + Real(0.5)) * f.dv);
        Real e = 0, err = 0;
        for (const auto& l : lums) {
          if (!l.used_at(centre, reach)) continue;
          CurvatureBound<Real> b;
          const Real value = far_value(l, f, centre, b);
          const V3<Real> d = centre - l.position;
          if (is_near_field(s, d.dot(d), l.near_ratio())) {
            err = std::numeric_limits<Real>::infinity();
          } else {
            e += l.scale * value;
            err += b.modelled ? l.scale * b.screen : std::numeric_limits<Real>::infinity();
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
    const Real reach = Real(0.5) * (f.du + f.dv);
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
          if (!lums[k].used_at(centre, reach)) continue;
          far[k] = far_value(lums[k], f, centre, bounds[k]);
          root_sum += std::sqrt(lums[k].scale * bounds[k].screen);
        }
        Real e = 0;
        for (std::size_t k = 0; k < lums.size(); ++k) {
          const auto& l = lums[k];
          if (!l.used_at(centre, reach)) continue;
          CurvatureBound<Real> b = bounds[k];
          const Real share = root_sum > Real(0) ? tol * std::sqrt(l.scale * b.screen) / root_sum : Real(0);
          const V3<Real> d = centre - l.position;
          const bool refine = is_near_field(s, d.dot(d), l.near_ratio()) || l.scale * b.screen > share;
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
  view.atlas = &atlas;
  view.atlas_x = L.atlas_x;
  view.atlas_y = L.atlas_y;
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
    view.centre = {l.to_local0.s[3], l.to_local1.s[3], l.to_local2.s[3]};
    view.half_extent = v3f(l.extent);
    view.facing = v3f(l.facing);
    view.e_lo = l.extent.s[3];
    view.e_hi = l.facing.s[3];
    view.share_kind = l.share;
    for (int k = 0; k < 4; ++k) view.sides[k] = l.sides.s[k];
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
