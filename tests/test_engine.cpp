// The whole compute path (scene -> kernels -> Basic Method -> Results) against closed forms.
#include <gtest/gtest.h>

#include <luxgrid/luxgrid.hpp>

#include <cmath>
#include <memory>

#include "support/device_fixture.hpp"
#include "support/isotropic.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

std::shared_ptr<const Photometry> isotropic_lm(double lumens) { return test::isotropic(lumens); }

// CIE 171:2006 test case 5.8: an empty 4 m cube, an isotropic 10 000 lm point source at its
// centre, every surface of reflectance rho, the working plane at the floor. Every surface then
// receives the same indirect illuminance E = rho Phi / (A (1 - rho)) with A = 96 m2 (a uniform
// enclosure: the interreflected flux Phi rho / (1 - rho) spreads evenly).
Scene cie_cube(double rho) {
  Scene s;
  s.name = "cie171-5.8";
  s.room = {4.0, 4.0, 4.0};
  s.workplane_height = 0.0;
  s.luminaire_plane_height = 2.0;
  s.reflectance.ceiling = rho;
  s.reflectance.frieze = rho;
  s.reflectance.walls = rho;
  s.reflectance.workplane = rho;
  s.texel_size = 0.1;
  LuminaireSpec l;
  l.photometry_path = "isotropic";
  l.photometry = isotropic_lm(10000.0);
  l.position = {2.0, 2.0, 2.0};
  s.luminaires.push_back(l);
  return s;
}

class EnginePath : public test::DeviceTest {};

// An EULUMDAT file with Isym 3 (symmetric to the C90-C270 plane), Mc = 24, gamma 0 and 180, one
// 1000 lm lamp set: the stored planes C270, C285 .. C345, C0 are dark, and C15 .. C90 carry
// 100 cd/klm, i.e. 100 cd. All its light goes to the +y side of the luminaire.
std::string isym3_plus_y_ldt() {
  std::string s = "luxgrid test\n1\n3\n24\n15\n2\n0\nreport\nluminaire\nnumber\nfile.ldt\ndate\n";
  s += "600\n300\n50\n0\n0\n0\n0\n0\n0\n100\n57.6\n1\n0\n1\n";  // lines 13 .. 26
  s += "1\nLED\n1000\n3000\n1B\n20\n";  // lamp set 1
  for (int i = 0; i < 10; ++i) s += "0.5\n";   // direct ratios
  for (int i = 0; i < 24; ++i) s += std::to_string(15 * i) + "\n";
  s += "0\n180\n";
  for (int k = 18; k <= 30; ++k) {  // stored planes 3 Mc/4 .. 3 Mc/4 + Mc/2, modulo Mc
    const int c = (15 * k) % 360;
    const char* cd = c > 0 && c <= 90 ? "100\n" : "0\n";
    s += std::string(cd) + cd;
  }
  return s;
}

