// The hierarchical exchange of the radiosity mode (host/indirect/hierarchical.cpp) against
// independent references:
//  - an exact dense solve, test-only: every pair of patches by the closed-form form factors of
//    axis-aligned rectangles (host/indirect/form_factors.hpp, Howell's catalogue, themselves
//    checked against quadrature in test_form_factors.cpp), the working plane by Lambert's exact
//    point-to-rectangle formula, solved by Gauss-Seidel in double;
//  - the energy balance of a closed furnished room (every lumen is absorbed somewhere);
//  - convergence as the tolerance halves.
// The same patches (the layout's leaves) and the same direct input go to both sides, so what is
// measured is the hierarchy's own error.
#include <luxgrid/engine.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include "host/direct/direct_engine.hpp"
#include "host/indirect/form_factors.hpp"
#include "host/indirect/hierarchical.hpp"
#include "support/device_fixture.hpp"
#include "support/isotropic.hpp"
#include "support/obstacle_box.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;
using detail::Interval;

// An empty L x W x 3 m office: ceiling 0.8, walls 0.5, floor 0.2, one isotropic 3000 lm
// source per 12.5 m2 on a grid at 2.9 m.
Scene open_plan(double L, double W, double patch, double texel, double tolerance) {
  Scene s;
  s.name = "open-plan";
  s.room = {L, W, 3.0};
  s.workplane_height = 0.75;
  s.luminaire_plane_height = 2.9;
  s.reflectance.ceiling = 0.8;
  s.reflectance.walls = 0.5;
  s.reflectance.frieze = 0.5;
  s.reflectance.floor = 0.2;
  s.indirect = IndirectMode::radiosity;
  s.texel_size = texel;
  s.patch_size = patch;
  s.radiosity_tolerance = tolerance;
  const int nx = std::max(1, static_cast<int>(std::lround(std::sqrt(L * W / 12.5 * L / W))));
  const int ny = std::max(1, static_cast<int>(std::lround(L * W / 12.5 / nx)));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      LuminaireSpec l;
      l.photometry_path = "isotropic";
      l.photometry = test::isotropic(3000.0);
      l.position = {(i + 0.5) * L / nx, (j + 0.5) * W / ny, 2.9};
      s.luminaires.push_back(l);
    }
  return s;
}

// The direct illuminance at each texel centre from the scene's isotropic point sources (no
// occlusion: the room is empty). Both sides of the comparison take it as their input.
std::vector<float> point_direct(const Scene& s, const std::vector<SceneFace>& faces) {
  std::vector<float> out;
  for (const SceneFace& f : faces)
    for (int iv = 0; iv < f.nv; ++iv)
      for (int iu = 0; iu < f.nu; ++iu) {
        const Vec3 p = f.point((iu + 0.5) * f.du, (iv + 0.5) * f.dv);
        double e = 0;
        for (const LuminaireSpec& l : s.luminaires) {
          const Vec3 d{l.position[0] - p[0], l.position[1] - p[1], l.position[2] - p[2]};
          const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
          const double c = (d[0] * f.normal[0] + d[1] * f.normal[1] + d[2] * f.normal[2]) / std::sqrt(r2);
          if (c > 0) e += 3000.0 / (4 * k_pi) * c / r2;
        }
        out.push_back(static_cast<float>(e));
      }
  return out;
}

// A patch as an axis-aligned rectangle: the plane x[axis] = c, facing `sign`, and its extent on
// every axis.
struct Rect {
  int axis = 2;
  double c = 0.0;
  int sign = 1;
  Interval iv[3];
};

Rect rect_of(const detail::AnyPatchLayout& L, const detail::AnyPatch& p) {
  const SceneFace& f = L.faces[static_cast<std::size_t>(p.face)];
  const Vec3 a = f.point(p.iu0 * f.du, p.iv0 * f.dv), b = f.point(p.iu1 * f.du, p.iv1 * f.dv);
  Rect r;
  for (int k = 0; k < 3; ++k)
    if (std::fabs(f.normal[static_cast<std::size_t>(k)]) > 0.5) r.axis = k;
  r.sign = f.normal[static_cast<std::size_t>(r.axis)] > 0 ? 1 : -1;
  r.c = a[static_cast<std::size_t>(r.axis)];
  for (int k = 0; k < 3; ++k)
    r.iv[k] = {std::min(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)]),
               std::max(a[static_cast<std::size_t>(k)], b[static_cast<std::size_t>(k)])};
  return r;
}

