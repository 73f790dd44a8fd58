// The radiosity mode in rooms of any shape with obstacles (host/indirect/radiosity_any.cpp).
// References: the energy balance of a closed enclosure of uniform reflectance (exact: the
// interreflected flux is rho / (1 - rho) of the luminaires' flux, whatever the shape), the
// L's walls that cannot see each other, and, as a cross-check, the box room's radiosity mode
// (itself tested against closed forms in test_radiosity.cpp) for the same room given as an
// outline.
#include <luxgrid/engine.hpp>
#include <luxgrid/geometry.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "host/direct/direct_engine.hpp"
#include "host/indirect/linear_solve.hpp"
#include "host/indirect/radiosity_any.hpp"
#include "support/device_fixture.hpp"
#include "support/isotropic.hpp"
#include "support/obstacle_box.hpp"

namespace luxgrid {
namespace {


using test::isotropic;

Scene uniform_scene(Room room, double rho) {
  Scene s;
  s.name = "uniform";
  s.room = std::move(room);
  s.workplane_height = 0.8;
  s.luminaire_plane_height = 2.5;
  s.reflectance.ceiling = s.reflectance.walls = rho;
  s.reflectance.frieze = rho;
  s.reflectance.floor = rho;
  s.reflectance.workplane = rho;
  s.indirect = IndirectMode::radiosity;
  s.texel_size = 0.1;
  s.patch_size = 0.3;
  LuminaireSpec l;
  l.photometry_path = "isotropic";
  l.photometry = isotropic(1000.0);
  l.position = {2.0, 2.0, 2.2};
  s.luminaires.push_back(l);
  return s;
}

std::vector<std::vector<CellPart>> all_cell_parts(const std::vector<SceneFace>& faces) {
  std::vector<std::vector<CellPart>> parts;
  for (const SceneFace& f : faces) parts.push_back(cell_parts(f));
  return parts;
}

const std::vector<Vec2> k_l = {{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}};

class OccludedRadiosity : public test::DeviceTest {};

// In a closed enclosure where every face has reflectance rho, all light is absorbed in the end:
// Phi = (1 - rho) (Phi + Phi_indirect), so the indirect flux over every face is
// rho / (1 - rho) Phi. It tests the patches' direct means, the balanced exchange with
// visibility, the solve and the texels' share of each patch's flux together.
TEST_F(OccludedRadiosity, EnergyBalanceOfAFurnishedLOfUniformReflectance) {
  for (const double rho : {0.5, 0.8}) {
    Scene s = uniform_scene(Room(k_l, 3.0), rho);
    s.obstacles = {test::box("desk-1", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75}),
                   test::box("cabinet", {1.0, 6.7, 0.0}, {1.2, 0.6, 2.0}),
                   test::box("baffle", {5.0, 2.0, 2.2}, {2.0, 0.05, 0.4})};
    for (Obstacle& o : s.obstacles) o.reflectance = {rho, rho, rho};
    Engine e(s);
    const Results r = e.compute();
    double direct = 0, indirect = 0;
    for (const FaceResult& f : r.faces) {
      if (f.grid.name == "workplane") continue;
      for (std::size_t i = 0; i < f.direct_lux.size(); ++i) {
        if (!f.present(i)) continue;
        direct += f.direct_lux[i] * f.area_of(i);
        indirect += f.indirect_lux[i] * f.area_of(i);
      }
    }
    EXPECT_NEAR(direct / 1000.0, 1.0, 1e-3) << rho;
    EXPECT_NEAR(indirect / (1000.0 * rho / (1 - rho)), 1.0, 1e-3) << rho;
    EXPECT_EQ(r.solver.method, "radiosity-pcg");
    EXPECT_TRUE(r.solver.converged);
    RecordProperty("indirect_ratio_" + std::to_string(static_cast<int>(rho * 10)), std::to_string(indirect / (1000.0 * rho / (1 - rho))));
  }
}

// The L's wall_1 (x = 8, the lower wing's end) and wall_4 (y = 7, the upper wing's end) see
// each other only near their far ends. A line from (8, y_a) to (x_b, 7) crosses y = 4 at
// x = 8 - (8 - x_b)(4 - y_a) / (7 - y_a); for y_a >= 1.2 and x_b >= 1.2 that is at least
// 8 - 6.8 * 2.8 / 5.8 = 4.72 > 4, in the notch: those parts of the walls exchange nothing. In
// the 8 x 7 box (an outline rectangle) the same parts do.
TEST_F(OccludedRadiosity, TheWingsOfAnLExchangeOnlyThroughTheOpening) {
  const auto exchange = [&](const std::vector<Vec2>& outline) {
    const Scene s = uniform_scene(Room(outline, 3.0), 0.5);
    const std::vector<SceneFace> faces = scene_faces(s);
    const auto parts = all_cell_parts(faces);
    const detail::OccludedGeometry g = detail::make_occluded_geometry(s, faces, parts);
    detail::AnyRadiosity rad(runtime(), s, faces, parts, g.occluders);
    int a = -1, b = -1;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      if (faces[f].name == "wall_1") a = static_cast<int>(f);
      if (faces[f].name == (outline.size() == 6 ? "wall_4" : "wall_2")) b = static_cast<int>(f);
    }
    double hidden = 0, all = 0;
    const auto& P = rad.patches();
    const std::size_t n = P.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        if (P[i].face != a || P[j].face != b) continue;
        const double g_ij = rad.exchange()[i * n + j];
        all += g_ij;
        // Patches of 0.3 m: their centres 0.15 m further in than their edges.
        if (P[i].centre[1] >= 1.35 && P[j].centre[0] >= 1.35) hidden += g_ij;
      }
    return std::array<double, 2>{hidden, all};
  };
  const auto l = exchange(k_l);
  EXPECT_EQ(l[0], 0.0);
  EXPECT_GT(l[1], 0.0);  // near the far ends they do see each other
  const auto box = exchange({{0, 0}, {8, 0}, {8, 7}, {0, 7}});
  EXPECT_GT(box[0], 0.1);
  EXPECT_GT(box[1], 10 * l[1]);
}