TEST_F(EnginePath, Isym3LightLandsOnTheSideTheFileMeasured) {
  // A black 4 x 4 x 3 m room, the luminaire at (2, 1, 1.5), unrotated (luminaire frame = room
  // frame, C90 along +y). Every direction towards wall_y1 (y = 4) has C between
  // atan2(3, 2) = 56.3 and 123.7 degrees, inside the 100 cd plateau C15 .. C165, so that wall
  // receives 100 cd times its solid angle. Seen from a point at distance d = 3 in front of its
  // centre, a 2a x 2b rectangle (a = 2, b = 1.5) subtends
  //   4 asin(a b / sqrt((a^2 + d^2)(b^2 + d^2))) = 4 asin(3 / sqrt(13 * 11.25)) = 1.0027477 sr,
  // so wall_y1 gets 100.27477 lm. Wall_y0 (y = 0) lies wholly on the dark -y side: 0 lm. The
  // walls x0 and x1 are mirror images about x = 2 (I(C) = I(180 - C)). All 575.9587 lm
  // (100 cd * 165 deg * 2, see test_photometry_written) land on the six faces.
  auto lid = std::make_shared<const Photometry>(parse_ldt(isym3_plus_y_ldt(), "isym3.ldt"));
  ASSERT_DOUBLE_EQ(lid->intensity_cd(90, 60), 100.0);
  ASSERT_EQ(lid->intensity_cd(270, 60), 0.0);
  Scene s = cie_cube(0.0);
  s.room = {4.0, 4.0, 3.0};
  s.luminaire_plane_height = 1.5;
  s.luminaires[0].photometry_path = "isym3.ldt";
  s.luminaires[0].photometry = lid;
  s.luminaires[0].position = {2.0, 1.0, 1.5};
  // The bilinear wedge C0 .. C15 puts kinks across the floor, ceiling and x walls; at 0.1 m
  // texels their midpoint sums overshoot by 0.18 %, at 0.05 m by 0.006 % (converging as h^2).
  s.texel_size = 0.05;
  Engine engine(s);
  const Results r = engine.compute();
  const double wall_y1 = 400.0 * std::asin(3.0 / std::sqrt(13.0 * 11.25));
  EXPECT_NEAR(wall_y1, 100.27477, 1e-5);
  EXPECT_NEAR(r.face(Face::wall_y1).direct_flux_lm, wall_y1, 1e-4 * wall_y1);
  EXPECT_EQ(r.face(Face::wall_y0).direct_flux_lm, 0.0);
  EXPECT_NEAR(r.face(Face::wall_x0).direct_flux_lm, r.face(Face::wall_x1).direct_flux_lm,
              1e-3 * r.face(Face::wall_x1).direct_flux_lm);
  EXPECT_GT(r.face(Face::wall_x1).direct_flux_lm, 10.0);
  double faces = 0;
  for (std::size_t f = 0; f < 6; ++f) faces += r.faces[f].direct_flux_lm;
  const double total = 100.0 * 165.0 * k_pi / 90.0;
  EXPECT_NEAR(faces, total, 1e-3 * total);
  EXPECT_NEAR(r.luminaire_lumens, total, 1e-9 * total);
}

TEST_F(EnginePath, Cie171Case5_8TableValues) {
  // CIE 171 Table 20, as printed: rho = 0.05 -> 5.48 lx, rho = 0.95 -> 1979 lx.
  struct Row {
    double rho, lux, printed_step;
  };
  for (const Row& row : {Row{0.05, 5.48, 0.01}, Row{0.95, 1979.0, 1.0}}) {
    Engine engine(cie_cube(row.rho));
    const Results r = engine.compute();
    for (Surface s : {Surface::ceiling, Surface::frieze, Surface::walls, Surface::workplane}) {
      EXPECT_NEAR(r.surface(s).indirect_lux, row.lux, 0.5 * row.printed_step) << surface_name(s) << " rho " << row.rho;
    }
  }
}

TEST_F(EnginePath, Cie171Case5_8ClosedFormAcrossReflectances) {
  for (double rho : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    Engine engine(cie_cube(rho));
    const Results r = engine.compute();
    const double expected = rho * 10000.0 / (96.0 * (1.0 - rho));
    for (Surface s : k_all_surfaces) {
      EXPECT_NEAR(r.surface(s).indirect_lux, expected, 2e-4 * expected) << surface_name(s) << " rho " << rho;
    }
    // Each face receives Phi/6 directly: 10000 / 6 / 16 m2 = 104.17 lx on average.
    EXPECT_NEAR(r.face(Face::ceiling).direct_flux_lm, 10000.0 / 6.0, 10000.0 / 6.0 * 2e-4);
    EXPECT_NEAR(r.luminaire_lumens, 10000.0, 1e-6);
  }
}

