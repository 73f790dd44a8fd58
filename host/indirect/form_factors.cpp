#include "host/indirect/form_factors.hpp"

#include "host/scene/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace luxgrid::detail {
namespace {

constexpr double k_pi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Derivation (contour-integral form, Sparrow 1963). For two planar areas,
//
//   A_1 F_12 = 1/(2 pi) * loop_1 loop_2 ln(r) dr_1 . dr_2 ,
//
// each contour oriented by the right-hand rule about its surface normal. For axis-aligned
// rectangles only pairs of parallel edges contribute (dr_1 . dr_2 = 0 otherwise). For two
// parallel edges along one axis, at perpendicular distance d of their lines, and with
// w = s_1 - s_2 the difference of the running coordinates along the axis,
//
//   integral integral ln(sqrt(w^2 + d^2)) ds_1 ds_2
//
// has the primitive (in the sense d^2 Q / ds_1 ds_2 = -(1/2) ln(w^2 + d^2))
//
//   Q(w; d) = (w^2 - d^2)/4 * ln(w^2 + d^2) + w d atan(w/d) - 3 w^2 / 4 ,
//
// so the double integral over [s_1a, s_1b] x [s_2a, s_2b] is the alternating sum of Q over the
// four endpoint differences. Summing over edge pairs gives the classical 4-fold sums over
// corner differences; the -3w^2/4 terms cancel in them (they do not depend on the other two
// indices) and are dropped. The overall sign is fixed so that the factor is positive for the
// facing configurations (checked against quadrature in the tests).
//
// Limits: Q is continuous with Q(0; 0) = 0 (w^2 ln w^2 -> 0), and w d atan(w/d) -> 0 as
// d -> 0, so shared edges (d = 0) and abutting extents (w = 0) need no special formula, only
// care not to evaluate 0 * ln(0) or atan(w/0).
// ---------------------------------------------------------------------------------------------

// x ln(y) with the limit 0 when x == 0 (y may then be 0 as well).
double x_log_y(double x, double y) { return x == 0.0 ? 0.0 : x * std::log(y); }

// a * atan(b / a) with the limit 0 as a -> 0+ (a >= 0).
double a_atan_b_over_a(double a, double b) { return a == 0.0 ? 0.0 : a * std::atan(b / a); }

// Parallel rectangles, separation c > 0: the classical primitive
//   G(u, v) = u sqrt(v^2+c^2) atan(u/sqrt(v^2+c^2)) + v sqrt(u^2+c^2) atan(v/sqrt(u^2+c^2))
//             - c^2/2 ln(u^2 + v^2 + c^2),
// u = x - xi, v = y - eta. (It is Q(u; sqrt(v^2+c^2)) + Q(v; sqrt(u^2+c^2)) less the
// cancelling polynomial terms.)
double parallel_primitive(double u, double v, double c2) {
  const double su = std::sqrt(u * u + c2);
  const double sv = std::sqrt(v * v + c2);
  return u * a_atan_b_over_a(sv, u) + v * a_atan_b_over_a(su, v) - 0.5 * c2 * std::log(u * u + v * v + c2);
}

// Perpendicular rectangles with common direction x: the primitive
//   G(w, d) = (w^2 - d^2)/4 ln(w^2 + d^2) + w d atan(w/d),   d = sqrt(y^2 + z^2),
// w = x - xi.
double perpendicular_primitive(double w, double y, double z) {
  const double d2 = y * y + z * z;
  const double r2 = w * w + d2;
  return 0.25 * x_log_y(w * w - d2, r2) + w * a_atan_b_over_a(std::sqrt(d2), w);
}

// Both closed forms are a sum over the 16 corner combinations (i, j, k, l) of two rectangles
// with alternating sign (-1)^(i+j+k+l) of a primitive function of the corner coordinates.
template <class Primitive>
double alternating_corner_sum(const double (&a)[2], const double (&b)[2], const double (&c)[2], const double (&d)[2],
                              Primitive primitive) {
  double sum = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) {
          const double sign = ((i + j + k + l) % 2 == 0) ? 1.0 : -1.0;
          sum += sign * primitive(a[i], b[j], c[k], d[l]);
        }
  return sum;
}

}  // namespace

double parallel_rectangles_ff(Interval x1, Interval y1, Interval x2, Interval y2, double separation) {
  const double a1 = x1.length() * y1.length();
  const double c = std::fabs(separation);
  if (!(a1 > 0.0) || !(x2.length() > 0.0) || !(y2.length() > 0.0) || c == 0.0) return 0.0;
  const double c2 = c * c;
  const double xs[2] = {x1.lo, x1.hi};
  const double ys[2] = {y1.lo, y1.hi};
  const double xis[2] = {x2.lo, x2.hi};
  const double etas[2] = {y2.lo, y2.hi};
  const double sum = alternating_corner_sum(
      xs, ys, xis, etas, [c2](double x, double y, double xi, double eta) { return parallel_primitive(x - xi, y - eta, c2); });
  return sum / (2.0 * k_pi * a1);
}

