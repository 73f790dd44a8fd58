// EN 12464-1 design checks (contract, "Calculation areas, cylindrical illuminance and glare"):
// the grid rule against values computed by hand, cylindrical illuminance and the modelling
// ratio of a point source against their closed forms, the radiosity gather of Ez against the
// definition (the mean of vertical illuminances over every azimuth), UGR of a hand-built
// observer, and the compliance table.
#include <gtest/gtest.h>

#include <luxgrid/areas.hpp>
#include <luxgrid/luxgrid.hpp>

#include <cmath>
#include <memory>

#include "support/device_fixture.hpp"
#include "support/isotropic.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// The grid rule, p = 0.2 * 5^log10(d) and the odd cell count nearest s / p.

TEST(GridRule, SpacingByHand) {
  EXPECT_DOUBLE_EQ(grid_spacing_m(1.0), 0.2);                    // 5^0 = 1
  EXPECT_NEAR(grid_spacing_m(10.0), 1.0, 1e-12);                 // 5^1
  EXPECT_NEAR(grid_spacing_m(100.0), 5.0, 1e-12);                // 5^2
  EXPECT_DOUBLE_EQ(grid_spacing_m(1000.0), 10.0);                // 0.2 * 125 = 25, capped at 10 m
  // d = 6: 5^0.7781513 = e^(0.7781513 * 1.6094379) = e^1.2523861 = 3.4986813.
  EXPECT_NEAR(grid_spacing_m(6.0), 0.6997363, 1e-7);
  // d = 1.6: 5^0.2041200 = e^0.3285184 = 1.3889088.
  EXPECT_NEAR(grid_spacing_m(1.6), 0.2777818, 1e-7);
}

TEST(GridRule, OddCellCountsByHand) {
  EXPECT_EQ(grid_cells(6.0, 0.6997363), 9);  // 8.575: 9 is nearer than 7
  EXPECT_EQ(grid_cells(4.0, 0.6997363), 5);  // 5.716: 5 (0.72 away) rather than 7
  EXPECT_EQ(grid_cells(1.6, 0.2777818), 5);  // 5.760
  EXPECT_EQ(grid_cells(0.8, 0.2777818), 3);  // 2.880
  EXPECT_EQ(grid_cells(2.0, 1.0), 3);        // 2: halfway between 1 and 3, the finer
  EXPECT_EQ(grid_cells(4.0, 1.0), 5);        // 4: halfway between 3 and 5
  EXPECT_EQ(grid_cells(0.4, 1.0), 1);        // at least one cell
  EXPECT_EQ(grid_cells(6.1, 1.0), 7);
}

TEST(GridRule, SurroundingRelationOfEn12464) {
  EXPECT_EQ(surrounding_required_em(1000), 500);
  EXPECT_EQ(surrounding_required_em(750), 500);
  EXPECT_EQ(surrounding_required_em(500), 300);
  EXPECT_EQ(surrounding_required_em(400), 200);
  EXPECT_EQ(surrounding_required_em(300), 200);
  EXPECT_EQ(surrounding_required_em(200), 150);
  EXPECT_EQ(surrounding_required_em(150), 150);
  EXPECT_EQ(surrounding_required_em(100), 100);
}

Scene box_room(double length, double width, double height) {
  Scene s;
  s.name = "design";
  s.room = {length, width, height};
  s.reflectance.ceiling = 0.0;
  s.reflectance.walls = 0.0;
  s.reflectance.workplane = 0.0;
  s.texel_size = 0.25;
  LuminaireSpec l;
  l.photometry_path = "isotropic";
  l.photometry = test::isotropic(1000.0);
  l.position = {length / 2, width / 2, height - 0.5};
  s.luminaires.push_back(l);
  return s;
}

