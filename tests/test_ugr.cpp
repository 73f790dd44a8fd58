// The UGR core (host/direct/ugr.hpp) and the CIE 190 tabular method (<luxgrid/glare.hpp>)
// against references that share nothing with the code under test: nodes of CIE 117 Table 4.1
// read off ../shared/spec/ugr.md 3.1 by hand, the worked arithmetic of ugr.md 8.1, projected
// areas worked out by hand, the scale laws of ugr.md 1, a Lambertian panel whose table cells
// the test derives in closed form with its own loop over the array, and the published CIE 190
// table of CIE's own example luminaire.
#include <gtest/gtest.h>

#include <luxgrid/error.hpp>
#include <luxgrid/glare.hpp>
#include <luxgrid/photometry.hpp>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "host/direct/opening.hpp"
#include "host/direct/ugr.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_deg = k_pi / 180.0;

using detail::guth_position_index;

// ---- Guth position index -------------------------------------------------------------------

TEST(UgrGuthPositionIndex, NodesEqualTheTable) {
  // (H/R, T/R, value of CIE 117 Table 4.1 as printed in ugr.md 3.1)
  const struct {
    double h, t, p;
  } nodes[] = {{0.0, 0.0, 1.00},  {0.5, 0.0, 2.86},  {1.0, 0.0, 7.00},   {1.7, 0.0, 16.20}, {0.1, 0.1, 1.22},
               {0.3, 1.3, 3.70},  {1.0, 1.0, 7.00},  {1.0, 2.0, 8.90},   {1.5, 2.0, 12.85}, {0.5, 3.0, 6.60},
               {1.9, 3.0, 16.00}, {0.0, 3.0, 4.22},  {0.6, 2.7, 7.50},   {1.8, 0.4, 16.00}, {1.9, 0.9, 16.00},
               {1.4, 1.2, 11.02}, {1.8, 1.5, 15.02}, {0.9, 1.9, 8.17},   {1.3, 0.7, 9.50},  {0.2, 2.5, 4.96}};
  for (const auto& n : nodes) {
    const auto p = guth_position_index(n.h, n.t);
    ASSERT_TRUE(p.has_value()) << "H/R " << n.h << " T/R " << n.t;
    EXPECT_NEAR(*p, n.p, 1e-12) << "H/R " << n.h << " T/R " << n.t;
  }
}

TEST(UgrGuthPositionIndex, InterpolatesBilinearly) {
  // The middle of a cell is the mean of its four corners: H/R 0.5..0.6, T/R 0.2..0.3.
  EXPECT_NEAR(*guth_position_index(0.55, 0.25), (2.66 + 3.18 + 2.70 + 3.25) / 4.0, 1e-12);
  // On an edge only its two nodes count: H/R 0.55 on the T/R = 0 row.
  EXPECT_NEAR(*guth_position_index(0.55, 0.0), (2.86 + 3.50) / 2.0, 1e-12);
  // A general point, H/R 1.03, T/R 0.26: weights 0.7 / 0.3 in H/R and 0.4 / 0.6 in T/R over
  // the cell H/R 1.0..1.1, T/R 0.2..0.3.
  const double row_02 = 0.7 * 6.50 + 0.3 * 7.60;
  const double row_03 = 0.7 * 6.45 + 0.3 * 7.40;
  EXPECT_NEAR(*guth_position_index(1.03, 0.26), 0.4 * row_02 + 0.6 * row_03, 1e-12);
  // |T| is used: a source on the left is a source on the right.
  EXPECT_NEAR(*guth_position_index(0.5, -1.0), 3.91, 1e-12);
}

