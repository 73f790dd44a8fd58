// Luminous openings against an independent reference (contract, "Luminaires of real size").
// The reference integrates the contract's definition directly, in double: every part of the
// opening emits I(d) times its share, its area projected onto a plane normal to d over the
// whole opening's (for a flat opening the share is 1 and the part's area divides), so that
//   E(P) = sum_k int_k I(d) s_k(d) cos(theta_P) / r^2 dA / A_k,
// and a texel is the mean of E over its cell. It shares nothing with the engine: the shares
// come from the shapes' projected areas in closed form (the cylinder's from a true cylinder,
// not the engine's ring of facets), the integral is a tensor Gauss-Legendre rule over cell and
// opening, refined until two estimates agree, and the intensity is the model's bilinear
// I(C, gamma). The point model is far off here (2.1 x on the ceiling above the example's
// luminaire, issue 13).
#include <gtest/gtest.h>

#include <luxgrid/photometry.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "host/direct/direct_engine.hpp"
#include "support/gauss_legendre.hpp"
#include "support/device_fixture.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

// Composite rule on [0, 1]: `segments` pieces of n-point Gauss.
struct Rule {
  std::vector<double> t, w;
};
Rule composite(int segments, int n) {
  const test::QuadratureRule q = test::composite_gauss_legendre(n, segments, 0.0, 1.0);
  return {q.x, q.w};
}

