// Direct light in rooms of any shape with obstacles, through the engine on the device (the
// kernels' occlusion variant). References are independent of our rule: the exact solid angle
// of rectangles and polygons (Van Oosterom and Strackee 1983), which for an isotropic source is
// the exact cell integral of I h / r^3, with the shadow worked out by similar triangles; and the
// conservation of the luminaires' flux over every face.
#include <luxgrid/engine.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>
#include <luxgrid/io.hpp>

#include <OpenImageIO/imageio.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support/device_fixture.hpp"
#include "support/isotropic.hpp"
#include "support/obstacle_box.hpp"
#include "support/temp_dir.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

// Solid angle of the triangle (a, b, c) seen from the origin.
double triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto dot = [](const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  const auto len = [&](const Vec3& p) { return std::sqrt(dot(p, p)); };
  const Vec3 bc{b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
  const double num = std::abs(dot(a, bc));
  const double den = len(a) * len(b) * len(c) + dot(a, b) * len(c) + dot(a, c) * len(b) + dot(b, c) * len(a);
  double w = 2.0 * std::atan2(num, den);
  if (w < 0) w += 2 * k_pi;
  return w;
}

// Solid angle of a convex polygon in the plane z = 0 (counter-clockwise or not), from `eye`.
double polygon_solid_angle(const std::vector<Vec2>& poly, const Vec3& eye) {
  double w = 0.0;
  const auto rel = [&](const Vec2& p) { return Vec3{p[0] - eye[0], p[1] - eye[1], -eye[2]}; };
  for (std::size_t k = 1; k + 1 < poly.size(); ++k) w += triangle_solid_angle(rel(poly[0]), rel(poly[k]), rel(poly[k + 1]));
  return w;
}

// The part of the rectangle [x0, x1] x [y0, y1] outside the axis-aligned square shadow
// [s0, s1]^2, as a list of rectangles.
std::vector<std::vector<Vec2>> outside_square(double x0, double x1, double y0, double y1, double s0, double s1) {
  std::vector<std::vector<Vec2>> out;
  const auto rect = [&](double a0, double a1, double b0, double b1) {
    if (a1 - a0 > 1e-15 && b1 - b0 > 1e-15) out.push_back({{a0, b0}, {a1, b0}, {a1, b1}, {a0, b1}});
  };
  const double cx0 = std::clamp(s0, x0, x1), cx1 = std::clamp(s1, x0, x1);
  const double cy0 = std::clamp(s0, y0, y1), cy1 = std::clamp(s1, y0, y1);
  rect(x0, cx0, y0, y1);
  rect(cx1, x1, y0, y1);
  rect(cx0, cx1, y0, cy0);
  rect(cx0, cx1, cy1, y1);
  return out;
}

using test::isotropic;

Scene base_scene(Room room, double texel) {
  Scene s;
  s.name = "occluded";
  s.room = std::move(room);
  s.workplane_height = 0.8;
  s.luminaire_plane_height = 2.5;
  s.reflectance.ceiling = 0.7;
  s.reflectance.walls = 0.5;
  s.reflectance.workplane = 0.2;
  s.indirect = IndirectMode::radiosity;
  s.texel_size = texel;
  return s;
}

void add_luminaire(Scene& s, std::shared_ptr<const Photometry> p, const Vec3& at, bool point = true) {
  LuminaireSpec l;
  l.photometry_path = "isotropic";
  l.photometry = std::move(p);
  l.position = at;
  l.point_source = point;
  s.luminaires.push_back(l);
}

Results direct_only(const Scene& s) {
  EngineOptions o;
  o.direct_only = true;
  Engine e(s, o);
  return e.compute();
}

class OccludedDirect : public test::DeviceTest {};

// A 1 m cube on the floor of a 4 x 4 x 3 m room and an isotropic 1000 lm source 2.9 m above
// the centre of its top: the floor's shadow is the top face scaled by 2.9 / 1.9 about the
// centre, [1.5 - 0.5 r, 1.5 + 0.5 r]^2 with r = 2.9 / 1.9. A floor cell's mean is I times the
// solid angle of its lit part over its area (the part outside the shadow square).
TEST_F(OccludedDirect, ExactShadowOfABoxOnTheFloorCellByCell) {
  Scene s = base_scene(Room(4.0, 4.0, 3.0), 0.1);
  s.obstacles = {test::box("cube", {1.5, 1.5, 0.0}, {1.0, 1.0, 1.0})};
  const Vec3 source{1.5, 1.5, 2.9};
  add_luminaire(s, isotropic(1000.0), source);
  const Results r = direct_only(s);
  const FaceResult& floor = r.face(Face::floor);
  const double I = 1000.0 / (4 * k_pi), ratio = 2.9 / 1.9;
  const double s0 = 1.5 - 0.5 * ratio, s1 = 1.5 + 0.5 * ratio;
  double worst_edge = 0.0, worst_lit = 0.0, max_dark = 0.0;
  int edge_cells = 0;
  float max_e = 0.0f;
  for (float e : floor.direct_lux) max_e = std::max(max_e, e);
  for (int iv = 0; iv < floor.grid.nv; ++iv) {
    for (int iu = 0; iu < floor.grid.nu; ++iu) {
      const double x0 = iu * floor.grid.du, x1 = x0 + floor.grid.du, y0 = iv * floor.grid.dv, y1 = y0 + floor.grid.dv;
      double omega = 0.0;
      for (const auto& part : outside_square(x0, x1, y0, y1, s0, s1)) omega += polygon_solid_angle(part, source);
      const double want = I * omega / (floor.grid.du * floor.grid.dv);
      const double got = floor.direct_lux[static_cast<std::size_t>(iv * floor.grid.nu + iu)];
      if (want == 0.0) {
        max_dark = std::max(max_dark, got);
        continue;
      }
      if (want < 0.01 * max_e) continue;
      const bool edge = x1 > s0 && x0 < s1 && y1 > s0 && y0 < s1;  // the shadow's edge cuts the cell
      (edge ? worst_edge : worst_lit) = std::max(edge ? worst_edge : worst_lit, std::abs(got - want) / want);
      edge_cells += edge ? 1 : 0;
    }
  }
  EXPECT_EQ(max_dark, 0.0);        // no light inside the shadow
  EXPECT_GT(edge_cells, 40);       // the shadow's edge crosses 4 x 16 cells
  EXPECT_LT(worst_lit, 1e-3);      // the contract's 0.1 % for cells in full light
  EXPECT_LT(worst_edge, 2e-3);     // the lit part of a cell the edge cuts: 6 halvings, 5 points each
  RecordProperty("worst_edge", std::to_string(worst_edge));
  RecordProperty("worst_lit", std::to_string(worst_lit));
}

// A square room with one corner cut: floor cells on the cut are partial. A cell's mean is I
// times the solid angle of its part (a convex polygon) over the part's area.
TEST_F(OccludedDirect, PartialCellsHoldTheMeanOverTheirPart) {
  Scene s = base_scene(Room({{0, 0}, {3, 0}, {3, 2}, {2, 3}, {0, 3}}, 3.0), 0.25);
  const Vec3 source{2.0, 2.0, 2.5};
  add_luminaire(s, isotropic(1000.0), source);
  const Results r = direct_only(s);
  const FaceResult& floor = r.face(Face::floor);
  ASSERT_FALSE(floor.whole());
  const double I = 1000.0 / (4 * k_pi);
  const std::vector<Vec2> outline = room_outline_ccw(s.room);
  double worst = 0.0;
  int partial = 0;
  for (int iv = 0; iv < floor.grid.nv; ++iv) {
    for (int iu = 0; iu < floor.grid.nu; ++iu) {
      const std::size_t i = static_cast<std::size_t>(iv * floor.grid.nu + iu);
      const double x0 = iu * floor.grid.du, x1 = x0 + floor.grid.du, y0 = iv * floor.grid.dv, y1 = y0 + floor.grid.dv;
      // The cell's part: the cell cut by the half-plane x + y <= 5 (the only cut edge).
      std::vector<Vec2> part;
      const Vec2 corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
      for (int k = 0; k < 4; ++k) {
        const Vec2& p = corners[k];
        const Vec2& q = corners[(k + 1) % 4];
        const double fp = p[0] + p[1] - 5.0, fq = q[0] + q[1] - 5.0;
        if (fp <= 0) part.push_back(p);
        if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
          const double t = fp / (fp - fq);
          part.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        }
      }
      if (part.size() < 3) {
        EXPECT_FALSE(floor.present(i));
        continue;
      }
      const double area = floor.area_of(i);
      const bool cut = area < 0.9999 * floor.grid.du * floor.grid.dv;
      if (!cut) continue;
      ++partial;
      const double want = I * polygon_solid_angle(part, source) / area;
      worst = std::max(worst, std::abs(floor.direct_lux[i] - want) / want);
    }
  }
  EXPECT_GT(partial, 3);
  EXPECT_LT(worst, 2e-3);
  RecordProperty("worst_partial", std::to_string(worst));
}