TEST(UgrGuthPositionIndex, VoidAndOutsideAreExcluded) {
  EXPECT_FALSE(guth_position_index(1.8, 0.0));   // a void cell itself
  EXPECT_FALSE(guth_position_index(1.75, 0.0));  // a void neighbour with weight 0.5
  EXPECT_FALSE(guth_position_index(1.9, 0.85));  // between 16.00 (T/R 0.9) and void (T/R 0.8)
  EXPECT_FALSE(guth_position_index(1.95, 1.0));  // beyond H/R 1.9
  EXPECT_FALSE(guth_position_index(2.0, 1.0));   // the first row of an SHR 1 array (ugr.md 3.2)
  EXPECT_FALSE(guth_position_index(0.5, 3.01));  // beyond T/R 3
  EXPECT_FALSE(guth_position_index(-0.1, 0.0));  // below the line of sight
  EXPECT_FALSE(guth_position_index(std::nan(""), 0.0));
  EXPECT_FALSE(guth_position_index(0.5, INFINITY));
  // A void neighbour with a weight of exactly 0 does not count (ugr.md 3.2).
  EXPECT_TRUE(guth_position_index(1.9, 0.9));
  EXPECT_TRUE(guth_position_index(1.8, 0.4));
  // Ratios that reach a node only up to rounding (1.8 = 3.6 / 2) are on the node.
  EXPECT_NEAR(*guth_position_index(3.6 / 2.0, 0.4), 16.00, 1e-9);
}

// ---- The formula (ugr.md 8.1) ----------------------------------------------------------------

TEST(UgrFormula, WorkedArithmetic) {
  // L = 10 000 cd/m^2, omega = 0.01 sr, p = 2, L_b = 20 cd/m^2: (0.25 / 20) * 250 000 = 3125.
  const double one = 1e8 * 0.01 / 4.0;
  EXPECT_NEAR(detail::ugr_from_sum(one, 20.0), 8.0 * std::log10(3125.0), 1e-12);
  EXPECT_NEAR(detail::ugr_from_sum(one, 20.0), 27.96, 0.005);
  EXPECT_NEAR(detail::ugr_from_sum(2.0 * one, 20.0) - detail::ugr_from_sum(one, 20.0), 2.41, 0.005);
  EXPECT_NEAR(detail::ugr_from_sum(one, 40.0) - detail::ugr_from_sum(one, 20.0), -2.41, 0.005);
}

// ---- Projected luminous area ----------------------------------------------------------------

OpeningShape shape(const std::string& kind, double length, double width, double height,
                   std::array<double, 4> side_heights) {
  OpeningShape s;
  s.shape = kind;
  s.length = length;
  s.width = width;
  s.height = height;
  s.side_heights = side_heights;
  return s;
}

Vec3 direction(double c_deg, double gamma_deg) {
  // Photometric frame: gamma from nadir (-z), C from +x toward +y.
  return {std::sin(gamma_deg * k_deg) * std::cos(c_deg * k_deg), std::sin(gamma_deg * k_deg) * std::sin(c_deg * k_deg),
          -std::cos(gamma_deg * k_deg)};
}

TEST(UgrProjectedLuminousArea, FlatRectangleIsAreaTimesCos) {
  const auto m = detail::opening_model(shape("rectangle", 1.0, 0.316, 0.0, {0, 0, 0, 0}));
  // ugr.md 2: 1000 x 316 mm at gamma = 57.69 deg gives 0.1689 m^2.
  EXPECT_NEAR(detail::projected_luminous_area(m, direction(0.0, 57.69)), 0.1689, 5e-5);
  for (double c : {0.0, 37.0, 90.0, 200.0}) {
    for (double g : {0.0, 30.0, 75.0}) {
      EXPECT_NEAR(detail::projected_luminous_area(m, direction(c, g)), 0.316 * std::cos(g * k_deg), 1e-12);
      // A flat opening emits both ways: seen from above it has the same projected area.
      EXPECT_NEAR(detail::projected_luminous_area(m, direction(c, 180.0 - g)), 0.316 * std::cos(g * k_deg), 1e-12);
    }
  }
  const auto disk = detail::opening_model(shape("disk", 0.2, 0.2, 0.0, {0, 0, 0, 0}));
  EXPECT_NEAR(detail::projected_luminous_area(disk, direction(10.0, 40.0)), k_pi * 0.01 * std::cos(40.0 * k_deg),
              1e-12);
  EXPECT_EQ(detail::projected_luminous_area(detail::opening_model(OpeningShape{}), direction(0, 30)), 0.0);
}