using V = Vec3;
V add(const V& a, const V& b, double s = 1) { return {a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]}; }
double dot(const V& a, const V& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// One flat emitting surface in the luminaire's frame: point(s, t) for s, t in [0, 1], its area
// element, its outward normal (zero: emits both ways, share 1 / area).
struct Surface {
  std::function<V(double, double)> point;
  std::function<double(double, double)> jacobian;  // dA / (ds dt)
  V normal;
  double area;
  double size_s, size_t;  // lengths along the two parameters, for the rule
  int min_segments_s = 1;    // the cylinder's side: its share has a kink in the angle
  bool normal_turns = false;  // the cylinder's side: the normal at (s, t) is (cos 2 pi s, sin 2 pi s, 0)
};

struct Opening {
  std::vector<Surface> surfaces;
  std::function<double(const V&)> projected;  // the whole opening's projected area along d (local); unused when flat
};

Surface rectangle(const V& centre, const V& a, const V& b, const V& normal) {
  const double area = 4 * std::sqrt(dot(a, a) * dot(b, b));
  return {[=](double s, double t) { return add(add(centre, a, 2 * s - 1), b, 2 * t - 1); }, [=](double, double) { return area; },
          normal, area, 2 * std::sqrt(dot(a, a)), 2 * std::sqrt(dot(b, b))};
}

Surface disk(const V& centre, double radius, const V& normal) {
  // s: radius fraction, t: angle fraction.
  return {[=](double s, double t) {
            return add(centre, {radius * s * std::cos(2 * k_pi * t), radius * s * std::sin(2 * k_pi * t), 0.0});
          },
          [=](double s, double) { return 2 * k_pi * radius * radius * s; }, normal, k_pi * radius * radius, radius,
          2 * k_pi * radius};
}

Opening flat_rectangle(double L, double W) { return {{rectangle({0, 0, 0}, {L / 2, 0, 0}, {0, W / 2, 0}, {0, 0, 0})}, {}}; }
Opening flat_disk(double D) { return {{disk({0, 0, 0}, D / 2, {0, 0, 0})}, {}}; }

Opening box(double L, double W, double H) {
  const double x = L / 2, y = W / 2, z = H / 2;
  Opening o;
  o.surfaces = {rectangle({0, 0, -z}, {x, 0, 0}, {0, y, 0}, {0, 0, -1}), rectangle({0, 0, z}, {x, 0, 0}, {0, y, 0}, {0, 0, 1}),
                rectangle({x, 0, 0}, {0, y, 0}, {0, 0, z}, {1, 0, 0}),   rectangle({-x, 0, 0}, {0, y, 0}, {0, 0, z}, {-1, 0, 0}),
                rectangle({0, y, 0}, {x, 0, 0}, {0, 0, z}, {0, 1, 0}),   rectangle({0, -y, 0}, {x, 0, 0}, {0, 0, z}, {0, -1, 0})};
  o.projected = [=](const V& d) { return L * W * std::fabs(d[2]) + W * H * std::fabs(d[0]) + L * H * std::fabs(d[1]); };
  return o;
}

// A true cylinder: its side's normal turns with the angle, so the share at each point of the
// side uses that point's own normal (see `E` below), and the angle is cut into at least 12
// segments (24 for the finer estimate) because the share has a kink in it.
Opening cylinder(double D, double H) {
  const double r = D / 2, z = H / 2;
  Opening o;
  o.surfaces = {disk({0, 0, -z}, r, {0, 0, -1}), disk({0, 0, z}, r, {0, 0, 1})};
  o.surfaces.push_back({[=](double s, double t) {
                          return V{r * std::cos(2 * k_pi * s), r * std::sin(2 * k_pi * s), -z + H * t};
                        },
                        [=](double, double) { return 2 * k_pi * r * H; }, {0, 0, 0} /* normal_turns */, 2 * k_pi * r * H,
                        k_pi * D, H, 12, true});
  o.projected = [=](const V& d) { return k_pi * r * r * std::fabs(d[2]) + D * H * std::hypot(d[0], d[1]); };
  return o;
}

struct Luminaire {
  const Photometry* photometry;
  Opening opening;
  V position, rotation_deg;
};

// Illuminance at P (unit face normal n into the room) from the opening, with `segments` x n
// Gauss points per unit of the surfaces' parameters for every `spacing` metres.
double E(const Luminaire& l, const Mat3& R, const V& P, const V& n, double spacing, int order, int density) {
  double sum = 0;
  for (const Surface& s : l.opening.surfaces) {
    const Rule a = composite(std::clamp(std::max(s.min_segments_s * density, static_cast<int>(std::ceil(s.size_s / spacing))), 1, 96), order);
    const Rule b = composite(std::clamp(static_cast<int>(std::ceil(s.size_t / spacing)), 1, 96), order);
    for (std::size_t i = 0; i < a.t.size(); ++i) {
      for (std::size_t j = 0; j < b.t.size(); ++j) {
        const V xl = s.point(a.t[i], b.t[j]);
        const V x = add(l.position, {R[0][0] * xl[0] + R[0][1] * xl[1] + R[0][2] * xl[2],
                                     R[1][0] * xl[0] + R[1][1] * xl[1] + R[1][2] * xl[2],
                                     R[2][0] * xl[0] + R[2][1] * xl[1] + R[2][2] * xl[2]});
        const V d = add(P, x, -1);
        const double r2 = dot(d, d), r = std::sqrt(r2);
        const double cos_p = -dot(d, n) / r;
        if (cos_p <= 0) continue;
        // Local direction R^T d / r.
        const V dl{(R[0][0] * d[0] + R[1][0] * d[1] + R[2][0] * d[2]) / r, (R[0][1] * d[0] + R[1][1] * d[1] + R[2][1] * d[2]) / r,
                   (R[0][2] * d[0] + R[1][2] * d[1] + R[2][2] * d[2]) / r};
        double share_per_area;
        if (s.normal == V{0, 0, 0} && !s.normal_turns) {
          share_per_area = 1 / s.area;
        } else {
          const V nl = s.normal_turns ? V{std::cos(2 * k_pi * a.t[i]), std::sin(2 * k_pi * a.t[i]), 0} : s.normal;
          const double c = dot(nl, dl);
          if (c <= 0) continue;
          share_per_area = c / l.opening.projected(dl);
        }
        const double gamma = std::atan2(std::hypot(dl[0], dl[1]), -dl[2]) * 180 / k_pi;
        double C = std::atan2(dl[1], dl[0]) * 180 / k_pi;
        if (C < 0) C += 360;
        sum += a.w[i] * b.w[j] * s.jacobian(a.t[i], b.t[j]) * share_per_area * l.photometry->intensity_cd(C, gamma) * cos_p / r2;
      }
    }
  }
  return sum;
}

// Cell mean of E over texel (iu, iv): the cell cut into sub x sub parts (the integrand has
// kinks inside cells level with a box's faces), order x order Gauss points in each, the
// opening's spacing `refine` times the distance e from the cell to the opening.
double cell_mean(const Luminaire& l, const Mat3& R, const FaceGrid& g, int iu, int iv, double e, int sub, int order,
                 double refine) {
  const Rule r = composite(sub, order);
  double sum = 0;
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    for (std::size_t j = 0; j < r.t.size(); ++j) {
      const V p = add(add(g.origin, g.u_axis, (iu + r.t[i]) * g.du), g.v_axis, (iv + r.t[j]) * g.dv);
      sum += r.w[i] * r.w[j] * E(l, R, p, g.normal, refine * e, 4, sub == 1 ? 1 : 2);
    }
  }
  return sum;
}

