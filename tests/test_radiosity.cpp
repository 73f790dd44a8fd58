// The radiosity mode against independent references: the device form factors
// against the double closed forms (host/form_factors.hpp), closure and reciprocity, a
// two-patch closed form, CIE 171 TC 5.8 on face means, energy balance, agreement with the Basic
// Method where it is exact, convergence as the patch size halves, the floor cavity by hand,
// sensors, smoothness, and a timing harness (printed, not asserted).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include <luxgrid/luxgrid.hpp>

#include "host/indirect/form_factors.hpp"
#include "host/indirect/radiosity.hpp"
#include "support/device_fixture.hpp"

namespace {

using namespace luxgrid;
using detail::RadPatch;

constexpr double k_pi = 3.14159265358979323846;

std::shared_ptr<const Photometry> isotropic(double lumens) {
  const double cd = lumens / (4 * k_pi);
  return std::make_shared<const Photometry>(photometry_from_table({0.0}, {0.0, 90.0, 180.0}, {cd, cd, cd}, "iso"));
}

Scene room_scene(double L, double W, double H, double wp, std::vector<Vec3> positions, double lumens, double texel,
                 double patch) {
  Scene s;
  s.name = "test-room";
  s.room = {L, W, H};
  s.workplane_height = wp;
  s.texel_size = texel;
  s.patch_size = patch;
  s.indirect = IndirectMode::radiosity;
  auto p = isotropic(lumens);
  for (const Vec3& x : positions) {
    LuminaireSpec l;
    l.photometry_path = "iso.ies";
    l.photometry = p;
    l.position = x;
    s.luminaires.push_back(l);
  }
  return s;
}

RadPatch patch(int axis, double side, Vec3 lo, Vec3 hi) {
  RadPatch p;
  p.face = -1;
  p.axis = axis;
  p.side = side;
  p.lo = lo;
  p.hi = hi;
  return p;
}

double wall_band_fraction(const FaceGrid& g, int iv, double z_lo, double z_hi) {
  const double z0 = iv * g.dv, z1 = z0 + g.dv;
  return std::max(0.0, std::min(z1, z_hi) - std::max(z0, z_lo)) / g.dv;
}

double face_indirect_mean(const Results& r, Face f) {
  const auto& v = r.face(f).indirect_lux;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// ---- patches ---------------------------------------------------------------------------------

TEST(RadiosityPatches, TexelRuleAndBandCuts) {
  const Room room{6.0, 4.0, 3.0};
  const double wp = 0.85, lum = 2.6;
  const auto grids = make_face_grids(room, wp, 0.05);
  const auto m = detail::make_room_patches(grids, room, wp, lum, 0.25);
  // floor/ceiling 24 x 16; walls rows 4 + 7 + 2 = 13 (ceil(0.85/0.25) = 4, 1.75/0.25 = 7, 0.4/0.25 -> 2)
  EXPECT_EQ(m.patches.size(), 2u * 384u + 2u * 24u * 13u + 2u * 16u * 13u);
  double area = 0;
  for (const auto& p : m.patches) {
    area += p.area();
    if (p.face >= 2) {
      const bool inside_one = (p.hi[2] <= wp + 1e-12) || (p.lo[2] >= wp - 1e-12 && p.hi[2] <= lum + 1e-12) ||
                              p.lo[2] >= lum - 1e-12;
      EXPECT_TRUE(inside_one) << p.lo[2] << " " << p.hi[2];
    }
  }
  EXPECT_NEAR(area, 2 * (6.0 * 4 + 6.0 * 3 + 4.0 * 3), 1e-9);
  EXPECT_EQ(detail::rule_cuts(0, 6.0, 0.25).size(), 25u);  // 6.0 / 0.25 stays 24 despite rounding
}

// ---- form factors on the device -------------------------------------------------------------

class RadiosityDevice : public test::DeviceTest {};

TEST_F(RadiosityDevice, PairsMatchTheClosedForms) {
  // near (closed form in the kernel), mid (4x4 Gauss) and far (2x2 Gauss) pairs
  std::vector<std::pair<RadPatch, RadPatch>> pairs = {
      {patch(2, 1, {0, 0, 0}, {1, 1, 0}), patch(2, -1, {0, 0, 1}, {1, 1, 1})},        // opposed unit squares
      {patch(2, 1, {0, 0, 0}, {1, 1, 0}), patch(1, 1, {0, 0, 0}, {1, 0, 1})},         // shared edge
      {patch(2, 1, {0, 0.2, 0}, {1, 1, 0}), patch(1, 1, {1, 0, 0.1}, {2, 0, 0.6})},   // corner contact, offsets
      {patch(2, 1, {0, 0, 0}, {1, 1, 0}), patch(2, -1, {1.5, 0.5, 2}, {2.5, 1.5, 2})},  // gap 2: quadrature 4x4
      {patch(2, 1, {0, 0, 0}, {0.25, 0.25, 0}), patch(0, -1, {3, 1, 0.5}, {3, 1.25, 0.75})},  // far
      {patch(2, 1, {0, 0, 0}, {0.25, 0.25, 0}), patch(2, -1, {4, 3, 3}, {4.25, 3.25, 3})},    // far parallel
  };
  std::vector<RadPatch> list;
  for (const auto& pq : pairs) {
    list.push_back(pq.first);
    list.push_back(pq.second);
  }
  const auto G = detail::device_exchange_matrix(runtime(), list);
  const std::size_t n = list.size();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const double exact = detail::exact_exchange(pairs[k].first, pairs[k].second);
    const double dev = G[2 * k * n + 2 * k + 1];
    EXPECT_NEAR(dev, exact, 2e-4 * exact) << "pair " << k;
    EXPECT_EQ(G[(2 * k + 1) * n + 2 * k], G[2 * k * n + 2 * k + 1]);
  }
  // Published values (Howell): 0.19982 and 0.20004.
  EXPECT_NEAR(G[0 * n + 1], 0.19982, 2e-5);
  EXPECT_NEAR(G[2 * n + 3], 0.20004, 2e-5);
  // Coplanar and back-to-back patches see nothing.
  EXPECT_EQ(G[0 * n + 6], 0.0f);  // two floor-plane patches (pairs 0 and 3 first members)
}

TEST_F(RadiosityDevice, RoomMatrixAgainstExactClosureAndReciprocity) {
  const Room room{3.0, 2.0, 2.5};
  const double wp = 0.8, lum = 2.2;
  const auto grids = make_face_grids(room, wp, 0.1);
  const auto m = detail::make_room_patches(grids, room, wp, lum, 0.4);
  const auto& P = m.patches;
  const std::size_t n = P.size();
  const auto G = detail::device_exchange_matrix(runtime(), P);
  std::vector<double> area(n);
  for (std::size_t i = 0; i < n; ++i) area[i] = P[i].area();

  double worst = 0, worst_row = 0, exact_row = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double row = 0, erow = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double e = i == j ? 0.0 : detail::exact_exchange(P[i], P[j]);
      erow += e;
      row += G[i * n + j];
      worst = std::max(worst, std::fabs(G[i * n + j] - e) / area[i]);
    }
    worst_row = std::max(worst_row, std::fabs(row / area[i] - 1));
    exact_row = std::max(exact_row, std::fabs(erow / area[i] - 1));
  }
  std::printf("  room %zu patches: max |F_dev - F_exact| = %.3g, closure defect device %.3g, exact %.3g\n", n, worst,
              worst_row, exact_row);
  EXPECT_LT(exact_row, 1e-9);  // the reference itself closes
  EXPECT_LT(worst, 2e-4);      // every factor to 2e-4 absolute
  // Closure of the raw device rows: quadrature (~1e-5 per far factor) and float rounding.
  EXPECT_LT(worst_row, 1e-3);
  EXPECT_LT(detail::max_closure_defect(G, area), 1e-3);

  // Reciprocity: the kernel evaluates each pair once from the lower index's side; reversing
  // the patch order makes it evaluate every pair from the other side.
  std::vector<RadPatch> rev(P.rbegin(), P.rend());
  const auto Gr = detail::device_exchange_matrix(runtime(), rev);
  double recip = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      const double a = G[i * n + j], b = Gr[(n - 1 - i) * n + (n - 1 - j)];
      recip = std::max(recip, std::fabs(a - b) / std::min(area[i], area[j]));
    }
  EXPECT_LT(recip, 2e-4);

  // Balancing: exact closure, symmetry kept, factors moved by no more than the defect.
  auto B = G;
  detail::balance_exchange(B, area);
  EXPECT_LT(detail::max_closure_defect(B, area), 1e-6);
  double moved = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) {
      EXPECT_EQ(B[i * n + j], B[j * n + i]);
      moved = std::max(moved, std::fabs(B[i * n + j] - G[i * n + j]) / std::max(1e-12, static_cast<double>(G[i * n + j])));
    }
  EXPECT_LT(moved, 2e-3);
}

