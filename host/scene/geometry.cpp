// Faces of rooms of any shape and of obstacles (contract: interfaces.md, "Rooms of any shape,
// and obstacles"). Plain double geometry on the host: polygons of at most 64 vertices, boxes,
// and the exact area and centroid of each cell's part inside its face by polygon clipping.
#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_min_edge_m = 0.01;

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

double dist(const Vec2& a, const Vec2& b) { return std::hypot(b[0] - a[0], b[1] - a[1]); }

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0.0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

// Closed segments ab and cd share a point. The orientation tests are exact for the collinear
// and touching cases that matter here up to a relative 1e-12 of the coordinates' scale.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double scale = std::max({std::abs(a[0]), std::abs(a[1]), std::abs(b[0]), std::abs(b[1]), std::abs(c[0]),
                                  std::abs(c[1]), std::abs(d[0]), std::abs(d[1]), 1.0});
  const double eps = 1e-12 * scale * scale;
  const auto sign = [eps](double v) { return v > eps ? 1 : (v < -eps ? -1 : 0); };
  const int o1 = sign(cross(a, b, c)), o2 = sign(cross(a, b, d)), o3 = sign(cross(c, d, a)), o4 = sign(cross(c, d, b));
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  const auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // r on segment pq, given collinear
    return std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) && std::min(p[1], q[1]) <= r[1] &&
           r[1] <= std::max(p[1], q[1]);
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) || (o4 == 0 && on(c, d, b));
}

// Sutherland-Hodgman against the half-plane n . p <= c. The subject may be non-convex: the
// result can then hold zero-width bridges, which add nothing to its area or first moments.
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& poly, double nx, double ny, double c) {
  std::vector<Vec2> out;
  const std::size_t n = poly.size();
  if (n == 0) return out;
  out.reserve(n + 4);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    const double dp = nx * p[0] + ny * p[1] - c, dq = nx * q[0] + ny * q[1] - c;
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) {
      const double t = dp / (dp - dq);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

std::vector<Vec2> clip_rect(std::vector<Vec2> poly, double u0, double u1, double v0, double v1) {
  poly = clip_half_plane(poly, 1, 0, u1);
  poly = clip_half_plane(poly, -1, 0, -u0);
  poly = clip_half_plane(poly, 0, 1, v1);
  return clip_half_plane(poly, 0, -1, -v0);
}

struct Moments {
  double area = 0.0, mu = 0.0, mv = 0.0;  // area and first moments (integral of u, of v)
};

Moments moments(const std::vector<Vec2>& p) {
  Moments m;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    const double c = a[0] * b[1] - b[0] * a[1];
    m.area += 0.5 * c;
    m.mu += (a[0] + b[0]) * c / 6.0;
    m.mv += (a[1] + b[1]) * c / 6.0;
  }
  return m;
}

/// Cells along one extent by the contract's texel rule (nu = max(1, ceil(a/t - 1e-6)), in
/// double as the grids count them), in long double only where the double quotient overflows.
long double cells_along(double extent, double t) {
  const double q = extent / t;
  if (std::isnan(q)) return std::numeric_limits<long double>::infinity();
  if (std::isfinite(q)) return std::max(1.0L, static_cast<long double>(std::ceil(q - 1e-6)));
  const long double ql = static_cast<long double>(extent) / static_cast<long double>(t);
  return std::max(1.0L, std::ceil(ql - 1e-6L));
}

Vec3 v3(const Vec2& p, double z) { return {p[0], p[1], z}; }

SceneFace rect_face(std::string name, FaceKind kind, Vec3 origin, Vec3 u, double a, Vec3 v, double b, Vec3 n) {
  SceneFace f;
  f.name = std::move(name);
  f.kind = kind;
  f.origin = origin;
  f.u_axis = u;
  f.v_axis = v;
  f.normal = n;
  f.size_u = a;
  f.size_v = b;
  return f;
}

bool inside_convex(const std::array<Vec2, 4>& ccw, const Vec2& p, double tolerance) {
  for (int k = 0; k < 4; ++k) {
    const Vec2& a = ccw[static_cast<std::size_t>(k)];
    const Vec2& b = ccw[static_cast<std::size_t>((k + 1) % 4)];
    if (cross(a, b, p) / dist(a, b) < -tolerance) return false;
  }
  return true;
}