// F from rectangle i to rectangle j, in closed form (both faces of a box room).
double exact_ff(const Rect& i, const Rect& j) {
  if (i.axis == j.axis) {
    if (i.sign == j.sign || i.sign * (j.c - i.c) <= 0) return 0.0;
    const int u = (i.axis + 1) % 3, v = (i.axis + 2) % 3;
    return detail::parallel_rectangles_ff(i.iv[u], i.iv[v], j.iv[u], j.iv[v], std::fabs(j.c - i.c));
  }
  // Perpendicular: X along the common axis, i's distance from j's plane (in front of j) and
  // j's distance from i's plane (in front of i).
  const int k = 3 - i.axis - j.axis;
  const auto in_front = [](Interval x, double c, int sign) {
    const double a = sign * (x.lo - c), b = sign * (x.hi - c);
    return Interval{std::max(0.0, std::min(a, b)), std::max(0.0, std::max(a, b))};
  };
  return detail::perpendicular_rectangles_ff(i.iv[k], in_front(i.iv[j.axis], j.c, j.sign), j.iv[k],
                                             in_front(j.iv[i.axis], i.c, i.sign));
}

// The dense reference: per patch and per layout point, the indirect irradiance (initial lux).
struct DenseAnswer {
  std::vector<double> patch_H, point_H;
};

DenseAnswer dense_reference(const detail::AnyPatchLayout& L, const std::vector<float>& direct) {
  const std::size_t n = L.patches.size();
  std::vector<Rect> R;
  for (const auto& p : L.patches) R.push_back(rect_of(L, p));
  // F_ij for i < j in closed form, F_ji by reciprocity; two threads over the rows.
  std::vector<float> F(n * n, 0.0f);
  const auto rows = [&](std::size_t first, std::size_t step) {
    for (std::size_t i = first; i < n; i += step)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double f = exact_ff(R[i], R[j]);
        F[i * n + j] = static_cast<float>(f);
        F[j * n + i] = static_cast<float>(f * L.patches[i].area / L.patches[j].area);
      }
  };
  std::thread other(rows, 1, 2);
  rows(0, 2);
  other.join();
  const std::vector<double> E = L.patch_direct(direct);
  std::vector<double> B(n, 0.0);
  for (int sweep = 0; sweep < 400; ++sweep) {
    double change = 0, size = 0;
    for (std::size_t i = 0; i < n; ++i) {
      double h = 0;
      for (std::size_t j = 0; j < n; ++j) h += F[i * n + j] * B[j];
      const double b = L.patches[i].rho * (E[i] + h);
      change = std::max(change, std::fabs(b - B[i]));
      size = std::max(size, b);
      B[i] = b;
    }
    if (change <= 1e-10 * size) break;
  }
  DenseAnswer a;
  a.patch_H.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double h = 0;
    for (std::size_t j = 0; j < n; ++j) h += F[i * n + j] * B[j];
    a.patch_H[i] = h;
  }
  for (std::size_t k = 0; k < L.positions.size(); ++k) {
    const std::array<double, 3> p{L.positions[k].s[0], L.positions[k].s[1], L.positions[k].s[2]};
    const std::array<double, 3> up{L.normals[k].s[0], L.normals[k].s[1], L.normals[k].s[2]};
    double h = 0;
    for (std::size_t j = 0; j < n; ++j) {
      detail::AxisRect q;
      q.axis = R[j].axis;
      q.coord = R[j].c;
      q.u = R[j].iv[(q.axis + 1) % 3];
      q.v = R[j].iv[(q.axis + 2) % 3];
      h += detail::point_to_rectangle_ff(p, up, q) * B[j];
    }
    a.point_H.push_back(h);
  }
  return a;
}

