// The CIE Basic Method host solve against independent references: closure and reciprocity,
// CIE 171:2006 test case 5.8 in closed form, uniform-room closed forms, energy conservation, an
// independently built 3-surface system, a bounce-by-bounce solution, and the floor cavity.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <luxgrid/error.hpp>
#include <luxgrid/surfaces.hpp>

#include "host/indirect/basic_method.hpp"
#include "host/indirect/form_factors.hpp"

namespace {

using luxgrid::InputError;
using luxgrid::detail::basic_method_system;
using luxgrid::detail::BasicMethodSystem;
using luxgrid::detail::floor_cavity_reflectance;
using luxgrid::detail::RoomGeometry;
using luxgrid::detail::solve_basic_method;

constexpr int C = 0, FZ = 1, WL = 2, WP = 3;  // luxgrid::Surface order
static_assert(static_cast<int>(luxgrid::Surface::ceiling) == C && static_cast<int>(luxgrid::Surface::frieze) == FZ &&
              static_cast<int>(luxgrid::Surface::walls) == WL && static_cast<int>(luxgrid::Surface::workplane) == WP);

RoomGeometry random_room(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RoomGeometry r;
  r.length = 1.0 + 29.0 * u(rng);
  r.width = 1.0 + 29.0 * u(rng);
  r.height = 2.0 + 8.0 * u(rng);
  const double pick = u(rng);
  r.workplane_height = pick < 0.2 ? 0.0 : 0.9 * r.height * u(rng);
  r.luminaire_plane_height =
      u(rng) < 0.2 ? r.height : r.workplane_height + (r.height - r.workplane_height) * (0.05 + 0.95 * u(rng));
  return r;
}

TEST(BasicMethodSystem, ClosureAndReciprocityOnRandomRooms) {
  std::mt19937_64 rng(20240517);
  for (int n = 0; n < 300; ++n) {
    const RoomGeometry r = random_room(rng);
    SCOPED_TRACE(testing::Message() << "room " << r.length << " x " << r.width << " x " << r.height << ", wp "
                                    << r.workplane_height << ", lum " << r.luminaire_plane_height);
    const BasicMethodSystem s = basic_method_system(r);
    const double perimeter = 2 * (r.length + r.width);
    EXPECT_DOUBLE_EQ(s.area_m2[C], r.length * r.width);
    EXPECT_DOUBLE_EQ(s.area_m2[WP], r.length * r.width);
    EXPECT_DOUBLE_EQ(s.area_m2[FZ], perimeter * (r.height - r.luminaire_plane_height));
    EXPECT_DOUBLE_EQ(s.area_m2[WL], perimeter * (r.luminaire_plane_height - r.workplane_height));
    for (int i = 0; i < 4; ++i) {
      if (s.area_m2[i] == 0.0) {
        for (int j = 0; j < 4; ++j) {
          EXPECT_EQ(s.form_factor[i][j], 0.0);
          EXPECT_EQ(s.form_factor[j][i], 0.0);
          EXPECT_EQ(s.exchange[i][j], 0.0);
          EXPECT_EQ(s.exchange[j][i], 0.0);
        }
        continue;
      }
      double sum = 0.0;
      for (int j = 0; j < 4; ++j) {
        sum += s.form_factor[i][j];
        EXPECT_GE(s.form_factor[i][j], 0.0);
        EXPECT_NEAR(s.exchange[i][j], s.area_m2[i] * s.form_factor[i][j], 1e-12 * s.area_m2[i]);
        if (s.area_m2[j] > 0.0) {
          EXPECT_NEAR(s.area_m2[i] * s.form_factor[i][j], s.area_m2[j] * s.form_factor[j][i],
                      1e-9 * std::min(s.area_m2[i], s.area_m2[j]))
              << i << " " << j;
        }
      }
      EXPECT_NEAR(sum, 1.0, 1e-9) << "surface " << i;
    }
    EXPECT_EQ(s.form_factor[C][C], 0.0);
    EXPECT_EQ(s.form_factor[WP][WP], 0.0);
    EXPECT_GT(s.form_factor[WL][WL], 0.0);
    if (s.area_m2[FZ] > 0.0) {
      EXPECT_GT(s.form_factor[FZ][FZ], 0.0);
    }
  }
}

TEST(BasicMethodSystem, UnitCubeFactorsFromPublishedValues) {
  // A cube, working plane at the floor, no frieze: ceiling -> floor 0.19982 (opposed unit
  // squares), one wall -> the other walls = opposite 0.19982 + 2 adjacent 0.20004.
  for (double edge : {1.0, 4.0}) {
    const BasicMethodSystem s = basic_method_system({edge, edge, edge, 0.0, edge});
    EXPECT_NEAR(s.form_factor[C][WP], 0.19982, 1e-5);
    EXPECT_NEAR(s.form_factor[C][WL], 4 * 0.20004, 1e-4);
    EXPECT_NEAR(s.form_factor[WL][C], 0.20004, 1e-5);
    EXPECT_NEAR(s.form_factor[WL][WL], 0.19982 + 2 * 0.20004, 1e-4);
    EXPECT_EQ(s.area_m2[FZ], 0.0);
  }
}

TEST(BasicMethodSystem, RejectsBadGeometry) {
  EXPECT_THROW(basic_method_system({0, 4, 3, 0.8, 2.5}), InputError);
  EXPECT_THROW(basic_method_system({6, 4, 3, 2.5, 2.5}), InputError);  // wp == luminaire plane
  EXPECT_THROW(basic_method_system({6, 4, 3, 0.8, 3.1}), InputError);  // above the ceiling
  EXPECT_THROW(basic_method_system({6, 4, 3, -0.1, 2.5}), InputError);
  EXPECT_THROW(basic_method_system({6, NAN, 3, 0.8, 2.5}), InputError);
}

// CIE 171:2006 test case 5.8: cube of 4 m, isotropic point source of 10 000 lm at its centre,
// working plane at the floor, no frieze. Each face gets Phi/6 directly; every surface's
// indirect illuminance is rho Phi / (96 (1 - rho)).
TEST(BasicMethodSolve, Cie171TestCase58) {
  const BasicMethodSystem s = basic_method_system({4, 4, 4, 0.0, 4.0});
  const double phi = 10000.0;
  const std::array<double, 4> F = {phi / 6, 0.0, 4 * phi / 6, phi / 6};
  struct Row {
    double rho, lux, tol;  // tol: half a unit in the last printed digit
  };
  // 5.48 and 1979 as printed in CIE 171 Table 20; the other rows from rho Phi / (96 (1 - rho)),
  // rounded by hand to two decimals.
  const Row rows[] = {{0.05, 5.48, 0.005},   {0.10, 11.57, 0.005},  {0.20, 26.04, 0.005},  {0.30, 44.64, 0.005},
                      {0.40, 69.44, 0.005},  {0.50, 104.17, 0.005}, {0.60, 156.25, 0.005}, {0.70, 243.06, 0.005},
                      {0.80, 416.67, 0.005}, {0.90, 937.50, 0.005}, {0.95, 1979.0, 0.5}};
  for (const Row& row : rows) {
    SCOPED_TRACE(testing::Message() << "rho " << row.rho);
    const auto sol = solve_basic_method(s, {row.rho, row.rho, row.rho, row.rho}, F);
    for (int j : {C, WL, WP}) {
      EXPECT_NEAR(sol.indirect_lux[j], row.lux, row.tol) << "surface " << j;
      EXPECT_NEAR(sol.indirect_lux[j], row.rho * phi / (96 * (1 - row.rho)), 1e-9 * row.lux);
      EXPECT_NEAR(sol.total_flux_lm[j], F[j] / (1 - row.rho), 1e-9 * F[j]);
      EXPECT_EQ(sol.direct_flux_lm[j], F[j]);
    }
    EXPECT_EQ(sol.indirect_lux[FZ], 0.0);
    EXPECT_EQ(sol.total_flux_lm[FZ], 0.0);
    EXPECT_GE(sol.condition_number, 1.0);
  }
}

TEST(BasicMethodSolve, BlackRoomHasNoIndirect) {
  const BasicMethodSystem s = basic_method_system({6, 4, 3, 0.85, 2.6});
  const std::array<double, 4> F = {120.0, 300.0, 2500.0, 4000.0};
  const auto sol = solve_basic_method(s, {0, 0, 0, 0}, F);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(sol.indirect_lux[j], 0.0);
    EXPECT_EQ(sol.total_flux_lm[j], F[j]);
  }
}