TEST(AreaGrids, DeskAndItsSurroundingByHand) {
  Scene s = box_room(6.0, 4.0, 3.0);
  CalculationArea desk;
  desk.name = "desk";
  desk.task = true;
  desk.rect = std::array<double, 4>{1.0, 0.6, 2.6, 1.4};
  desk.height = 0.75;
  const AreaGrid g = area_grid(s, desk);
  EXPECT_EQ(g.nx, 5);
  EXPECT_EQ(g.ny, 3);
  ASSERT_EQ(g.points.size(), 15u);
  EXPECT_NEAR(g.points[0][0], 1.0 + 0.16, 1e-12);  // 1.6 / 5 = 0.32 m cells
  EXPECT_NEAR(g.points[0][1], 0.6 + 0.4 / 3.0, 1e-12);
  // The band: 0.5 m around the desk, over [0.5, 3.1] x [0.1, 1.9] (2.6 x 1.8 m): d = 2.6 gives
  // p = 0.2 * e^(0.4149733 * 1.6094379) = 0.3900173, 2.6 / p = 6.67 -> 7 cells of 0.3714 m and 1.8 / p =
  // 4.62 -> 5 of 0.36 m. 15 of the 35 centres lie on the desk; the farthest of the others, the
  // corners (0.686, 0.28) and the like, are sqrt(0.314^2 + 0.32^2) = 0.448 m from it: 20 kept.
  const AreaGrid b = surrounding_grid(s, desk);
  EXPECT_EQ(b.nx, 7);
  EXPECT_EQ(b.ny, 5);
  EXPECT_NEAR(b.spacing_m, 0.3900173, 1e-7);
  EXPECT_EQ(b.points.size(), 20u);
  // A border of 0.5 m on the whole 6 x 4 room: 5 x 3 m, d = 5, p = 0.2 * 5^0.69897 = 0.616,
  // 8.1 -> 9 and 4.87 -> 5 cells.
  CalculationArea room;
  room.name = "room";
  room.outline = {{0, 0}, {6, 0}, {6, 4}, {0, 4}};
  room.border = 0.5;
  const AreaGrid r = area_grid(s, room);
  EXPECT_EQ(r.nx, 9);
  EXPECT_EQ(r.ny, 5);
  EXPECT_EQ(r.points.size(), 45u);
  for (const Vec2& p : r.points) {
    EXPECT_GE(p[0], 0.5);
    EXPECT_LE(p[0], 5.5);
  }
}

TEST(AreaGrids, PointsInsideAnObstacleAreDroppedAndADeskTopKeepsItsOwn) {
  Scene s = box_room(6.0, 4.0, 3.0);
  s.indirect = IndirectMode::radiosity;
  Obstacle cabinet;
  cabinet.name = "cabinet";
  cabinet.position = {1.0, 2.0, 0.0};
  cabinet.size = {2.0, 4.0, 2.0};  // covers x in [0, 2]
  s.obstacles.push_back(cabinet);
  CalculationArea a;
  a.name = "floor";
  a.rect = std::array<double, 4>{0.0, 0.0, 6.0, 4.0};
  a.height = 0.85;
  const AreaGrid g = area_grid(s, a);  // 9 x 5 cells of 0.667 m: x centres 0.33, 1.0, 1.67 inside
  EXPECT_EQ(g.points.size(), 45u - 3u * 5u);
  CalculationArea top;
  top.name = "top";
  top.rect = std::array<double, 4>{0.2, 0.2, 1.8, 3.8};
  top.height = 2.0;  // on the cabinet's top face: on its boundary, not inside
  EXPECT_EQ(area_grid(s, top).points.size(), static_cast<std::size_t>(area_grid(s, top).nx * area_grid(s, top).ny));
}

// ---------------------------------------------------------------------------------------------
// Device: cylindrical illuminance and the modelling ratio against closed forms.

class DesignChecks : public test::DeviceTest {};