class OpeningReference : public test::DeviceTest {
 protected:
  struct Case {
    const char* what;
    Luminaire lum;
    double texel;
    std::vector<Face> faces;
    double tolerance;
    // Wall texels level with the opening (their cell's heights overlap it) see its faces edge
    // on: a part's share turns on or off inside the cell, which the engine takes at the cell
    // centre (docs/direct.md, "Luminous openings"). They get their own measured limit.
    double level_tolerance = 0.0;
  };

  // Worst relative error over (a sample of at most ~120 of) the texels of `faces` above 1 % of
  // their face's maximum.
  double worst_error(const Case& c) {
    const Room room{4.0, 3.0, 3.0};
    const auto grids = make_face_grids(room, 0.85, c.texel);
    const std::vector<const Photometry*> distributions{c.lum.photometry};
    const auto emitters = detail::make_opening_emitters(*c.lum.photometry);
    EXPECT_TRUE(emitters != nullptr) << c.what;
    const detail::LuminaireInstance instance{c.lum.position, c.lum.rotation_deg, 1.0, 0, emitters};
    detail::DirectEngine engine(runtime(), grids, 0.85, std::max(0.9, c.lum.position[2]), distributions,
                                detail::device_entry_count(instance.opening.get()));
    engine.set_luminaires({instance});
    detail::DirectRun out;
    engine.run(out);
    const Mat3 R = luminaire_rotation_matrix(c.lum.rotation_deg);
    const OpeningShape shape = luminous_opening_shape(*c.lum.photometry);
    double worst = 0, worst_convergence = 0;
    std::string worst_at;
    std::size_t first = 0, checked = 0;
    for (const FaceGrid& g : grids) {
      if (std::find(c.faces.begin(), c.faces.end(), g.face) != c.faces.end()) {
        float face_max = 0;
        std::size_t relevant = 0;
        for (std::size_t i = 0; i < g.texel_count(); ++i) face_max = std::max(face_max, out.direct_lux[first + i]);
        for (std::size_t i = 0; i < g.texel_count(); ++i) relevant += out.direct_lux[first + i] > 0.01f * face_max ? 1 : 0;
        const std::size_t stride = std::max<std::size_t>(1, relevant / 120) | 1;  // odd: not aligned with rows
        std::size_t seen = 0;
        for (int iv = 0; iv < g.nv; ++iv) {
          for (int iu = 0; iu < g.nu; ++iu) {
            const float device = out.direct_lux[first + static_cast<std::size_t>(iv * g.nu + iu)];
            if (device <= 0.01f * face_max || seen++ % stride != 0) continue;
            const V centre = add(add(g.origin, g.u_axis, (iu + 0.5) * g.du), g.v_axis, (iv + 0.5) * g.dv);
            // Distance from the cell to the opening's bounding box.
            const V d = add(centre, c.lum.position, -1);
            const V half{shape.length / 2, (shape.shape == "disk" || shape.shape == "cylinder" ? shape.length : shape.width) / 2,
                         shape.height / 2};
            double out2 = 0;
            for (int k = 0; k < 3; ++k) {
              const double local = R[0][k] * d[0] + R[1][k] * d[1] + R[2][k] * d[2];
              const double o = std::max(std::fabs(local) - half[static_cast<std::size_t>(k)], 0.0);
              out2 += o * o;
            }
            const double e = std::max(std::sqrt(out2) - 0.71 * c.texel, 0.02);
            const double coarse = cell_mean(c.lum, R, g, iu, iv, e, 1, 4, 0.5);
            const double ref = cell_mean(c.lum, R, g, iu, iv, e, 3, 4, 0.3);
            worst_convergence = std::max(worst_convergence, std::fabs(coarse - ref) / ref);
            const double rel = std::fabs(device - ref) / ref;
            const double z0 = g.origin[2] + iv * g.dv * g.v_axis[2], z1 = z0 + g.dv * g.v_axis[2];
            const bool level = is_wall(g.face) && std::min(z0, z1) < c.lum.position[2] + 0.5 * shape.height &&
                               std::max(z0, z1) > c.lum.position[2] - 0.5 * shape.height;
            const double tolerance = level ? c.level_tolerance : c.tolerance;
            EXPECT_LT(std::fabs(coarse - ref) / ref, 0.5 * tolerance) << c.what << ": the reference is not converged";
            if (rel > worst) {
              worst = rel;
              worst_at = std::string(face_name(g.face)) + " (" + std::to_string(iu) + ", " + std::to_string(iv) + ")";
            }
            ++checked;
            EXPECT_LT(rel, tolerance) << c.what << ": " << face_name(g.face) << " texel (" << iu << ", " << iv
                                        << ") device " << device << " reference " << ref;
          }
        }
      }
      first += g.texel_count();
    }
    EXPECT_GT(checked, 0u) << c.what;
    std::printf("%-52s texel %4.2f m: %4zu texels, worst %.2e at %s (reference converged to %.1e)\n", c.what, c.texel,
                checked, worst, worst_at.c_str(), worst_convergence);
    return worst;
  }
};

