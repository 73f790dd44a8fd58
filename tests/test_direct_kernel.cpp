// Kernel-level tests of the direct stage against independent references.
#include <gtest/gtest.h>

#include <luxgrid/photometry.hpp>
#include <luxgrid/results.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "host/direct/direct_engine.hpp"
#include "host/direct/direct_reference.hpp"
#include "support/device_fixture.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

std::vector<double> range(double a, double b, double step) {
  std::vector<double> v;
  const int n = static_cast<int>(std::lround((b - a) / step));
  for (int i = 0; i <= n; ++i) v.push_back(a + step * i);
  return v;
}

// I(C, gamma) sampled on a grid; `f` in candela.
template <class F>
Photometry table(const std::vector<double>& c, const std::vector<double>& g, F f) {
  std::vector<double> cd;
  for (double ci : c)
    for (double gi : g) cd.push_back(f(ci, gi));
  return photometry_from_table(c, g, cd, "test-table");
}

Photometry isotropic(double cd) {
  return table({0.0}, {0.0, 90.0, 180.0}, [&](double, double) { return cd; });
}

// I = 1000 cos(gamma) on the lower hemisphere (CIE 171 test case 5.2).
Photometry cosine_lobe(double i0) {
  return table({0.0}, range(0, 180, 0.5), [&](double, double g) { return g <= 90 ? i0 * std::cos(g * k_pi / 180) : 0.0; });
}

// I = 500 (1 + cos C) cos(gamma): bright toward C = 0, dark toward C = 180.
Photometry asymmetric() {
  return table(range(0, 360, 5), range(0, 180, 2.5), [](double c, double g) {
    return g <= 90 ? 500.0 * (1.0 + std::cos(c * k_pi / 180)) * std::cos(g * k_pi / 180) : 0.0;
  });
}

// A distribution on an irregular grid with an uplight part, like real files mixing steps.
Photometry irregular() {
  std::vector<double> c = {0, 10, 22.5, 45, 60, 90, 135, 180, 200, 270, 300, 330, 360};
  std::vector<double> g = {0, 2.5, 5, 10, 15, 25, 35, 45, 55, 60, 65, 70, 75, 80, 85, 87.5, 90, 100, 120, 150, 180};
  return table(c, g, [](double ci, double gi) {
    return 300.0 + 200.0 * std::cos(gi * k_pi / 90) + 80.0 * std::sin(ci * k_pi / 120) * std::sin(gi * k_pi / 180);
  });
}

struct RoomSetup {
  Room room;
  double workplane = 0.85;
  double luminaire_plane = 2.6;
  double texel = 0.1;
  std::vector<const Photometry*> lids;
  std::vector<detail::LuminaireInstance> luminaires;
};

std::vector<detail::ReferenceLuminaire> reference_of(const RoomSetup& s) {
  std::vector<detail::ReferenceLuminaire> r;
  for (const auto& l : s.luminaires) r.push_back({s.lids[static_cast<std::size_t>(l.lid)], l.position, l.rotation_deg, l.candela_scale});
  return r;
}

class DirectKernel : public test::DeviceTest {
 protected:
  detail::DirectRun run(const RoomSetup& s, const std::vector<Sensor>& sensors = {}) {
    grids_ = make_face_grids(s.room, s.workplane, s.texel);
    detail::DirectEngine engine(runtime(), grids_, s.workplane, s.luminaire_plane, s.lids, s.luminaires.size());
    engine.set_luminaires(s.luminaires);
    engine.set_sensors(sensors);
    detail::DirectRun out;
    engine.run(out);
    return out;
  }
  // Runs `s` on every device path (image or buffer LID table, scalar or float8 kernel) that
  // this device offers, and hands each run to `check` with a trace naming the path.
  template <class Check>
  void for_each_kernel_path(const RoomSetup& s, const Check& check) {
    grids_ = make_face_grids(s.room, s.workplane, s.texel);
    for (bool image : {false, true}) {
      for (bool vector : {false, true}) {
        if (image && !runtime().info().image_support) continue;
        detail::DirectEngine engine(runtime(), grids_, s.workplane, s.luminaire_plane, s.lids, s.luminaires.size(),
                                    {image, vector});
        ASSERT_EQ(engine.lid_in_image(), image);
        ASSERT_EQ(engine.uses_vector_kernel(), vector);
        engine.set_luminaires(s.luminaires);
        detail::DirectRun out;
        engine.run(out);
        SCOPED_TRACE(std::string(image ? "image" : "buffer") + (vector ? " float8" : " scalar"));
        check(out);
      }
    }
  }
  std::array<FaceGrid, k_face_count> grids_;
};

