// Closed-form rectangle form factors against independent references: published values,
// textbook closed forms for special cases, and brute-force Gauss-Legendre quadrature of the
// defining double area integral.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "host/indirect/form_factors.hpp"
#include "support/gauss_legendre.hpp"

namespace {

using luxgrid::detail::AxisRect;
using luxgrid::detail::Interval;
using luxgrid::detail::parallel_rectangles_ff;
using luxgrid::detail::perpendicular_rectangles_ff;
using luxgrid::detail::point_to_rectangle_ff;

constexpr double k_pi = 3.14159265358979323846;

// Gauss-Legendre nodes and weights on [a, b] (Newton iteration on P_n).
using Rule = luxgrid::test::QuadratureRule;

// Composite rule: `panels` equal panels of an n-point rule.
Rule composite(int n, int panels, Interval iv) {
  return luxgrid::test::composite_gauss_legendre(n, panels, iv.lo, iv.lo + iv.length());
}

// F_12 = 1/A_1 \int_A1 \int_A2 cos t1 cos t2 / (pi r^2) dA2 dA1 by 2-D x 2-D quadrature.
double quad_parallel(Interval x1, Interval y1, Interval x2, Interval y2, double c, int n, int panels) {
  const Rule rx1 = composite(n, panels, x1), ry1 = composite(n, panels, y1);
  const Rule rx2 = composite(n, panels, x2), ry2 = composite(n, panels, y2);
  double sum = 0.0;
  for (std::size_t a = 0; a < rx1.x.size(); ++a)
    for (std::size_t b = 0; b < ry1.x.size(); ++b)
      for (std::size_t p = 0; p < rx2.x.size(); ++p)
        for (std::size_t q = 0; q < ry2.x.size(); ++q) {
          const double dx = rx1.x[a] - rx2.x[p], dy = ry1.x[b] - ry2.x[q];
          const double r2 = dx * dx + dy * dy + c * c;
          sum += rx1.w[a] * ry1.w[b] * rx2.w[p] * ry2.w[q] * c * c / (k_pi * r2 * r2);
        }
  return sum / (x1.length() * y1.length());
}

// Rectangle 1 in z = 0 (normal +z), rectangle 2 in y = 0 (normal +y):
// cos t1 = z / r, cos t2 = y / r.
double quad_perpendicular(Interval x1, Interval y1, Interval x2, Interval z2, int n, int panels) {
  const Rule rx1 = composite(n, panels, x1), ry1 = composite(n, panels, y1);
  const Rule rx2 = composite(n, panels, x2), rz2 = composite(n, panels, z2);
  double sum = 0.0;
  for (std::size_t a = 0; a < rx1.x.size(); ++a)
    for (std::size_t b = 0; b < ry1.x.size(); ++b)
      for (std::size_t p = 0; p < rx2.x.size(); ++p)
        for (std::size_t q = 0; q < rz2.x.size(); ++q) {
          const double dx = rx1.x[a] - rx2.x[p], y = ry1.x[b], z = rz2.x[q];
          const double r2 = dx * dx + y * y + z * z;
          sum += rx1.w[a] * ry1.w[b] * rx2.w[p] * rz2.w[q] * y * z / (k_pi * r2 * r2);
        }
  return sum / (x1.length() * y1.length());
}

// Textbook directly opposed parallel rectangles a x b at distance c.
double opposed_textbook(double a, double b, double c) {
  const double X = a / c, Y = b / c;
  const double sx = std::sqrt(1 + X * X), sy = std::sqrt(1 + Y * Y);
  return 2.0 / (k_pi * X * Y) *
         (std::log(std::sqrt((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y))) + X * sy * std::atan(X / sy) +
          Y * sx * std::atan(Y / sx) - X * std::atan(X) - Y * std::atan(Y));
}

// Textbook perpendicular rectangles with a common edge of length l: surface i extends `wi`
// from the edge, surface j extends `hj` (Incropera, Table 13.2).
double common_edge_textbook(double l, double wi, double hj) {
  const double W = wi / l, H = hj / l;
  const double w2 = W * W, h2 = H * H, s = std::sqrt(w2 + h2);
  const double log_term = std::log((1 + w2) * (1 + h2) / (1 + w2 + h2)) +
                          w2 * std::log(w2 * (1 + w2 + h2) / ((1 + w2) * (w2 + h2))) +
                          h2 * std::log(h2 * (1 + h2 + w2) / ((1 + h2) * (h2 + w2)));
  return 1.0 / (k_pi * W) * (W * std::atan(1 / W) + H * std::atan(1 / H) - s * std::atan(1 / s) + 0.25 * log_term);
}

TEST(FormFactors, OpposedUnitSquaresAtDistanceOne) {
  EXPECT_NEAR(parallel_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 1}, 1.0), 0.19982, 1e-5);
}

