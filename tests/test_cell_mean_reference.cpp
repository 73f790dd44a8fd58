// The direct stage against an independent reference: each texel's cell mean of the bilinear
// candela table, integrated by a converged midpoint quadrature in double, with no near/far or
// curvature rule (only the contract's definition: the mean over the cell of I(d) cos / r^2).
// Cases: narrow Gaussian beams (sigma 4, 8 and 15 degrees) 1.75 m above the working plane on
// 1 to 25 cm texels, straight down and tilted; an asymmetric table, tilted; a source 2 cm from
// a wall. Contract promise checked: every texel with E above 1 % of its face's maximum is within
// 0.1 % of its cell mean.
//
// Also a table measured to 90 degrees with light at the horizon (a step, integrated over the
// lit part of each cell exactly), and the example office's own kinked luminaire. Before the
// curvature rule (docs/direct.md, "The intensity's variation across a cell") the worst errors
// here were 4.7 % (sigma 4, 5 cm), 16 % (10 cm), 21 % (tilted, 25 cm), 6.3 % for the office
// luminaire 0.4 m below the ceiling at 5 cm and 37 % tilted at 10 cm.
#include <gtest/gtest.h>

#include <luxgrid/photometry.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "host/direct/direct_engine.hpp"
#include "support/device_fixture.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;

Photometry table(std::vector<double> c, std::vector<double> g, const std::function<double(double, double)>& f) {
  std::vector<double> cd;
  for (double ci : c)
    for (double gi : g) cd.push_back(f(ci, gi));
  return photometry_from_table(c, g, cd, "reference-table");
}

std::vector<double> steps(double from, double to, double step) {
  std::vector<double> v;
  for (double x = from; x <= to + 1e-9; x += step) v.push_back(x);
  return v;
}

// A rotationally symmetric Gaussian beam I = I0 exp(-gamma^2 / (2 sigma^2)), tabulated every
// 0.5 degrees (as narrow-beam data sheets are), scaled to 1000 lm.
Photometry gaussian_beam(double sigma_deg) {
  const Photometry unit =
      table({0.0}, steps(0, 180, 0.5), [&](double, double g) { return std::exp(-g * g / (2 * sigma_deg * sigma_deg)); });
  const double scale = 1000.0 / integrate_flux(unit).total_lm;
  return table({0.0}, steps(0, 180, 0.5),
               [&](double, double g) { return scale * std::exp(-g * g / (2 * sigma_deg * sigma_deg)); });
}

// Asymmetric in C and gamma, on a 15 x 5 degree grid: 400 (1 + 0.8 sin(gamma) cos C) cos^2(gamma)
// below. The sin(gamma) keeps the nadir value one value for every C, as for any physical
// luminaire (a table whose pole value depends on C has no single intensity straight down).
Photometry asymmetric_table() {
  return table(steps(0, 360, 15), steps(0, 180, 5), [](double c, double g) {
    const double gr = g * k_pi / 180;
    return g <= 90 ? 400.0 * (1 + 0.8 * std::sin(gr) * std::cos(c * k_pi / 180)) * std::pow(std::cos(gr), 2) : 0.0;
  });
}

// Point illuminance at p on a face with unit normal n from a luminaire at lp with frame R.
double point_lux(const Photometry& photometry, const Vec3& lp, const Mat3& R, const Vec3& p, const Vec3& n) {
  const Vec3 d{p[0] - lp[0], p[1] - lp[1], p[2] - lp[2]};
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  const double cos_t = -(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / std::sqrt(r2);
  if (cos_t <= 0) return 0.0;
  // Local direction R^T d; gamma from local -z, C from local +x toward +y.
  const double x = R[0][0] * d[0] + R[1][0] * d[1] + R[2][0] * d[2];
  const double y = R[0][1] * d[0] + R[1][1] * d[1] + R[2][1] * d[2];
  const double z = R[0][2] * d[0] + R[1][2] * d[1] + R[2][2] * d[2];
  const double gamma = std::atan2(std::hypot(x, y), -z) * 180 / k_pi;
  double c = std::atan2(y, x) * 180 / k_pi;
  if (c < 0) c += 360;
  return photometry.intensity_cd(c, gamma) * cos_t / r2;
}

// Cell mean by the m x m midpoint rule, m doubling from 4 until two estimates agree to 2e-6
// (the midpoint rule's error then is a third of that), at most m = 1024.
double cell_mean(const std::function<double(const Vec3&)>& E, const FaceGrid& g, int iu, int iv) {
  double previous = -1;
  for (int m = 4; m <= 1024; m *= 2) {
    double sum = 0;
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        const double a = (iu + (i + 0.5) / m) * g.du, b = (iv + (j + 0.5) / m) * g.dv;
        const Vec3 p{g.origin[0] + a * g.u_axis[0] + b * g.v_axis[0], g.origin[1] + a * g.u_axis[1] + b * g.v_axis[1],
                     g.origin[2] + a * g.u_axis[2] + b * g.v_axis[2]};
        sum += E(p);
      }
    }
    const double mean = sum / (static_cast<double>(m) * m);
    if (previous >= 0 && std::fabs(mean - previous) <= 2e-6 * std::max(mean, 1e-12)) return mean;
    previous = mean;
  }
  return previous;
}