double face_flux_sum(const detail::DirectRun& r) {
  double sum = 0;
  for (int f = 0; f < 6; ++f) sum += r.channel_flux_lm[static_cast<std::size_t>(f)];
  return sum;
}

// CIE 171:2006 test case 5.2: I = 1000 cos(gamma) cd, 3 m above a plane. With theta = gamma,
// E = I(gamma) cos(gamma) / r^2 = 1000 cos^4(gamma) / 9. Solving the table values for the
// horizontal offset d (tan gamma = d / 3) gives, to within millimetres, the points of a 0.5 m grid: A (0,0), B (0.5,0),
// C (1,0), D (1.5,0), E (0.5,0.5), F (1,0.5), G (1.5,0.5), H (1,1), I (1.5,1), J (1.5,1.5).
struct CiePoint {
  const char* name;
  double dx, dy, lux;
};
const CiePoint k_cie_5_2[] = {{"A", 0, 0, 111.11},   {"B", 0.5, 0, 105.21}, {"C", 1, 0, 90.02},   {"D", 1.5, 0, 71.11},
                              {"E", 0.5, 0.5, 99.73}, {"F", 1, 0.5, 85.64}, {"G", 1.5, 0.5, 68.06}, {"H", 1, 1, 74.36},
                              {"I", 1.5, 1, 59.98},  {"J", 1.5, 1.5, 49.39}};

TEST_F(DirectKernel, Cie171Case5_2AtSensorsAndTexelCentres) {
  const Photometry lobe = cosine_lobe(1000);
  RoomSetup s;
  s.room = {6.0, 6.0, 4.0};
  s.workplane = 0.0;
  s.luminaire_plane = 3.0;
  s.texel = 0.1;
  s.lids = {&lobe};
  // At (3.05, 3.05, 3) the floor texel centres (0.05 + 0.1 k) fall on the 0.5 m grid.
  const Vec3 source{3.05, 3.05, 3.0};
  s.luminaires = {{source, {0, 0, 0}, 1.0, 0}};
  std::vector<Sensor> sensors;
  for (const auto& p : k_cie_5_2) sensors.push_back({p.name, {source[0] + p.dx, source[1] + p.dy, 0.0}, {0, 0, 1}});
  const auto out = run(s, sensors);
  const FaceGrid& floor = grids_[0];
  // The closed form E(d) = 1000 cos^4(gamma) / 9 at horizontal offset (x, y) from the foot point.
  const auto closed_form = [](double x, double y) {
    const double c2 = 9.0 / (9.0 + x * x + y * y);  // cos^2 gamma
    return 1000.0 * c2 * c2 / 9.0;
  };
  double worst_sensor = 0, worst_texel = 0;
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const auto& p = k_cie_5_2[i];
    // Point values against the closed form: float and the bilinear lookup of the tabulated
    // cosine lobe reach 1e-5 (measured worst 9.9e-6).
    EXPECT_NEAR(out.sensor_lux[i], closed_form(p.dx, p.dy), 2e-5 * p.lux) << "sensor " << p.name;
    // Against CIE 171's printed table: it is printed to 0.01 lx, and its points lie within
    // millimetres of the 0.5 m grid (B and C differ from the closed form at 0.5 m and 1 m by
    // 2.3e-4), so 3e-4.
    EXPECT_NEAR(out.sensor_lux[i], p.lux, 3e-4 * p.lux) << "sensor " << p.name;
    worst_sensor = std::max(worst_sensor, std::fabs(out.sensor_lux[i] - closed_form(p.dx, p.dy)) / p.lux);
    // A texel is its cell mean: the 0.1 m cell centred on the point, integrated by a converged
    // 64 x 64 midpoint rule of the closed form (error ~1e-9 relative).
    const int iu = static_cast<int>(std::lround((source[0] + p.dx - 0.05) / 0.1));
    const int iv = static_cast<int>(std::lround((source[1] + p.dy - 0.05) / 0.1));
    const float texel = out.direct_lux[static_cast<std::size_t>(iv * floor.nu + iu)];
    double mean = 0;
    const int n = 64;
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) mean += closed_form(p.dx - 0.05 + (k + 0.5) * 0.1 / n, p.dy - 0.05 + (j + 0.5) * 0.1 / n);
    mean /= n * n;
    // The far-field rule corrects the geometric term to second order, not the intensity's own
    // curvature: measured worst 9.3e-5 here, so 2e-4.
    EXPECT_NEAR(texel, mean, 2e-4 * mean) << "texel at point " << p.name;
    worst_texel = std::max(worst_texel, std::fabs(texel - mean) / mean);
  }
  std::printf("CIE 171 5.2: worst relative error %.2e at sensors, %.2e of texels against their cell mean\n", worst_sensor,
              worst_texel);
}