// ---- solve -----------------------------------------------------------------------------------

TEST_F(RadiosityDevice, TwoPatchClosedForm) {
  // Two opposed unit squares 1 m apart: B1 = r1 (E1 + F12 B2), B2 = r2 (E2 + F21 B1), so
  // B1 = r1 (E1 + F12 r2 E2) / (1 - r1 r2 F12 F21).
  const std::vector<RadPatch> P = {patch(2, 1, {0, 0, 0}, {1, 1, 0}), patch(2, -1, {0, 0, 1}, {1, 1, 1})};
  const auto G = detail::device_exchange_matrix(runtime(), P);
  const double F = detail::parallel_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 1}, 1.0);  // F12 = F21
  const double r1 = 0.7, r2 = 0.4, E1 = 120, E2 = 35;
  const double B1 = r1 * (E1 + F * r2 * E2) / (1 - r1 * r2 * F * F);
  const double B2 = r2 * (E2 + F * B1);
  for (auto solver : {detail::RadSolver::conjugate_gradients, detail::RadSolver::gauss_seidel, detail::RadSolver::jacobi}) {
    std::vector<double> B;
    const auto st = detail::solve_radiosity(G, {1.0, 1.0}, {r1, r2}, {E1, E2}, B, solver);
    EXPECT_LT(st.relative_residual, 1e-6);
    EXPECT_NEAR(B[0], B1, 2e-5 * B1);
    EXPECT_NEAR(B[1], B2, 2e-5 * B2);
  }
  // A black patch keeps B = 0 and the other sees only its own direct light.
  std::vector<double> B;
  detail::solve_radiosity(G, {1.0, 1.0}, {0.0, r2}, {E1, E2}, B);
  EXPECT_EQ(B[0], 0.0);
  EXPECT_NEAR(B[1], r2 * E2, 1e-9 * r2 * E2);
}

