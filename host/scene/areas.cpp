// EN 12464-1 calculation grids (include/luxgrid/areas.hpp; docs/glare.md, "Calculation areas").
#include <luxgrid/areas.hpp>
#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace luxgrid {

std::vector<Vec2> CalculationArea::polygon() const {
  if (rect) {
    const auto& r = *rect;
    return {{r[0], r[1]}, {r[2], r[1]}, {r[2], r[3]}, {r[0], r[3]}};
  }
  std::vector<Vec2> p = outline;
  if (polygon_signed_area(p) < 0.0) std::reverse(p.begin() + 1, p.end());
  return p;
}

double grid_spacing_m(double d) {
  if (!(d > 0.0)) return 0.0;
  return std::min(10.0, 0.2 * std::pow(5.0, std::log10(d)));
}

int grid_cells(double side_m, double spacing_m) {
  if (!(side_m > 0.0) || !(spacing_m > 0.0)) return 1;
  const double ratio = side_m / spacing_m;
  // Odd integers are 2k + 1: the nearest k to (ratio - 1) / 2, a tie rounding up.
  const double k = std::floor((ratio - 1.0) / 2.0 + 0.5);
  return static_cast<int>(std::max(0.0, std::min(k, 1e6)) * 2.0 + 1.0);
}

double surrounding_required_em(double task_em) {
  if (task_em >= 750.0) return 500.0;
  if (task_em >= 500.0) return 300.0;
  if (task_em >= 300.0) return 200.0;
  if (task_em >= 200.0) return 150.0;
  return task_em;
}

namespace {

// Distance from the area's polygon's boundary, negative inside.
double signed_distance(const std::vector<Vec2>& polygon, const Vec2& p) {
  const double d = distance_to_polygon_boundary(polygon, p);
  return point_in_polygon(polygon, p) ? -d : d;
}

bool in_room(const std::vector<Vec2>& room, const Vec2& p) {
  return point_in_polygon(room, p) || distance_to_polygon_boundary(room, p) == 0.0;
}

// The rule's grid over [x0, x1] x [y0, y1], keeping the centres `keep` accepts.
template <class Keep>
AreaGrid grid_over(double x0, double y0, double x1, double y1, double height, Keep keep) {
  AreaGrid g;
  g.height = height;
  g.x0 = x0;
  g.y0 = y0;
  const double sx = x1 - x0, sy = y1 - y0;
  if (!(sx > 0.0) || !(sy > 0.0)) return g;
  g.spacing_m = grid_spacing_m(std::max(sx, sy));
  g.nx = grid_cells(sx, g.spacing_m);
  g.ny = grid_cells(sy, g.spacing_m);
  g.dx = sx / g.nx;
  g.dy = sy / g.ny;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const Vec2 p{x0 + (i + 0.5) * g.dx, y0 + (j + 0.5) * g.dy};
      if (keep(p)) g.points.push_back(p);
    }
  return g;
}

struct Box2 {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
};
Box2 bounds(const std::vector<Vec2>& polygon) {
  Box2 b;
  for (const Vec2& v : polygon) {
    b.x0 = std::min(b.x0, v[0]);
    b.y0 = std::min(b.y0, v[1]);
    b.x1 = std::max(b.x1, v[0]);
    b.y1 = std::max(b.y1, v[1]);
  }
  return b;
}

}  // namespace

// The border shrinks the polygon by erosion: a point belongs when it lies inside and at least
// `border` from the boundary. The grid covers the polygon's bounding box shrunk by the border
// on every side (exact for rectangles and for outlines whose extreme edges are axis-aligned).
AreaGrid area_grid(const Scene& scene, const CalculationArea& area) {
  const std::vector<Vec2> polygon = area.polygon();
  const std::vector<Vec2> room = room_outline_ccw(scene.room);
  const Box2 b = bounds(polygon);
  const double e = area.border;
  return grid_over(b.x0 + e, b.y0 + e, b.x1 - e, b.y1 - e, area.height, [&](const Vec2& p) {
    return signed_distance(polygon, p) <= -e && in_room(room, p) && !inside_an_obstacle(scene, {p[0], p[1], area.height});
  });
}

// The task is the area after its border; a point's distance from it is taken as its signed
// distance from the polygon plus the border (exact for convex polygons).
AreaGrid surrounding_grid(const Scene& scene, const CalculationArea& area) {
  const std::vector<Vec2> polygon = area.polygon();
  const std::vector<Vec2> room = room_outline_ccw(scene.room);
  const Box2 b = bounds(polygon), r = bounds(room);
  const double grow = area.surrounding - area.border;
  const double x0 = std::max(b.x0 - grow, r.x0), y0 = std::max(b.y0 - grow, r.y0);
  const double x1 = std::min(b.x1 + grow, r.x1), y1 = std::min(b.y1 + grow, r.y1);
  if (!(area.surrounding > 0.0)) {
    AreaGrid g;
    g.height = area.height;
    return g;
  }
  return grid_over(x0, y0, x1, y1, area.height, [&](const Vec2& p) {
    const double d = signed_distance(polygon, p) + area.border;
    return d > 0.0 && d <= area.surrounding && in_room(room, p) && !inside_an_obstacle(scene, {p[0], p[1], area.height});
  });
}

std::size_t evaluation_point_count(const Scene& scene) {
  std::size_t n = 0;
  for (const CalculationArea& a : scene.areas) {
    n += 3 * area_grid(scene, a).points.size();
    if (a.task) n += surrounding_grid(scene, a).points.size();
  }
  for (const Observer& o : scene.observers) n += o.view_azimuth_deg ? 1 : 24;
  return n;
}

}  // namespace luxgrid