// CIE 171 test case 5.4-style conservation: all flux lands on the six faces of a closed room.
TEST_F(DirectKernel, FaceFluxesSumToTheLuminaireFlux) {
  const Photometry iso = isotropic(1000.0 / (4 * k_pi));  // 1000 lm
  const Photometry asym = asymmetric();
  const Photometry irr = irregular();
  const double asym_lm = integrate_flux(asym).total_lm;
  const double irr_lm = integrate_flux(irr).total_lm;
  struct Case {
    const Photometry* p;
    double lm;
    Vec3 pos, rot;
  };
  const Case cases[] = {
      {&iso, 1000.0, {3.0, 2.0, 2.6}, {0, 0, 0}},
      {&iso, 1000.0, {0.05, 1.3, 1.7}, {0, 0, 0}},   // 5 cm from wall_x0
      {&iso, 1000.0, {5.2, 3.97, 2.95}, {0, 0, 0}},  // 3 cm from wall_y1, 5 cm below the ceiling
      {&asym, asym_lm, {1.1, 2.9, 2.2}, {0, 0, 37}},
      {&asym, asym_lm, {4.0, 0.05, 2.5}, {30, 20, 45}},  // 5 cm from wall_y0, tilted
      {&irr, irr_lm, {2.5, 1.5, 1.2}, {80, -10, 10}},
  };
  for (const auto& c : cases) {
    RoomSetup s;
    s.room = {6.0, 4.0, 3.0};
    s.texel = 0.05;
    s.workplane = 0.85;
    s.luminaire_plane = std::max(0.9, c.pos[2]);
    s.lids = {c.p};
    s.luminaires = {{c.pos, c.rot, 1.0, 0}};
    const auto out = run(s);
    const double total = face_flux_sum(out);
    EXPECT_NEAR(total, c.lm, 0.001 * c.lm) << "source at " << c.pos[0] << "," << c.pos[1] << "," << c.pos[2];
    // Contract identity: ceiling + frieze + walls + workplane = luminaire lumens.
    const double bands = out.channel_flux_lm[LG_FACE_CEILING] + out.channel_flux_lm[LG_CHANNEL_FRIEZE] +
                         out.channel_flux_lm[LG_CHANNEL_WALLS] + out.channel_flux_lm[LG_FACE_WORKPLANE];
    EXPECT_NEAR(bands, c.lm, 0.001 * c.lm);
    // The device reduction equals the host sum of its own texels times cell area.
    double wp = 0;
    const FaceGrid& g = grids_[LG_FACE_WORKPLANE];
    const std::size_t first = out.direct_lux.size() - g.texel_count();
    for (std::size_t i = first; i < out.direct_lux.size(); ++i) wp += out.direct_lux[i] * g.cell_area_m2();
    EXPECT_NEAR(out.channel_flux_lm[LG_FACE_WORKPLANE], wp, 1e-4 * c.lm);
  }
}