// ---- the engine: CIE 171 TC 5.8, energy, Basic Method -----------------------------------------

TEST_F(RadiosityDevice, CieTestCase58FaceMeansEnergyAndBasicMethod) {
  for (double rho : {0.5, 0.8}) {
    SCOPED_TRACE(rho);
    Scene s = room_scene(4, 4, 4, 0.0, {{2, 2, 2}}, 10000, 0.1, 0.25);
    s.reflectance.ceiling = s.reflectance.walls = rho;
    s.reflectance.workplane = rho;
    s.reflectance.floor = rho;
    Engine e(s);
    ASSERT_EQ(e.indirect_mode(), "radiosity");
    const Results r = e.compute();
    const double expected = rho * 10000 / (96 * (1 - rho));
    double absorbed = 0;
    for (std::size_t f = 0; f < 6; ++f) {
      const Face face = static_cast<Face>(f);
      const double m = face_indirect_mean(r, face);
      EXPECT_NEAR(m, expected, 0.01 * expected) << face_name(face);
      const auto& fr = r.face(face);
      absorbed += (1 - rho) * (fr.direct_flux_lm + m * fr.grid.area_m2());
    }
    EXPECT_NEAR(absorbed, r.luminaire_lumens, 1e-3 * r.luminaire_lumens);
    // Not point by point: the corners get less than the face centres.
    const auto& floor = r.face(Face::floor);
    const float corner = floor.indirect_lux[0];
    const float centre = floor.indirect_lux[static_cast<std::size_t>(20 * floor.grid.nu + 20)];
    EXPECT_LT(corner, 0.9f * centre);
    // The working plane at the floor's height gathers what the floor does.
    EXPECT_NEAR(face_indirect_mean(r, Face::workplane), expected, 0.01 * expected);
    // Bands and the Basic Method, exact here.
    s.indirect = IndirectMode::basic;
    const Results b = Engine(s).compute();
    for (std::size_t f = 0; f < 6; ++f) {
      const Face face = static_cast<Face>(f);
      EXPECT_NEAR(r.face(face).mean_lux, b.face(face).mean_lux, 0.01 * b.face(face).mean_lux) << face_name(face);
    }
    for (Surface sf : {Surface::ceiling, Surface::walls, Surface::workplane}) {
      EXPECT_NEAR(r.surface(sf).indirect_lux, b.surface(sf).indirect_lux, 0.01 * b.surface(sf).indirect_lux)
          << surface_name(sf);
    }
    EXPECT_NEAR(r.utilance, b.utilance, 0.01 * b.utilance);
  }
}