// Cross-check against the box room's radiosity mode: a 6 x 4 x 3 m room given as an outline
// rectangle (a different patch layout, exchange and gather: radiosity_any.cpp) agrees on every
// face's mean within 1.5 %, and on the working plane's.
TEST_F(OccludedRadiosity, CrossCheckAnOutlineRectangleAgainstTheBoxRadiosity) {
  Scene box = uniform_scene(Room(6.0, 4.0, 3.0), 0.6);
  box.reflectance.ceiling = 0.8;
  box.reflectance.floor = 0.3;
  box.reflectance.workplane = 0.3;
  box.patch_size = 0.25;
  Scene outline = box;
  outline.room = Room({{0, 0}, {6, 0}, {6, 4}, {0, 4}}, 3.0);
  const Results a = Engine(box).compute();
  const Results b = Engine(outline).compute();
  const char* pairs[][2] = {{"floor", "floor"},     {"ceiling", "ceiling"}, {"wall_y0", "wall_0"},
                            {"wall_x1", "wall_1"},  {"wall_y1", "wall_2"},  {"wall_x0", "wall_3"},
                            {"workplane", "workplane"}};
  for (const auto& p : pairs) {
    const FaceResult* fa = a.find_face(p[0]);
    const FaceResult* fb = b.find_face(p[1]);
    ASSERT_TRUE(fa && fb) << p[0];
    double ia = 0, ib = 0;
    for (float v : fa->indirect_lux) ia += v;
    for (float v : fb->indirect_lux) ib += v;
    ia /= static_cast<double>(fa->indirect_lux.size());
    ib /= static_cast<double>(fb->indirect_lux.size());
    EXPECT_NEAR(ib / ia, 1.0, 0.015) << p[0] << " " << ia << " " << ib;
  }
}