// A source millimetres from a face (the scene's minimum is 0.5 mm). For an isotropic source a
// cell's mean is I times the cell's solid angle over its area, and a rectangle's solid angle
// from a point at height h has the closed form sum over corners of atan(xy / (h r)). Each of
// the 5 x 5 ceiling texels around the foot point must match it, and all faces together must
// receive the lumens.
TEST_F(DirectKernel, NearFieldHoldsAtMillimetres) {
  const double cd = 1000.0 / (4 * k_pi);
  const Photometry iso = isotropic(cd);
  const auto solid_angle = [](double x0, double x1, double y0, double y1, double h) {
    const auto corner = [h](double x, double y) { return std::atan(x * y / (h * std::sqrt(x * x + y * y + h * h))); };
    return corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
  };
  double worst = 0;
  for (double d_mm : {1.0, 2.0, 5.0}) {
    const double d = d_mm * 1e-3;
    RoomSetup s;
    s.room = {5.0, 3.0, 3.0};
    s.texel = 0.05;
    s.lids.push_back(&iso);  // (a braced list here trips GCC 12's false -Wnonnull)
    const Vec3 p{1.225, 0.925, 3.0 - d};  // under the centre of ceiling texel (24, 18)
    s.luminaire_plane = p[2];
    s.luminaires = {{p, {0, 0, 0}, 1.0, 0}};
    const auto out = run(s);
    EXPECT_NEAR(face_flux_sum(out), 1000.0, 1.0) << d_mm << " mm";
    const FaceGrid& ceiling = grids_[LG_FACE_CEILING];
    std::size_t first = 0;
    for (int f = 0; f < LG_FACE_CEILING; ++f) first += grids_[static_cast<std::size_t>(f)].texel_count();
    for (int iv = 16; iv <= 20; ++iv) {
      for (int iu = 22; iu <= 26; ++iu) {
        const double x0 = iu * 0.05 - p[0], y0 = iv * 0.05 - p[1];
        const double mean = cd * solid_angle(x0, x0 + 0.05, y0, y0 + 0.05, d) / (0.05 * 0.05);
        const float texel = out.direct_lux[first + static_cast<std::size_t>(iv * ceiling.nu + iu)];
        EXPECT_NEAR(texel, mean, 1e-3 * mean) << d_mm << " mm, texel " << iu << "," << iv;
        worst = std::max(worst, std::fabs(texel - mean) / mean);
      }
    }
  }
  std::printf("near field at 1-5 mm: worst relative error of the 25 texels %.2e\n", worst);
}

// For an isotropic source the flux on a face is I times its solid angle, which has a closed
// form (sum over corners of atan(xy / (h r))). Check the ceiling of a room exactly.
TEST_F(DirectKernel, CeilingFluxMatchesTheClosedFormSolidAngle) {
  const double cd = 100.0;
  const Photometry iso = isotropic(cd);
  RoomSetup s;
  s.room = {5.0, 3.0, 3.0};
  s.texel = 0.05;
  s.lids = {&iso};
  const Vec3 p{1.2, 0.9, 2.8};
  s.luminaire_plane = 2.8;
  s.luminaires = {{p, {0, 0, 0}, 1.0, 0}};
  const auto out = run(s);
  const double h = 3.0 - p[2];
  auto corner = [&](double x, double y) { return std::atan(x * y / (h * std::sqrt(x * x + y * y + h * h))); };
  const double x0 = -p[0], x1 = 5.0 - p[0], y0 = -p[1], y1 = 3.0 - p[1];
  const double omega = corner(x1, y1) - corner(x0, y1) - corner(x1, y0) + corner(x0, y0);
  EXPECT_NEAR(out.channel_flux_lm[LG_FACE_CEILING], cd * omega, 5e-4 * cd * omega);
}