TEST_F(RadiosityDevice, EnergyBalanceWithDistinctBands) {
  // A lamp near the ceiling, off centre; every band its own reflectance, maintenance 0.8.
  Scene s = room_scene(5.0, 3.5, 2.8, 0.75, {{1.2, 1.0, 2.55}}, 5000, 0.05, 0.25);
  s.luminaire_plane_height = 2.3;
  s.reflectance.ceiling = 0.85;
  s.reflectance.frieze = 0.6;
  s.reflectance.walls = 0.45;
  s.reflectance.floor = 0.15;
  s.reflectance.workplane = 0.3;
  s.maintenance_factor = 0.8;
  const Results r = Engine(s).compute();
  const double mf = 0.8, wp = 0.75, H = 2.8;
  // Surfaces absorb what the luminaire emits: ceiling, frieze, walls from the band figures,
  // the floor face and the wall parts below the working plane from the texels.
  double absorbed = (1 - 0.85) * r.surface(Surface::ceiling).total_flux_lm +
                    (1 - 0.6) * r.surface(Surface::frieze).total_flux_lm + (1 - 0.45) * r.surface(Surface::walls).total_flux_lm;
  const auto& fl = r.face(Face::floor);
  double floor_flux = 0;
  for (std::size_t i = 0; i < fl.direct_lux.size(); ++i) floor_flux += fl.total_lux(i) * fl.grid.cell_area_m2();
  absorbed += (1 - 0.15) * floor_flux;
  for (Face f : {Face::wall_x0, Face::wall_x1, Face::wall_y0, Face::wall_y1}) {
    const auto& fr = r.face(f);
    for (int iv = 0; iv < fr.grid.nv; ++iv) {
      const double frac = wall_band_fraction(fr.grid, iv, 0, wp);
      if (frac == 0) continue;
      for (int iu = 0; iu < fr.grid.nu; ++iu)
        absorbed += (1 - 0.45) * frac * fr.total_lux(static_cast<std::size_t>(iv * fr.grid.nu + iu)) * fr.grid.cell_area_m2();
    }
  }
  EXPECT_NEAR(absorbed / mf, r.luminaire_lumens, 1e-3 * r.luminaire_lumens);
  // The bands' indirect flux split by area adds up to the faces' flux.
  double wall_ind = 0, band_ind = r.surface(Surface::frieze).total_flux_lm - r.surface(Surface::frieze).direct_flux_lm +
                                  r.surface(Surface::walls).total_flux_lm - r.surface(Surface::walls).direct_flux_lm;
  for (Face f : {Face::wall_x0, Face::wall_x1, Face::wall_y0, Face::wall_y1}) {
    const auto& fr = r.face(f);
    for (int iv = 0; iv < fr.grid.nv; ++iv) {
      const double frac = wall_band_fraction(fr.grid, iv, wp, H);
      for (int iu = 0; iu < fr.grid.nu; ++iu)
        wall_ind += frac * fr.indirect_lux[static_cast<std::size_t>(iv * fr.grid.nu + iu)] * fr.grid.cell_area_m2();
    }
  }
  EXPECT_NEAR(band_ind, wall_ind, 1e-4 * wall_ind);
  // reflectance_used: floor, ceiling, frieze, walls and the working plane's value.
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("floor"), 0.15);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("frieze"), 0.6);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("workplane"), 0.3);
  EXPECT_EQ(r.indirect_mode, "radiosity");
  // utilance: initial workplane total over luminaire lumens.
  EXPECT_NEAR(r.utilance, r.surface(Surface::workplane).total_flux_lm / mf / r.luminaire_lumens, 1e-9);
}