TEST(FormFactors, PerpendicularUnitSquaresSharingAnEdge) {
  EXPECT_NEAR(perpendicular_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 1}), 0.20004, 1e-5);
}

TEST(FormFactors, DirectlyOpposedMatchesTextbookFormula) {
  for (auto [a, b, c] : {std::array<double, 3>{2, 3, 1}, {0.5, 7, 2.5}, {10, 1, 0.1}, {1, 1, 20}}) {
    SCOPED_TRACE(testing::Message() << a << " x " << b << " at " << c);
    EXPECT_NEAR(parallel_rectangles_ff({0, a}, {0, b}, {0, a}, {0, b}, c), opposed_textbook(a, b, c), 1e-10);
    // Translation invariance.
    EXPECT_NEAR(parallel_rectangles_ff({5, 5 + a}, {-3, -3 + b}, {5, 5 + a}, {-3, -3 + b}, -c),
                opposed_textbook(a, b, c), 1e-10);
  }
}

TEST(FormFactors, CommonEdgeMatchesTextbookFormula) {
  for (auto [l, wi, hj] : {std::array<double, 3>{1, 2, 3}, {4, 0.3, 2.5}, {0.7, 5, 0.2}, {8, 3, 3}}) {
    SCOPED_TRACE(testing::Message() << l << " " << wi << " " << hj);
    EXPECT_NEAR(perpendicular_rectangles_ff({0, l}, {0, wi}, {0, l}, {0, hj}), common_edge_textbook(l, wi, hj), 1e-10);
    EXPECT_NEAR(perpendicular_rectangles_ff({-2, -2 + l}, {0, wi}, {-2, -2 + l}, {0, hj}),
                common_edge_textbook(l, wi, hj), 1e-10);
  }
}

TEST(FormFactors, ParallelGeneralOffsetsMatchQuadrature) {
  struct Case {
    Interval x1, y1, x2, y2;
    double c;
  };
  const Case cases[] = {
      {{0.0, 1.3}, {0.2, 0.9}, {0.7, 2.5}, {-0.4, 0.6}, 0.8},  // partial overlap
      {{0.0, 1.0}, {0.0, 1.0}, {1.5, 2.5}, {2.0, 3.5}, 1.0},   // no overlap in x or y
      {{0.0, 1.0}, {0.0, 2.0}, {1.0, 2.0}, {0.0, 2.0}, 0.7},   // abutting in x (zero-length terms)
      {{-1.0, 1.0}, {-0.5, 0.5}, {-0.2, 0.3}, {-0.1, 0.4}, 1.2},  // small one inside the shadow
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(testing::Message() << "x2 " << k.x2.lo << ".." << k.x2.hi << " c " << k.c);
    const double closed = parallel_rectangles_ff(k.x1, k.y1, k.x2, k.y2, k.c);
    EXPECT_NEAR(closed, quad_parallel(k.x1, k.y1, k.x2, k.y2, k.c, 12, 3), 1e-6);
    // Reciprocity: A1 F12 = A2 F21 (swapping the rectangles, mirrored in z).
    const double a1 = k.x1.length() * k.y1.length(), a2 = k.x2.length() * k.y2.length();
    EXPECT_NEAR(a1 * closed, a2 * parallel_rectangles_ff(k.x2, k.y2, k.x1, k.y1, k.c), 1e-12);
  }
}