TEST_F(DirectKernel, RotationAboutZPutsC0OnPlusY) {
  const Photometry asym = asymmetric();
  RoomSetup s;
  s.room = {4.0, 4.0, 3.0};
  s.workplane = 0.0;
  s.luminaire_plane = 2.0;
  s.lids = {&asym};
  s.luminaires = {{{2.0, 2.0, 2.0}, {0, 0, 90}, 1.0, 0}};
  // Points 1 m from the foot point, on the floor 2 m below: gamma = atan(1/2) for all four.
  const std::vector<Sensor> sensors = {{"+y", {2, 3, 0}, {0, 0, 1}}, {"-y", {2, 1, 0}, {0, 0, 1}},
                                       {"+x", {3, 2, 0}, {0, 0, 1}}, {"-x", {1, 2, 0}, {0, 0, 1}}};
  const auto out = run(s, sensors);
  // Rz(90) turns local +x (C = 0) to room +y and local +y (C = 90) to room -x, so
  // +y sees C = 0 (1 + cos 0 = 2), -y sees C = 180 (0), +x and -x see C = 270 / 90 (1).
  // The expected values use the table's own bilinear value at gamma = atan(1/2) (the 2.5 degree
  // grid is 2.4e-4 below the analytic cosine there); C = 0, 90, 180, 270 are grid nodes.
  const double g = std::atan(0.5);
  const double r2 = 5.0;
  const double e_c90 = asym.intensity_cd(90.0, g * 180.0 / k_pi) * std::cos(g) / r2;
  EXPECT_NEAR(e_c90, 500.0 * std::cos(g) * std::cos(g) / r2, 3e-4 * e_c90);
  EXPECT_NEAR(out.sensor_lux[0], 2 * e_c90, 1e-4 * e_c90);
  EXPECT_NEAR(out.sensor_lux[1], 0.0, 1e-4 * e_c90);
  EXPECT_NEAR(out.sensor_lux[2], e_c90, 1e-4 * e_c90);
  EXPECT_NEAR(out.sensor_lux[3], e_c90, 1e-4 * e_c90);
}

// Port checks: host/direct/direct_reference.cpp is the kernel's own rule in double, so these
// prove that the float device code matches its algorithm, not that the algorithm is right.
// The independent reference is tests/test_cell_mean_reference.cpp.
void expect_matches_reference(const detail::DirectRun& out, const std::vector<double>& ref, double tolerance) {
  ASSERT_EQ(out.direct_lux.size(), ref.size());
  double max = 0;
  for (double v : ref) max = std::max(max, v);
  double worst = 0;
  std::size_t worst_i = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (ref[i] <= 0.01 * max) continue;
    const double rel = std::fabs(out.direct_lux[i] - ref[i]) / ref[i];
    if (rel > worst) {
      worst = rel;
      worst_i = i;
    }
  }
  EXPECT_LT(worst, tolerance) << "texel " << worst_i << ": device " << out.direct_lux[worst_i] << " reference " << ref[worst_i];
}

TEST_F(DirectKernel, GeneralRotationPortCheckVsDoubleHost) {
  const Photometry asym = asymmetric();
  RoomSetup s;
  s.room = {6.0, 4.0, 3.0};
  s.texel = 0.1;
  s.lids = {&asym};
  s.luminaires = {{{2.2, 1.7, 2.4}, {30, 20, 45}, 1.0, 0}};
  const auto out = run(s);
  expect_matches_reference(out, detail::reference_direct_lux(grids_, reference_of(s)), 1e-4);
}

TEST_F(DirectKernel, RandomScenesPortCheckVsDoubleHost) {
  const Photometry asym = asymmetric();
  const Photometry irr = irregular();
  const Photometry lobe = cosine_lobe(800);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int scene = 0; scene < 3; ++scene) {
    RoomSetup s;
    s.room = {3.0 + 5 * unit(rng), 2.5 + 4 * unit(rng), 2.5 + 1.5 * unit(rng)};
    s.texel = 0.08 + 0.1 * unit(rng);
    s.workplane = 0.75;
    s.lids = {&asym, &irr, &lobe};
    const int n = 1 + scene * 3;
    double zsum = 0;
    for (int k = 0; k < n; ++k) {
      const Vec3 pos{s.room.length * (0.05 + 0.9 * unit(rng)), s.room.width * (0.05 + 0.9 * unit(rng)),
                     s.workplane + 0.2 + (s.room.height - s.workplane - 0.3) * unit(rng)};
      zsum += pos[2];
      s.luminaires.push_back({pos, {360 * unit(rng) - 180, 90 * unit(rng) - 45, 360 * unit(rng)}, 0.5 + unit(rng), k % 3});
    }
    s.luminaire_plane = zsum / n;
    const auto out = run(s);
    expect_matches_reference(out, detail::reference_direct_lux(grids_, reference_of(s)), 1e-4);
  }
}

