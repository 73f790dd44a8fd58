#pragma once
// The CIE Basic Method (CIE 40 / CIE 52; the paper's section 4, eqs. 5-11) on the host: the
// exchange coefficients of the four surfaces of a rectangular room from exact rectangle form
// factors, the 4x4 interreflection solve, and the floor cavity's effective reflectance.
// Pure math: no OpenCL, no files. See docs/method.md for the equations and assumptions.
//
// Surfaces are indexed as luxgrid::Surface: 0 ceiling, 1 frieze, 2 walls, 3 workplane.
#include <array>

#include <luxgrid/surfaces.hpp>

namespace luxgrid::detail {

/// The room [0,L] x [0,W] x [0,H] and the two planes of the method.
/// Valid when length, width > 0 and 0 <= workplane_height < luminaire_plane_height <= height.
struct RoomGeometry {
  double length = 0.0;                  ///< L, along x
  double width = 0.0;                   ///< W, along y
  double height = 0.0;                  ///< H, along z
  double workplane_height = 0.0;        ///< h_wp
  double luminaire_plane_height = 0.0;  ///< h_lum
};

/// The four surfaces of the method, forming the closed box [0,L] x [0,W] x [h_wp, H]:
/// ceiling (z = H, L x W), frieze (the 4 wall strips h_lum <= z <= H), walls (the 4 wall strips
/// h_wp <= z <= h_lum) and workplane (z = h_wp, L x W, standing for the floor cavity).
/// A surface of zero area (the frieze when h_lum == H) has area 0 and all-zero rows and
/// columns. For every surface i of non-zero area, sum_j form_factor[i][j] == 1 (closure) and
/// exchange[i][j] == exchange[j][i] (reciprocity), both to rounding.
struct BasicMethodSystem {
  std::array<double, 4> area_m2{};
  /// f[i][j]: the fraction of the flux leaving surface i diffusely that arrives at surface j.
  /// f[i][i] is 0 for the planes, > 0 for the frieze and walls bands (wall to other walls).
  std::array<std::array<double, 4>, 4> form_factor{};
  /// g[i][j] = A_i f_ij (m^2).
  std::array<std::array<double, 4>, 4> exchange{};
};

/// Exchange coefficients of the room's four surfaces, every one from the closed-form
/// rectangle factors (host/form_factors.hpp), each computed from surface i's side.
/// Throws luxgrid::InputError on an invalid geometry (see RoomGeometry).
BasicMethodSystem basic_method_system(const RoomGeometry& room);

struct BasicMethodSolution {
  std::array<double, 4> direct_flux_lm{};  ///< F_j (0 for a zero-area surface)
  std::array<double, 4> total_flux_lm{};   ///< Phi_j = F_j + IF_j
  std::array<double, 4> indirect_lux{};    ///< IE_j = (Phi_j - F_j) / A_j (0 for zero area)
  double condition_number = 0.0;           ///< ||M||_1 ||M^-1||_1 of the solved matrix
};

/// Solves Phi = [I - g R A^-1]^-1 F (paper eqs. 5-11) in double precision with partial-pivot
/// LU, over the surfaces of non-zero area (a zero-area surface drops out; its figures are 0).
/// `reflectance` per surface must be finite and in [0, 1), else luxgrid::InputError.
/// `direct_flux_lm` must be finite and >= 0, and 0 for a zero-area surface, else
/// std::invalid_argument (a caller bug, not bad input).
/// Throws luxgrid::InputError naming the reflectances when the matrix is singular or its
/// 1-norm condition number exceeds 1e12.
BasicMethodSolution solve_basic_method(const BasicMethodSystem& system, const std::array<double, 4>& reflectance,
                                       const std::array<double, 4>& direct_flux_lm);

/// Largest accepted 1-norm condition number of the Basic Method matrix.
inline constexpr double k_basic_method_max_condition = 1e12;

/// The effective reflectance of the floor cavity (the floor plus the walls below the working
/// plane) seen through the working plane: the fraction of the flux entering the cavity's
/// opening uniformly and diffusely that comes back out through it, after all interreflections
/// between floor and cavity walls (exact rectangle form factors, the cavity walls' mutual
/// exchange included). `cavity_depth` is the working-plane height. Depth 0 returns
/// `floor_reflectance` exactly. Reflectances in [0, 1), length and width > 0, depth >= 0 and
/// all finite, else luxgrid::InputError.
double floor_cavity_reflectance(double floor_reflectance, double wall_reflectance, double length, double width,
                                double cavity_depth);

}  // namespace luxgrid::detail