// ---- smoothness, sensors, convergence -------------------------------------------------------

TEST_F(RadiosityDevice, SmoothFieldAndSensorsGatheredAtTheirNormal) {
  Scene s = room_scene(6.0, 4.0, 3.0, 0.85, {{1.5, 1.0, 2.6}, {4.5, 3.0, 2.6}}, 4000, 0.05, 0.25);
  s.reflectance.ceiling = 0.8;
  s.reflectance.walls = 0.5;
  s.reflectance.workplane = 0.2;
  s.sensors.push_back({"desk", {3.025, 2.025, 0.85}, {0, 0, 1}});
  s.sensors.push_back({"wall", {3.0, 2.0, 1.5}, {1, 0, 0}});
  s.sensors.push_back({"on-wall", {0.0, 2.025, 1.525}, {1, 0, 0}});
  // Point gathers at working-plane texel centres, borders and corners included.
  const std::vector<std::pair<int, int>> probes = {{0, 0}, {0, 40}, {1, 40}, {2, 40}, {3, 40}, {5, 40}, {10, 40},
                                                   {60, 0}, {60, 1}, {60, 3}, {30, 20}, {119, 79}, {90, 60},
                                                   {27, 20}, {28, 20}, {29, 20}, {31, 20}, {32, 20}};
  for (const auto& [iu, iv] : probes)
    s.sensors.push_back({"p", {(iu + 0.5) * 0.05, (iv + 0.5) * 0.05, 0.85}, {0, 0, 1}});
  const Results r = Engine(s).compute();
  const auto& wp = r.face(Face::workplane);
  double worst_probe = 0;
  for (std::size_t k = 0; k < probes.size(); ++k) {
    const auto [iu, iv] = probes[k];
    const double t = wp.indirect_lux[static_cast<std::size_t>(iv * wp.grid.nu + iu)];
    const double g = r.sensors[3 + k].indirect_lux;
    std::printf("  texel (%3d,%2d): interpolated %.2f lx, point gather %.2f lx (%+.2f %%)\n", iu, iv, t, g, 100 * (t / g - 1));
    worst_probe = std::max(worst_probe, std::fabs(t / g - 1));
  }
  EXPECT_LT(worst_probe, 0.02);
  const double mean = face_indirect_mean(r, Face::workplane);
  // No patch blocks: a block edge would be one step between neighbouring texels worth the
  // change over a whole patch (5 texels here, ~5x the largest step, which is the true
  // gradient). The second difference along u (a kink of the bilinear interpolation at a node)
  // stays below 1 % of the mean.
  double step = 0, kink = 0;
  for (int iv = 0; iv < wp.grid.nv; ++iv)
    for (int iu = 1; iu + 1 < wp.grid.nu; ++iu) {
      const std::size_t i = static_cast<std::size_t>(iv * wp.grid.nu + iu);
      const double d0 = wp.indirect_lux[i] - wp.indirect_lux[i - 1], d1 = wp.indirect_lux[i + 1] - wp.indirect_lux[i];
      step = std::max(step, std::fabs(d1));
      if (iu >= 5 && iu + 6 < wp.grid.nu) kink = std::max(kink, std::fabs(d1 - d0));
    }
  std::printf("  workplane indirect mean %.2f lx, largest neighbour step %.3f lx, largest kink %.3f lx\n", mean, step, kink);
  EXPECT_LT(kink, 0.01 * mean);
  EXPECT_LT(step, 0.03 * mean);
  // The desk sensor lies on the texel centre (60, 40) of the working plane.
  const float texel = wp.indirect_lux[static_cast<std::size_t>(40 * wp.grid.nu + 60)];
  EXPECT_NEAR(r.sensors[0].indirect_lux, texel, 0.01 * texel);
  // A sensor facing +x in mid-room sees the wall x1 and part of everything else: not the desk value.
  EXPECT_GT(r.sensors[1].indirect_lux, 0.0);
  EXPECT_GT(std::fabs(r.sensors[1].indirect_lux - r.sensors[0].indirect_lux), 0.02 * r.sensors[0].indirect_lux);
  // A sensor on wall_x0 matches that wall's texel at the same place.
  const auto& w = r.face(Face::wall_x0);
  const float wt = w.indirect_lux[static_cast<std::size_t>(30 * w.grid.nu + 40)];  // centre (2.025, 1.525)
  EXPECT_NEAR(r.sensors[2].indirect_lux, wt, 0.01 * wt);
}