TEST(FormFactors, PerpendicularGeneralOffsetsMatchQuadrature) {
  struct Case {
    Interval x1, y1, x2, z2;
  };
  const Case cases[] = {
      {{0.0, 1.0}, {0.3, 1.2}, {0.4, 1.7}, {0.4, 1.5}},    // both off the common line, partial x overlap
      {{0.0, 1.0}, {0.0, 1.0}, {2.0, 3.0}, {0.5, 1.0}},    // rectangle 1 on the line, no x overlap
      {{0.0, 2.0}, {0.5, 1.0}, {-1.0, 3.0}, {0.0, 0.8}},   // rectangle 2 on the line, x1 inside x2
      {{0.0, 1.0}, {0.6, 1.6}, {1.0, 2.0}, {0.0, 1.0}},    // abutting in x
  };
  for (const Case& k : cases) {
    SCOPED_TRACE(testing::Message() << "x2 " << k.x2.lo << ".." << k.x2.hi << " z2 " << k.z2.lo << ".." << k.z2.hi);
    const double closed = perpendicular_rectangles_ff(k.x1, k.y1, k.x2, k.z2);
    EXPECT_NEAR(closed, quad_perpendicular(k.x1, k.y1, k.x2, k.z2, 12, 3), 1e-6);
    // Reciprocity: in the frame with y and z exchanged, rectangle 2 is the canonical first one.
    const double a1 = k.x1.length() * k.y1.length(), a2 = k.x2.length() * k.z2.length();
    EXPECT_NEAR(a1 * closed, a2 * perpendicular_rectangles_ff(k.x2, k.z2, k.x1, k.y1), 1e-12);
  }
}

TEST(FormFactors, SharedEdgeIsAdditiveAndContinuous) {
  // Splitting the receiver at any x (terms with zero differences appear) is additive, also when
  // the rectangles share part of their edge line.
  const Interval x1{0, 1}, y1{0, 1}, z2{0, 1.5};
  const double whole = perpendicular_rectangles_ff(x1, y1, {-0.5, 1.5}, z2);
  const double parts = perpendicular_rectangles_ff(x1, y1, {-0.5, 0.0}, z2) +
                       perpendicular_rectangles_ff(x1, y1, {0.0, 0.5}, z2) +
                       perpendicular_rectangles_ff(x1, y1, {0.5, 1.0}, z2) +
                       perpendicular_rectangles_ff(x1, y1, {1.0, 1.5}, z2);
  EXPECT_TRUE(std::isfinite(whole));
  EXPECT_NEAR(whole, parts, 1e-13);
  // The shared-edge value is the limit of a vanishing gap.
  EXPECT_NEAR(perpendicular_rectangles_ff(x1, {1e-9, 1}, {0, 1}, {1e-9, 1}), perpendicular_rectangles_ff(x1, y1, {0, 1}, {0, 1}),
              1e-7);
  // Parallel: additive in the receiver, abutting pieces.
  const double pw = parallel_rectangles_ff({0, 1}, {0, 1}, {-1, 2}, {0, 1}, 0.5);
  const double pp = parallel_rectangles_ff({0, 1}, {0, 1}, {-1, 0}, {0, 1}, 0.5) +
                    parallel_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 1}, 0.5) +
                    parallel_rectangles_ff({0, 1}, {0, 1}, {1, 2}, {0, 1}, 0.5);
  EXPECT_NEAR(pw, pp, 1e-13);
}

TEST(FormFactors, DegenerateInputsGiveZeroNotNaN) {
  EXPECT_EQ(parallel_rectangles_ff({0, 0}, {0, 1}, {0, 1}, {0, 1}, 1.0), 0.0);
  EXPECT_EQ(parallel_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {2, 2}, 1.0), 0.0);
  EXPECT_EQ(parallel_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 1}, 0.0), 0.0);
  EXPECT_EQ(perpendicular_rectangles_ff({0, 1}, {0, 0}, {0, 1}, {0, 1}), 0.0);
  EXPECT_EQ(perpendicular_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {0, 0}), 0.0);
  EXPECT_EQ(perpendicular_rectangles_ff({0, 1}, {0, 1}, {3, 3}, {0, 1}), 0.0);
  EXPECT_THROW(perpendicular_rectangles_ff({0, 1}, {-0.1, 1}, {0, 1}, {0, 1}), std::invalid_argument);
  EXPECT_THROW(perpendicular_rectangles_ff({0, 1}, {0, 1}, {0, 1}, {-0.1, 1}), std::invalid_argument);
  // Touching only at a corner point: finite and small.
  const double corner = perpendicular_rectangles_ff({0, 1}, {0, 1}, {1, 2}, {0, 1});
  EXPECT_TRUE(std::isfinite(corner));
  EXPECT_GT(corner, 0.0);
}

