// Occluders of a scene and the segment test on the host, in double (host/scene/occluders.hpp).
#include "host/scene/occluders.hpp"

#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace luxgrid::detail {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_eps = k_occlusion_eps_m;

double cross2(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

bool outline_is_convex(const std::vector<Vec2>& p) {
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2& a = p[k];
    const Vec2& b = p[(k + 1) % n];
    const Vec2& c = p[(k + 2) % n];
    if (cross2(b[0] - a[0], b[1] - a[1], c[0] - b[0], c[1] - b[1]) < -1e-12) return false;
  }
  return true;
}

bool Occluders::item_blocks(int k, const Vec3& a, const Vec3& b) const {
  const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
  if (k >= 0) {
    // Slab test in the box's own frame; the segment is blocked where it runs inside.
    const Box& o = boxes[static_cast<std::size_t>(k)];
    const double rx = a[0] - o.centre[0], ry = a[1] - o.centre[1];
    const double p[3] = {o.cos_z * rx + o.sin_z * ry, -o.sin_z * rx + o.cos_z * ry, a[2] - o.centre[2]};
    const double d[3] = {o.cos_z * dx + o.sin_z * dy, -o.sin_z * dx + o.cos_z * dy, dz};
    double t0 = 0.0, t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
      const double h = o.half[static_cast<std::size_t>(i)];
      if (std::abs(d[i]) < 1e-300) {
        if (std::abs(p[i]) >= h) return false;
        continue;
      }
      double ta = (-h - p[i]) / d[i], tb = (h - p[i]) / d[i];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 >= t1) return false;
    }
    return (t1 - t0) * std::sqrt(dx * dx + dy * dy + dz * dz) > k_eps;
  }
  const std::array<Vec2, 2>& w = walls[static_cast<std::size_t>(-1 - k)];
  const double ex = w[1][0] - w[0][0], ey = w[1][1] - w[0][1];
  const double denom = cross2(dx, dy, ex, ey);
  const double len = std::hypot(dx, dy);
  if (!(std::abs(denom) > 1e-15 * len * std::hypot(ex, ey))) return false;  // parallel
  const double px = w[0][0] - a[0], py = w[0][1] - a[1];
  const double t = cross2(px, py, ex, ey) / denom;  // along the segment
  const double s = cross2(px, py, dx, dy) / denom;  // along the wall
  return s >= 0.0 && s <= 1.0 && t * len > k_eps && (1.0 - t) * len > k_eps;
}

bool Occluders::inside_box(const Vec3& p) const {
  if (boxes.empty()) return false;
  const int ix = std::clamp(static_cast<int>(std::floor((p[0] - x0) / cell)), 0, nx - 1);
  const int iy = std::clamp(static_cast<int>(std::floor((p[1] - y0) / cell)), 0, ny - 1);
  const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
  for (int i = cell_start[c]; i < cell_start[c + 1]; ++i) {
    const int k = cell_items[static_cast<std::size_t>(i)];
    if (k < 0) continue;
    const Box& o = boxes[static_cast<std::size_t>(k)];
    const double rx = p[0] - o.centre[0], ry = p[1] - o.centre[1];
    if (std::abs(o.cos_z * rx + o.sin_z * ry) < o.half[0] && std::abs(-o.sin_z * rx + o.cos_z * ry) < o.half[1] &&
        std::abs(p[2] - o.centre[2]) < o.half[2])
      return true;
  }
  return false;
}

bool Occluders::blocked(const Vec3& a, const Vec3& b) const {
  if (empty()) return false;
  // Walk the grid cells the segment's floor-plan projection crosses (Amanatides and Woo).
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const auto clampi = [](double v, int n) { return std::clamp(static_cast<int>(std::floor(v)), 0, n - 1); };
  int ix = clampi((a[0] - x0) / cell, nx), iy = clampi((a[1] - y0) / cell, ny);
  const int ex = clampi((b[0] - x0) / cell, nx), ey = clampi((b[1] - y0) / cell, ny);
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dtx = dx != 0.0 ? cell / std::abs(dx) : inf, dty = dy != 0.0 ? cell / std::abs(dy) : inf;
  double tx = dx != 0.0 ? ((x0 + (ix + (sx > 0 ? 1 : 0)) * cell) - a[0]) / dx : inf;
  double ty = dy != 0.0 ? ((y0 + (iy + (sy > 0 ? 1 : 0)) * cell) - a[1]) / dy : inf;
  for (int steps = 0; steps <= nx + ny + 2; ++steps) {
    const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
    for (int i = cell_start[c]; i < cell_start[c + 1]; ++i)
      if (item_blocks(cell_items[static_cast<std::size_t>(i)], a, b)) return true;
    if (ix == ex && iy == ey) break;
    if (tx < ty) {
      if (tx > 1.0) break;
      ix += sx;
      tx += dtx;
    } else {
      if (ty > 1.0) break;
      iy += sy;
      ty += dty;
    }
    if (ix < 0 || ix >= nx || iy < 0 || iy >= ny) break;
  }
  return false;
}