TEST(UgrProjectedLuminousArea, BoxWithLuminousSides) {
  // A box 1.0 (x) x 0.5 (y) x 0.1 m (z), every side luminous: seen at gamma 60, C 30 the eye
  // sees the bottom (cos 60), the +x side (sin 60 cos 30) and the +y side (sin 60 sin 30).
  const auto box = detail::opening_model(shape("box", 1.0, 0.5, 0.1, {0.1, 0.1, 0.1, 0.1}));
  const double s60 = std::sqrt(3.0) / 2.0;
  const double by_hand = 1.0 * 0.5 * 0.5 + 0.5 * 0.1 * s60 * (std::sqrt(3.0) / 2.0) + 1.0 * 0.1 * s60 * 0.5;
  EXPECT_NEAR(detail::projected_luminous_area(box, direction(30.0, 60.0)), by_hand, 1e-12);
  // Seen from C 210 the -x and -y sides face the eye instead: the same by symmetry.
  EXPECT_NEAR(detail::projected_luminous_area(box, direction(210.0, 60.0)), by_hand, 1e-12);
  // Level with the box (gamma 90) only the sides count; from above, the top face.
  EXPECT_NEAR(detail::projected_luminous_area(box, direction(0.0, 90.0)), 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(detail::projected_luminous_area(box, direction(0.0, 180.0)), 0.5, 1e-12);
  // EULUMDAT-like sides of their own heights (+x 0.1, +y 0.05, -x and -y dark): from C 180
  // only the bottom is seen, from C 90 the bottom and the 0.05 m band of the +y side.
  const auto partial = detail::opening_model(shape("box", 1.0, 0.5, 0.1, {0.1, 0.05, 0.0, 0.0}));
  EXPECT_NEAR(detail::projected_luminous_area(partial, direction(180.0, 60.0)), 0.5 * 0.5, 1e-12);
  EXPECT_NEAR(detail::projected_luminous_area(partial, direction(90.0, 60.0)), 0.5 * 0.5 + 1.0 * 0.05 * s60, 1e-12);
}

// ---- The tabular method ----------------------------------------------------------------------

std::vector<double> steps(double first, double last, double step) {
  std::vector<double> out;
  const int n = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= n; ++i) out.push_back(first + i * step);
  return out;
}

// Relative photometry of one lamp of `lamp_lm`.
void set_lamp(Photometry& p, double lamp_lm) {
  p.lamps = 1;
  p.lumens_per_lamp = lamp_lm;
  p.rated_lumens = lamp_lm;
}

// A flat Lambertian panel, I = i0 cos(gamma) downward, of `length` (C0) x `width` (C90) m.
Photometry lambertian_panel(double i0_cd, double length, double width) {
  const std::vector<double> gamma = steps(0.0, 180.0, 1.0);
  std::vector<double> cd;
  for (double g : gamma) cd.push_back(g < 90.0 ? i0_cd * std::cos(g * k_deg) : 0.0);
  Photometry p = photometry_from_table({0.0}, gamma, cd, "lambertian");
  // The table reader keeps the LM-63 convention: length along C0, width along C90.
  p.luminous_opening_m.length = length;
  p.luminous_opening_m.width = width;
  return p;
}

