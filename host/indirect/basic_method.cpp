#include "host/indirect/basic_method.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <luxgrid/error.hpp>

#include "host/indirect/form_factors.hpp"

namespace luxgrid::detail {
namespace {

// ---------------------------------------------------------------------------------------------
// Exchange coefficients A_i F_ij in a box [0,L] x [0,W] x [.., ..] whose surfaces are the two
// horizontal planes (L x W) and wall *bands* (the four wall strips between two heights). Each
// function computes the value from surface i's side, as a sum over the rectangles of i and j.
// ---------------------------------------------------------------------------------------------

// Horizontal plane to the parallel opposed plane at distance `sep`.
double plane_to_plane(double L, double W, double sep) {
  return L * W * parallel_rectangles_ff({0.0, L}, {0.0, W}, {0.0, L}, {0.0, W}, sep);
}

// Horizontal plane to a wall band whose distances from that plane span `d`.
// The planes meet each wall along the wall's edge line: walls x = 0 and x = L share the
// direction y (extent W) and the plane extends L away from them; walls y = 0 and y = W share x.
double plane_to_band(double L, double W, Interval d) {
  const double to_x_wall = perpendicular_rectangles_ff({0.0, W}, {0.0, L}, {0.0, W}, d);
  const double to_y_wall = perpendicular_rectangles_ff({0.0, L}, {0.0, W}, {0.0, L}, d);
  return L * W * 2.0 * (to_x_wall + to_y_wall);
}

// Wall band (distances `d` from the plane) to a horizontal plane.
double band_to_plane(double L, double W, Interval d) {
  const double h = d.length();
  const double from_x_wall = W * h * perpendicular_rectangles_ff({0.0, W}, d, {0.0, W}, {0.0, L});
  const double from_y_wall = L * h * perpendicular_rectangles_ff({0.0, L}, d, {0.0, L}, {0.0, W});
  return 2.0 * (from_x_wall + from_y_wall);
}

// Wall band at heights `a` to wall band at heights `b` (a == b allowed: the band's
// self-exchange). Sum over the ordered pairs (p in a, q in b) of distinct walls:
//  - opposite walls are parallel: x = 0 <-> x = L at distance L (W wide), y = 0 <-> y = W at
//    distance W (L wide), each pair twice (p -> q and q -> p, equal by symmetry);
//  - adjacent walls are perpendicular with the common direction z, meeting at a vertical
//    corner line: from an x-wall (extending W from the corner) to a y-wall (extending L), 4
//    ordered pairs; from a y-wall to an x-wall, 4 more.
//  - a wall and itself are coplanar: 0.
double band_to_band(double L, double W, Interval a, Interval b) {
  const double h = a.length();
  const double opposite_x = W * h * parallel_rectangles_ff({0.0, W}, a, {0.0, W}, b, L);
  const double opposite_y = L * h * parallel_rectangles_ff({0.0, L}, a, {0.0, L}, b, W);
  const double x_to_y = W * h * perpendicular_rectangles_ff(a, {0.0, W}, b, {0.0, L});
  const double y_to_x = L * h * perpendicular_rectangles_ff(a, {0.0, L}, b, {0.0, W});
  return 2.0 * opposite_x + 2.0 * opposite_y + 4.0 * x_to_y + 4.0 * y_to_x;
}

bool finite_all(std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void check_reflectance(const char* what, double rho) {
  if (!std::isfinite(rho) || rho < 0.0 || rho >= 1.0)
    throw InputError(std::string("reflectance of the ") + what + " is " + fmt(rho) + ", outside [0, 1)");
}

std::string reflectance_list(const std::array<double, 4>& r) {
  std::string s;
  for (std::size_t i = 0; i < 4; ++i) {
    if (i) s += ", ";
    s += std::string(surface_name(static_cast<Surface>(i))) + " " + fmt(r[i]);
  }
  return s;
}

}  // namespace

BasicMethodSystem basic_method_system(const RoomGeometry& room) {
  const double L = room.length, W = room.width, H = room.height;
  const double hw = room.workplane_height, hl = room.luminaire_plane_height;
  if (!finite_all({L, W, H, hw, hl}) || !(L > 0.0) || !(W > 0.0) || !(H > 0.0))
    throw InputError("room geometry: length, width and height must be finite and > 0 (got " + fmt(L) + " x " +
                     fmt(W) + " x " + fmt(H) + ")");
  if (!(hw >= 0.0 && hw < hl && hl <= H))
    throw InputError("room geometry: need 0 <= workplane_height < luminaire_plane_height <= height (got " + fmt(hw) +
                     ", " + fmt(hl) + ", " + fmt(H) + ")");

  constexpr int C = static_cast<int>(Surface::ceiling);
  constexpr int Fz = static_cast<int>(Surface::frieze);
  constexpr int Wl = static_cast<int>(Surface::walls);
  constexpr int P = static_cast<int>(Surface::workplane);

  BasicMethodSystem s;
  const double perimeter = 2.0 * (L + W);
  s.area_m2[C] = L * W;
  s.area_m2[Fz] = perimeter * (H - hl);
  s.area_m2[Wl] = perimeter * (hl - hw);
  s.area_m2[P] = L * W;

  // Band extents: as distances from the ceiling, from the working plane, and as heights z.
  const Interval frieze_from_ceiling{0.0, H - hl}, walls_from_ceiling{H - hl, H - hw};
  const Interval walls_from_wp{0.0, hl - hw}, frieze_from_wp{hl - hw, H - hw};
  const Interval frieze_z{hl, H}, walls_z{hw, hl};

  auto& g = s.exchange;
  g[C][P] = plane_to_plane(L, W, H - hw);
  g[P][C] = plane_to_plane(L, W, H - hw);
  g[C][Fz] = plane_to_band(L, W, frieze_from_ceiling);
  g[C][Wl] = plane_to_band(L, W, walls_from_ceiling);
  g[P][Wl] = plane_to_band(L, W, walls_from_wp);
  g[P][Fz] = plane_to_band(L, W, frieze_from_wp);
  g[Fz][C] = band_to_plane(L, W, frieze_from_ceiling);
  g[Wl][C] = band_to_plane(L, W, walls_from_ceiling);
  g[Wl][P] = band_to_plane(L, W, walls_from_wp);
  g[Fz][P] = band_to_plane(L, W, frieze_from_wp);
  g[Fz][Fz] = band_to_band(L, W, frieze_z, frieze_z);
  g[Fz][Wl] = band_to_band(L, W, frieze_z, walls_z);
  g[Wl][Fz] = band_to_band(L, W, walls_z, frieze_z);
  g[Wl][Wl] = band_to_band(L, W, walls_z, walls_z);
  // g[C][C] = g[P][P] = 0: planes do not see themselves.

  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      if (s.area_m2[i] == 0.0 || s.area_m2[j] == 0.0) g[i][j] = 0.0;  // zero-area surface drops out
      s.form_factor[i][j] = s.area_m2[i] > 0.0 ? g[i][j] / s.area_m2[i] : 0.0;
    }
  return s;
}

// ---------------------------------------------------------------------------------------------
// The solve. Paper eqs. 5-6, with our indices:
//
//   Phi_j = F_j + IF_j,   IF_j = sum_i g_ij R_i Phi_i / A_i                      (5), (6)
//
// Surface i reflects R_i Phi_i diffusely; the fraction f_ij of it reaches j, and
// g_ij / A_i = f_ij. So IF_j = sum_i f_ij R_i Phi_i: the element of the matrix (gRA^-1) in
// row j, column i is f_ij R_i = g_ij R_i / A_i (the paper's "g" in eq. 7 is therefore the
// transpose of our g as a matrix, g^T_ji = g_ij; since g is symmetric by reciprocity,
// g_ij = A_i f_ij = A_j f_ji = g_ji, the two readings agree, but we build the matrix from
// f_ij R_i, which is the physically right one even if reciprocity holds only to rounding).
//
//   M Phi = F,   M_ji = delta_ji - f_ij R_i                                       (8)
//   Phi = M^-1 F,   IF_j = Phi_j - F_j,   IE_j = IF_j / A_j                       (9)-(11)
//
// Only surfaces of non-zero area take part. Since sum_j f_ij = 1 and R_i < 1, the columns of
// M are strictly diagonally dominant (1 - f_ii R_i > sum_{j != i} f_ij R_i), so M is
// non-singular for every admissible reflectance set, and ||M^-1||_1 <= 1 / (1 - max R).
// The condition check catches reflectances so close to 1 that the answer is meaningless.
// ---------------------------------------------------------------------------------------------
BasicMethodSolution solve_basic_method(const BasicMethodSystem& system, const std::array<double, 4>& reflectance,
                                       const std::array<double, 4>& direct_flux_lm) {
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string name(surface_name(static_cast<Surface>(i)));
    check_reflectance(name.c_str(), reflectance[i]);
    const double F = direct_flux_lm[i];
    if (!std::isfinite(F) || F < 0.0)
      throw std::invalid_argument("solve_basic_method: direct flux of the " + name + " is " + fmt(F) +
                                  " (must be finite and >= 0)");
    if (!(system.area_m2[i] > 0.0) && F != 0.0)
      throw std::invalid_argument("solve_basic_method: the " + name + " has zero area but direct flux " + fmt(F));
  }