// Conservation: every lumen of the sources lands on exactly one face, room or obstacle.
TEST_F(OccludedDirect, FluxOverAllFacesEqualsTheLumensInAFurnishedL) {
  Scene s = base_scene(Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0), 0.1);
  s.obstacles = {test::box("desk-1", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75}),
                 test::box("desk-2", {6.0, 2.0, 0.0}, {1.6, 0.8, 0.75}, 30.0),
                 test::box("cabinet", {1.0, 6.7, 0.0}, {1.2, 0.6, 2.0}),
                 test::box("baffle", {5.0, 2.0, 2.2}, {2.0, 0.05, 0.4})};
  add_luminaire(s, isotropic(1000.0), {5.5, 1.5, 2.6});
  add_luminaire(s, isotropic(2000.0), {1.5, 5.0, 1.9});
  // A 1.2 x 0.15 x 0.05 m box opening (direct-indirect, cos-shaped both ways), emitting from
  // its parts' quadrature points, each tested for visibility.
  {
    std::vector<double> gammas, cd;
    for (int g = 0; g <= 180; g += 5) {
      gammas.push_back(g);
      cd.push_back((g <= 90 ? 300.0 : 120.0) * std::fabs(std::cos(g * k_pi / 180.0)));
    }
    Photometry p = photometry_from_table({0.0}, gammas, cd, "box-opening");
    p.format = "IES LM-63-2002";
    p.luminous_opening_m = {0.15, 1.2, 0.05, {}};
    const auto photometry = std::make_shared<const Photometry>(p);
    add_luminaire(s, photometry, {2.0, 3.0, 2.5}, /*point=*/false);
  }
  const double lumens = 3000.0 + integrate_flux(*s.luminaires[2].photometry).total_lm;
  const Results r = direct_only(s);
  ASSERT_FALSE(r.luminaire_items[2].point_source);
  double flux = 0.0;
  for (const FaceResult& f : r.faces)
    if (f.grid.name != "workplane") flux += f.direct_flux_lm;
  EXPECT_NEAR(flux / lumens, 1.0, 1e-3);
  RecordProperty("flux_ratio", std::to_string(flux / lumens));
  // The faces left out are not there; the others are.
  EXPECT_EQ(r.find_face("desk-1.bottom"), nullptr);
  EXPECT_EQ(r.find_face("cabinet.side_2"), nullptr);
  ASSERT_NE(r.find_face("baffle.bottom"), nullptr);
  EXPECT_GT(r.find_face("baffle.bottom")->direct_flux_lm, 0.0);
  ASSERT_EQ(r.obstacles.size(), 4u);
  EXPECT_EQ(r.obstacles[2].first, "cabinet");
  EXPECT_EQ(r.obstacles[2].second, (std::vector<std::string>{"cabinet.top", "cabinet.side_0", "cabinet.side_1", "cabinet.side_3"}));
}