double perpendicular_rectangles_ff(Interval x1, Interval y1, Interval x2, Interval z2) {
  if (y1.lo < 0.0 || z2.lo < 0.0)
    throw std::invalid_argument("perpendicular_rectangles_ff: the rectangles must lie on one side of each other's plane");
  const double a1 = x1.length() * y1.length();
  if (!(a1 > 0.0) || !(x2.length() > 0.0) || !(z2.length() > 0.0)) return 0.0;
  const double xs[2] = {x1.lo, x1.hi};
  const double ys[2] = {y1.lo, y1.hi};
  const double xis[2] = {x2.lo, x2.hi};
  const double zs[2] = {z2.lo, z2.hi};
  const double sum = alternating_corner_sum(
      xs, ys, xis, zs, [](double x, double y, double xi, double z) { return perpendicular_primitive(x - xi, y, z); });
  return sum / (2.0 * k_pi * a1);
}

double point_to_rectangle_ff(const Vec3& point, const Vec3& normal, const AxisRect& rect) {
  const double nlen = norm(normal);
  if (!(nlen > 0.0) || !std::isfinite(nlen))
    throw std::invalid_argument("point_to_rectangle_ff: the normal must be a non-zero finite vector");
  if (rect.axis < 0 || rect.axis > 2) throw std::invalid_argument("point_to_rectangle_ff: axis must be 0, 1 or 2");
  if (!(rect.u.length() > 0.0) || !(rect.v.length() > 0.0)) return 0.0;
  const Vec3 n = {normal[0] / nlen, normal[1] / nlen, normal[2] / nlen};

  // Corners relative to the point, in order around the rectangle.
  const int a = rect.axis;
  const int iu = (a + 1) % 3;
  const int iv = (a + 2) % 3;
  auto corner = [&](double u, double v) {
    Vec3 c{};
    c[a] = rect.coord;
    c[iu] = u;
    c[iv] = v;
    return sub(c, point);
  };
  std::vector<Vec3> poly = {corner(rect.u.lo, rect.v.lo), corner(rect.u.hi, rect.v.lo),
                            corner(rect.u.hi, rect.v.hi), corner(rect.u.lo, rect.v.hi)};

  // Clip to the front half-space n . r >= 0 (Sutherland-Hodgman against one plane).
  std::vector<Vec3> clipped;
  clipped.reserve(8);
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec3& p = poly[k];
    const Vec3& q = poly[(k + 1) % poly.size()];
    const double dp = dot(n, p);
    const double dq = dot(n, q);
    if (dp >= 0.0) clipped.push_back(p);
    if ((dp > 0.0 && dq < 0.0) || (dp < 0.0 && dq > 0.0)) {
      const double t = dp / (dp - dq);
      clipped.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])});
    }
  }
  if (clipped.size() < 3) return 0.0;

  // Lambert's formula: F = 1/(2 pi) * sum_k gamma_k n . (r_k x r_k+1) / |r_k x r_k+1|, with
  // gamma_k the angle between r_k and r_k+1. Edges through the point (zero-length r_k or
  // collinear r_k, r_k+1) contribute nothing.
  double sum = 0.0;
  for (std::size_t k = 0; k < clipped.size(); ++k) {
    const Vec3& p = clipped[k];
    const Vec3& q = clipped[(k + 1) % clipped.size()];
    const Vec3 c = cross(p, q);
    const double cl = norm(c);
    if (!(cl > 0.0)) continue;
    const double gamma = std::atan2(cl, dot(p, q));
    sum += gamma * dot(n, c) / cl;
  }
  return std::fabs(sum) / (2.0 * k_pi);
}

}  // namespace luxgrid::detail

namespace luxgrid::detail {

double point_to_rectangle_cylinder(const Vec3& point, const AxisRect& rect) {
  const int a = rect.axis, iu = (a + 1) % 3, iv = (a + 2) % 3;
  const double h = rect.coord - point[static_cast<std::size_t>(a)];
  const double su = rect.u.length(), sv = rect.v.length();
  if (std::fabs(h) < 1e-9 || !(su > 0.0) || !(sv > 0.0)) return 0.0;
  // Distance from the point to the rectangle's centre sets the rule's resolution.
  const double cu = 0.5 * (rect.u.lo + rect.u.hi) - point[static_cast<std::size_t>(iu)];
  const double cv = 0.5 * (rect.v.lo + rect.v.hi) - point[static_cast<std::size_t>(iv)];
  const double dist = std::sqrt(h * h + cu * cu + cv * cv);
  const int m = std::clamp(static_cast<int>(std::ceil(8.0 * std::max(su, sv) / dist)), 2, 16);
  double sum = 0.0;
  for (int s = 0; s < m; ++s)
    for (int t = 0; t < m; ++t) {
      Vec3 x{};
      x[static_cast<std::size_t>(a)] = h;
      x[static_cast<std::size_t>(iu)] = rect.u.lo + (s + 0.5) * su / m - point[static_cast<std::size_t>(iu)];
      x[static_cast<std::size_t>(iv)] = rect.v.lo + (t + 0.5) * sv / m - point[static_cast<std::size_t>(iv)];
      const double r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      const double r = std::sqrt(r2);
      const double cos_r = std::fabs(h) / r;
      const double sin_theta = std::sqrt(std::max(0.0, 1.0 - x[2] * x[2] / r2));
      sum += sin_theta * cos_r / r2;
    }
  return sum * su * sv / (m * m) / (k_pi * k_pi);
}

}  // namespace luxgrid::detail