TEST(FormFactors, LargeEnclosureLimits) {
  // A tiny square under a huge parallel plane sees (almost) only it; a square at the foot of a
  // huge wall sends it (almost) half its flux.
  EXPECT_NEAR(parallel_rectangles_ff({0, 0.01}, {0, 0.01}, {-1e3, 1e3}, {-1e3, 1e3}, 1.0), 1.0, 1e-3);
  EXPECT_NEAR(perpendicular_rectangles_ff({-0.005, 0.005}, {0, 0.01}, {-1e3, 1e3}, {0, 1e3}), 0.5, 2e-3);
}

// ---- Point to rectangle --------------------------------------------------------------------

// Brute force: F = \int cos t1 cos t2 / (pi r^2) dA over the rectangle (front part only).
double quad_point(const std::array<double, 3>& p, const std::array<double, 3>& normal, const AxisRect& r, int n,
                  int panels) {
  const double nl = std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
  const Rule ru = composite(n, panels, r.u), rv = composite(n, panels, r.v);
  const int a = r.axis, iu = (a + 1) % 3, iv = (a + 2) % 3;
  double sum = 0.0;
  for (std::size_t i = 0; i < ru.x.size(); ++i)
    for (std::size_t j = 0; j < rv.x.size(); ++j) {
      std::array<double, 3> q{};
      q[a] = r.coord;
      q[iu] = ru.x[i];
      q[iv] = rv.x[j];
      const double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
      const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
      const double rr = std::sqrt(r2);
      const double c1 = (d[0] * normal[0] + d[1] * normal[1] + d[2] * normal[2]) / (nl * rr);
      const double c2 = std::fabs(d[a]) / rr;
      if (c1 > 0.0) sum += ru.w[i] * rv.w[j] * c1 * c2 / (k_pi * r2);
    }
  return sum;
}

TEST(PointToRectangle, ParallelCornerMatchesTextbook) {
  // Element below a corner of an a x b rectangle at distance c.
  for (auto [a, b, c] : {std::array<double, 3>{1, 1, 1}, {2, 0.5, 0.3}, {4, 3, 2.5}}) {
    const double A = a / c, B = b / c;
    const double expected = 1.0 / (2 * k_pi) *
                            (A / std::sqrt(1 + A * A) * std::atan(B / std::sqrt(1 + A * A)) +
                             B / std::sqrt(1 + B * B) * std::atan(A / std::sqrt(1 + B * B)));
    EXPECT_NEAR(point_to_rectangle_ff({0, 0, 0}, {0, 0, 1}, AxisRect{2, c, {0, a}, {0, b}}), expected, 1e-12);
    // Looking down at a rectangle below: the same.
    EXPECT_NEAR(point_to_rectangle_ff({0, 0, c}, {0, 0, -1}, AxisRect{2, 0, {0, a}, {0, b}}), expected, 1e-12);
  }
}

TEST(PointToRectangle, PerpendicularAndTiltedMatchQuadrature) {
  // Perpendicular: element on the floor (normal +z) in front of a wall x = 1.
  EXPECT_NEAR(point_to_rectangle_ff({0.2, 0.3, 0.0}, {0, 0, 1}, AxisRect{0, 1.0, {-0.5, 1.5}, {0.2, 1.3}}),
              quad_point({0.2, 0.3, 0.0}, {0, 0, 1}, AxisRect{0, 1.0, {-0.5, 1.5}, {0.2, 1.3}}, 16, 4), 1e-8);
  // Wall element (normal -x) facing the ceiling z = 2 (perpendicular the other way).
  EXPECT_NEAR(point_to_rectangle_ff({1.0, 0.5, 0.4}, {-1, 0, 0}, AxisRect{2, 2.0, {-1.0, 0.7}, {0.0, 2.0}}),
              quad_point({1.0, 0.5, 0.4}, {-1, 0, 0}, AxisRect{2, 2.0, {-1.0, 0.7}, {0.0, 2.0}}, 16, 4), 1e-8);
  // Tilted, unnormalised normal, rectangle fully in front.
  EXPECT_NEAR(point_to_rectangle_ff({0, 0, 0}, {0.3, 0.2, 1.0}, AxisRect{2, 1.0, {-0.5, 0.7}, {-0.3, 0.9}}),
              quad_point({0, 0, 0}, {0.3, 0.2, 1.0}, AxisRect{2, 1.0, {-0.5, 0.7}, {-0.3, 0.9}}, 16, 4), 1e-8);
}