TEST_F(EnginePath, BlackRoomHasNoIndirectAndBandsSumToTheLumens) {
  Scene s = cie_cube(0.0);
  s.room = {6.0, 4.0, 3.0};
  s.workplane_height = 0.85;
  s.luminaire_plane_height = 2.5;
  s.luminaires[0].position = {1.7, 2.9, 2.5};
  Engine engine(s);
  const Results r = engine.compute();
  double bands = 0;
  for (Surface j : k_all_surfaces) {
    EXPECT_EQ(r.surface(j).indirect_lux, 0.0);
    EXPECT_EQ(r.surface(j).total_flux_lm, r.surface(j).direct_flux_lm);
    bands += r.surface(j).direct_flux_lm;
  }
  EXPECT_NEAR(bands, 10000.0, 10.0);  // contract identity, 0.1 %
  double faces = 0;
  for (std::size_t f = 0; f < 6; ++f) faces += r.faces[f].direct_flux_lm;
  EXPECT_NEAR(faces, 10000.0, 10.0);
  for (const auto& f : r.faces)
    for (float v : f.indirect_lux) EXPECT_EQ(v, 0.0f);
}

TEST_F(EnginePath, MaintenanceFactorScalesIlluminanceNotUtilance) {
  Scene s = cie_cube(0.5);
  const Results full = Engine(s).compute();
  s.maintenance_factor = 0.8;
  const Results maintained = Engine(s).compute();
  EXPECT_NEAR(maintained.workplane.mean_lux, 0.8 * full.workplane.mean_lux, 1e-9 * full.workplane.mean_lux + 1e-4);
  EXPECT_NEAR(maintained.surface(Surface::walls).total_flux_lm, 0.8 * full.surface(Surface::walls).total_flux_lm, 1e-3);
  EXPECT_DOUBLE_EQ(maintained.utilance, full.utilance);
  // Utilance = workplane total flux / lumens (initial): in the uniform cube Phi/6 / (1 - rho).
  EXPECT_NEAR(full.utilance, (1.0 / 6.0) / (1.0 - 0.5), 2e-4);
}

TEST_F(EnginePath, DirectOnlyGivesZeroIndirect) {
  EngineOptions o;
  o.direct_only = true;
  Engine engine(cie_cube(0.7), o);
  const Results r = engine.compute();
  EXPECT_EQ(r.indirect_mode, "none");
  for (Surface j : k_all_surfaces) {
    EXPECT_EQ(r.surface(j).indirect_lux, 0.0);
    EXPECT_EQ(r.surface(j).mean_lux, r.surface(j).direct_lux);
  }
}

TEST_F(EnginePath, ZeroAreaFriezeStaysWithZeroFigures) {
  Scene s = cie_cube(0.5);
  s.luminaire_plane_height = 4.0;  // luminaires at ceiling height: no frieze
  s.luminaires[0].position = {2.0, 2.0, 3.95};
  const Results r = Engine(s).compute();
  const SurfaceResult& f = r.surface(Surface::frieze);
  EXPECT_EQ(f.area_m2, 0.0);
  EXPECT_EQ(f.direct_flux_lm, 0.0);
  EXPECT_EQ(f.total_flux_lm, 0.0);
  EXPECT_EQ(f.indirect_lux, 0.0);
  // A closed enclosure of uniform rho: the interreflected flux is Phi rho / (1 - rho) in all
  // (closure of the three remaining surfaces), whatever the split of the direct flux.
  double interreflected = 0;
  for (Surface j : k_all_surfaces) interreflected += r.surface(j).indirect_lux * r.surface(j).area_m2;
  EXPECT_NEAR(interreflected, 10000.0 * 0.5 / 0.5, 10.0);
}