// Every device path (image or buffer LID table, scalar or float8 kernel) on this device, so a
// GPU's path is exercised even where CI has only a CPU.
TEST_F(DirectKernel, EveryKernelPathPortCheckVsDoubleHost) {
  const Photometry asym = asymmetric();
  const Photometry irr = irregular();
  RoomSetup s;
  s.room = {5.0, 3.5, 2.8};
  s.texel = 0.07;
  s.lids = {&asym, &irr};
  s.luminaires = {{{1.2, 1.1, 2.5}, {10, 0, 20}, 1.0, 0}, {{3.9, 0.3, 1.9}, {0, 30, 0}, 1.3, 1},
                  {{2.5, 3.2, 2.7}, {0, 0, 0}, 0.7, 0}};
  grids_ = make_face_grids(s.room, s.workplane, s.texel);
  const auto ref = detail::reference_direct_lux(grids_, reference_of(s));
  for_each_kernel_path(s, [&](const detail::DirectRun& out) { expect_matches_reference(out, ref, 1e-4); });
}

// Tables that do not cover the sphere: every kernel path must be dark outside the measured gamma
// range exactly where the model is (no ramp past the last measured angle).
TEST_F(DirectKernel, MeasuredGammaRangeIsDarkOutsideOnEveryPath) {
  // Down only, bright at 90 (500 - 3 g cd, so 230 cd at the horizon), and up only from 90.
  const Photometry down = table(range(0, 360, 15), range(0, 90, 7.5),
                                [](double c, double g) { return 500.0 - 3.0 * g + 40.0 * std::cos(c * k_pi / 180); });
  const Photometry up = table({0.0}, {90, 100, 120, 150, 180}, [](double, double g) { return 100.0 + g; });
  RoomSetup s;
  s.room = {5.0, 3.5, 2.8};
  s.texel = 0.07;
  s.lids = {&down, &up};
  // Unrotated at 1.9 m, so every ceiling direction has gamma > 90, plus one tilted copy whose
  // edge crosses the walls obliquely, and an uplight.
  s.luminaires = {{{1.2, 1.1, 1.9}, {0, 0, 0}, 1.0, 0}, {{3.9, 2.3, 1.6}, {0, 25, 10}, 1.0, 0},
                  {{2.5, 1.7, 1.2}, {0, 0, 0}, 1.0, 1}};
  grids_ = make_face_grids(s.room, s.workplane, s.texel);
  const auto ref = detail::reference_direct_lux(grids_, reference_of(s));
  for_each_kernel_path(s, [&](const detail::DirectRun& out) { expect_matches_reference(out, ref, 1e-4); });
  // The downlight alone, unrotated: nothing reaches the ceiling, and the six faces receive the
  // table's own flux (integrated over 0..90 only).
  s.luminaires = {{{1.2, 1.1, 1.9}, {0, 0, 0}, 1.0, 0}};
  s.texel = 0.05;
  const auto out = run(s);
  EXPECT_EQ(out.channel_flux_lm[static_cast<std::size_t>(Face::ceiling)], 0.0);
  // By hand: the cos C term sums to 0 over the planes, and 2 pi integral_0^{pi/2}
  // (500 - 3 (180/pi) g) sin g dg = 2 pi (500 - 540/pi) = 1000 pi - 1080 = 2061.5927 lm.
  const double lumens = integrate_flux(down).total_lm;
  EXPECT_NEAR(lumens, 1000.0 * k_pi - 1080.0, 1e-9);
  EXPECT_EQ(integrate_flux(down).upward_lm, 0.0);
  EXPECT_NEAR(face_flux_sum(out), lumens, 1e-3 * lumens);
}