// Cell mean over the part of the cell on the lit side of a plane through the source (normal
// `lit_normal`: lit where (p - source) . lit_normal > 0), for a table that ends at 90 degrees
// with light at the end: the integrand steps there, which a midpoint rule resolves only as
// 1/m. The clipped polygon is cut into triangles, each split into k^2 similar ones with the
// centroid rule (exact for linear functions; the integrand is smooth apart from the table's
// kinks), k doubling until two estimates agree to 2e-6, at most k = 256.
double clipped_cell_mean(const std::function<double(const Vec3&)>& E, const FaceGrid& g, int iu, int iv,
                         const Vec3& source, const Vec3& lit_normal) {
  const auto at = [&](double a, double b) {
    return Vec3{g.origin[0] + a * g.u_axis[0] + b * g.v_axis[0], g.origin[1] + a * g.u_axis[1] + b * g.v_axis[1],
                g.origin[2] + a * g.u_axis[2] + b * g.v_axis[2]};
  };
  const auto side = [&](const Vec3& p) {
    return (p[0] - source[0]) * lit_normal[0] + (p[1] - source[1]) * lit_normal[1] + (p[2] - source[2]) * lit_normal[2];
  };
  std::vector<Vec3> poly = {at(iu * g.du, iv * g.dv), at((iu + 1) * g.du, iv * g.dv), at((iu + 1) * g.du, (iv + 1) * g.dv),
                            at(iu * g.du, (iv + 1) * g.dv)};
  std::vector<Vec3> clipped;  // Sutherland-Hodgman against one plane
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[(i + 1) % poly.size()];
    const double sa = side(a), sb = side(b);
    if (sa > 0) clipped.push_back(a);
    if ((sa > 0) != (sb > 0)) {
      const double t = sa / (sa - sb);
      clipped.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
  }
  if (clipped.size() < 3) return 0.0;
  const auto lerp = [](const Vec3& a, const Vec3& b, double t) {
    return Vec3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
  };
  const auto triangle_area = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 e{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, f{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 x{e[1] * f[2] - e[2] * f[1], e[2] * f[0] - e[0] * f[2], e[0] * f[1] - e[1] * f[0]};
    return 0.5 * std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  };
  double previous = -1;
  for (int k = 4; k <= 256; k *= 2) {
    double sum = 0;
    for (std::size_t t = 1; t + 1 < clipped.size(); ++t) {
      const Vec3 &a = clipped[0], &b = clipped[t], &c = clipped[t + 1];
      const double small = triangle_area(a, b, c) / (static_cast<double>(k) * k);
      // Sub-triangles of the k x k split in barycentric steps: centroids of the upright and
      // the inverted ones.
      for (int i = 0; i < k; ++i) {
        for (int j = 0; j + i < k; ++j) {
          const auto point = [&](double bi, double bj) {
            const Vec3 p = lerp(a, b, bi / k);
            return Vec3{p[0] + (c[0] - a[0]) * bj / k, p[1] + (c[1] - a[1]) * bj / k, p[2] + (c[2] - a[2]) * bj / k};
          };
          sum += E(point(i + 1.0 / 3, j + 1.0 / 3)) * small;
          if (i + j + 1 < k) sum += E(point(i + 2.0 / 3, j + 2.0 / 3)) * small;
        }
      }
    }
    const double mean = sum / (g.du * g.dv);
    if (previous >= 0 && std::fabs(mean - previous) <= 2e-6 * std::max(mean, 1e-12)) return mean;
    previous = mean;
  }
  return previous;
}

class CellMeanReference : public test::DeviceTest {
 protected:
  struct Case {
    const char* what;
    const Photometry* photometry;
    Vec3 position, rotation_deg;
    double texel;
    std::vector<Face> faces;  // checked faces
    bool step_at_90 = false;  // the table ends at 90 degrees with light there (clipped_cell_mean)
  };

  // Worst relative error over the texels of `faces` above 1 % of that face's maximum.
  double worst_error(const Case& c) {
    const Room room{4.0, 3.0, 3.0};
    const auto grids = make_face_grids(room, 0.85, c.texel);
    detail::DirectEngine engine(runtime(), grids, 0.85, std::max(0.9, c.position[2]), {c.photometry}, 1);
    engine.set_luminaires({{c.position, c.rotation_deg, 1.0, 0}});
    detail::DirectRun out;
    engine.run(out);
    const Mat3 R = luminaire_rotation_matrix(c.rotation_deg);
    double worst = 0;
    std::size_t first = 0, checked = 0;
    for (const FaceGrid& g : grids) {
      const bool wanted = std::find(c.faces.begin(), c.faces.end(), g.face) != c.faces.end();
      if (wanted) {
        float face_max = 0;
        for (std::size_t i = 0; i < g.texel_count(); ++i) face_max = std::max(face_max, out.direct_lux[first + i]);
        const auto E = [&](const Vec3& p) { return point_lux(*c.photometry, c.position, R, p, g.normal); };
        for (int iv = 0; iv < g.nv; ++iv) {
          for (int iu = 0; iu < g.nu; ++iu) {
            const float device = out.direct_lux[first + static_cast<std::size_t>(iv * g.nu + iu)];
            if (device <= 0.01f * face_max) continue;
            // The luminaire's local -z (gamma = 0) in the room: the lit side of gamma = 90.
            const double ref = c.step_at_90 ? clipped_cell_mean(E, g, iu, iv, c.position, {-R[0][2], -R[1][2], -R[2][2]})
                                            : cell_mean(E, g, iu, iv);
            const double rel = std::fabs(device - ref) / ref;
            worst = std::max(worst, rel);
            ++checked;
            EXPECT_LT(rel, 1e-3) << c.what << ": " << face_name(g.face) << " texel (" << iu << ", " << iv << ") device "
                                 << device << " reference " << ref;
          }
        }
      }
      first += g.texel_count();
    }
    EXPECT_GT(checked, 0u) << c.what;
    std::printf("%-44s texel %5.3f m: %6zu texels, worst %.2e\n", c.what, c.texel, checked, worst);
    return worst;
  }
};

TEST_F(CellMeanReference, NarrowBeamsHoldTheirCellMeans) {
  const Photometry b4 = gaussian_beam(4), b8 = gaussian_beam(8), b15 = gaussian_beam(15);
  const Vec3 down{2.0, 1.5, 2.6};  // 1.75 m above the working plane at 0.85 m
  for (double texel : {0.05, 0.10, 0.25}) {
    worst_error({"gaussian sigma 4 deg, down", &b4, down, {0, 0, 0}, texel, {Face::workplane}});
    worst_error({"gaussian sigma 8 deg, down", &b8, down, {0, 0, 0}, texel, {Face::workplane}});
    worst_error({"gaussian sigma 15 deg, down", &b15, down, {0, 0, 0}, texel, {Face::workplane}});
    worst_error({"gaussian sigma 4 deg, tilted 25/0/40", &b4, down, {25, 0, 40}, texel, {Face::workplane}});
  }
  worst_error({"gaussian sigma 4 deg, down", &b4, down, {0, 0, 0}, 0.01, {Face::workplane}});
  // Aimed at a wall: the beam lands on wall_x1, 2 m away.
  worst_error({"gaussian sigma 8 deg, at wall_x1", &b8, down, {0, -90, 0}, 0.05, {Face::wall_x1}});
}

TEST_F(CellMeanReference, AsymmetricTiltedAndNearAWall) {
  const Photometry asym = asymmetric_table();
  worst_error({"asymmetric, tilted 30/20/45", &asym, {2.0, 1.5, 2.4}, {30, 20, 45}, 0.1, {Face::workplane, Face::floor}});
  worst_error({"asymmetric, 2 cm from wall_y0", &asym, {2.0, 0.02, 2.4}, {0, 0, 0}, 0.05,
               {Face::wall_y0, Face::floor, Face::workplane}});
}

// A table measured to 90 degrees only, with 230 cd at the horizon: a step there, which lands
// on the walls at the luminaire's height (tilted, so that it crosses them obliquely).
TEST_F(CellMeanReference, StepAtTheEndOfTheMeasuredRange) {
  const Photometry down = table(steps(0, 360, 15), steps(0, 90, 7.5),
                                [](double c, double g) { return 500.0 - 3.0 * g + 40.0 * std::cos(c * k_pi / 180); });
  worst_error({"step at 90, level", &down, {1.2, 1.1, 1.9}, {0, 0, 0}, 0.07,
               {Face::wall_x0, Face::wall_y0, Face::wall_x1, Face::floor}, true});
  worst_error({"step at 90, tilted 0/25/10", &down, {2.9, 1.8, 1.6}, {0, 25, 10}, 0.07,
               {Face::wall_x0, Face::wall_x1, Face::wall_y0, Face::wall_y1, Face::ceiling}, true});
}

// The example office's direct-indirect luminaire (5 degree table with a sharp uplight peak at
// 130 degrees and a kink at 90): a wide distribution whose kinks alone put centre values up to
// about 1e-2 off on 5 cm texels near it.
TEST_F(CellMeanReference, KinkedRealTableNearTheLuminaire) {
  const Photometry di = read_photometry_file(std::string(LUXGRID_SOURCE_DIR) + "/examples/luminaires/direct-indirect.ies");
  worst_error({"direct-indirect, 0.4 m below the ceiling", &di, {2.0, 1.5, 2.6}, {0, 0, 90}, 0.05,
               {Face::ceiling, Face::wall_x0, Face::wall_y0, Face::workplane}});
  worst_error({"direct-indirect, tilted 10/5/30", &di, {1.0, 1.0, 2.2}, {10, 5, 30}, 0.10,
               {Face::ceiling, Face::wall_x0, Face::wall_y0, Face::workplane}});
}

}  // namespace
}  // namespace luxgrid