// CIE 190's example luminaire (CIE 190:2010; the same data as 123VincentB/eulumdat-ugr
// data/input/sample_11.ldt): a 1000 x 316 mm flat luminous area, the 316 mm side along C0,
// 1000 lm lamp, quadrant symmetry, cd/klm at gamma 0, 5, ..., 90 for C 0, 15, ..., 90.
Photometry cie190_example() {
  const double planes[7][19] = {
      {264, 264, 258, 258, 242, 216, 193, 178, 158, 136, 114, 92, 72, 54, 44, 27, 22, 14, 5},
      {264, 265, 257, 257, 244, 218, 194, 179, 160, 135, 115, 94, 73, 55, 44, 29, 21, 14, 5},
      {264, 264, 258, 255, 246, 223, 197, 181, 162, 140, 118, 99, 77, 59, 43, 34, 20, 13, 4},
      {264, 265, 260, 255, 249, 232, 208, 182, 167, 145, 123, 105, 86, 65, 47, 33, 18, 12, 3},
      {264, 264, 262, 256, 249, 238, 222, 194, 171, 153, 130, 111, 92, 75, 55, 36, 21, 8, 1},
      {264, 263, 261, 258, 251, 240, 231, 214, 189, 163, 143, 119, 99, 79, 61, 44, 25, 8, 0},
      {264, 264, 260, 257, 250, 240, 232, 217, 204, 184, 152, 125, 101, 79, 60, 43, 25, 9, 0}};
  const std::vector<double> gamma = steps(0.0, 180.0, 5.0);
  std::vector<double> cd;
  for (const auto& plane : planes) {
    for (std::size_t g = 0; g < gamma.size(); ++g) cd.push_back(g < 19 ? plane[g] : 0.0);
  }
  Photometry p = photometry_from_table(steps(0.0, 90.0, 15.0), gamma, cd, "cie190");
  p.luminous_opening_m.length = 0.316;
  p.luminous_opening_m.width = 1.0;
  set_lamp(p, 1000.0);
  return p;
}

// The published table (CIE 190 via the same repository's data/reference/ugr_table_11_cie190.csv):
// per room, the 5 crosswise then the 5 endwise values, SHR 1.
constexpr double k_cie190_published[19][10] = {
    {8.9, 10.5, 9.3, 10.8, 11.1, 10.7, 12.2, 11.0, 12.5, 12.9},   {10.5, 11.9, 10.8, 12.2, 12.6, 12.4, 13.8, 12.8, 14.2, 14.5},
    {11.0, 12.3, 11.4, 12.6, 13.0, 13.1, 14.5, 13.5, 14.8, 15.2}, {11.5, 12.7, 11.9, 13.1, 13.5, 13.6, 14.8, 14.0, 15.2, 15.6},
    {11.7, 12.9, 12.2, 13.3, 13.7, 13.8, 14.9, 14.2, 15.3, 15.7}, {12.0, 13.2, 12.5, 13.5, 14.0, 13.8, 15.0, 14.3, 15.3, 15.8},
    {9.6, 11.0, 10.0, 11.3, 11.7, 11.0, 12.4, 11.4, 12.7, 13.1},  {11.4, 12.5, 11.8, 12.9, 13.3, 13.0, 14.1, 13.4, 14.5, 14.9},
    {12.0, 13.0, 12.4, 13.4, 13.9, 13.9, 14.9, 14.3, 15.3, 15.7}, {12.7, 13.5, 13.1, 14.0, 14.4, 14.5, 15.4, 15.0, 15.8, 16.3},
    {13.0, 13.8, 13.5, 14.2, 14.7, 14.7, 15.5, 15.2, 16.0, 16.4}, {13.4, 14.1, 13.8, 14.6, 15.0, 14.8, 15.6, 15.3, 16.0, 16.5},
    {12.4, 13.2, 12.8, 13.6, 14.1, 14.0, 14.8, 14.5, 15.3, 15.8}, {13.2, 13.8, 13.7, 14.3, 14.8, 14.8, 15.4, 15.3, 15.9, 16.4},
    {13.6, 14.2, 14.1, 14.7, 15.2, 15.0, 15.6, 15.5, 16.1, 16.6}, {14.1, 14.7, 14.6, 15.1, 15.7, 15.2, 15.7, 15.7, 16.2, 16.8},
    {12.4, 13.1, 12.9, 13.6, 14.1, 14.0, 14.8, 14.5, 15.2, 15.7}, {13.2, 13.8, 13.8, 14.3, 14.8, 14.8, 15.4, 15.3, 15.9, 16.4},
    {13.7, 14.3, 14.3, 14.8, 15.3, 15.1, 15.6, 15.6, 16.1, 16.7}};