struct Agreement {
  double p95 = 0, worst_face_mean = 0;
  std::size_t links = 0;
};

// The hierarchy at `tolerance` against the dense answer: per texel total illuminance (direct +
// indirect) over every face, and the faces' area means.
Agreement compare(detail::ClRuntime& runtime, Scene s, double tolerance, const DenseAnswer* given, DenseAnswer* keep) {
  s.radiosity_tolerance = tolerance;
  const std::vector<SceneFace> faces = scene_faces(s);
  std::vector<std::vector<CellPart>> parts;
  for (const SceneFace& f : faces) parts.push_back(cell_parts(f));
  const detail::Occluders none;
  detail::HierarchicalRadiosity hr(runtime, s, faces, parts, none, nullptr, tolerance);
  const std::vector<float> direct = point_direct(s, faces);
  detail::AnyRadiosityRun run;
  hr.run(direct, run);
  EXPECT_LT(run.solve.relative_residual, 1e-6);
  DenseAnswer computed;
  if (!given) {
    computed = dense_reference(hr.layout(), direct);
    given = &computed;
  }
  std::vector<float> dense_lux;
  hr.layout().scatter(given->patch_H, given->point_H, dense_lux);
  Agreement a;
  a.links = hr.link_count();
  std::vector<double> err;
  std::size_t first = 0;
  for (const SceneFace& f : faces) {
    double sh = 0, sd = 0;
    for (std::size_t i = 0; i < f.texel_count(); ++i) {
      const double d = static_cast<double>(direct[first + i]) + dense_lux[first + i];
      const double h = static_cast<double>(direct[first + i]) + run.indirect_lux[first + i];
      sd += d;
      sh += h;
      err.push_back(std::fabs(h - d) / d);
    }
    a.worst_face_mean = std::max(a.worst_face_mean, std::fabs(sh / sd - 1.0));
    first += f.texel_count();
  }
  std::sort(err.begin(), err.end());
  a.p95 = err[static_cast<std::size_t>(0.95 * static_cast<double>(err.size()))];
  if (keep) *keep = *given;
  return a;
}

class HierarchicalRadiosity : public test::DeviceTest {};

// Issue 15's reference case: the empty 30 x 20 x 3 m room at 0.5 m patches (6400 patches, 41
// million exact form factors), 48 sources. At the default tolerance (1 %) every texel's total
// illuminance agrees with the exact dense solve to 1 % at the 95th percentile and every face
// mean to 0.3 %.
TEST_F(HierarchicalRadiosity, AgreesWithTheExactDenseSolveIn30x20Room) {
  const Scene s = open_plan(30.0, 20.0, 0.5, 0.25, 0.01);
  const Agreement a = compare(runtime(), s, 0.01, nullptr, nullptr);
  std::printf("30 x 20 m at 0.5 m: %zu links, p95 %.4f, worst face mean %.4f\n", a.links, a.p95, a.worst_face_mean);
  EXPECT_LT(a.p95, 0.01);
  EXPECT_LT(a.worst_face_mean, 0.003);
}

// Results converge as the tolerance halves: against the same dense answer, the 95th percentile
// of the per-texel error falls at every halving, and the links grow.
TEST_F(HierarchicalRadiosity, ConvergesAsTheToleranceHalves) {
  const Scene s = open_plan(12.0, 8.0, 0.5, 0.25, 0.04);
  DenseAnswer dense;
  const Agreement a = compare(runtime(), s, 0.04, nullptr, &dense);
  const Agreement b = compare(runtime(), s, 0.02, &dense, nullptr);
  const Agreement c = compare(runtime(), s, 0.01, &dense, nullptr);
  const Agreement d = compare(runtime(), s, 0.005, &dense, nullptr);
  for (const Agreement* x : {&a, &b, &c, &d})
    std::printf("links %zu: p95 %.5f, worst face mean %.5f\n", x->links, x->p95, x->worst_face_mean);
  EXPECT_LT(b.p95, a.p95);
  EXPECT_LT(c.p95, b.p95);
  EXPECT_LT(d.p95, c.p95);
  EXPECT_LT(a.links, b.links);
  EXPECT_LT(b.links, c.links);
  EXPECT_LT(c.links, d.links);
  EXPECT_LT(c.p95, 0.01);
}