TEST_F(EnginePath, SensorsTakeTheOffsetOfTheirBand) {
  Scene s = cie_cube(0.6);
  s.reflectance.ceiling = 0.8;  // non-uniform, so the bands differ
  s.reflectance.workplane = 0.2;
  s.sensors = {{"ceiling", {1.0, 1.0, 4.0}, {0, 0, -1}},
               {"frieze", {0.0, 1.0, 3.0}, {1, 0, 0}},
               {"walls", {1.0, 4.0, 1.0}, {0, -1, 0}},
               {"floor", {3.0, 3.0, 0.0}, {0, 0, 1}},
               {"air", {2.0, 1.0, 1.0}, {0, 1, 0}}};
  const Results r = Engine(s).compute();
  ASSERT_EQ(r.sensors.size(), 5u);
  EXPECT_EQ(r.sensors[0].indirect_lux, static_cast<float>(r.surface(Surface::ceiling).indirect_lux));
  EXPECT_EQ(r.sensors[1].indirect_lux, static_cast<float>(r.surface(Surface::frieze).indirect_lux));
  EXPECT_EQ(r.sensors[2].indirect_lux, static_cast<float>(r.surface(Surface::walls).indirect_lux));
  EXPECT_EQ(r.sensors[3].indirect_lux, static_cast<float>(r.surface(Surface::workplane).indirect_lux));
  EXPECT_EQ(r.sensors[4].indirect_lux, static_cast<float>(r.surface(Surface::workplane).indirect_lux));
  // The floor sensor 2 m below and sqrt(2) m aside: E = I cos^3(gamma) / h^2, tan(gamma) = sqrt(2)/2.
  const double cd = 10000.0 / (4 * k_pi);
  const double cos_g = 2.0 / std::sqrt(6.0);
  EXPECT_NEAR(r.sensors[3].direct_lux, cd * cos_g * cos_g * cos_g / 4.0, 1e-4 * cd / 4.0);
}

TEST_F(EnginePath, MovingALuminaireIsCheapAndValidated) {
  Engine engine(cie_cube(0.5));
  const Results a = engine.compute();
  engine.set_luminaire_pose(0, {1.0, 3.0, 2.0}, {0, 0, 0});
  const Results b = engine.compute();
  EXPECT_NE(a.face(Face::floor).direct_lux[0], b.face(Face::floor).direct_lux[0]);
  EXPECT_NEAR(b.surface(Surface::workplane).direct_flux_lm + b.surface(Surface::walls).direct_flux_lm +
                  b.surface(Surface::frieze).direct_flux_lm + b.surface(Surface::ceiling).direct_flux_lm,
              10000.0, 10.0);
  EXPECT_THROW(engine.set_luminaire_pose(0, {1.0, 3.0, 4.5}, {0, 0, 0}), InputError);
  EXPECT_THROW(engine.set_luminaire_pose(3, {1.0, 3.0, 2.0}, {0, 0, 0}), InputError);
  // A refused update leaves the engine as it was.
  const Results c = engine.compute();
  EXPECT_EQ(c.face(Face::floor).direct_lux[0], b.face(Face::floor).direct_lux[0]);
}

// The incremental direct stage (engine.cpp, run_direct): a move recomputes one luminaire's
// contribution and sums them all in scene order, so the result depends only on the poses. The
// reference is a fresh engine built at the same poses: every texel, flux and sensor must agree
// bit for bit, and so must the Basic Method's figures, which are a function of them.
TEST_F(EnginePath, MovingOneOfSeveralLuminairesEqualsAFreshEngine) {
  Scene s = cie_cube(0.5);
  s.luminaires[0].position = {1.0, 1.0, 2.0};
  for (const Vec3 p : {Vec3{3.0, 1.0, 2.0}, Vec3{2.0, 3.0, 2.0}}) {
    LuminaireSpec l = s.luminaires[0];
    l.position = p;
    s.luminaires.push_back(l);
  }
  Sensor probe;
  probe.name = "desk";
  probe.position = {2.5, 1.5, 0.0};
  probe.normal = {0, 0, 1};
  s.sensors.push_back(probe);
  Engine dragged(s);
  const Results before = dragged.compute();
  Scene moved = s;
  moved.luminaires[2].position = {2.5, 2.5, 2.0};
  dragged.set_luminaire_pose(2, moved.luminaires[2].position, moved.luminaires[2].rotation_deg);
  const Results after = dragged.compute(), fresh = Engine(moved).compute();
  for (std::size_t f = 0; f < k_face_count; ++f) EXPECT_EQ(after.faces[f].direct_lux, fresh.faces[f].direct_lux) << f;
  EXPECT_EQ(after.sensors[0].direct_lux, fresh.sensors[0].direct_lux);
  EXPECT_EQ(after.surface(Surface::walls).total_flux_lm, fresh.surface(Surface::walls).total_flux_lm);
  EXPECT_NE(after.face(Face::floor).direct_lux, before.face(Face::floor).direct_lux);
  // Three isotropic 10 000 lm sources in a closed cube: every lumen lands on a face (0.1 %).
  double direct = 0;
  for (std::size_t j = 0; j < k_surface_count; ++j) direct += after.surfaces[j].direct_flux_lm;
  EXPECT_NEAR(direct, 30000.0, 30.0);
}