TEST(UgrTable, Cie190ExampleMatchesThePublishedTable) {
  const UgrTable t = ugr_table(cie190_example(), 1.0);
  ASSERT_EQ(t.crosswise.size(), 19u);
  double worst = 0.0;
  for (std::size_t room = 0; room < 19; ++room) {
    for (std::size_t s = 0; s < 5; ++s) {
      // Published with one decimal, rounded or truncated: 0.15 (ugr.md pitfall 10).
      EXPECT_NEAR(t.crosswise[room][s], k_cie190_published[room][s], 0.15) << "room " << room << " set " << s;
      EXPECT_NEAR(t.endwise[room][s], k_cie190_published[room][s + 5], 0.15) << "room " << room << " set " << s;
      worst = std::max({worst, std::fabs(t.crosswise[room][s] - k_cie190_published[room][s]),
                        std::fabs(t.endwise[room][s] - k_cie190_published[room][s + 5])});
    }
  }
  RecordProperty("max_abs_difference", std::to_string(worst));
  EXPECT_NEAR(t.correction, 0.0, 1e-12);
}

// One cell of the SHR table of the Lambertian panel, derived here without the code under
// test (except the Guth index, checked above):
// * L = I / A_p = i0 cos(gamma) / (A cos(gamma)) = i0 / A for every luminaire, and
//   omega = A cos(gamma) / r^2, so L^2 omega / p^2 = (i0 / A)^2 A cos(gamma) / (r^2 p^2);
// * the zonal fluxes of a Lambertian emitter are closed-form: the share of its flux within
//   gamma is sin^2(gamma), so the flux-code cones hold 1000 lm times
//   sin^2 40 + 0.130 (sin^2 50 - sin^2 40), sin^2 60, sin^2 70 + 0.547 (sin^2 80 - sin^2 70), 1
//   (CIE 190's partial-zone shares, ugr.md 4.2) and R_DLO = 1, R_ULO = 0;
// * L_b from F_GL (Table 4) and F_T (Table 5) of the room, typed in here.
// The height is 3 m, not the table's 2 m: the table is scale-free (ugr.md 1).
struct RoomFactors {
  double x, y;                // in units of H
  std::array<double, 4> f_gl;  // CIE 190 Table 4 at this room's k
  std::array<double, 3> f_t;   // Table 5, reflectances 0.7 / 0.5 / 0.2
};

double lambertian_cell(double i0_cd, double area_m2, const RoomFactors& room, double shr) {
  const double h = 3.0;
  const double s = shr * h;
  double sum = 0.0;
  const int across = static_cast<int>(std::lround(room.x / shr));
  const int along = static_cast<int>(std::lround(room.y / shr));
  for (int j = 0; j < along; ++j) {
    for (int i = 0; i < across; ++i) {
      const double r = (j + 0.5) * s;
      const double t = (i + 0.5) * s - 0.5 * room.x * h;
      const auto p = guth_position_index(h / r, t / r);
      if (!p) continue;
      const double dist2 = r * r + t * t + h * h;
      const double cos_gamma = h / std::sqrt(dist2);
      const double luminance = i0_cd / area_m2;
      sum += luminance * luminance * area_m2 * cos_gamma / dist2 / (*p * *p);
    }
  }
  auto within = [](double gamma_deg) { return std::pow(std::sin(gamma_deg * k_deg), 2); };
  const std::array<double, 4> cones = {within(40) + 0.130 * (within(50) - within(40)), within(60),
                                       within(70) + 0.547 * (within(80) - within(70)), 1.0};
  double on_floor = 0.0;
  for (int c = 0; c < 4; ++c) on_floor += cones[c] * room.f_gl[c];
  const double on_walls = 1.0 - on_floor;
  const double to_walls = on_floor * room.f_t[0] + on_walls * room.f_t[1];  // nothing reaches the ceiling directly
  const double luminaires = room.x * room.y / (shr * shr);
  const double wall_lux = 1000.0 * luminaires / (2.0 * h * h * (room.x + room.y)) * to_walls;
  return 8.0 * std::log10(0.25 / (wall_lux / k_pi) * sum);
}