  // Active (non-zero area) surfaces.
  int idx[4];
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (system.area_m2[i] > 0.0) idx[n++] = i;

  double M[4][4] = {};
  for (int r = 0; r < n; ++r)      // r <-> receiving surface j
    for (int c = 0; c < n; ++c) {  // c <-> reflecting surface i
      const int j = idx[r], i = idx[c];
      M[r][c] = (r == c ? 1.0 : 0.0) - system.form_factor[i][j] * reflectance[i];
    }

  double norm_m = 0.0;  // 1-norm: the largest column sum of |M|
  for (int c = 0; c < n; ++c) {
    double col = 0.0;
    for (int r = 0; r < n; ++r) col += std::fabs(M[r][c]);
    norm_m = std::max(norm_m, col);
  }

  // LU with partial pivoting, in place.
  double LU[4][4];
  int perm[4];
  for (int r = 0; r < n; ++r) {
    perm[r] = r;
    for (int c = 0; c < n; ++c) LU[r][c] = M[r][c];
  }
  bool singular = false;
  for (int k = 0; k < n && !singular; ++k) {
    int p = k;
    for (int r = k + 1; r < n; ++r)
      if (std::fabs(LU[r][k]) > std::fabs(LU[p][k])) p = r;
    if (!(std::fabs(LU[p][k]) > 0.0) || !std::isfinite(LU[p][k])) {
      singular = true;
      break;
    }
    if (p != k) {
      for (int c = 0; c < n; ++c) std::swap(LU[k][c], LU[p][c]);
      std::swap(perm[k], perm[p]);
    }
    for (int r = k + 1; r < n; ++r) {
      const double m = LU[r][k] / LU[k][k];
      LU[r][k] = m;
      for (int c = k + 1; c < n; ++c) LU[r][c] -= m * LU[k][c];
    }
  }
  auto lu_solve = [&](const double* b, double* x) {
    double y[4];
    for (int r = 0; r < n; ++r) {
      double s = b[perm[r]];
      for (int c = 0; c < r; ++c) s -= LU[r][c] * y[c];
      y[r] = s;
    }
    for (int r = n - 1; r >= 0; --r) {
      double s = y[r];
      for (int c = r + 1; c < n; ++c) s -= LU[r][c] * x[c];
      x[r] = s / LU[r][r];
    }
  };