TEST(BasicMethodSolve, UniformRoomClosedFormNearOne) {
  // Cube: rho = 0.99 -> 10000 * 0.99 / (96 * 0.01) = 10312.5 lx on every surface.
  const BasicMethodSystem cube = basic_method_system({4, 4, 4, 0.0, 4.0});
  const double phi = 10000.0;
  const auto sol = solve_basic_method(cube, {0.99, 0.99, 0.99, 0.99}, {phi / 6, 0.0, 4 * phi / 6, phi / 6});
  for (int j : {C, WL, WP}) {
    EXPECT_TRUE(std::isfinite(sol.indirect_lux[j]));
    EXPECT_NEAR(sol.indirect_lux[j], 10312.5, 10312.5 * 1e-9);
  }
  // Any room: direct flux proportional to area (uniform direct illuminance E0) and uniform rho
  // give the uniform solution E_indirect = E0 rho / (1 - rho) on every surface.
  std::mt19937_64 rng(7);
  for (int n = 0; n < 50; ++n) {
    const RoomGeometry r = random_room(rng);
    const BasicMethodSystem s = basic_method_system(r);
    const double e0 = 250.0;
    std::array<double, 4> F{};
    for (int j = 0; j < 4; ++j) F[j] = e0 * s.area_m2[j];
    for (double rho : {0.5, 0.99}) {
      const auto u = solve_basic_method(s, {rho, rho, rho, rho}, F);
      for (int j = 0; j < 4; ++j)
        if (s.area_m2[j] > 0.0) {
          EXPECT_NEAR(u.indirect_lux[j], e0 * rho / (1 - rho), 1e-8 * e0 * rho / (1 - rho));
        }
    }
  }
}