TEST(UgrTable, LambertianPanelCellsInClosedForm) {
  const double i0 = 1000.0 / k_pi;  // 1000 lm, all of it downward
  Photometry p = lambertian_panel(i0, 0.6, 0.6);
  set_lamp(p, 1000.0);
  const RoomFactors r2x2{2, 2, {0.690, 0.109, 0.085, -0.016}, {.220, .422, .646}};
  const RoomFactors r4x8{4, 8, {0.280, 0.165, 0.499, 0.006}, {.115, .211, .307}};
  const RoomFactors r12x8{12, 8, {0.232, -0.084, 0.740, 0.098}, {.071, .133, .183}};
  for (double shr : {1.0, 0.25}) {
    const UgrTable t = ugr_table(p, shr);
    // Rows 0 (2H x 2H), 10 (4H x 8H) and 18 (12H x 8H); set 0 (70/50/20). The model's 1 degree
    // table of cos(gamma), interpolated linearly, is what keeps them 1e-4 apart.
    EXPECT_NEAR(t.crosswise[0][0], lambertian_cell(i0, 0.36, r2x2, shr), 1e-3) << "SHR " << shr;
    EXPECT_NEAR(t.crosswise[10][0], lambertian_cell(i0, 0.36, r4x8, shr), 1e-3) << "SHR " << shr;
    EXPECT_NEAR(t.crosswise[18][0], lambertian_cell(i0, 0.36, r12x8, shr), 1e-3) << "SHR " << shr;
    // A square panel of a rotationally symmetric distribution looks the same both ways.
    for (std::size_t room = 0; room < 19; ++room) {
      for (std::size_t s = 0; s < 5; ++s) EXPECT_NEAR(t.crosswise[room][s], t.endwise[room][s], 1e-9);
    }
  }
}

TEST(UgrTable, CorrectionSummand) {
  Photometry p = cie190_example();
  set_lamp(p, 11500.0);
  // The candela are per 11 500 lm now: the uncorrected table is for 1000 lm, the summand
  // 8 log10(11.5) = 8.486 (ugr.md 1).
  EXPECT_NEAR(ugr_table(p, 1.0).correction, 8.486, 0.0005);
  // With the lamp flux fixed at 1000 lm, 11.5 times the candela raise every cell by the same
  // 8.486: L^2 grows by 11.5^2 and L_b by 11.5.
  const UgrTable base = ugr_table(cie190_example(), 1.0);
  Photometry brighter = cie190_example();
  scale_candela(brighter, 11.5);
  const UgrTable raised = ugr_table(brighter, 1.0);
  for (std::size_t room = 0; room < 19; ++room) {
    for (std::size_t s = 0; s < 5; ++s) {
      EXPECT_NEAR(raised.crosswise[room][s] - base.crosswise[room][s], 8.0 * std::log10(11.5), 1e-9);
      EXPECT_NEAR(raised.endwise[room][s] - base.endwise[room][s], 8.0 * std::log10(11.5), 1e-9);
    }
  }
}

TEST(UgrTable, ScaleInvariance) {
  const double k = 3.7;
  for (double shr : {1.0, 0.25}) {
    // Relative photometry: k times the candela of a k times brighter lamp is the same
    // luminaire; the uncorrected table stays, the summand grows by 8 log10 k.
    const UgrTable base = ugr_table(cie190_example(), shr);
    Photometry scaled = cie190_example();
    scale_candela(scaled, k);
    set_lamp(scaled, 1000.0 * k);
    const UgrTable same = ugr_table(scaled, shr);
    EXPECT_NEAR(same.correction - base.correction, 8.0 * std::log10(k), 1e-12);
    // Absolute photometry: the lamp flux is the luminaire's own, so k times the candela
    // change only the summand.
    Photometry absolute = lambertian_panel(200.0, 1.2, 0.3);
    const UgrTable abs_base = ugr_table(absolute, shr);
    scale_candela(absolute, k);
    const UgrTable abs_scaled = ugr_table(absolute, shr);
    EXPECT_NEAR(abs_scaled.correction - abs_base.correction, 8.0 * std::log10(k), 1e-12);
    EXPECT_NEAR(abs_base.lamp_flux_lm, integrate_flux(lambertian_panel(200.0, 1.2, 0.3)).total_lm, 1e-9);
    for (std::size_t room = 0; room < 19; ++room) {
      for (std::size_t s = 0; s < 5; ++s) {
        EXPECT_NEAR(same.crosswise[room][s], base.crosswise[room][s], 1e-9);
        EXPECT_NEAR(same.endwise[room][s], base.endwise[room][s], 1e-9);
        EXPECT_NEAR(abs_scaled.crosswise[room][s], abs_base.crosswise[room][s], 1e-9);
        EXPECT_NEAR(abs_scaled.endwise[room][s], abs_base.endwise[room][s], 1e-9);
      }
    }
  }
}

