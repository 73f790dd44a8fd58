// The faces of a room of any shape, with its obstacles, enclose the light exactly once
// (contract: "the direct flux over all faces, room and obstacles, equals the luminaire
// lumens"). An isotropic point source sends I dω into every solid angle; summing
// I cos(theta) / r^2 over every present cell's part on its face, where the point sees the source
// (host/scene/occluders.cpp), must give 4 pi I: a face missing, counted twice, left out wrongly
// (flat against another), a partial cell with the wrong part, or a shadow in the wrong place
// would each break the sum. This is the conservation law the direct kernels will be held to; it
// tests scene_faces(), cell_part() and the occluders on the host, with no kernel of ours.
#include <luxgrid/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "host/scene/occluders.hpp"
#include "support/obstacle_box.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

bool inside_face(const SceneFace& f, double u, double v) {
  if (!f.region.empty() && !point_in_polygon(f.region, {u, v})) return false;
  for (const auto& hole : f.holes)
    if (point_in_polygon(std::vector<Vec2>(hole.begin(), hole.end()), {u, v})) return false;
  return true;
}

struct FluxSum {
  double total = 0.0;   // sum over faces of the visible solid angle, in units of 4 pi
  double shadowed = 0.0;  // the part of the faces' solid angle that the occluders hid
};

// Midpoint rule with n x n points per cell, each point weighted by du dv / n^2 where it lies on
// the face (the mask integrates each cell's part, as cell_part() measures it).
FluxSum enclosed_solid_angle(const Scene& scene, const Vec3& source, int n) {
  const std::vector<SceneFace> faces = scene_faces(scene);
  const detail::Occluders occluders = detail::make_occluders(scene);
  FluxSum sum;
  for (const SceneFace& f : faces) {
    if (f.kind == FaceKind::workplane) continue;  // a transparent measuring plane, not a face of the enclosure
    const double w = f.du * f.dv / (n * n);
    for (int iv = 0; iv < f.nv; ++iv) {
      for (int iu = 0; iu < f.nu; ++iu) {
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i < n; ++i) {
            const double u = (iu + (i + 0.5) / n) * f.du, v = (iv + (j + 0.5) / n) * f.dv;
            if (!inside_face(f, u, v)) continue;
            const Vec3 p = f.point(u, v);
            const Vec3 d{source[0] - p[0], source[1] - p[1], source[2] - p[2]};
            const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            const double c = (d[0] * f.normal[0] + d[1] * f.normal[1] + d[2] * f.normal[2]) / std::sqrt(r2);
            if (c <= 0.0) continue;
            const double dw = w * c / r2 / (4 * k_pi);
            if (occluders.blocked(p, source)) {
              sum.shadowed += dw;
            } else {
              sum.total += dw;
            }
          }
        }
      }
    }
  }
  return sum;
}

Scene furnished_l() {
  Scene s;
  s.room = Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0);
  s.workplane_height = 0.85;
  s.texel_size = 0.1;
  s.obstacles = {
      test::box("desk-1", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75}),
      test::box("desk-2", {6.0, 2.0, 0.0}, {1.6, 0.8, 0.75}, 30.0),
      test::box("cabinet", {1.0, 6.7, 0.0}, {1.2, 0.6, 2.0}),        // against wall_4 (y = 7): no side_2
      test::box("column", {3.8, 3.8, 0.0}, {0.4, 0.4, 3.0}),         // floor to ceiling, by the inner corner
      test::box("baffle", {5.0, 2.0, 2.2}, {2.0, 0.05, 0.4}),        // hung: all six faces
      test::box("monitor", {2.0, 1.3, 0.75}, {0.5, 0.2, 0.35}),      // standing on desk-1: no bottom
  };
  return s;
}

TEST(EnclosureFlux, AnLWithFurnitureReceivesEverySolidAngleOnce) {
  const Scene s = furnished_l();
  // The source sits in the lower wing, with the column, the baffle and both desks casting
  // shadows, and the upper wing seen only past the corner.
  const FluxSum sum = enclosed_solid_angle(s, {5.5, 1.5, 2.6}, 8);
  EXPECT_NEAR(sum.total, 1.0, 1e-3) << "shadowed " << sum.shadowed;
  RecordProperty("total", std::to_string(sum.total));
  EXPECT_GT(sum.shadowed, 0.05);  // a real share of the room lies in shadow, counted once only
}

TEST(EnclosureFlux, TheSourceAboveADeskInTheUpperWing) {
  const FluxSum sum = enclosed_solid_angle(furnished_l(), {1.5, 5.0, 1.9}, 8);
  EXPECT_NEAR(sum.total, 1.0, 1e-3) << "shadowed " << sum.shadowed;
  RecordProperty("total", std::to_string(sum.total));
}

TEST(EnclosureFlux, StackedAndSideBySideBoxesInTheBoxRoom) {
  Scene s;
  s.room = Room(5.0, 4.0, 3.0);
  s.texel_size = 0.1;
  s.obstacles = {
      test::box("a", {0.5, 1.0, 0.0}, {1.0, 1.0, 2.0}),     // against wall_x0
      test::box("b", {1.5, 1.0, 0.0}, {1.0, 1.0, 1.0}),     // beside a, lower
      test::box("base", {3.5, 2.0, 0.0}, {1.0, 1.0, 1.0}),
      test::box("top", {3.5, 2.0, 1.0}, {0.5, 0.5, 0.5}),   // on base
  };
  const FluxSum sum = enclosed_solid_angle(s, {2.5, 3.0, 2.5}, 8);
  EXPECT_NEAR(sum.total, 1.0, 1e-3) << "shadowed " << sum.shadowed;
  RecordProperty("total", std::to_string(sum.total));
}

}  // namespace
}  // namespace luxgrid