TEST_F(RadiosityDevice, ConvergesAsThePatchSizeHalves) {
  std::vector<std::array<double, 7>> means;
  for (double ps : {0.8, 0.4, 0.2}) {
    Scene s = room_scene(5.0, 3.5, 2.8, 0.8, {{1.2, 1.0, 2.5}}, 5000, 0.1, ps);
    s.reflectance.ceiling = 0.8;
    s.reflectance.walls = 0.5;
    s.reflectance.floor = 0.2;
    const Results r = Engine(s).compute();
    std::array<double, 7> m{};
    for (std::size_t f = 0; f < 7; ++f) m[f] = face_indirect_mean(r, static_cast<Face>(f));
    means.push_back(m);
  }
  double d1 = 0, d2 = 0;
  for (std::size_t f = 0; f < 7; ++f) {
    d1 = std::max(d1, std::fabs(means[1][f] - means[0][f]) / means[2][f]);
    d2 = std::max(d2, std::fabs(means[2][f] - means[1][f]) / means[2][f]);
  }
  std::printf("  face-mean change 0.8 -> 0.4: %.4f, 0.4 -> 0.2: %.4f\n", d1, d2);
  EXPECT_LT(d2, d1);
  EXPECT_LT(d2, 0.01);
}

// ---- floor cavity (Basic Method), by hand -----------------------------------------------------

TEST_F(RadiosityDevice, FloorCavityReflectanceByHandAtTheEngine) {
  // Contract: floor 0.2, walls 0.5, depth 0.8 m, 8 x 6 m -> 0.190.
  const double L = 8, W = 6, d = 0.8, rf = 0.2, rw = 0.5;
  const double A0 = L * W, A2 = 2 * (L + W) * d;
  const double f01 = detail::parallel_rectangles_ff({0, L}, {0, W}, {0, L}, {0, W}, d);
  const double f02 = 1 - f01, f21 = A0 * f02 / A2, f22 = 1 - 2 * f21;
  // Phi1 = f01 + rw f21 Phi2;  Phi2 = f02 + rf f02 Phi1 + rw f22 Phi2  (f12 = f02)
  const double phi2 = (f02 + rf * f02 * f01) / (1 - rw * f22 - rw * f21 * rf * f02);
  const double phi1 = f01 + rw * f21 * phi2;
  const double by_hand = rf * f01 * phi1 + rw * f21 * phi2;
  EXPECT_NEAR(by_hand, 0.190, 5e-4);

  Scene s = room_scene(L, W, 3.0, d, {{4, 3, 2.7}}, 5000, 0.2, 0.5);
  s.indirect = IndirectMode::basic;
  s.reflectance.ceiling = 0.7;
  s.reflectance.walls = rw;
  s.reflectance.floor = rf;
  const Results b = Engine(s).compute();
  EXPECT_NEAR(b.reflectance_used.at("workplane"), by_hand, 1e-9);
  EXPECT_DOUBLE_EQ(b.reflectance_used.at("floor"), rf);
  // The radiosity mode reports the same derived working-plane value and uses the floor's own.
  s.indirect = IndirectMode::radiosity;
  const Results r = Engine(s).compute();
  EXPECT_NEAR(r.reflectance_used.at("workplane"), by_hand, 1e-9);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("floor"), rf);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("ceiling"), 0.7);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("walls"), rw);
  EXPECT_DOUBLE_EQ(r.reflectance_used.at("frieze"), rw);
  // Without a floor value the radiosity floor takes the working plane's.
  s.reflectance.floor.reset();
  s.reflectance.workplane = 0.25;
  EXPECT_DOUBLE_EQ(Engine(s).compute().reflectance_used.at("floor"), 0.25);
}