// An isotropic 1000 lm source, I = 1000 / 4 pi cd, at S = (2, 2, 2.5) in a black room, direct
// light only. A point P at height z with r = S - P, horizontal distance h and height difference
// dz: E_h = I dz / r^3, and light arriving at angle theta from the vertical (sin theta = h / r)
// counts E_n sin(theta) / pi, so E_z = I h / (pi r^3) and the modelling ratio is h / (pi dz).
TEST_F(DesignChecks, CylindricalIlluminanceOfAPointSourceIsItsClosedForm) {
  Scene s = box_room(4.0, 4.0, 3.0);
  CalculationArea a;
  a.name = "a";
  a.rect = std::array<double, 4>{0.4, 0.6, 1.6, 1.4};
  a.height = 0.75;
  a.ez_height = 1.2;
  s.areas.push_back(a);
  EngineOptions o;
  o.direct_only = true;
  Engine engine(s, o);
  const Results r = engine.compute();
  ASSERT_EQ(r.areas.size(), 1u);
  const AreaResult& ar = r.areas[0];
  ASSERT_GT(ar.points.size(), 1u);
  const double I = 1000.0 / (4.0 * k_pi);
  double ratio_sum = 0.0, ez_sum = 0.0;
  for (std::size_t k = 0; k < ar.points.size(); ++k) {
    const double dx = 2.0 - ar.points[k][0], dy = 2.0 - ar.points[k][1];
    const double h = std::hypot(dx, dy);
    const auto at = [&](double z, double& eh, double& ez) {
      const double dz = 2.5 - z, r = std::sqrt(h * h + dz * dz);
      eh = I * dz / (r * r * r);
      ez = I * h / (k_pi * r * r * r);
    };
    double eh_low = 0, ez_low = 0, eh = 0, ez = 0;
    at(0.75, eh_low, ez_low);
    at(1.2, eh, ez);
    EXPECT_NEAR(ar.E_lux[k], eh_low, 1e-4 * eh_low) << k;
    EXPECT_NEAR(ar.Ez_lux[k], ez, 1e-4 * ez) << k;
    EXPECT_NEAR(ar.Eh_lux[k], eh, 1e-4 * eh) << k;
    ratio_sum += h / (k_pi * (2.5 - 1.2));
    ez_sum += ez;
  }
  const double n = static_cast<double>(ar.points.size());
  EXPECT_NEAR(ar.modelling, ratio_sum / n, 1e-4 * ratio_sum / n);
  EXPECT_NEAR(ar.Ez, ez_sum / n, 1e-4 * ez_sum / n);
  EXPECT_NEAR(ar.U0z, ar.Ez_min / ar.Ez, 1e-12);
}