  double cond = std::numeric_limits<double>::infinity();
  if (!singular) {
    double norm_inv = 0.0;  // 1-norm of M^-1, column by column
    for (int c = 0; c < n; ++c) {
      double e[4] = {}, col[4] = {};
      e[c] = 1.0;
      lu_solve(e, col);
      double sum = 0.0;
      for (int r = 0; r < n; ++r) sum += std::fabs(col[r]);
      norm_inv = std::max(norm_inv, sum);
    }
    cond = norm_m * norm_inv;
  }
  if (singular || !std::isfinite(cond) || cond > k_basic_method_max_condition)
    throw InputError("the CIE Basic Method interreflection system is " +
                     std::string(singular ? "singular" : "too ill-conditioned (condition number " + fmt(cond) +
                                                             " > " + fmt(k_basic_method_max_condition) + ")") +
                     " for the reflectances " + reflectance_list(reflectance) + "; lower the reflectances");

  double b[4] = {}, phi[4] = {};
  for (int r = 0; r < n; ++r) b[r] = direct_flux_lm[idx[r]];
  lu_solve(b, phi);

  BasicMethodSolution sol;
  sol.condition_number = cond;
  for (int r = 0; r < n; ++r) {
    const int j = idx[r];
    sol.direct_flux_lm[j] = direct_flux_lm[j];
    sol.total_flux_lm[j] = phi[r];
    sol.indirect_lux[j] = (phi[r] - direct_flux_lm[j]) / system.area_m2[j];
  }
  return sol;
}