// Sensors: sources A above a desk and B in the open. A sensor on the floor under the desk sees
// neither (A straight through the desk's top; B through its side: at x = 2.8, where the
// segment leaves the desk's footprint, it is only 0.5 m up, below the top at 0.75 m). One beside
// the desk receives I h / r^3 from both. One in the L's other wing, facing +x, sees B only
// past the inner corner (4, 4): the line crosses x = 4 at y = 4.25, in the notch; A lies in its
// plane (cos = 0). Nothing.
TEST_F(OccludedDirect, SensorsTestTheSameVisibility) {
  Scene s = base_scene(Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0), 0.2);
  s.obstacles = {test::box("desk", {2.0, 2.0, 0.0}, {1.6, 0.8, 0.75})};
  const Vec3 a{2.0, 2.0, 2.5}, b{6.0, 2.0, 2.5};
  add_luminaire(s, isotropic(1000.0), a);
  add_luminaire(s, isotropic(1000.0), b);
  s.sensors = {{"under", {2.0, 2.0, 0.0}, {0, 0, 1}}, {"beside", {6.0, 3.0, 0.0}, {0, 0, 1}}, {"wing", {2.0, 6.5, 1.0}, {1, 0, 0}}};
  const Results r = direct_only(s);
  ASSERT_EQ(r.sensors.size(), 3u);
  const double I = 1000.0 / (4 * k_pi);
  const auto point = [&](const Vec3& q, const Vec3& p) {
    const double dx = q[0] - p[0], dy = q[1] - p[1], dz = q[2] - p[2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    return I * dz / (r2 * std::sqrt(r2));
  };
  EXPECT_EQ(r.sensors[0].direct_lux, 0.0);
  EXPECT_NEAR(r.sensors[1].direct_lux / (point(a, {6, 3, 0}) + point(b, {6, 3, 0})), 1.0, 1e-5);
  EXPECT_EQ(r.sensors[2].direct_lux, 0.0);
}