std::vector<double> steps(double from, double to, double step) {
  std::vector<double> v;
  for (double x = from; x <= to + 1e-9; x += step) v.push_back(x);
  return v;
}

// A rotationally symmetric table on a 5 degree grid with the file's opening: `down` times
// cos(gamma) below, `up` times |cos(gamma)| above.
Photometry with_opening(double down, double up, LuminousOpening o, const char* format = "IES LM-63-2002") {
  std::vector<double> cd;
  for (double g : steps(0, 180, 5)) cd.push_back((g <= 90 ? down : up) * std::fabs(std::cos(g * k_pi / 180)));
  Photometry p = photometry_from_table({0.0}, steps(0, 180, 5), cd, "opening-table");
  p.format = format;
  p.luminous_opening_m = o;
  return p;
}

TEST_F(OpeningReference, FlatPanelNearAWall) {
  // 0.6 m square panel, 2.5 m high, its edge 0.2 m from wall_x0 (LM-63: width, length).
  const Photometry panel = with_opening(1000, 0, {0.6, 0.6, 0.0, {}});
  worst_error({"0.6 m panel, edge 0.2 m from wall_x0", {&panel, flat_rectangle(0.6, 0.6), {0.5, 1.5, 2.5}, {0, 0, 0}}, 0.10,
               {Face::wall_x0, Face::workplane}, 2e-3, 2e-3});
}

TEST_F(OpeningReference, UplightDiskBelowTheCeiling) {
  const Photometry d = with_opening(300, 1000, {-0.5, -0.5, 0.0, {}});
  worst_error({"0.5 m disk 0.3 m below the ceiling", {&d, flat_disk(0.5), {2.0, 1.5, 2.7}, {0, 0, 0}}, 0.05, {Face::ceiling}, 2e-3, 2e-3});
}

TEST_F(OpeningReference, ExampleLuminaireBoxBelowTheCeiling) {
  const Photometry di = read_photometry_file(std::string(LUXGRID_SOURCE_DIR) + "/examples/luminaires/direct-indirect.ies");
  const OpeningShape s = luminous_opening_shape(di);
  ASSERT_EQ(s.shape, "box");
  worst_error({"example box 1.2 x 0.15 x 0.05, 0.4 m below the ceiling",
               {&di, box(s.length, s.width, s.height), {2.0, 1.5, 2.6}, {0, 0, 90}}, 0.10, {Face::ceiling, Face::wall_y0},
               1e-2, 2.5e-2});
}