TEST_F(EnginePath, RadiosityPatchBudgetIsCheckedBeforeAllocation) {
  Scene s = cie_cube(0.5);
  s.room = {20.0, 15.0, 4.0};
  s.luminaires[0].position = {10.0, 7.0, 2.0};
  s.indirect = IndirectMode::radiosity;
  s.patch_size = 0.01;  // 6.4 million patches: the dense matrices alone would need 3e14 bytes
  EngineOptions dense;
  dense.exchange = RadiosityExchange::dense;
  try {
    Engine engine(s, dense);
    FAIL() << "an absurd patch count must be refused by the dense exchange";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cie171-5.8: /patch_size: 0.01 m gives "), std::string::npos) << msg;
    const std::size_t at = msg.find("use patch_size >= ");
    ASSERT_NE(at, std::string::npos) << msg;
    const double suggested = std::stod(msg.substr(at + 18));
    // Recount independently of the engine: 2 L W faces, wall rows cut at 2.0 m (the planes are
    // 0 and 2 here: workplane 0, luminaire plane 2), the texel rule ceil(a / p - 1e-6).
    auto cells = [](double a, double p) { return std::max(1.0, std::ceil(a / p - 1e-6)); };
    auto count = [&](double p) {
      const double rows = cells(2.0, p) + cells(2.0, p);
      return 2 * cells(20, p) * cells(15, p) + 2 * rows * (cells(20, p) + cells(15, p));
    };
    EXPECT_LE(count(suggested), 8192.0);
    EXPECT_GT(count(suggested * 0.99), 8192.0);
  }
}

// The hierarchical exchange (automatic above 8192 patches) has its own budget, checked before
// anything is allocated: a 60 x 40 m floor at 5 cm patches is 2.16 million patches (floor and
// ceiling 1200 x 800 each, walls 200 m x 60 rows), over its 2 million. The suggestion must fit.
TEST(EngineValidation, HierarchicalPatchBudgetIsCheckedBeforeAllocation) {
  Scene s = cie_cube(0.5);
  s.room = {60.0, 40.0, 3.0};
  s.luminaires[0].position = {30.0, 20.0, 2.0};
  s.indirect = IndirectMode::radiosity;
  s.texel_size = 0.05;
  s.patch_size = 0.05;
  EngineOptions options;
  options.device = "no-such-device-anywhere";  // refused before the device is looked up
  try {
    Engine engine(s, options);
    FAIL() << "2.16 million patches must be refused";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cie171-5.8: /patch_size: 0.05 m gives 2160000 patches"), std::string::npos) << msg;
    EXPECT_NE(msg.find("hierarchical exchange handles at most 2000000"), std::string::npos) << msg;
    const std::size_t at = msg.find("use patch_size >= ");
    ASSERT_NE(at, std::string::npos) << msg;
    // Whole texels: 0.1 m patches (2 texels) give 540 000 patches, within the budget.
    EXPECT_LE(std::stod(msg.substr(at + 18)), 0.1);
  }
}

// An invalid scene is refused before any device work: with a device spec that matches no
// device, the error still names the scene's JSON pointer, not the device.
TEST(EngineValidation, BadSceneFailsBeforeTheDeviceIsOpened) {
  EngineOptions options;
  options.device = "no-such-device-anywhere";
  Scene s = cie_cube(0.5);
  s.texel_size = -1.0;
  try {
    Engine engine(s, options);
    FAIL() << "a negative texel size must be refused";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("/texel_size"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("--device"), std::string::npos) << msg;
  }
  s = cie_cube(0.5);
  s.room = {20.0, 15.0, 4.0};
  s.luminaires[0].position = {10.0, 7.0, 2.0};
  s.indirect = IndirectMode::radiosity;
  s.patch_size = 0.01;
  options.exchange = RadiosityExchange::dense;
  try {
    Engine engine(s, options);
    FAIL() << "the patch budget must be checked before the device";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/patch_size"), std::string::npos) << e.what();
  }
  // The same valid scene reaches the device lookup, which then fails on the spec.
  try {
    Engine engine(cie_cube(0.5), options);
    FAIL() << "no device matches the spec";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--device"), std::string::npos) << e.what();
  }
}