// ---------------------------------------------------------------------------------------------
// Floor cavity. The cavity is the box [0,L] x [0,W] x [0,d] with three surfaces: 0 the opening
// (the working plane, area A0 = L W, black: what reaches it leaves the cavity), 1 the floor
// (rho_f, area A0) and 2 the cavity walls (rho_w, area A2 = 2 (L + W) d). A flux Phi_0 = 1
// enters uniformly and diffusely through the opening, so the floor receives f_01 and the walls
// f_02. With Phi_k the total flux received by surface k,
//
//   Phi_1 = f_01 + rho_w f_21 Phi_2                  (f_11 = 0)
//   Phi_2 = f_02 + rho_f f_12 Phi_1 + rho_w f_22 Phi_2
//   rho_eff = rho_f f_10 Phi_1 + rho_w f_20 Phi_2.
//
// Hand check for the contract's case (L = 8, W = 6, d = 0.8, rho_f = 0.2, rho_w = 0.5).
// Aspect ratios X = L/d = 10, Y = W/d = 7.5 in the directly opposed parallel-rectangle formula
//   f_01 = 2/(pi X Y) [ ln sqrt((1+X^2)(1+Y^2)/(1+X^2+Y^2)) + X sqrt(1+Y^2) atan(X/sqrt(1+Y^2))
//                      + Y sqrt(1+X^2) atan(Y/sqrt(1+X^2)) - X atan X - Y atan Y ]
//        = 0.0084883 [ 1.80236 + 69.84223 + 48.32342 - 14.71128 - 10.78684 ]
//        = 0.0084883 * 94.46989 = 0.801885,
// so f_10 = f_01 = 0.801885 and, by closure, f_02 = f_12 = 0.198115. With A0 = 48 m^2 and
// A2 = 22.4 m^2, reciprocity gives f_21 = f_20 = 48 * 0.198115 / 22.4 = 0.424532, and closure
// f_22 = 1 - 2 * 0.424532 = 0.150936. The 2x2 system
//   Phi_1 - 0.212266 Phi_2 = 0.801885
//   -0.039623 Phi_1 + 0.924532 Phi_2 = 0.198115
// has det = 0.924532 - 0.212266 * 0.039623 = 0.916122, so
//   Phi_1 = (0.801885 * 0.924532 + 0.212266 * 0.198115) / det = 0.855150
//   Phi_2 = (0.198115 + 0.039623 * 0.801885) / det = 0.250936
//   rho_eff = 0.2 * 0.801885 * 0.855150 + 0.5 * 0.424532 * 0.250936 = 0.137146 + 0.053265
//           = 0.190412  -> 0.190, the contract's value.
// (The code computes f_02, f_20 and f_22 from the rectangle formulas, not by closure; the
// tests check that both agree.)
// Depth 0: no walls, Phi_1 = 1, f_10 = 1, rho_eff = rho_f.
// ---------------------------------------------------------------------------------------------
double floor_cavity_reflectance(double floor_reflectance, double wall_reflectance, double length, double width,
                                double cavity_depth) {
  check_reflectance("floor", floor_reflectance);
  check_reflectance("walls", wall_reflectance);
  if (!finite_all({length, width, cavity_depth}) || !(length > 0.0) || !(width > 0.0) || cavity_depth < 0.0)
    throw InputError("floor cavity: need length, width > 0 and depth >= 0 (got " + fmt(length) + " x " + fmt(width) +
                     ", depth " + fmt(cavity_depth) + ")");
  if (cavity_depth == 0.0) return floor_reflectance;

  const double L = length, W = width, d = cavity_depth;
  const double A0 = L * W;
  const double A2 = 2.0 * (L + W) * d;
  const Interval band{0.0, d};  // distances from either plane, and heights z
  const double f01 = plane_to_plane(L, W, d) / A0;
  const double f02 = plane_to_band(L, W, band) / A0;
  const double f10 = f01;
  const double f12 = f02;
  const double f20 = band_to_plane(L, W, band) / A2;
  const double f21 = f20;
  const double f22 = band_to_band(L, W, band, band) / A2;

  const double rf = floor_reflectance, rw = wall_reflectance;
  // [ 1            -rw f21     ] [Phi_1]   [f01]
  // [ -rf f12      1 - rw f22  ] [Phi_2] = [f02]
  const double a11 = 1.0, a12 = -rw * f21, a21 = -rf * f12, a22 = 1.0 - rw * f22;
  const double det = a11 * a22 - a12 * a21;  // >= (1 - rw)(1 - ...) > 0 for reflectances < 1
  const double phi1 = (f01 * a22 - a12 * f02) / det;
  const double phi2 = (a11 * f02 - a21 * f01) / det;
  return rf * f10 * phi1 + rw * f20 * phi2;
}

}  // namespace luxgrid::detail
