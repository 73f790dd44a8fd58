#pragma once
// Closed-form view factors of axis-aligned rectangles (double precision), used by the CIE
// Basic Method (host/basic_method.cpp) and, for the point form, by the radiosity mode.
//
// All surfaces are ideal diffuse (Lambertian) emitters/receivers with no occlusion between
// them. A form factor F_12 is the fraction of the flux leaving surface 1 diffusely (uniform
// exitance) that arrives at surface 2.
//
// References (formulas re-derived in form_factors.cpp from the contour-integral form of the
// form factor, and checked against brute-force quadrature in tests/test_form_factors.cpp):
//   - J. R. Howell, "A Catalog of Radiation Heat Transfer Configuration Factors", section C
//     (parallel rectangles with arbitrary offsets; perpendicular rectangles with a common edge
//     direction and arbitrary offsets) and section B (differential element to rectangle).
//   - E. M. Sparrow, "A new and simpler formulation for radiative angle factors",
//     J. Heat Transfer 85 (1963) 81-88 (the contour-integral form).
//   - M. F. Cohen, J. R. Wallace, "Radiosity and Realistic Image Synthesis" (1993), eq. 4.21
//     (Lambert's formula for a differential area to a polygon).
#include <array>

namespace luxgrid::detail {

/// A closed interval [lo, hi] of one coordinate. lo <= hi; lo == hi is a degenerate
/// (zero-length) interval, for which every form factor is 0.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  double length() const { return hi - lo; }
};

/// Parallel opposed rectangles with arbitrary offsets.
///
/// Rectangle 1 lies in the plane z = 0: x in `x1`, y in `y1`.
/// Rectangle 2 lies in the plane z = `separation`: x in `x2`, y in `y2`.
/// The two face each other. Returns F_12 (from 1 to 2); F_21 follows by reciprocity
/// (A_1 F_12 = A_2 F_21), or by swapping the arguments.
/// `separation` == 0 (coplanar) gives 0; a negative separation is taken by its absolute value.
/// A zero-area rectangle 1 gives 0.
double parallel_rectangles_ff(Interval x1, Interval y1, Interval x2, Interval y2, double separation);

/// Perpendicular rectangles sharing a common edge direction (x), with arbitrary offsets.
///
/// Rectangle 1 lies in the plane z = 0 (normal +z): x in `x1`, y in `y1`, with y1.lo >= 0.
/// Rectangle 2 lies in the plane y = 0 (normal +y): x in `x2`, z in `z2`, with z2.lo >= 0.
/// The line y = z = 0 is where the two planes meet; the rectangles may touch it (a shared
/// edge, handled exactly: the log singularity has a finite limit) or not, and their x extents
/// may overlap or not. Returns F_12. Throws std::invalid_argument when y1.lo < 0 or
/// z2.lo < 0 (a rectangle straddling the other's plane is not the closed-form configuration).
/// A zero-area rectangle 1 gives 0.
double perpendicular_rectangles_ff(Interval x1, Interval y1, Interval x2, Interval z2);

/// An axis-aligned rectangle in 3-D: the plane x[axis] = `coord`, spanning `u` along axis
/// (axis + 1) % 3 and `v` along axis (axis + 2) % 3. So axis 0 (x = coord) spans u = y, v = z;
/// axis 1 (y = coord) spans u = z, v = x; axis 2 (z = coord) spans u = x, v = y.
struct AxisRect {
  int axis = 2;
  double coord = 0.0;
  Interval u;
  Interval v;
};

/// Differential area to a finite rectangle: the fraction of the flux leaving a differential
/// Lambertian element at `point` with unit normal `normal` (the side it radiates to) that
/// arrives at `rect`.
///
/// `normal` need not be axis-aligned; it is normalised here (a zero normal throws
/// std::invalid_argument). The parallel orientation is `normal` = +-e_axis of the rectangle;
/// the perpendicular orientation is a `normal` perpendicular to e_axis; any other direction
/// works too. The rectangle is two-sided: which of its faces is hit does not matter. The part of
/// the rectangle behind the element's tangent plane (normal . (x - point) < 0) is clipped away,
/// so a rectangle partly or wholly behind the element is handled (wholly behind gives 0).
/// A point in the rectangle's own plane sees it edge-on and gets 0 (this includes a point on
/// an edge shared with a perpendicular rectangle: the value jumps there from its limit, about
/// 0.5 for a large rectangle, so sample at interior points such as patch centres).
/// By reciprocity, the irradiance at the point from a uniformly diffuse rectangle of exitance M
/// is E = M * F (dA -> rect).
double point_to_rectangle_ff(const std::array<double, 3>& point, const std::array<double, 3>& normal,
                             const AxisRect& rect);

/// The cylindrical twin of point_to_rectangle_ff: the mean irradiance over the curved surface
/// of a very small vertical cylinder at `point` per unit exitance of the (two-sided, Lambertian)
/// rectangle, (1 / pi) int sin(theta) / pi cos(theta_r) / r^2 dA with theta from the vertical.
/// A midpoint rule on m x m sub-rectangles, m growing as the rectangle nears (2 to 16); 0 for
/// a point in the rectangle's plane.
double point_to_rectangle_cylinder(const std::array<double, 3>& point, const AxisRect& rect);

}  // namespace luxgrid::detail