TEST_F(OpeningReference, CylinderPendant) {
  // 0.3 m diameter, 0.3 m high (LM-63: negative width and length are round); the engine's
  // side is a ring of 12 facets, the reference's a true cylinder.
  const Photometry c = with_opening(800, 400, {-0.3, -0.3, 0.3, {}});
  worst_error({"cylinder 0.3 x 0.3 m, 0.5 m below the ceiling", {&c, cylinder(0.3, 0.3), {2.0, 1.5, 2.5}, {0, 0, 0}}, 0.10,
               {Face::ceiling, Face::wall_y0}, 2e-2, 3e-2});
}


// Conservation: whatever the shape, the direct flux over the six room faces is the luminaire's
// flux (the parts' shares add up to 1 in every direction, and every band's weights to 1), to
// the grid accuracy, as for a point. The shares themselves add up to 1 over a sphere of
// directions (checked on the host copy).
TEST_F(OpeningReference, EveryShapeConservesTheFlux) {
  struct Shape {
    const char* what;
    LuminousOpening o;
  };
  for (const Shape& sh : {Shape{"rectangle", {0.3, 1.2, 0.0, {}}}, Shape{"disk", {-0.4, -0.4, 0.0, {}}}, Shape{"box", {0.3, 0.6, 0.2, {}}},
                          Shape{"cylinder", {-0.3, -0.3, 0.4, {}}}, Shape{"vertical line", {0.0, 0.0, 0.5, {}}},
                          // width b1 along C0, length along C90, side heights C0, then C90, C180, C270
                          Shape{"EULUMDAT box", {0.3, 0.6, 0.1, std::array<double, 3>{0.2, 0.0, 0.05}}}}) {
    Photometry p = with_opening(600, 300, sh.o);
    if (std::string(sh.what) == "EULUMDAT box") p.format = "EULUMDAT";
    const auto emitters = detail::make_opening_emitters(p);
    ASSERT_TRUE(emitters != nullptr) << sh.what;
    for (const detail::EmitterLevel& level : emitters->levels) {
      std::vector<double> weight(emitters->model.parts.size(), 0.0);
      for (const detail::EmitterPoint& q : level.points) weight[q.part] += q.weight;
      for (double w : weight) EXPECT_NEAR(w, 1.0, 1e-12) << sh.what;
    }
    for (int i = 0; i < 200; ++i) {
      // A Fibonacci sphere of directions.
      const double zz = -1 + (i + 0.5) / 100.0, phi = 2.39996322972865332 * i, rho = std::sqrt(1 - zz * zz);
      const V d{rho * std::cos(phi), rho * std::sin(phi), zz};
      double sum = 0;
      for (std::size_t k = 0; k < emitters->model.parts.size(); ++k) sum += detail::part_share(emitters->model, k, d);
      EXPECT_NEAR(sum, 1.0, 1e-12) << sh.what;
    }
    const Room room{4.0, 3.0, 3.0};
    const auto grids = make_face_grids(room, 0.85, 0.05);
    const detail::LuminaireInstance instance{{2.0, 1.5, 2.4}, {10, 0, 30}, 1.0, 0, emitters};
    detail::DirectEngine engine(runtime(), grids, 0.85, 2.4, {&p}, detail::device_entry_count(instance.opening.get()));
    engine.set_luminaires({instance});
    detail::DirectRun out;
    engine.run(out, false);
    double six = 0;
    for (int f = 0; f < 6; ++f) six += out.channel_flux_lm[static_cast<std::size_t>(f)];
    const double lm = integrate_flux(p).total_lm;
    EXPECT_NEAR(six, lm, 1e-3 * lm) << sh.what;
    std::printf("%-14s %3zu device entries: six faces %.2f lm, luminaire %.2f lm (%+.1e)\n", sh.what,
                detail::device_entry_count(instance.opening.get()), six, lm, six / lm - 1);
  }
}

}  // namespace
}  // namespace luxgrid