// A closed form for an occluded pair: a 1 m square on the floor and the 1 m square of ceiling
// right above it, 3 m apart, exchange A F = the parallel-rectangle closed form (Howell's
// catalogue, C-11: F = 0.0675 for a = b = 1, c = 3, computed here from the formula) when nothing
// is between them, and exactly 0 when a 1.6 m square slab hangs in between.
TEST_F(OccludedRadiosity, ClosedFormForAnOccludedPairOfPatches) {
  const auto pair_exchange = [&](bool slab) {
    Scene s = uniform_scene(Room(4.0, 4.0, 3.0), 0.5);
    s.texel_size = 0.25;
    s.patch_size = 1.0;
    s.luminaires[0].position = {3.5, 3.5, 2.5};
    if (slab) s.obstacles = {test::box("slab", {1.5, 1.5, 1.4}, {1.6, 1.6, 0.2})};
    const std::vector<SceneFace> faces = scene_faces(s);
    const auto parts = all_cell_parts(faces);
    const detail::OccludedGeometry g = detail::make_occluded_geometry(s, faces, parts);
    detail::AnyRadiosity rad(runtime(), s, faces, parts, g.occluders,
                                   /*balance_closure=*/false);
    const auto& P = rad.patches();
    int floor = -1, ceiling = -1;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const SceneFace& f = faces[static_cast<std::size_t>(P[i].face)];
      const bool here = std::abs(P[i].centre[0] - 1.5) < 1e-9 && std::abs(P[i].centre[1] - 1.5) < 1e-9;
      if (here && f.kind == FaceKind::floor) floor = static_cast<int>(i);
      if (here && f.kind == FaceKind::ceiling) ceiling = static_cast<int>(i);
    }
    EXPECT_GE(floor, 0);
    EXPECT_GE(ceiling, 0);
    return rad.exchange()[static_cast<std::size_t>(floor) * P.size() + static_cast<std::size_t>(ceiling)];
  };
  // Parallel, directly opposed unit squares at distance c: X = a/c, Y = b/c,
  // F = 2/(pi X Y) [ ln sqrt((1+X^2)(1+Y^2)/(1+X^2+Y^2)) + X sqrt(1+Y^2) atan(X/sqrt(1+Y^2))
  //                 + Y sqrt(1+X^2) atan(Y/sqrt(1+X^2)) - X atan X - Y atan Y ].
  const double X = 1.0 / 3.0, Y = X;
  const double F = 2.0 / (3.14159265358979323846 * X * Y) *
                   (std::log(std::sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y))) +
                    X * std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y)) +
                    Y * std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) - X * std::atan(X) - Y * std::atan(Y));
  // The raw exchange (before closure balancing) of the two 1 m2 patches is A F = F.
  EXPECT_NEAR(pair_exchange(false) / F, 1.0, 1e-3);
  EXPECT_EQ(pair_exchange(true), 0.0);
}

// The incremental direct stage keeps each luminaire's contribution and recomputes only the one
// that moved. Its reference is a fresh engine built at the new poses: the direct texels depend
// only on the current poses, so they must agree bit for bit, and the warm-started solve must
// reach the same radiosities to its stopping residual (1e-6 relative, so 1e-5 per texel).
TEST_F(OccludedRadiosity, MovingOneLuminaireEqualsAFreshEngineAtTheNewPoses) {
  Scene s = uniform_scene(Room(6.0, 4.0, 3.0), 0.5);
  s.obstacles.push_back(test::box("desk", {2.0, 1.5, 0.0}, {1.2, 0.6, 0.75}, 20.0));
  s.luminaires[0].position = {1.5, 1.0, 2.2};
  LuminaireSpec second = s.luminaires[0];
  second.position = {4.5, 3.0, 2.2};
  s.luminaires.push_back(second);
  LuminaireSpec third = s.luminaires[0];
  third.position = {3.0, 2.0, 2.2};
  third.multiplier = 2.0;
  s.luminaires.push_back(third);

  Engine dragged(s);
  const Results before = dragged.compute();
  Scene moved = s;
  moved.luminaires[1].position = {4.0, 2.5, 2.2};
  dragged.set_luminaire_pose(1, moved.luminaires[1].position, moved.luminaires[1].rotation_deg);
  const Results after = dragged.compute();
  const Results fresh = Engine(moved).compute();
  ASSERT_EQ(after.faces.size(), fresh.faces.size());
  double worst = 0;
  for (std::size_t f = 0; f < fresh.faces.size(); ++f) {
    const FaceResult &a = after.faces[f], &b = fresh.faces[f];
    ASSERT_EQ(a.direct_lux.size(), b.direct_lux.size());
    for (std::size_t i = 0; i < a.direct_lux.size(); ++i) {
      if (!b.present(i)) continue;
      ASSERT_EQ(a.direct_lux[i], b.direct_lux[i]) << b.grid.name << " texel " << i;
      worst = std::max(worst, std::fabs(static_cast<double>(a.indirect_lux[i]) - b.indirect_lux[i]) / std::max(1e-3, static_cast<double>(b.indirect_lux[i])));
    }
  }
  EXPECT_LT(worst, 1e-5);
  EXPECT_NE(before.face(Face::floor).direct_lux, after.face(Face::floor).direct_lux);
  // And back: the first poses' direct light again, exactly.
  dragged.set_luminaire_pose(1, s.luminaires[1].position, s.luminaires[1].rotation_deg);
  const Results back = dragged.compute();
  EXPECT_EQ(back.face(Face::floor).direct_lux, before.face(Face::floor).direct_lux);
  EXPECT_EQ(back.face(Face::workplane).direct_lux, before.face(Face::workplane).direct_lux);
}

}  // namespace
}  // namespace luxgrid
