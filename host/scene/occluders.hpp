#pragma once
// What can hide a light from a point (contract: "Light travels in straight lines inside the
// room"): the obstacle boxes and, when the outline is not convex, the room's own walls, binned
// on a uniform grid over the floor plan so that a segment tests only the items of the cells it
// crosses. Built once per scene on the host; kernels/occlusion.h walks the same grid on the
// device (host/direct/occlusion_device.cpp uploads it).
#include <luxgrid/scene.hpp>

#include <array>
#include <vector>

namespace luxgrid::detail {

/// A segment is blocked only where it runs at least this far (m) inside a box, or crosses a
/// wall further than this from its ends (LG_OCCLUSION_EPS on the device).
inline constexpr double k_occlusion_eps_m = 1e-4;

struct Occluders {
  struct Box {
    Vec3 centre{0, 0, 0};  ///< centre of the box (not of its base)
    Vec3 half{0, 0, 0};    ///< half sizes along its own axes
    double cos_z = 1.0, sin_z = 0.0;
  };
  std::vector<Box> boxes;
  std::vector<std::array<Vec2, 2>> walls;  ///< only for a non-convex outline
  // The grid: cell (ix, iy) covers [x0 + ix cell, x0 + (ix + 1) cell) x [y0 + ...); it lists
  // cell_items[cell_start[c] .. cell_start[c + 1]), c = iy nx + ix; k >= 0 a box, k < 0 wall -1 - k.
  double x0 = 0.0, y0 = 0.0, cell = 1.0;
  int nx = 1, ny = 1;
  std::vector<int> cell_start{0, 0};
  std::vector<int> cell_items;

  bool empty() const { return boxes.empty() && walls.empty(); }
  /// Whether the segment a-b runs through a box (at least LG_OCCLUSION_EPS inside it) or
  /// crosses a wall further than that from its ends.
  bool blocked(const Vec3& a, const Vec3& b) const;
  /// The same test for item k alone (a box for k >= 0, a wall for k < 0).
  bool item_blocks(int k, const Vec3& a, const Vec3& b) const;
  /// Whether p lies strictly inside a box (the grid cell under p lists the candidates; the
  /// host twin of lg_in_a_box in kernels/occlusion.h).
  bool inside_box(const Vec3& p) const;
};

/// Whether a counter-clockwise outline is convex (collinear vertices allowed).
bool outline_is_convex(const std::vector<Vec2>& ccw);

/// The occluders of a validated scene. The grid has about two cells per item, at most 2^16.
Occluders make_occluders(const Scene& scene);

}  // namespace luxgrid::detail