// Radiosity is such a room's default mode; a patch size that would exceed the budget over the
// room's and the obstacles' faces is refused before anything is allocated.
TEST_F(OccludedDirect, RadiosityIsTheDefaultAndItsPatchBudgetCountsEveryFace) {
  Scene s = base_scene(Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0), 0.2);
  add_luminaire(s, isotropic(1000.0), {2.0, 2.0, 2.5});
  s.patch_size = 0.4;
  EXPECT_EQ(Engine(s).indirect_mode(), "radiosity");
  s.texel_size = 0.05;  // patches are whole texels: at 5 cm the 44 m2 of floor alone are 17 600 patches
  s.patch_size = 0.05;
  EngineOptions dense;
  dense.exchange = RadiosityExchange::dense;  // automatic would take the hierarchical exchange
  try {
    Engine e(s, dense);
    FAIL() << "the patch budget was not checked";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(std::string(e.what()).rfind("occluded: /patch_size: 0.05 m gives ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("use patch_size >= "), std::string::npos) << e.what();
  }
}

// The files of a face with absent cells: its EXR holds NaN there (contract), its CSV lists the
// present cells only, at the centroids of their parts.
TEST_F(OccludedDirect, ExrHoldsNanForAbsentCells) {
  Scene s = base_scene(Room({{0, 0}, {3, 0}, {3, 2}, {2, 3}, {0, 3}}, 3.0), 0.25);
  add_luminaire(s, isotropic(1000.0), {1.5, 1.5, 2.5});
  const Results r = direct_only(s);
  const test::TempDir dir;
  write_results(r, (dir.path() / "out").string());
  auto in = OIIO::ImageInput::open((dir.path() / "out" / "floor.exr").string());
  ASSERT_TRUE(in) << OIIO::geterror();
  const int w = in->spec().width, h = in->spec().height;
  ASSERT_EQ(w, 12);
  ASSERT_EQ(h, 12);
  std::vector<float> px(static_cast<std::size_t>(w * h));
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, px.data()));
  in->close();
  // Plan view from above, row 0 at the top (y = 3): the cell [2.75, 3] x [2.75, 3] lies beyond
  // the cut x + y = 5 (absent); [0, 0.25] x [2.75, 3] is whole.
  EXPECT_TRUE(std::isnan(px[static_cast<std::size_t>(w - 1)]));
  EXPECT_TRUE(std::isfinite(px[0]));
  int nan = 0;
  for (float v : px) nan += std::isnan(v) ? 1 : 0;
  // Cells wholly beyond the cut: those with x0 + y0 >= 5, at 0.25 m: 1 + 2 + 3 = 6 in the corner.
  EXPECT_EQ(nan, 6);
  EXPECT_EQ(r.face(Face::floor).cells, 144u - 6u);
}