TEST(UgrTable, RoomsReflectancesAndLayout) {
  const UgrTable t = ugr_table(cie190_example(), 0.25);
  EXPECT_EQ(t.shr, 0.25);
  ASSERT_EQ(t.rooms.size(), 19u);
  EXPECT_EQ(t.rooms.front(), (std::array<double, 2>{2, 2}));
  EXPECT_EQ(t.rooms[10], (std::array<double, 2>{4, 8}));
  EXPECT_EQ(t.rooms.back(), (std::array<double, 2>{12, 8}));
  ASSERT_EQ(t.reflectances.size(), 5u);
  EXPECT_EQ(t.reflectances[0], (std::array<double, 3>{0.7, 0.5, 0.2}));
  EXPECT_EQ(t.reflectances[4], (std::array<double, 3>{0.3, 0.3, 0.2}));
  EXPECT_EQ(t.endwise.size(), 19u);

  const auto j = nlohmann::ordered_json::parse(ugr_table_to_json(t));
  const std::vector<std::string> contract = {"shr", "rooms", "reflectances", "crosswise", "endwise", "correction"};
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  ASSERT_GE(keys.size(), contract.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + 6), contract);
  EXPECT_EQ(j["crosswise"].size(), 19u);
  EXPECT_EQ(j["endwise"][18].size(), 5u);
  EXPECT_NEAR(j["endwise"][18][4].get<double>(), t.endwise[18][4], 1e-12);

  const std::string text = ugr_table_to_text(t);
  EXPECT_NE(text.find("crosswise"), std::string::npos);
  EXPECT_NE(text.find("endwise"), std::string::npos);
  EXPECT_NE(text.find("12H"), std::string::npos);
  EXPECT_NE(text.find("SHR 0.25"), std::string::npos);
}

TEST(UgrTable, NoLuminaireInViewIsNull) {
  // A narrow downlight (no light beyond 20 deg) in the standard rooms: every luminaire that
  // is in the field of Table 4.1 (H/R <= 1.9) is seen at gamma > 27 deg, where it is dark.
  const std::vector<double> gamma = steps(0.0, 180.0, 5.0);
  std::vector<double> cd;
  for (double g : gamma) cd.push_back(g <= 20.0 ? 5000.0 * std::cos(4.0 * g * k_deg) : 0.0);
  Photometry p = photometry_from_table({0.0}, gamma, cd, "spot");
  p.luminous_opening_m.length = -0.1;  // round, 0.1 m across
  const UgrTable t = ugr_table(p, 1.0);
  for (std::size_t room = 0; room < 19; ++room) EXPECT_TRUE(std::isnan(t.crosswise[room][0]));
  const auto j = nlohmann::json::parse(ugr_table_to_json(t));
  EXPECT_TRUE(j["crosswise"][0][0].is_null());
}

TEST(UgrTable, BadInput) {
  EXPECT_THROW(ugr_table(cie190_example(), 0.5), InputError);
  EXPECT_THROW(ugr_table(cie190_example(), 0.0), InputError);
  Photometry point = cie190_example();
  point.luminous_opening_m = LuminousOpening{};
  EXPECT_THROW(ugr_table(point, 1.0), InputError);
}

}  // namespace
}  // namespace luxgrid