// Whether [lo, hi] is covered by the union of the intervals, each within the tolerance.
bool covered(std::vector<std::array<double, 2>> intervals, double lo, double hi, double tolerance) {
  std::sort(intervals.begin(), intervals.end());
  double reach = lo;
  for (const auto& iv : intervals) {
    if (iv[0] > reach + tolerance) break;
    reach = std::max(reach, iv[1]);
  }
  return reach >= hi - tolerance;
}

// A vertical face from a to b (outward normal to its right, seen from above) lies flat against
// the edges of `boundary` on its line whose own normal faces it: the room's walls run the same
// way round as the box's sides (both keep their inside to the left: `same_way`), another box's
// sides run the other way.
bool side_against(const std::vector<Vec2>& boundary, const Vec2& a, const Vec2& b, bool same_way, double tol) {
  const double len = dist(a, b);
  const double ux = (b[0] - a[0]) / len, uy = (b[1] - a[1]) / len;
  std::vector<std::array<double, 2>> spans;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    const Vec2& p = boundary[k];
    const Vec2& q = boundary[(k + 1) % boundary.size()];
    // Parallel or antiparallel as asked, and both ends on the side's line.
    const double wl = dist(p, q);
    const double wx = (q[0] - p[0]) / wl, wy = (q[1] - p[1]) / wl;
    const double along = wx * ux + wy * uy;
    if (same_way ? along < 1.0 - 1e-9 : along > -1.0 + 1e-9) continue;
    if (std::abs(cross(a, b, p)) / len > tol || std::abs(cross(a, b, q)) / len > tol) continue;
    const double s0 = (p[0] - a[0]) * ux + (p[1] - a[1]) * uy, s1 = (q[0] - a[0]) * ux + (q[1] - a[1]) * uy;
    spans.push_back({std::min(s0, s1), std::max(s0, s1)});
  }
  return covered(std::move(spans), 0.0, len, tol);
}