// A closed furnished room: every lumen the luminaires put on the enclosure's faces is absorbed
// there in the end, sum (1 - rho) A (E + H) = sum A E over the room's and the boxes' faces
// (0.1 %), with desks, a cabinet against a wall and a rotated desk in the way.
TEST_F(HierarchicalRadiosity, FurnishedRoomKeepsTheEnergyBalance) {
  Scene s = open_plan(12.0, 8.0, 0.4, 0.2, 0.01);
  s.obstacles = {test::box("desk-1", {3.0, 2.0, 0.0}, {1.6, 0.8, 0.75}), test::box("desk-2", {8.0, 2.5, 0.0}, {1.6, 0.8, 0.75}, 30.0),
                 test::box("desk-3", {4.0, 5.5, 0.0}, {1.6, 0.8, 0.75}), test::box("cabinet", {10.0, 7.7, 0.0}, {1.2, 0.6, 2.0})};
  s.obstacles[1].reflectance = {0.6, 0.2, 0.4};
  EngineOptions options;
  options.exchange = RadiosityExchange::hierarchical;
  Engine engine(s, options);
  const Results r = engine.compute();
  ASSERT_EQ(r.solver.exchange, "hierarchical");
  EXPECT_GT(r.solver.links, 0u);
  double incident = 0, absorbed = 0;
  const auto rho_of = [&](const FaceResult& f) -> double {
    const std::string& name = f.grid.name;
    if (name == "floor") return *s.reflectance.floor;
    if (name == "ceiling") return s.reflectance.ceiling;
    if (name.rfind("wall", 0) == 0) return s.reflectance.walls;
    for (const Obstacle& o : s.obstacles) {
      if (name.rfind(o.name + ".", 0) != 0) continue;
      if (name == o.name + ".top") return o.reflectance.top;
      if (name == o.name + ".bottom") return o.reflectance.bottom;
      return o.reflectance.sides;
    }
    return -1.0;
  };
  for (const FaceResult& f : r.faces) {
    if (f.grid.name == "workplane") continue;
    const double rho = rho_of(f);
    ASSERT_GE(rho, 0.0) << f.grid.name;
    for (std::size_t i = 0; i < f.direct_lux.size(); ++i) {
      if (!f.present(i)) continue;
      const double a = f.area_of(i);
      incident += a * f.direct_lux[i];
      absorbed += a * (1.0 - rho) * (static_cast<double>(f.direct_lux[i]) + f.indirect_lux[i]);
    }
  }
  EXPECT_NEAR(absorbed / incident, 1.0, 1e-3) << incident << " lm in, " << absorbed << " lm absorbed";
  // And the direct flux is the luminaires' (the direct stage's own identity).
  EXPECT_NEAR(incident / r.luminaire_lumens, 1.0, 1e-3);
}

// The link budget is enforced as the links are found, before any form factor is computed, and
// the refusal names the key to change. Here the 12 x 8 m room (about 0.9 million links at the
// default) against a budget of 100 000.
TEST_F(HierarchicalRadiosity, RefusesMoreLinksThanItsBudget) {
  const Scene s = open_plan(12.0, 8.0, 0.5, 0.25, 0.01);
  const std::vector<SceneFace> faces = scene_faces(s);
  std::vector<std::vector<CellPart>> parts;
  for (const SceneFace& f : faces) parts.push_back(cell_parts(f));
  const detail::Occluders none;
  try {
    detail::HierarchicalRadiosity hr(runtime(), s, faces, parts, none, nullptr, 0.01, 100000);
    FAIL() << "the budget was not checked";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("/radiosity_tolerance: the hierarchical exchange needs more than 100000 links", 0), 0u) << msg;
    EXPECT_NE(msg.find("use a larger radiosity_tolerance or patch_size"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace luxgrid