TEST_F(DirectKernel, BitIdenticalRunToRun) {
  const Photometry irr = irregular();
  RoomSetup s;
  s.room = {6.0, 4.0, 3.0};
  s.texel = 0.05;
  s.lids = {&irr};
  s.luminaires = {{{1.5, 1.0, 2.6}, {0, 0, 0}, 1.0, 0}, {{4.5, 3.0, 2.6}, {0, 10, 30}, 2.0, 0}};
  const auto a = run(s);
  const auto b = run(s);
  ASSERT_EQ(a.direct_lux.size(), b.direct_lux.size());
  EXPECT_EQ(std::memcmp(a.direct_lux.data(), b.direct_lux.data(), a.direct_lux.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(a.channel_flux_lm.data(), b.channel_flux_lm.data(), sizeof(a.channel_flux_lm)), 0);
}

TEST_F(DirectKernel, SensorMatchesHostPointReferenceWithAnyNormal) {
  const Photometry irr = irregular();
  RoomSetup s;
  s.room = {6.0, 4.0, 3.0};
  s.lids = {&irr};
  s.luminaires = {{{1.5, 1.0, 2.6}, {10, 20, 30}, 1.5, 0}, {{4.5, 3.0, 2.2}, {0, 0, 0}, 1.0, 0}};
  std::vector<Sensor> sensors;
  std::mt19937 rng(7);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 20; ++i) {
    Vec3 n{gauss(rng), gauss(rng), gauss(rng)};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto& c : n) c /= len;
    sensors.push_back({"s", {0.3 + 5.4 * (i % 5) / 4.0, 0.3 + 3.4 * (i / 5) / 3.0, 0.5 + 0.1 * i}, n});
  }
  const auto out = run(s, sensors);
  const auto ref = reference_of(s);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const double e = detail::reference_point_lux(sensors[i].position, sensors[i].normal, ref);
    EXPECT_NEAR(out.sensor_lux[i], e, 1e-4 * std::max(e, 1.0)) << "sensor " << i;
  }
}

TEST_F(DirectKernel, PortCheckHostFloatScalarLoopVsDevice) {
  const Photometry irr = irregular();
  RoomSetup s;
  s.room = {6.0, 4.0, 3.0};
  s.texel = 0.1;
  s.lids = {&irr};
  s.luminaires = {{{1.5, 1.0, 2.6}, {0, 0, 0}, 1.0, 0}, {{4.5, 3.0, 2.6}, {0, 10, 30}, 2.0, 0}};
  grids_ = make_face_grids(s.room, s.workplane, s.texel);
  detail::DirectEngine engine(runtime(), grids_, s.workplane, s.luminaire_plane, s.lids, 2);
  engine.set_luminaires(s.luminaires);
  detail::DirectRun out;
  engine.run(out);
  const auto scalar = detail::scalar_direct_lux(engine.face_table(), engine.device_luminaires(), engine.atlas());
  std::vector<double> as_double(scalar.begin(), scalar.end());
  expect_matches_reference(out, as_double, 1e-5);
}


// Luminous openings through both far kernels, against the same rule in float on the host (a
// port check: tests/test_opening_reference.cpp checks the rule itself): a box and a cylinder,
// each a list of quadrature points in distance bands with their parts' shares.
TEST_F(DirectKernel, OpeningsPortCheckHostFloatScalarLoopVsDevice) {
  Photometry box = irregular(), cyl = irregular();
  box.luminous_opening_m = {0.3, 0.9, 0.1, {}};     // width, length, height: a box
  cyl.luminous_opening_m = {-0.25, -0.25, 0.3, {}};  // round with a height: a cylinder
  const Room room{6.0, 4.0, 3.0};
  grids_ = make_face_grids(room, 0.85, 0.2);
  const std::vector<detail::LuminaireInstance> lums = {
      {{1.5, 1.0, 2.6}, {0, 0, 20}, 1.0, 0, detail::make_opening_emitters(box)},
      {{4.5, 3.0, 2.5}, {0, 10, 30}, 2.0, 1, detail::make_opening_emitters(cyl)}};
  std::size_t entries = 0;
  for (const auto& l : lums) entries += detail::device_entry_count(l.opening.get());
  std::vector<double> twin;  // the same tables and entries on both paths: computed once
  for (const bool vector : {false, true}) {
    detail::DirectPathOverride path;
    path.vector_kernel = vector;
    detail::DirectEngine engine(runtime(), grids_, 0.85, 2.6, {&box, &cyl}, entries, path);
    engine.set_luminaires(lums);
    ASSERT_EQ(engine.device_luminaires().size(), entries);
    detail::DirectRun out;
    engine.run(out);
    if (twin.empty()) {
      const auto scalar = detail::scalar_direct_lux(engine.face_table(), engine.device_luminaires(), engine.atlas());
      twin.assign(scalar.begin(), scalar.end());
    }
    SCOPED_TRACE(vector ? "vector kernel" : "scalar kernel");
    expect_matches_reference(out, twin, 1e-4);
  }
}

}  // namespace
}  // namespace luxgrid