// The faces before their grids (cheap: no per-cell work), so that the texel budget can be
// counted first.
std::vector<SceneFace> face_geometry(const Scene& s) {
  std::vector<SceneFace> faces;
  const Room& r = s.room;
  const double h = r.height, wp = s.workplane_height;
  const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  const std::vector<Vec2> outline = room_outline_ccw(r);
  double x0 = 0, y0 = 0, x1 = r.length, y1 = r.width;
  if (r.has_outline()) {
    x0 = y0 = std::numeric_limits<double>::infinity();
    x1 = y1 = -x0;
    for (const Vec2& p : outline) {
      x0 = std::min(x0, p[0]);
      y0 = std::min(y0, p[1]);
      x1 = std::max(x1, p[0]);
      y1 = std::max(y1, p[1]);
    }
  }
  std::vector<Vec2> region;
  if (r.has_outline())
    for (const Vec2& p : outline) region.push_back({p[0] - x0, p[1] - y0});

  SceneFace floor = rect_face("floor", FaceKind::floor, {x0, y0, 0}, ex, x1 - x0, ey, y1 - y0, ez);
  SceneFace ceiling = rect_face("ceiling", FaceKind::ceiling, {x0, y0, h}, ex, x1 - x0, ey, y1 - y0, {0, 0, -1});
  SceneFace workplane = rect_face("workplane", FaceKind::workplane, {x0, y0, wp}, ex, x1 - x0, ey, y1 - y0, ez);
  floor.region = ceiling.region = workplane.region = region;
  for (const Obstacle& o : s.obstacles) {
    if (!(o.position[2] < wp && o.position[2] + o.size[2] > wp)) continue;
    std::array<Vec2, 4> hole = obstacle_footprint(o);
    for (Vec2& p : hole) p = {p[0] - x0, p[1] - y0};
    workplane.holes.push_back(hole);
  }

  faces.push_back(std::move(floor));
  faces.push_back(std::move(ceiling));
  if (!r.has_outline()) {
    // The box room's walls, as make_face_grids makes them (Face order).
    faces.push_back(rect_face("wall_x0", FaceKind::wall, {0, 0, 0}, ey, r.width, ez, h, ex));
    faces.push_back(rect_face("wall_x1", FaceKind::wall, {r.length, 0, 0}, ey, r.width, ez, h, {-1, 0, 0}));
    faces.push_back(rect_face("wall_y0", FaceKind::wall, {0, 0, 0}, ex, r.length, ez, h, ey));
    faces.push_back(rect_face("wall_y1", FaceKind::wall, {0, r.width, 0}, ex, r.length, ez, h, {0, -1, 0}));
    for (int k = 0; k < 4; ++k) faces[static_cast<std::size_t>(2 + k)].index = k;
  } else {
    for (std::size_t k = 0; k < outline.size(); ++k) {
      const Vec2& a = outline[k];
      const Vec2& b = outline[(k + 1) % outline.size()];
      const double len = dist(a, b);
      const Vec3 u{(b[0] - a[0]) / len, (b[1] - a[1]) / len, 0};
      SceneFace w = rect_face("wall_" + std::to_string(k), FaceKind::wall, v3(a, 0), u, len, ez, h, {-u[1], u[0], 0});
      w.index = static_cast<int>(k);
      faces.push_back(std::move(w));
    }
  }
  faces.push_back(std::move(workplane));

  constexpr double tol = k_touch_tolerance_m;
  std::vector<std::array<Vec2, 4>> prints;
  prints.reserve(s.obstacles.size());
  for (const Obstacle& o : s.obstacles) prints.push_back(obstacle_footprint(o));
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::array<Vec2, 4>& c = prints[i];
    const double a = o.rotation_z_deg * k_pi / 180.0;
    const Vec3 bx{std::cos(a), std::sin(a), 0}, by{-std::sin(a), std::cos(a), 0};
    const double zb = o.position[2], zt = o.position[2] + o.size[2];
    // Stacked on or hung under another box: covered when the whole footprint lies in the other's.
    const auto covered_by_other = [&](double z, bool other_top) {
      for (std::size_t j = 0; j < s.obstacles.size(); ++j) {
        if (j == i) continue;
        const Obstacle& q = s.obstacles[j];
        const double zq = other_top ? q.position[2] + q.size[2] : q.position[2];
        if (std::abs(zq - z) > tol) continue;
        if (std::all_of(c.begin(), c.end(), [&](const Vec2& p) { return inside_convex(prints[j], p, tol); })) return true;
      }
      return false;
    };
    const std::string base = o.name + ".";
    if (!(zt >= h - tol || covered_by_other(zt, false))) {
      SceneFace f = rect_face(base + "top", FaceKind::obstacle_top, v3(c[0], zt), bx, o.size[0], by, o.size[1], ez);
      f.obstacle = static_cast<int>(i);
      faces.push_back(std::move(f));
    }
    if (!(zb <= tol || covered_by_other(zb, true))) {
      SceneFace f =
          rect_face(base + "bottom", FaceKind::obstacle_bottom, v3(c[0], zb), bx, o.size[0], by, o.size[1], {0, 0, -1});
      f.obstacle = static_cast<int>(i);
      faces.push_back(std::move(f));
    }
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec2& p = c[k];
      const Vec2& q = c[(k + 1) % 4];
      const double len = dist(p, q);
      const Vec3 u{(q[0] - p[0]) / len, (q[1] - p[1]) / len, 0};
      if (side_against(outline, p, q, /*same_way=*/true, tol)) continue;
      // Against a side of another box: antiparallel, on the same line, covering it in u and z.
      bool against = false;
      for (std::size_t j = 0; j < s.obstacles.size() && !against; ++j) {
        if (j == i) continue;
        const Obstacle& other = s.obstacles[j];
        if (other.position[2] > zb + tol || other.position[2] + other.size[2] < zt - tol) continue;
        const std::vector<Vec2> quad(prints[j].begin(), prints[j].end());
        against = side_against(quad, p, q, /*same_way=*/false, tol);
      }
      if (against) continue;
      SceneFace f = rect_face(base + "side_" + std::to_string(k), FaceKind::obstacle_side, v3(p, zb), u, len, ez,
                              o.size[2], {u[1], -u[0], 0});
      f.obstacle = static_cast<int>(i);
      f.index = static_cast<int>(k);
      faces.push_back(std::move(f));
    }
  }
  return faces;
}

}  // namespace

std::vector<Vec2> room_outline_ccw(const Room& room) {
  if (!room.has_outline()) return {{0, 0}, {room.length, 0}, {room.length, room.width}, {0, room.width}};
  std::vector<Vec2> p = room.outline;
  if (polygon_signed_area(p) < 0.0) std::reverse(p.begin() + 1, p.end());
  return p;
}