TEST(PointToRectangle, ClipsThePartBehindTheElement) {
  // Wall x = 1 straddling the floor element's tangent plane z = 0: only z in [0, 1] counts.
  const std::array<double, 3> p{0, 0, 0}, n{0, 0, 1};
  const double clipped = point_to_rectangle_ff(p, n, AxisRect{0, 1.0, {-1, 1}, {-0.5, 1.0}});
  EXPECT_NEAR(clipped, point_to_rectangle_ff(p, n, AxisRect{0, 1.0, {-1, 1}, {0.0, 1.0}}), 1e-14);
  EXPECT_NEAR(clipped, quad_point(p, n, AxisRect{0, 1.0, {-1, 1}, {0.0, 1.0}}, 16, 4), 1e-8);
  // Wholly behind.
  EXPECT_EQ(point_to_rectangle_ff(p, n, AxisRect{2, -1.0, {-1, 1}, {-1, 1}}), 0.0);
  // In the rectangle's own plane (edge-on), including on its edge line.
  EXPECT_EQ(point_to_rectangle_ff({1.0, 0.0, 0.0}, n, AxisRect{0, 1.0, {-1, 1}, {0.0, 1.0}}), 0.0);
  EXPECT_THROW(point_to_rectangle_ff(p, {0, 0, 0}, AxisRect{2, 1.0, {0, 1}, {0, 1}}), std::invalid_argument);
}

TEST(PointToRectangle, HemisphereLimits) {
  EXPECT_NEAR(point_to_rectangle_ff({0, 0, 0}, {0, 0, 1}, AxisRect{2, 1.0, {-1e4, 1e4}, {-1e4, 1e4}}), 1.0, 1e-4);
  // Just in front of the foot of a huge wall: half the hemisphere's projected solid angle.
  EXPECT_NEAR(point_to_rectangle_ff({0.999999, 0, 0}, {0, 0, 1}, AxisRect{0, 1.0, {-1e4, 1e4}, {0.0, 1e4}}), 0.5, 1e-4);
}

TEST(PointToRectangle, IntegratesToTheRectangleFactors) {
  // \int_A1 F(dA1 -> A2) dA1 = A1 F12, for the parallel and the perpendicular closed forms.
  const Interval x1{0, 1.2}, y1{0.1, 0.9};
  const Rule rx = composite(10, 4, x1), ry = composite(10, 4, y1);
  double par = 0.0, perp = 0.0;
  for (std::size_t i = 0; i < rx.x.size(); ++i)
    for (std::size_t j = 0; j < ry.x.size(); ++j) {
      const std::array<double, 3> p{rx.x[i], ry.x[j], 0.0};
      par += rx.w[i] * ry.w[j] * point_to_rectangle_ff(p, {0, 0, 1}, AxisRect{2, 0.9, {0.5, 2.0}, {-0.3, 0.6}});
      // Rectangle 2 in the plane y = 0 (axis 1: u = z, v = x).
      perp += rx.w[i] * ry.w[j] * point_to_rectangle_ff(p, {0, 0, 1}, AxisRect{1, 0.0, {0.2, 1.1}, {0.3, 1.8}});
    }
  const double a1 = x1.length() * y1.length();
  EXPECT_NEAR(par / a1, parallel_rectangles_ff(x1, y1, {0.5, 2.0}, {-0.3, 0.6}, 0.9), 1e-8);
  EXPECT_NEAR(perp / a1, perpendicular_rectangles_ff(x1, y1, {0.3, 1.8}, {0.2, 1.1}), 1e-8);
}

}  // namespace