// The definition of cylindrical illuminance is the mean of the vertical illuminances over every
// azimuth: (1 / 2 pi) int max(0, cos(phi - phi_w)) dphi sin(theta) = sin(theta) / pi. The
// vertical sensors use Lambert's exact point-to-rectangle factor, the Ez point the cylinder's
// own quadrature: the indirect parts must agree (the radiosity gather of both).
void expect_ez_is_the_mean_of_vertical_values(Scene s, const Vec3& p) {
  CalculationArea a;
  a.name = "probe";
  // 1 cm square: p = 0.2 * 5^-2 = 0.008 m, 1.25 cells -> one point at its centre.
  a.rect = std::array<double, 4>{p[0] - 0.005, p[1] - 0.005, p[0] + 0.005, p[1] + 0.005};
  a.height = 0.75;
  a.ez_height = p[2];
  s.areas.push_back(a);
  const int n_az = 240;
  for (int k = 0; k < n_az; ++k) {
    const double t = 2.0 * k_pi * (k + 0.5) / n_az;
    s.sensors.push_back({"v" + std::to_string(k), p, {std::cos(t), std::sin(t), 0.0}});
  }
  Engine engine(s);
  const Results r = engine.compute();
  ASSERT_EQ(r.areas[0].points.size(), 1u);
  double direct = 0.0, indirect = 0.0;
  for (const SensorResult& v : r.sensors) {
    direct += v.direct_lux / n_az;
    indirect += v.indirect_lux / n_az;
  }
  const double ez = r.areas[0].Ez_lux[0];
  ASSERT_GT(indirect, 1.0);
  // The direct part of the Ez point against the mean of vertical direct values (midpoint rule
  // over 240 azimuths, kinks only where the source crosses a plane's horizon: ~1e-4).
  const double ez_direct_closed = [&] {
    const LuminaireSpec& l = s.luminaires[0];
    const double I = 1000.0 / (4.0 * k_pi) * s.maintenance_factor;
    const double dx = l.position[0] - p[0], dy = l.position[1] - p[1], dz = l.position[2] - p[2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    return I * std::hypot(dx, dy) / (k_pi * r2 * std::sqrt(r2));
  }();
  EXPECT_NEAR(direct, ez_direct_closed, 1e-4 * ez_direct_closed);  // measured 1.1e-5
  // Indirect: the cylinder's midpoint rule (2 to 16 per side on the box path, 2 to 8 on the
  // device) against Lambert's formula for the planes.
  EXPECT_NEAR(ez - ez_direct_closed, indirect, 2e-3 * indirect);  // measured 6.5e-4 (box), 9.5e-4 (obstacle)
}

TEST_F(DesignChecks, RadiosityGatherOfEzMatchesTheMeanOfVerticalPlanesInTheBox) {
  Scene s = box_room(5.0, 4.0, 3.0);
  s.indirect = IndirectMode::radiosity;
  s.reflectance = {0.7, std::nullopt, 0.5, std::nullopt, 0.2};
  s.patch_size = 0.5;
  expect_ez_is_the_mean_of_vertical_values(s, {1.5, 1.2, 1.2});
}

TEST_F(DesignChecks, RadiosityGatherOfEzMatchesTheMeanOfVerticalPlanesWithAnObstacle) {
  Scene s = box_room(5.0, 4.0, 3.0);
  s.indirect = IndirectMode::radiosity;
  s.reflectance = {0.7, std::nullopt, 0.5, std::nullopt, 0.2};
  s.patch_size = 0.5;
  Obstacle desk;
  desk.name = "desk";
  desk.position = {3.5, 2.0, 0.0};
  desk.size = {1.2, 0.8, 0.75};
  desk.reflectance = {0.5, 0.3, 0.4};
  s.obstacles.push_back(desk);
  expect_ez_is_the_mean_of_vertical_values(s, {1.5, 1.2, 1.2});
}

// ---------------------------------------------------------------------------------------------
// UGR of one observer and one luminaire, by hand.

// A downlight of 1000 cd toward every direction below the horizon, 0 above, with a 0.6 x 0.6 m
// flat luminous area (IES: length along C0, width along C90).
std::shared_ptr<const Photometry> square_downlight() {
  Photometry p = photometry_from_table({0.0}, {0.0, 90.0, 90.5, 180.0}, {1000.0, 1000.0, 0.0, 0.0}, "panel");
  p.luminous_opening_m.length = 0.6;
  p.luminous_opening_m.width = 0.6;
  return std::make_shared<const Photometry>(p);
}

Scene glare_room() {
  Scene s = box_room(6.0, 4.0, 3.0);
  s.reflectance = {0.7, std::nullopt, 0.5, 0.2, std::nullopt};
  s.maintenance_factor = 0.8;
  s.luminaires[0].photometry = square_downlight();
  s.luminaires[0].photometry_path = "panel";
  s.luminaires[0].position = {3.0, 2.0, 2.2};
  s.luminaires[0].point_source = true;
  return s;
}

// The eye at (1, 2, 1.2) looking along +x: the luminaire's centre is R = 2 ahead, H = 1 above,
// T = 0 aside, so p = 2.86 (CIE 117 Table 4.1 at H/R = 0.5, T/R = 0). Toward the eye,
// cos(gamma) = 1 / sqrt(5): A_p = 0.36 / sqrt(5) = 0.160997 m^2, L = 1000 / A_p =
// 6211.18 cd/m^2, omega = A_p / 5 = 0.0321994 sr, and L^2 omega / p^2 = 1000^2 / (A_p 5 p^2)
// = 151 879.9. In basic mode the background is the working plane's indirect offset (contract),
// initial: Lb = E_ind / (pi MF).
TEST_F(DesignChecks, UgrOfOneLuminaireByHand) {
  Scene s = glare_room();
  s.observers.push_back({"eye", {1.0, 2.0, 1.2}, 0.0});
  s.observers.push_back({"scan", {1.0, 2.0, 1.2}, std::nullopt});
  s.observers.push_back({"away", {1.0, 2.0, 1.2}, 180.0});
  Engine engine(s);
  const Results r = engine.compute();
  ASSERT_EQ(r.observers.size(), 3u);
  const ObserverResult& o = r.observers[0];
  ASSERT_EQ(o.terms.size(), 1u);
  const UgrTerm& t = o.terms[0];
  const double ap = 0.36 / std::sqrt(5.0);
  EXPECT_NEAR(t.position_index, 2.86, 1e-12);
  EXPECT_NEAR(t.luminance_cd_m2, 1000.0 / ap, 1e-6 * 1000.0 / ap);
  EXPECT_NEAR(t.solid_angle_sr, ap / 5.0, 1e-9);
  const double term = 1e6 / (ap * 5.0 * 2.86 * 2.86);
  EXPECT_NEAR(t.term, term, 1e-6 * term);
  const double e_ind = r.surface(Surface::workplane).indirect_lux / s.maintenance_factor;
  ASSERT_GT(e_ind, 0.0);
  EXPECT_NEAR(o.background_cd_m2, e_ind / k_pi, 1e-6 * e_ind);
  ASSERT_TRUE(o.ugr);
  EXPECT_NEAR(*o.ugr, 8.0 * std::log10(0.25 / (e_ind / k_pi) * term), 1e-6);
  // Every 15 degrees: the largest is reported with its azimuth. At 15 degrees the source is
  // R = 2 cos 15 = 1.932 ahead and T = 0.518 aside (H/R = 0.518, T/R = 0.268), where CIE 117's
  // table dips below its T/R = 0 row (2.75 against 2.86), so 15 (and 345) rate higher than 0:
  // with the background unchanged, by 16 log10(p0 / p15).
  const ObserverResult& scan = r.observers[1];
  ASSERT_EQ(scan.azimuths.size(), 24u);
  ASSERT_TRUE(scan.ugr && scan.azimuths[0].second && scan.azimuths[1].second);
  EXPECT_NEAR(*scan.azimuths[0].second, *o.ugr, 1e-9);
  double worst = -1e300;
  for (const auto& [az, u] : scan.azimuths)
    if (u) worst = std::max(worst, *u);
  EXPECT_EQ(*scan.ugr, worst);
  EXPECT_TRUE(scan.azimuth_deg == 15.0 || scan.azimuth_deg == 345.0) << scan.azimuth_deg;
  // Bilinear in the table at (0.5176, 0.2679): rows T/R 0.2 and 0.3, columns H/R 0.5 and 0.6.
  const double hr = 1.0 / (2.0 * std::cos(k_pi / 12)), tr = std::tan(k_pi / 12);
  const double fh = (hr - 0.5) / 0.1, ft = (tr - 0.2) / 0.1;
  const double p15 = (1 - ft) * ((1 - fh) * 2.66 + fh * 3.18) + ft * ((1 - fh) * 2.70 + fh * 3.25);
  // The eye-to-source distance and A_p are the same at every azimuth (only the sight line turns).
  EXPECT_NEAR(*scan.azimuths[1].second - *o.ugr, 16.0 * std::log10(2.86 / p15), 1e-6);
  // Behind the eye: nothing in the field of view.
  EXPECT_TRUE(r.observers[2].terms.empty());
  EXPECT_FALSE(r.observers[2].ugr);
}

TEST_F(DesignChecks, AHiddenLuminaireDoesNotCount) {
  Scene s = glare_room();
  s.indirect = IndirectMode::radiosity;
  Obstacle screen;
  screen.name = "screen";
  screen.position = {2.0, 2.0, 0.0};
  screen.size = {0.1, 3.0, 2.0};  // between the eye (x = 1) and the luminaire (x = 3)
  screen.reflectance = {0.5, 0.5, 0.5};
  s.obstacles.push_back(screen);
  s.observers.push_back({"eye", {1.0, 2.0, 1.2}, 0.0});
  Engine engine(s);
  const Results r = engine.compute();
  EXPECT_TRUE(r.observers[0].terms.empty());
  EXPECT_FALSE(r.observers[0].ugr);
  bool said = false;
  for (const std::string& w : r.observers[0].warnings) said = said || w.find("hidden") != std::string::npos;
  EXPECT_TRUE(said);
}

// ---------------------------------------------------------------------------------------------
// Compliance.

TEST_F(DesignChecks, ComplianceItemsPassAndFailOnTheirValues) {
  Scene s = glare_room();
  CalculationArea desk;
  desk.name = "desk";
  desk.task = true;
  desk.rect = std::array<double, 4>{2.2, 1.4, 3.8, 2.6};
  desk.height = 0.75;
  desk.requirements.Em = 1.0;     // surely met
  desk.requirements.U0 = 0.99;    // not met under one downlight
  desk.requirements.UGR_L = 40.0;
  desk.requirements.Ez = 1e6;     // not met
  s.areas.push_back(desk);
  s.observers.push_back({"eye", {1.0, 2.0, 1.2}, 0.0});
  s.walls_ceiling_check = true;
  Engine engine(s);
  const Results r = engine.compute();
  std::map<std::string, ComplianceItem> by;
  for (const ComplianceItem& c : r.compliance) by[c.item] = c;
  ASSERT_TRUE(by.count("desk.Em") && by.count("desk.U0") && by.count("desk.UGR_L") && by.count("desk.Ez"));
  EXPECT_TRUE(by["desk.Em"].pass);
  EXPECT_FALSE(by["desk.U0"].pass);
  EXPECT_NEAR(*by["desk.U0"].achieved, r.areas[0].U0, 1e-12);
  EXPECT_TRUE(by["desk.UGR_L"].pass);
  EXPECT_NEAR(*by["desk.UGR_L"].achieved, *r.observers[0].ugr, 1e-12);
  EXPECT_FALSE(by["desk.Ez"].pass);
  // The task's Em of 1 lx asks the surrounding for 1 lx (EN 12464-1: 150 or less, the same).
  ASSERT_TRUE(by.count("desk.surrounding.Em"));
  EXPECT_EQ(by["desk.surrounding.Em"].required, 1.0);
  EXPECT_EQ(by["desk.surrounding.U0"].required, 0.40);
  // Walls and ceiling: the means over the wall faces (area-weighted) and over the ceiling.
  double sum = 0.0, area = 0.0;
  for (const FaceResult& f : r.faces)
    if (f.grid.name.rfind("wall_", 0) == 0) {
      sum += f.mean_lux * f.area_m2;
      area += f.area_m2;
    }
  ASSERT_TRUE(by.count("walls.Em") && by.count("ceiling.Em") && by.count("walls.U0") && by.count("ceiling.U0"));
  EXPECT_NEAR(*by["walls.Em"].achieved, sum / area, 1e-6 * sum / area);  // float cell values summed two ways
  EXPECT_EQ(by["walls.Em"].pass, sum / area >= 50.0);
  EXPECT_NEAR(*by["ceiling.Em"].achieved, r.face(Face::ceiling).mean_lux, 1e-6 * r.face(Face::ceiling).mean_lux);
  EXPECT_FALSE(r.compliant());
}

// A cabinet against wall_y1 hides the wall behind it: the wall figures leave those cells out
// (their centres have x in (2.4, 3.6) and z < 2 on the plane y = 4), which the test finds by
// their coordinates.
TEST_F(DesignChecks, WallFiguresLeaveOutCellsAnObstacleCovers) {
  Scene s = glare_room();
  s.indirect = IndirectMode::radiosity;
  s.texel_size = 0.2;
  Obstacle cabinet;
  cabinet.name = "cabinet";
  cabinet.position = {3.0, 3.7, 0.0};
  cabinet.size = {1.2, 0.6, 2.0};
  cabinet.reflectance = {0.5, 0.5, 0.5};
  s.obstacles.push_back(cabinet);
  s.walls_ceiling_check = true;
  Engine engine(s);
  const Results r = engine.compute();
  double sum = 0.0, area = 0.0, mn = 1e300, covered_max = 0.0;
  int covered = 0;
  for (const FaceResult& f : r.faces) {
    if (f.grid.name.rfind("wall_", 0) != 0) continue;
    for (int iv = 0; iv < f.grid.nv; ++iv)
      for (int iu = 0; iu < f.grid.nu; ++iu) {
        const std::size_t i = static_cast<std::size_t>(iv * f.grid.nu + iu);
        const Vec3 c = f.grid.texel_centre(iu, iv);
        if (std::fabs(c[1] - 4.0) < 1e-9 && c[0] > 2.4 && c[0] < 3.6 && c[2] < 2.0) {
          ++covered;
          covered_max = std::max(covered_max, static_cast<double>(f.total_lux(i)));
          continue;
        }
        sum += f.total_lux(i) * f.area_of(i);
        area += f.area_of(i);
        mn = std::min(mn, static_cast<double>(f.total_lux(i)));
      }
  }
  EXPECT_EQ(covered, 6 * 10);  // 1.2 m / 0.2 by 2.0 m / 0.2
  EXPECT_LT(covered_max, 1e-3 * sum / area);  // dark behind the cabinet
  std::map<std::string, ComplianceItem> by;
  for (const ComplianceItem& c : r.compliance) by[c.item] = c;
  EXPECT_NEAR(*by["walls.Em"].achieved, sum / area, 1e-6 * sum / area);
  EXPECT_NEAR(*by["walls.U0"].achieved, mn / (sum / area), 1e-6);
  EXPECT_GT(*by["walls.U0"].achieved, 0.05);
}

TEST_F(DesignChecks, UgrLimitWithoutObserversCannotPass) {
  Scene s = glare_room();
  CalculationArea desk;
  desk.name = "desk";
  desk.rect = std::array<double, 4>{2.2, 1.4, 3.8, 2.6};
  desk.requirements.UGR_L = 19.0;
  s.areas.push_back(desk);
  Engine engine(s);
  const Results r = engine.compute();
  ASSERT_EQ(r.compliance.size(), 1u);
  EXPECT_FALSE(r.compliance[0].achieved);
  EXPECT_FALSE(r.compliance[0].pass);
  EXPECT_NE(r.compliance[0].note.find("no observer"), std::string::npos);
}

}  // namespace
}  // namespace luxgrid