std::array<Vec2, 4> obstacle_footprint(const Obstacle& o) {
  const double a = o.rotation_z_deg * k_pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  const double hx = 0.5 * o.size[0], hy = 0.5 * o.size[1];
  const double local[4][2] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
  std::array<Vec2, 4> out{};
  for (std::size_t k = 0; k < 4; ++k)
    out[k] = {o.position[0] + c * local[k][0] - s * local[k][1], o.position[1] + s * local[k][0] + c * local[k][1]};
  return out;
}

double polygon_signed_area(const std::vector<Vec2>& polygon) { return moments(polygon).area; }

double area_inside_quad(const std::vector<Vec2>& subject, const std::array<Vec2, 4>& q) {
  std::vector<Vec2> p = subject;
  for (std::size_t k = 0; k < 4; ++k) {
    const Vec2& a = q[k];
    const Vec2& b = q[(k + 1) % 4];
    // Keep the left of a -> b: n = right-hand normal (dy, -dx), n . p <= n . a.
    const double nx = b[1] - a[1], ny = a[0] - b[0];
    p = clip_half_plane(p, nx, ny, nx * a[0] + ny * a[1]);
  }
  return std::abs(moments(p).area);
}

double quad_penetration(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b) {
  double depth = std::numeric_limits<double>::infinity();
  for (const auto* q : {&a, &b}) {
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec2& p0 = (*q)[k];
      const Vec2& p1 = (*q)[(k + 1) % 4];
      const double len = dist(p0, p1);
      const double nx = (p1[1] - p0[1]) / len, ny = (p0[0] - p1[0]) / len;
      double a0 = std::numeric_limits<double>::infinity(), a1 = -a0, b0 = a0, b1 = -a0;
      for (const Vec2& v : a) {
        const double t = nx * v[0] + ny * v[1];
        a0 = std::min(a0, t);
        a1 = std::max(a1, t);
      }
      for (const Vec2& v : b) {
        const double t = nx * v[0] + ny * v[1];
        b0 = std::min(b0, t);
        b1 = std::max(b1, t);
      }
      depth = std::min(depth, std::min(a1, b1) - std::max(a0, b0));
    }
  }
  return depth;
}

double obstacle_signed_distance(const Obstacle& o, const Vec3& p) {
  const double a = o.rotation_z_deg * k_pi / 180.0;
  const double c = std::cos(a), s = std::sin(a);
  const double rx = p[0] - o.position[0], ry = p[1] - o.position[1];
  // Distances beyond each pair of faces (negative inside).
  const double d[3] = {std::abs(c * rx + s * ry) - 0.5 * o.size[0], std::abs(-s * rx + c * ry) - 0.5 * o.size[1],
                       std::abs(p[2] - (o.position[2] + 0.5 * o.size[2])) - 0.5 * o.size[2]};
  const double outside = std::hypot(std::max(d[0], 0.0), std::max(d[1], 0.0), std::max(d[2], 0.0));
  return outside > 0.0 ? outside : std::max({d[0], d[1], d[2]});
}

bool inside_an_obstacle(const Scene& scene, const Vec3& p) {
  for (const Obstacle& o : scene.obstacles)
    if (obstacle_signed_distance(o, p) < 0.0) return true;
  return false;
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  if (distance_to_polygon_boundary(poly, p) == 0.0) return false;
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
  }
  return inside;
}

double distance_to_polygon_boundary(const std::vector<Vec2>& poly, const Vec2& p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

OutlineCheck check_outline(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  if (n < 3 || n > k_max_outline_vertices)
    return {false, -1, "needs 3 to " + std::to_string(k_max_outline_vertices) + " vertices (got " + std::to_string(n) + ")"};
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(p[k][0]) || !std::isfinite(p[k][1])) return {false, static_cast<int>(k), "must be finite"};
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double len = dist(p[k], p[(k + 1) % n]);
    if (!(len >= k_min_edge_m)) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "the edge to vertex %zu is %.4g m long (at least 0.01 m)", (k + 1) % n, len);
      return {false, static_cast<int>(k), buf};
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec2& c = p[j];
      const Vec2& d = p[(j + 1) % n];
      const bool next = j == i + 1, wrap = i == 0 && j == n - 1;
      if (next || wrap) {
        // Consecutive edges meet only at their shared vertex: refuse one that folds back on
        // the other (collinear, pointing back).
        const Vec2& shared = next ? b : a;
        const Vec2& e1 = next ? a : b;
        const Vec2& e2 = next ? d : c;
        const double ux = e1[0] - shared[0], uy = e1[1] - shared[1], vx = e2[0] - shared[0], vy = e2[1] - shared[1];
        const double lu = std::hypot(ux, uy), lv = std::hypot(vx, vy);
        if (std::abs(ux * vy - uy * vx) <= 1e-12 * lu * lv && ux * vx + uy * vy > 0.0)
          return {false, static_cast<int>(next ? j : i), "the edges meeting at this vertex fold back onto each other"};
        continue;
      }
      if (segments_meet(a, b, c, d)) {
        return {false, -1,
                "is not a simple polygon: edge " + std::to_string(i) + " (vertex " + std::to_string(i) + " to " +
                    std::to_string((i + 1) % n) + ") meets edge " + std::to_string(j) + " (vertex " + std::to_string(j) +
                    " to " + std::to_string((j + 1) % n) + ")"};
      }
    }
  }
  if (!(std::abs(polygon_signed_area(p)) > 0.0)) return {false, -1, "encloses no area"};
  return {};
}

