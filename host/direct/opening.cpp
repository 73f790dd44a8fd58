#include "host/direct/opening.hpp"

#include <algorithm>
#include <cmath>

namespace luxgrid::detail {
namespace {

constexpr double k_pi = 3.14159265358979323846;
// The quadrature rule per axis of a part (docs/direct.md, "Luminous openings"): with q the
// axis's length over the distance e from the opening, a midpoint's error in the illuminance
// is below q^2 / 2, a 2-point Gauss rule's below q^4 / 20 and a 3-point rule's below q^6 / 100
// (the worst case of the geometric factor cos / r^2 over the part, at grazing incidence); each
// rule is used where its bound is under 2e-3 of the part's contribution, and nearer the
// axis is cut into segments of 3-point rules.
constexpr double k_q_midpoint = 0.06;
constexpr double k_q_gauss2 = 0.45;
constexpr double k_q_gauss3 = 0.77;
// The nearest band uses 4 segments along the longest axis: it holds to e = a / (4 * 0.77),
// about a third of the opening's largest dimension; nearer, the error grows (docs/direct.md).
constexpr int k_max_segments = 4;

struct AxisRule {
  int segments = 1;
  int points = 1;  // per segment: 1, 2 or 3
};

AxisRule axis_rule(double length, double e) {
  if (length <= 0.0) return {1, 1};
  const double q = length / e;
  if (q <= k_q_midpoint) return {1, 1};
  if (q <= k_q_gauss2) return {1, 2};
  return {std::clamp(static_cast<int>(std::ceil(q / k_q_gauss3 - 1e-9)), 1, k_max_segments), 3};
}

// Composite Gauss-Legendre nodes and weights on [-1, 1] (the weights add up to 2).
void composite_nodes(const AxisRule& r, std::vector<double>& t, std::vector<double>& w) {
  static const double n1[] = {0.0}, w1[] = {2.0};
  static const double n2[] = {-0.57735026918962576, 0.57735026918962576}, w2[] = {1.0, 1.0};
  static const double n3[] = {-0.77459666924148338, 0.0, 0.77459666924148338},
                      w3[] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const double* n = r.points == 1 ? n1 : r.points == 2 ? n2 : n3;
  const double* ww = r.points == 1 ? w1 : r.points == 2 ? w2 : w3;
  t.clear();
  w.clear();
  const double h = 2.0 / r.segments;
  for (int s = 0; s < r.segments; ++s) {
    const double mid = -1.0 + h * (s + 0.5);
    for (int i = 0; i < r.points; ++i) {
      t.push_back(mid + 0.5 * h * n[i]);
      w.push_back(0.5 * h * ww[i]);
    }
  }
}

double norm(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
Vec3 add(const Vec3& a, const Vec3& b, double sb) { return {a[0] + sb * b[0], a[1] + sb * b[1], a[2] + sb * b[2]}; }

void add_part(OpeningModel& m, const Vec3& centre, const Vec3& a, const Vec3& b, bool round, const Vec3& normal,
              double area) {
  if (area <= 0.0 && normal != Vec3{0, 0, 0}) return;  // a face of no area emits nothing
  m.parts.push_back({centre, a, b, round, normal, area});
}

// The points of one part for the rule of distance e.
void part_points(const OpeningPart& part, std::size_t index, double e, std::vector<EmitterPoint>& out) {
  std::vector<double> ta, wa, tb, wb;
  if (!part.round) {
    composite_nodes(axis_rule(2.0 * norm(part.axis_a), e), ta, wa);
    composite_nodes(axis_rule(2.0 * norm(part.axis_b), e), tb, wb);
    for (std::size_t i = 0; i < ta.size(); ++i) {
      for (std::size_t j = 0; j < tb.size(); ++j) {
        out.push_back({add(add(part.centre, part.axis_a, ta[i]), part.axis_b, tb[j]), 0.25 * wa[i] * wb[j], index});
      }
    }
    return;
  }
  // A disk: Gauss in the radius with the weight rho, equal steps in the angle (exact for the
  // angle's trigonometric polynomials up to the step's order).
  const double radius = norm(part.axis_a);
  const AxisRule radial = axis_rule(radius, e);
  if (axis_rule(2.0 * radius, e).points == 1) {
    out.push_back({part.centre, 1.0, index});
    return;
  }
  composite_nodes(radial, ta, wa);
  const int n_rho = static_cast<int>(ta.size());
  const int n_theta = std::max(4, 3 * n_rho);
  for (int i = 0; i < n_rho; ++i) {
    const double rho = 0.5 * (ta[static_cast<std::size_t>(i)] + 1.0);  // in [0, 1] of the radius
    const double w_rho = wa[static_cast<std::size_t>(i)] * rho;  // (w / 2) rho over int_0^1 rho = 1/2
    for (int k = 0; k < n_theta; ++k) {
      const double th = 2.0 * k_pi * (k + 0.5) / n_theta;
      const Vec3 p = add(add(part.centre, part.axis_a, rho * std::cos(th)), part.axis_b, rho * std::sin(th));
      out.push_back({p, w_rho / n_theta, index});
    }
  }
}

}  // namespace

OpeningModel opening_model(const OpeningShape& s) {
  OpeningModel m;
  m.shape = s;
  const double L = s.length, W = s.width, H = s.height;
  if (s.shape == "rectangle" || (s.shape == "cylinder" && L == 0.0 && W == 0.0)) {
    // A flat rectangle, or a vertical line (a cylinder of no diameter): one part that emits
    // both ways with the luminaire's own table.
    if (s.shape == "rectangle") {
      add_part(m, {0, 0, 0}, {0.5 * L, 0, 0}, {0, 0.5 * W, 0}, false, {0, 0, 0}, L * W);
      m.half_extent = {0.5 * L, 0.5 * W, 0};
    } else {
      add_part(m, {0, 0, 0}, {0, 0, 0.5 * H}, {0, 0, 0}, false, {0, 0, 0}, 0.0);
      m.half_extent = {0, 0, 0.5 * H};
    }
  } else if (s.shape == "disk") {
    add_part(m, {0, 0, 0}, {0.5 * L, 0, 0}, {0, 0.5 * L, 0}, true, {0, 0, 0}, 0.25 * k_pi * L * L);
    m.half_extent = {0.5 * L, 0.5 * L, 0};
  } else if (s.shape == "box") {
    // Each side is luminous from the bottom face up to its own height (EULUMDAT gives them
    // apart; IES has one height); the box is as tall as its tallest side, and its top emits.
    const double x = 0.5 * L, y = 0.5 * W, z = 0.5 * H;
    const auto& h = s.side_heights;
    add_part(m, {0, 0, -z}, {x, 0, 0}, {0, y, 0}, false, {0, 0, -1}, L * W);
    add_part(m, {0, 0, z}, {x, 0, 0}, {0, y, 0}, false, {0, 0, 1}, L * W);
    add_part(m, {x, 0, -z + 0.5 * h[0]}, {0, y, 0}, {0, 0, 0.5 * h[0]}, false, {1, 0, 0}, W * h[0]);
    add_part(m, {0, y, -z + 0.5 * h[1]}, {x, 0, 0}, {0, 0, 0.5 * h[1]}, false, {0, 1, 0}, L * h[1]);
    add_part(m, {-x, 0, -z + 0.5 * h[2]}, {0, y, 0}, {0, 0, 0.5 * h[2]}, false, {-1, 0, 0}, W * h[2]);
    add_part(m, {0, -y, -z + 0.5 * h[3]}, {x, 0, 0}, {0, 0, 0.5 * h[3]}, false, {0, -1, 0}, L * h[3]);
    m.half_extent = {x, y, z};
    m.side_heights = h;
    m.share = LG_SHARE_BOX;
  } else if (s.shape == "cylinder") {
    const double r = 0.5 * L, z = 0.5 * H;
    add_part(m, {0, 0, -z}, {r, 0, 0}, {0, r, 0}, true, {0, 0, -1}, k_pi * r * r);
    add_part(m, {0, 0, z}, {r, 0, 0}, {0, r, 0}, true, {0, 0, 1}, k_pi * r * r);
    // A ring of LG_CYLINDER_FACETS flat facets. Their circumradius makes the ring's mean
    // projected width (perimeter / pi) equal to the cylinder's diameter, so the ring emits from
    // where the cylinder does and its projected area is the cylinder's within 1.7 %.
    const int n = LG_CYLINDER_FACETS;
    const double side = k_pi * L / n;                           // the ring's perimeter is the cylinder's
    const double apothem = 0.5 * side / std::tan(k_pi / n);
    for (int k = 0; k < n; ++k) {
      const double phi = 2.0 * k_pi * k / n;
      const Vec3 normal{std::cos(phi), std::sin(phi), 0};
      const Vec3 tangent{-std::sin(phi) * 0.5 * side, std::cos(phi) * 0.5 * side, 0};
      add_part(m, {apothem * normal[0], apothem * normal[1], 0}, tangent, {0, 0, z}, false, normal, side * H);
    }
    m.half_extent = {r, r, z};
    m.share = LG_SHARE_CYLINDER;
  }
  return m;
}

double part_share(const OpeningModel& m, std::size_t k, const Vec3& d) {
  if (m.share == LG_SHARE_ALL) return 1.0;
  double sum = 0.0, mine = 0.0;
  for (std::size_t j = 0; j < m.parts.size(); ++j) {
    const OpeningPart& p = m.parts[j];
    const double c = p.normal[0] * d[0] + p.normal[1] * d[1] + p.normal[2] * d[2];
    const double proj = p.area * std::max(c, 0.0);
    sum += proj;
    if (j == k) mine = proj;
  }
  if (sum > 1e-12 * std::max(m.parts[k].area, 1e-30)) return mine / sum;
  return 1.0 / static_cast<double>(m.parts.size());
}

std::vector<EmitterLevel> emitter_levels(const OpeningModel& model) {
  std::vector<EmitterLevel> levels;
  if (model.is_point()) return levels;
  double a = 0.0;  // the longest axis of any part
  for (const OpeningPart& p : model.parts) a = std::max({a, 2.0 * norm(p.axis_a), 2.0 * norm(p.axis_b)});
  // Band j is used from e_j = a / q_j outwards, up to the previous band's e: each band's rule
  // is chosen for its nearest distance.
  std::vector<double> q{k_q_midpoint, k_q_gauss2, k_q_gauss3};
  for (int m = 2; m <= k_max_segments; m *= 2) q.push_back(k_q_gauss3 * m);
  double e_hi = INFINITY;
  for (std::size_t j = 0; j < q.size(); ++j) {
    EmitterLevel level;
    const double e = a / q[j];
    level.e_lo = j + 1 == q.size() ? 0.0 : e;
    level.e_hi = e_hi;
    for (std::size_t k = 0; k < model.parts.size(); ++k) part_points(model.parts[k], k, e, level.points);
    e_hi = e;
    levels.push_back(std::move(level));
  }
  return levels;
}

}  // namespace luxgrid::detail