Occluders make_occluders(const Scene& s) {
  Occluders o;
  for (const Obstacle& b : s.obstacles) {
    const double a = b.rotation_z_deg * k_pi / 180.0;
    Occluders::Box box;
    box.centre = {b.position[0], b.position[1], b.position[2] + 0.5 * b.size[2]};
    box.half = {0.5 * b.size[0], 0.5 * b.size[1], 0.5 * b.size[2]};
    box.cos_z = std::cos(a);
    box.sin_z = std::sin(a);
    o.boxes.push_back(box);
  }
  const std::vector<Vec2> outline = room_outline_ccw(s.room);
  if (!outline_is_convex(outline))
    for (std::size_t k = 0; k < outline.size(); ++k) o.walls.push_back({outline[k], outline[(k + 1) % outline.size()]});

  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  o.x0 = o.y0 = -x1;
  for (const Vec2& p : outline) {
    o.x0 = std::min(o.x0, p[0]);
    o.y0 = std::min(o.y0, p[1]);
    x1 = std::max(x1, p[0]);
    y1 = std::max(y1, p[1]);
  }
  const std::size_t items = o.boxes.size() + o.walls.size();
  const double target = std::clamp(2.0 * static_cast<double>(items), 1.0, 65536.0);
  const double w = x1 - o.x0, h = y1 - o.y0;
  o.cell = std::max(std::sqrt(w * h / target), 1e-3);
  o.nx = std::clamp(static_cast<int>(std::ceil(w / o.cell)), 1, 1024);
  o.ny = std::clamp(static_cast<int>(std::ceil(h / o.cell)), 1, 1024);
  o.cell = std::max(w / o.nx, h / o.ny);

  // Bin each item by its floor-plan bounding box (conservative), in two passes: count, fill.
  std::vector<std::array<int, 4>> range(items);
  const auto cell_range = [&](double xa, double ya, double xb, double yb) {
    const auto c = [&](double v, double origin, int n) {
      return std::clamp(static_cast<int>(std::floor((v - origin) / o.cell)), 0, n - 1);
    };
    return std::array<int, 4>{c(xa, o.x0, o.nx), c(ya, o.y0, o.ny), c(xb, o.x0, o.nx), c(yb, o.y0, o.ny)};
  };
  for (std::size_t k = 0; k < o.boxes.size(); ++k) {
    const auto corners = obstacle_footprint(s.obstacles[k]);
    double xa = corners[0][0], xb = xa, ya = corners[0][1], yb = ya;
    for (const Vec2& p : corners) {
      xa = std::min(xa, p[0]);
      xb = std::max(xb, p[0]);
      ya = std::min(ya, p[1]);
      yb = std::max(yb, p[1]);
    }
    range[k] = cell_range(xa, ya, xb, yb);
  }
  for (std::size_t k = 0; k < o.walls.size(); ++k) {
    const auto& e = o.walls[k];
    range[o.boxes.size() + k] = cell_range(std::min(e[0][0], e[1][0]), std::min(e[0][1], e[1][1]),
                                           std::max(e[0][0], e[1][0]), std::max(e[0][1], e[1][1]));
  }
  const std::size_t cells = static_cast<std::size_t>(o.nx) * static_cast<std::size_t>(o.ny);
  std::vector<int> count(cells + 1, 0);
  for (const auto& r : range)
    for (int iy = r[1]; iy <= r[3]; ++iy)
      for (int ix = r[0]; ix <= r[2]; ++ix) ++count[static_cast<std::size_t>(iy * o.nx + ix)];
  o.cell_start.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) o.cell_start[c + 1] = o.cell_start[c] + count[c];
  o.cell_items.assign(static_cast<std::size_t>(o.cell_start[cells]), 0);
  std::vector<int> fill(o.cell_start.begin(), o.cell_start.end() - 1);
  for (std::size_t k = 0; k < range.size(); ++k) {
    const int item = k < o.boxes.size() ? static_cast<int>(k) : -1 - static_cast<int>(k - o.boxes.size());
    const auto& r = range[k];
    for (int iy = r[1]; iy <= r[3]; ++iy)
      for (int ix = r[0]; ix <= r[2]; ++ix) o.cell_items[static_cast<std::size_t>(fill[static_cast<std::size_t>(iy * o.nx + ix)]++)] = item;
  }
  return o;
}

}  // namespace luxgrid::detail