Vec3 SceneFace::point(double u, double v) const {
  return {origin[0] + u * u_axis[0] + v * v_axis[0], origin[1] + u * u_axis[1] + v * v_axis[1],
          origin[2] + u * u_axis[2] + v * v_axis[2]};
}

CellPart cell_part(const SceneFace& f, int iu, int iv) {
  const double u0 = iu * f.du, u1 = (iu + 1) * f.du, v0 = iv * f.dv, v1 = (iv + 1) * f.dv;
  Moments m;
  if (f.region.empty()) {
    m.area = f.du * f.dv;
    m.mu = m.area * 0.5 * (u0 + u1);
    m.mv = m.area * 0.5 * (v0 + v1);
  } else {
    m = moments(clip_rect(f.region, u0, u1, v0, v1));
  }
  for (const auto& hole : f.holes) {
    // Holes lie inside the region (validation): subtracting their clipped moments is exact.
    const Moments h = moments(clip_rect(std::vector<Vec2>(hole.begin(), hole.end()), u0, u1, v0, v1));
    m.area -= h.area;
    m.mu -= h.mu;
    m.mv -= h.mv;
  }
  CellPart c;
  // Slivers of round-off where an edge runs along a cell boundary are not cells.
  if (m.area <= 1e-9 * f.du * f.dv) return c;
  c.area_m2 = m.area;
  c.centroid_uv = {m.mu / m.area, m.mv / m.area};
  return c;
}

std::vector<std::array<double, 2>> scene_face_extents(const Scene& s) {
  std::vector<std::array<double, 2>> out;
  for (const SceneFace& f : face_geometry(s)) out.push_back({f.size_u, f.size_v});
  return out;
}

long double texel_count_of(const std::vector<std::array<double, 2>>& extents, double t) {
  if (!(t > 0.0)) return std::numeric_limits<long double>::infinity();
  long double n = 0.0L;
  for (const auto& e : extents) n += cells_along(e[0], t) * cells_along(e[1], t);
  return n;
}

std::vector<SceneFace> scene_faces(const Scene& s) {
  std::vector<SceneFace> faces = face_geometry(s);
  long double texels = 0.0L;
  for (const SceneFace& f : faces) texels += cells_along(f.size_u, s.texel_size) * cells_along(f.size_v, s.texel_size);
  if (!(texels <= static_cast<long double>(k_max_texels)))
    throw InputError((s.name.empty() ? std::string("scene") : s.name) + ": /texel_size: the faces exceed the limit of " +
                     std::to_string(k_max_texels) + " texels");
  for (SceneFace& f : faces) {
    // The contract's texel rule, as make_face_grids applies it (finite here: within the budget).
    f.nu = static_cast<int>(cells_along(f.size_u, s.texel_size));
    f.nv = static_cast<int>(cells_along(f.size_v, s.texel_size));
    f.du = f.size_u / f.nu;
    f.dv = f.size_v / f.nv;
  }
  return faces;
}

std::vector<CellPart> cell_parts(const SceneFace& f) {
  std::vector<CellPart> parts;
  if (f.whole_rectangle()) return parts;
  parts.reserve(f.texel_count());
  for (int iv = 0; iv < f.nv; ++iv)
    for (int iu = 0; iu < f.nu; ++iu) parts.push_back(cell_part(f, iu, iv));
  return parts;
}

}  // namespace luxgrid