// ---- timing harness (printed) -----------------------------------------------------------------

TEST_F(RadiosityDevice, TimingOfTheBenchScene) {
  using Clock = std::chrono::steady_clock;
  const std::string path = std::string(LUXGRID_SOURCE_DIR) + "/bench/office8.json";
  Scene s = load_scene(path);
  s.indirect = IndirectMode::radiosity;
  const auto t0 = Clock::now();
  Engine e(s);
  const double setup_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  Results r = e.compute();  // warm-up
  std::vector<double> total, solve, gather;
  for (int i = 0; i < 7; ++i) {
    Vec3 p = s.luminaires[0].position;
    p[0] += (i % 2) ? 0.01 : 0.0;
    const auto t1 = Clock::now();
    e.set_luminaire_pose(0, p, s.luminaires[0].rotation_deg);
    r = e.compute();
    total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
    solve.push_back(r.timing.solve_ms);
    gather.push_back(r.timing.indirect_ms);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  s.indirect = IndirectMode::basic;
  Engine eb(s);
  eb.compute();
  std::vector<double> basic;
  for (int i = 0; i < 7; ++i) {
    const auto t1 = Clock::now();
    eb.compute();
    basic.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t1).count());
  }
  std::printf("  office8 radiosity: engine setup %.0f ms; update total %.1f ms (solve %.1f, gather %.1f); basic update %.1f ms\n",
              setup_ms, median(total), median(solve), median(gather), median(basic));

  // Solver comparison on the same room and direct field.
  const auto grids = make_face_grids(s.room, s.workplane_height, s.texel_size);
  detail::RadiosityReflectances rr{0.4, 0.8, 0.55, 0.55};
  detail::RadiositySolver solver(runtime(), grids, s.room, s.workplane_height, *s.luminaire_plane_height, s.patch_size, rr, {});
  std::printf("  geometry stage: %zu patches, %zu gather points; total %.0f ms (exchange kernel %.0f ms, gather operator %.0f ms), raw closure defect %.2e\n",
              solver.model().patches.size(), solver.gather_point_count(), solver.precompute_ms(), solver.exchange_ms(),
              solver.gather_operator_ms(), solver.raw_closure_defect());
  std::vector<float> direct;
  for (const auto& f : r.faces) direct.insert(direct.end(), f.direct_lux.begin(), f.direct_lux.end());
  for (auto kind : {detail::RadSolver::conjugate_gradients, detail::RadSolver::gauss_seidel, detail::RadSolver::jacobi}) {
    detail::RadiosityRun run;
    solver.run(direct, run, kind);
    solver.run(direct, run, kind);
    const char* name = kind == detail::RadSolver::conjugate_gradients ? "PCG" : (kind == detail::RadSolver::gauss_seidel ? "Gauss-Seidel" : "Jacobi");
    std::printf("  %-12s %3d iterations, relative residual %.2e, solve %.2f ms, gather %.2f ms\n", name,
                run.solve.iterations, run.solve.relative_residual, run.solve.milliseconds, run.gather_ms);
    EXPECT_LT(run.solve.relative_residual, 1e-6);
  }
}

}  // namespace