// A convex outline equal to the box (the rectangle [0, 6] x [0, 4]) runs the occlusion variant
// with nothing to occlude: it must give the box room's numbers, texel by texel.
TEST_F(OccludedDirect, AnOutlineEqualToTheBoxGivesTheBoxNumbers) {
  Scene box = base_scene(Room(6.0, 4.0, 3.0), 0.1);
  add_luminaire(box, isotropic(1000.0), {1.5, 1.0, 2.6});
  add_luminaire(box, isotropic(2000.0), {4.2, 2.9, 2.2});
  Scene outline = box;
  outline.room = Room({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, 3.0);
  const Results a = direct_only(box), b = direct_only(outline);
  const char* pairs[][2] = {{"floor", "floor"},    {"ceiling", "ceiling"}, {"wall_y0", "wall_0"}, {"wall_x1", "wall_1"},
                            {"wall_y1", "wall_2"}, {"wall_x0", "wall_3"},  {"workplane", "workplane"}};
  for (const auto& p : pairs) {
    const FaceResult* fa = a.find_face(p[0]);
    const FaceResult* fb = b.find_face(p[1]);
    ASSERT_TRUE(fa && fb) << p[0];
    ASSERT_EQ(fa->grid.nu, fb->grid.nu) << p[0];
    ASSERT_EQ(fa->grid.nv, fb->grid.nv) << p[0];
    // wall_0 runs along +x like wall_y0; wall_1 along +y like wall_x1; wall_2 and wall_3 run
    // the other way (counter-clockwise) than wall_y1 and wall_x0: their u is mirrored.
    const bool reversed = std::string(p[1]) == "wall_2" || std::string(p[1]) == "wall_3";
    double worst = 0.0;
    for (int iv = 0; iv < fa->grid.nv; ++iv)
      for (int iu = 0; iu < fa->grid.nu; ++iu) {
        const float ea = fa->direct_lux[static_cast<std::size_t>(iv * fa->grid.nu + iu)];
        const float eb = fb->direct_lux[static_cast<std::size_t>(iv * fb->grid.nu + (reversed ? fb->grid.nu - 1 - iu : iu))];
        if (ea > 0) worst = std::max(worst, std::abs(static_cast<double>(eb) - ea) / ea);
      }
    EXPECT_LT(worst, 1e-5) << p[0];
    EXPECT_NEAR(fb->direct_flux_lm / fa->direct_flux_lm, 1.0, 1e-5) << p[0];
  }
}

// Mirrored and turned copies of a furnished L give the mirrored and turned values: x -> 8 - x
// (the outline then runs clockwise and is reversed by the orientation rule), and a quarter
// turn (x, y) -> (7 - y, x) of the outline, the boxes (rotation + 90 degrees) and the sources.
TEST_F(OccludedDirect, MirroredAndTurnedCopiesGiveMirroredAndTurnedValues) {
  Scene s = base_scene(Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0), 0.1);
  s.obstacles = {test::box("desk", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75}, 20.0), test::box("column", {6.0, 2.5, 0.0}, {0.4, 0.4, 3.0})};
  add_luminaire(s, isotropic(1000.0), {3.0, 2.0, 2.5});
  add_luminaire(s, isotropic(1500.0), {1.5, 5.5, 2.2});
  const auto transformed = [&](auto map, double turn_deg) {
    Scene t = s;
    for (Vec2& v : t.room.outline) {
      const Vec3 q = map(Vec3{v[0], v[1], 0});
      v = {q[0], q[1]};
    }
    for (Obstacle& o : t.obstacles) {
      o.position = map(o.position);
      o.rotation_z_deg = turn_deg == 0.0 ? -o.rotation_z_deg : o.rotation_z_deg + turn_deg;
    }
    for (LuminaireSpec& l : t.luminaires) l.position = map(l.position);
    return t;
  };
  const Results base = direct_only(s);
  const FaceResult& floor = base.face(Face::floor);
  const auto compare = [&](const Results& r, auto cell_of, const char* what) {
    const FaceResult& f = r.face(Face::floor);
    double worst = 0.0;
    int compared = 0;
    for (int iv = 0; iv < floor.grid.nv; ++iv)
      for (int iu = 0; iu < floor.grid.nu; ++iu) {
        const std::size_t i = static_cast<std::size_t>(iv * floor.grid.nu + iu);
        if (!floor.present(i) || !(floor.direct_lux[i] > 1.0f)) continue;
        const std::size_t j = cell_of(iu, iv, f.grid.nu);
        worst = std::max(worst, std::abs(static_cast<double>(f.direct_lux[j]) - floor.direct_lux[i]) / floor.direct_lux[i]);
        ++compared;
      }
    EXPECT_GT(compared, 3000) << what;
    EXPECT_LT(worst, 1e-4) << what;  // the same shadows on the mirrored grid, to float rounding
    RecordProperty(std::string("worst_") + what, std::to_string(worst));
  };
  const Results mirrored = direct_only(transformed([](const Vec3& p) { return Vec3{8.0 - p[0], p[1], p[2]}; }, 0.0));
  compare(mirrored, [&](int iu, int iv, int nu) { return static_cast<std::size_t>(iv * nu + (nu - 1 - iu)); }, "mirrored");
  // The quarter turn maps the floor's bounding box [0, 8] x [0, 7] to [0, 7] x [0, 8]: cell
  // (iu, iv) goes to (69 - iv, iu).
  const Results turned = direct_only(transformed([](const Vec3& p) { return Vec3{7.0 - p[1], p[0], p[2]}; }, 90.0));
  compare(turned, [&](int iu, int iv, int nu) { return static_cast<std::size_t>(iu * nu + (69 - iv)); }, "turned");
}

}  // namespace
}  // namespace luxgrid