TEST(BasicMethodSolve, RefusesBadReflectancesAndIllConditioning) {
  const BasicMethodSystem s = basic_method_system({6, 4, 3, 0.85, 2.6});
  const std::array<double, 4> F = {0.0, 100.0, 1000.0, 3000.0};
  EXPECT_THROW(solve_basic_method(s, {1.0, 1.0, 1.0, 1.0}, F), InputError);
  EXPECT_THROW(solve_basic_method(s, {0.8, 0.5, 1.0, 0.2}, F), InputError);
  EXPECT_THROW(solve_basic_method(s, {0.8, -0.01, 0.5, 0.2}, F), InputError);
  EXPECT_THROW(solve_basic_method(s, {0.8, 0.5, NAN, 0.2}, F), InputError);
  // Admissible but so close to 1 that the condition number exceeds 1e12.
  const double r = 1.0 - 1e-14;
  try {
    solve_basic_method(s, {r, r, r, r}, F);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("condition"), std::string::npos) << msg;
    EXPECT_NE(msg.find("ceiling"), std::string::npos) << msg;
    EXPECT_NE(msg.find("workplane"), std::string::npos) << msg;
  }
  // Caller bugs.
  EXPECT_THROW(solve_basic_method(s, {0.8, 0.5, 0.5, 0.2}, {0.0, -1.0, 0.0, 0.0}), std::invalid_argument);
  const BasicMethodSystem no_frieze = basic_method_system({6, 4, 3, 0.85, 3.0});
  EXPECT_THROW(solve_basic_method(no_frieze, {0.8, 0.5, 0.5, 0.2}, {0.0, 5.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(BasicMethodSolve, EnergyConservationOnRandomRooms) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 200; ++n) {
    const RoomGeometry r = random_room(rng);
    const BasicMethodSystem s = basic_method_system(r);
    std::array<double, 4> rho{}, F{};
    double total_direct = 0.0;
    for (int j = 0; j < 4; ++j) {
      rho[j] = 0.95 * u(rng);
      F[j] = s.area_m2[j] > 0.0 ? 5000.0 * u(rng) : 0.0;
      total_direct += F[j];
    }
    const auto sol = solve_basic_method(s, rho, F);
    double absorbed = 0.0;
    for (int j = 0; j < 4; ++j) absorbed += (1 - rho[j]) * sol.total_flux_lm[j];
    EXPECT_NEAR(absorbed, total_direct, 1e-10 * total_direct);
  }
}

// Independent solution: follow the light bounce by bounce. The flux received on surface i,
// Phi_i, is reflected as rho_i Phi_i, of which the fraction f_ij reaches j.
std::array<double, 4> bounce_solution(const std::array<std::array<double, 4>, 4>& f, const std::array<double, 4>& rho,
                                      const std::array<double, 4>& F) {
  std::array<double, 4> total = F, wave = F;
  for (int bounce = 0; bounce < 5000; ++bounce) {
    std::array<double, 4> next{};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) next[j] += f[i][j] * rho[i] * wave[i];
    for (int j = 0; j < 4; ++j) total[j] += next[j];
    wave = next;
  }
  return total;
}

TEST(BasicMethodSolve, MatchesBounceByBounceSolution) {
  // Unequal reflectances and direct flux on a single surface: a transposed matrix would show.
  const RoomGeometry r{8, 5, 3.2, 0.75, 2.4};
  const BasicMethodSystem s = basic_method_system(r);
  const std::array<double, 4> rho = {0.85, 0.3, 0.6, 0.1};
  for (int lit = 0; lit < 4; ++lit) {
    std::array<double, 4> F{};
    F[lit] = 1000.0;
    const auto sol = solve_basic_method(s, rho, F);
    const auto ref = bounce_solution(s.form_factor, rho, F);
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(sol.total_flux_lm[j], ref[j], 1e-9 * 1000.0) << "lit " << lit << " surface " << j;
      EXPECT_NEAR(sol.indirect_lux[j], (ref[j] - F[j]) / s.area_m2[j], 1e-9 * 1000.0);
    }
  }
}

