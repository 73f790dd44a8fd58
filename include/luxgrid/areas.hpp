#pragma once
/// \file areas.hpp
/// EN 12464-1 calculation grids of a scene's areas (contract, "Calculation areas, cylindrical
/// illuminance and glare"): the spacing rule, the point counts, and the points an area and a
/// task's immediate surrounding keep. Pure geometry, no device: the engine evaluates the points.
#include <luxgrid/scene.hpp>

#include <cstddef>
#include <vector>

namespace luxgrid {

/// EN 12464-1's grid spacing for an area whose bounding box's longer side is `longest_side_m`:
/// p = 0.2 * 5^log10(d), at most 10 m.
double grid_spacing_m(double longest_side_m);

/// The number of cells along a side of length `side_m`: the odd integer nearest to side / p,
/// at least 1; halfway between two odd numbers it takes the larger (the finer grid).
int grid_cells(double side_m, double spacing_m);

/// An area's grid: `nx` x `ny` cells of `dx` x `dy` over the box from (x0, y0), and the cell
/// centres it keeps (row by row from y0, x ascending): those inside the area (after its border),
/// inside the room, and not inside an obstacle at the grid's height.
struct AreaGrid {
  double spacing_m = 0.0;  ///< the rule's p
  int nx = 0, ny = 0;
  double x0 = 0.0, y0 = 0.0, dx = 0.0, dy = 0.0;
  double height = 0.0;
  std::vector<Vec2> points;
};

/// The grid of an area of a validated scene.
AreaGrid area_grid(const Scene& scene, const CalculationArea& area);

/// The grid of a task's immediate surrounding: the band of width `area.surrounding` around the
/// task (points whose distance from the task lies in (0, surrounding]), clipped to the room, on
/// the rule's grid over the band's bounding box. Empty when the band holds no point.
AreaGrid surrounding_grid(const Scene& scene, const CalculationArea& area);

/// How many points the design checks evaluate at most: per area its E points and, above each,
/// an Ez and an Eh point, plus a task's surrounding points; per observer one vertical plane
/// per azimuth (24 for "all"). Counted without evaluating anything.
std::size_t evaluation_point_count(const Scene& scene);

/// Limit on evaluation_point_count (bad input above it).
inline constexpr std::size_t k_max_evaluation_points = 200000;

/// EN 12464-1's requirement on the immediate surrounding for a task requirement Em (lx):
/// >= 750 -> 500, >= 500 -> 300, >= 300 -> 200, >= 200 -> 150, else the task's own value.
double surrounding_required_em(double task_em);
/// The uniformity the immediate surrounding must reach.
inline constexpr double k_surrounding_required_u0 = 0.40;

}  // namespace luxgrid