// The solver report: the Basic Method's 4 x 4 LU solve leaves only rounding in its residual;
// the radiosity PCG stops below the contract's 1e-6, and its patch count is the texel rule's
// count over the cube's faces (6 faces of 4 x 4 m at 0.5 m: 6 * 8 * 8 = 384; the wall rows are
// cut at the luminaire plane z = 2, which is a patch boundary anyway).
TEST_F(EnginePath, SolverReportsItsResidualAndIterations) {
  Scene s = cie_cube(0.5);
  {
    Engine engine(s);
    const Results r = engine.compute();
    EXPECT_EQ(r.solver.method, "basic-lu");
    EXPECT_LT(r.solver.relative_residual, 1e-12);
    EXPECT_TRUE(r.solver.converged);
    EXPECT_TRUE(r.warnings.empty());
  }
  s.indirect = IndirectMode::radiosity;
  s.patch_size = 0.5;
  {
    Engine engine(s);
    const Results r = engine.compute();
    EXPECT_EQ(r.solver.method, "radiosity-pcg");
    EXPECT_EQ(r.solver.patches, 384u);
    EXPECT_GT(r.solver.iterations, 0);
    EXPECT_LT(r.solver.relative_residual, 1e-6);
    EXPECT_EQ(r.solver.tolerance, 1e-6);
    EXPECT_TRUE(r.solver.converged);
    EXPECT_TRUE(r.warnings.empty());
  }
  EngineOptions direct_only;
  direct_only.direct_only = true;
  Engine engine(s, direct_only);
  EXPECT_EQ(engine.compute().solver.method, "none");
}

// A sweep's step: the poses and fluxes of a scene of the same geometry give the numbers a fresh
// engine of that scene gives; a scene of another geometry is refused and changes nothing.
TEST_F(EnginePath, SetLuminairesFromASceneOfTheSameGeometry) {
  Scene s = cie_cube(0.5);
  Engine engine(s);
  Scene moved = s;
  moved.luminaires[0].position = {1.5, 2.5, 2.0};  // same z: the implied luminaire plane stays
  moved.luminaires[0].multiplier = 0.5;
  engine.set_luminaires_from(moved);
  const Results a = engine.compute(), b = Engine(moved).compute();
  EXPECT_EQ(a.workplane.mean_lux, b.workplane.mean_lux);
  EXPECT_EQ(a.surface(Surface::ceiling).total_flux_lm, b.surface(Surface::ceiling).total_flux_lm);
  Scene other = moved;
  other.reflectance.walls = 0.3;
  EXPECT_THROW(engine.set_luminaires_from(other), InputError);
  EXPECT_EQ(engine.compute().workplane.mean_lux, a.workplane.mean_lux);
  // The check is against the geometry the engine was built for: a pose that moves the implied
  // luminaire plane (no luminaire_plane_height in the scene) leaves the engine's bands where
  // they were, so a scene whose plane is the new mean z is another geometry.
  Scene implied = cie_cube(0.5);
  implied.luminaire_plane_height.reset();
  Engine e2(implied);
  Scene higher = implied;
  higher.luminaires[0].position[2] = 2.5;
  e2.set_luminaire_pose(0, higher.luminaires[0].position, higher.luminaires[0].rotation_deg);
  EXPECT_NE(scene_geometry_key(higher), e2.geometry_key());
  EXPECT_THROW(e2.set_luminaires_from(higher), InputError);
}

}  // namespace
}  // namespace luxgrid