TEST(BasicMethodSolve, ZeroAreaFriezeDropsOut) {
  // Luminaire plane at the ceiling: compare with a 3-surface system (ceiling, walls, workplane)
  // built here from the ceiling-workplane factor alone, by closure and reciprocity.
  const double L = 7, W = 4.5, H = 2.9, hw = 0.8;
  const BasicMethodSystem s = basic_method_system({L, W, H, hw, H});
  EXPECT_EQ(s.area_m2[FZ], 0.0);
  const double Ac = L * W, Aw = 2 * (L + W) * (H - hw);
  const double f_cp = luxgrid::detail::parallel_rectangles_ff({0, L}, {0, W}, {0, L}, {0, W}, H - hw);
  const double f_wc = Ac * (1 - f_cp) / Aw;
  std::array<std::array<double, 4>, 4> f{};
  f[C][WP] = f[WP][C] = f_cp;
  f[C][WL] = f[WP][WL] = 1 - f_cp;
  f[WL][C] = f[WL][WP] = f_wc;
  f[WL][WL] = 1 - 2 * f_wc;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(s.form_factor[i][j], f[i][j], 1e-12) << i << " " << j;

  const std::array<double, 4> rho = {0.7, 0.5, 0.5, 0.2};
  const std::array<double, 4> F = {150.0, 0.0, 2200.0, 5100.0};
  const auto sol = solve_basic_method(s, rho, F);
  const auto ref = bounce_solution(f, rho, F);
  for (int j : {C, WL, WP}) {
    EXPECT_NEAR(sol.total_flux_lm[j], ref[j], 1e-9 * ref[j]);
    EXPECT_NEAR(sol.indirect_lux[j], (ref[j] - F[j]) / s.area_m2[j], 1e-9 * ref[j] / s.area_m2[j]);
  }
  EXPECT_EQ(sol.direct_flux_lm[FZ], 0.0);
  EXPECT_EQ(sol.total_flux_lm[FZ], 0.0);
  EXPECT_EQ(sol.indirect_lux[FZ], 0.0);
  // The frieze's reflectance does not matter.
  const auto sol2 = solve_basic_method(s, {0.7, 0.0, 0.5, 0.2}, F);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(sol2.total_flux_lm[j], sol.total_flux_lm[j]);
}

TEST(FloorCavity, ContractValueAndDepthZero) {
  EXPECT_NEAR(floor_cavity_reflectance(0.2, 0.5, 8, 6, 0.8), 0.190, 0.0005);
  EXPECT_EQ(floor_cavity_reflectance(0.2, 0.5, 8, 6, 0.0), 0.2);
  EXPECT_EQ(floor_cavity_reflectance(0.37, 0.9, 3, 11, 0.0), 0.37);
  EXPECT_EQ(floor_cavity_reflectance(0.0, 0.0, 8, 6, 0.8), 0.0);
  EXPECT_THROW(floor_cavity_reflectance(1.0, 0.5, 8, 6, 0.8), InputError);
  EXPECT_THROW(floor_cavity_reflectance(0.2, 0.5, 8, 6, -0.1), InputError);
}

TEST(FloorCavity, MatchesHandDerivationFromOneFormFactor) {
  // Only f_01 from the rectangle formula; every other factor by closure and reciprocity, then
  // the 2x2 interreflection system solved by bounces.
  for (auto [L, W, d, rf, rw] : {std::array<double, 5>{8, 6, 0.8, 0.2, 0.5}, {3, 3, 1.5, 0.1, 0.7},
                                 {20, 4, 0.4, 0.35, 0.25}, {5, 5, 0.01, 0.2, 0.5}}) {
    const double A0 = L * W, A2 = 2 * (L + W) * d;
    const double f01 = luxgrid::detail::parallel_rectangles_ff({0, L}, {0, W}, {0, L}, {0, W}, d);
    const double f02 = 1 - f01, f21 = A0 * f02 / A2, f22 = 1 - 2 * f21;
    // Surfaces 0 floor, 1 cavity walls; the opening (black) collects what escapes.
    std::array<std::array<double, 4>, 4> f{};
    f[0][1] = f02;
    f[1][0] = f21;
    f[1][1] = f22;
    const auto phi = bounce_solution(f, {rf, rw, 0, 0}, {f01, f02, 0, 0});
    const double expected = rf * f01 * phi[0] + rw * f21 * phi[1];
    EXPECT_NEAR(floor_cavity_reflectance(rf, rw, L, W, d), expected, 1e-10) << L << " " << W << " " << d;
  }
  // The contract's room by the numbers worked out in host/basic_method.cpp.
  EXPECT_NEAR(floor_cavity_reflectance(0.2, 0.5, 8, 6, 0.8), 0.190412, 1e-6);
}

}  // namespace
