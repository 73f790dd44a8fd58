#include "host/direct/direct_reference.hpp"

#include <algorithm>
#include <cmath>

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

// Mean illuminance over one cell by the far/near rule (host/direct/cell_mean_rule.hpp), for any Real and any intensity lookup `intensity(point)` (direction from the
// luminaire at `lp`).
template <class Real, class Intensity>
Real cell_illuminance(const V3<Real>& lp, const V3<Real>& corner, const V3<Real>& u, const V3<Real>& v,
                      const V3<Real>& n, Real du, Real dv, const Intensity& intensity) {
  const Real h = (lp - corner).dot(n);
  if (h <= Real(0)) return Real(0);
  const V3<Real> centre = corner + u * (Real(0.5) * du) + v * (Real(0.5) * dv);
  const V3<Real> d = centre - lp;
  const Real r2 = d.dot(d);
  const Real s = std::max(du, dv);
  if (!is_near_field(s, r2)) {
    const Real r = std::sqrt(r2);
    const Real mean = far_cell_mean_factor(d.dot(u), d.dot(v), r2, du, dv);
    return intensity(centre) * h / (r2 * r) * mean;
  }
  const int n_sub = near_subcell_count(s, r2);
  const V3<Real> foot = lp - n * h;
  const Real a = (foot - corner).dot(u), b = (foot - corner).dot(v);
  const Real sx = du / Real(n_sub), sy = dv / Real(n_sub);
  Real sum = 0;
  for (int j = 0; j < n_sub; ++j) {
    const Real y0 = Real(j) * sy - b;
    for (int i = 0; i < n_sub; ++i) {
      const Real x0 = Real(i) * sx - a;
      const Real omega = rectangle_solid_angle(x0, x0 + sx, y0, y0 + sy, h);
      const V3<Real> p = foot + u * (x0 + Real(0.5) * sx) + v * (y0 + Real(0.5) * sy);
      sum += intensity(p) * omega;
    }
  }
  return sum / (du * dv);
}

V3<double> v3(const Vec3& a) { return {a[0], a[1], a[2]}; }
V3<float> v3f(const lg_float4& a) { return {a.s[0], a.s[1], a.s[2]}; }

double reference_intensity(const ReferenceLuminaire& l, const Mat3& r, const V3<double>& p) {
  const V3<double> d = p - v3(l.position);
  const auto angles = photometric_angles_deg(to_local(r, {d.x, d.y, d.z}));
  return l.candela_scale * l.photometry->intensity_cd(angles[0], angles[1]);
}

}  // namespace

std::vector<double> reference_direct_lux(const std::array<FaceGrid, k_face_count>& grids,
                                         const std::vector<ReferenceLuminaire>& luminaires) {
  std::vector<Mat3> frames;
  for (const auto& l : luminaires) frames.push_back(rotation_matrix(l.rotation_deg));
  std::vector<double> out;
  for (const FaceGrid& g : grids) {
    const V3<double> u = v3(g.u_axis), v = v3(g.v_axis), n = v3(g.normal), o = v3(g.origin);
    for (int iv = 0; iv < g.nv; ++iv) {
      for (int iu = 0; iu < g.nu; ++iu) {
        const V3<double> corner = o + u * (iu * g.du) + v * (iv * g.dv);
        double e = 0;
        for (std::size_t k = 0; k < luminaires.size(); ++k) {
          const auto& l = luminaires[k];
          const Mat3& r = frames[k];
          e += cell_illuminance<double>(v3(l.position), corner, u, v, n, g.du, g.dv,
                                        [&](const V3<double>& p) { return reference_intensity(l, r, p); });
        }
        out.push_back(e);
      }
    }
  }
  return out;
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
  std::vector<float> out;
  for (const lg_face& f : faces) {
    const V3<float> u = v3f(f.u_axis), v = v3f(f.v_axis), n = v3f(f.normal), o = v3f(f.origin);
    for (int iv = 0; iv < f.nv; ++iv) {
      for (int iu = 0; iu < f.nu; ++iu) {
        const V3<float> corner = o + u * (static_cast<float>(iu) * f.du) + v * (static_cast<float>(iv) * f.dv);
        float e = 0;
        for (const lg_luminaire& l : luminaires) {
          const V3<float> lp = v3f(l.position);
          const V3<float> r0 = v3f(l.to_local0), r1 = v3f(l.to_local1), r2 = v3f(l.to_local2);
          auto intensity = [&](const V3<float>& p) {
            const V3<float> d = p - lp;
            const float x = r0.dot(d), y = r1.dot(d), z = r2.dot(d);
            const float rad = 57.295779513082320876f;
            const float gamma = std::atan2(std::sqrt(x * x + y * y), -z) * rad;
            float c = std::atan2(y, x) * rad;
            if (c < 0.0f) c += 360.0f;
            return atlas_intensity(atlas, l.lid, c, gamma);
          };
          e += l.position.s[3] * cell_illuminance<float>(lp, corner, u, v, n, f.du, f.dv, intensity);
        }
        out.push_back(e);
      }
    }
  }
  return out;
}

}  // namespace luxgrid::detail
