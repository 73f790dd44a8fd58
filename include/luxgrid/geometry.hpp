#pragma once
/// \file geometry.hpp
/// The faces of a scene of any shape (contract, "Rooms of any shape, and obstacles"): the
/// room's own faces and every obstacle face, each a planar rectangle with its texel grid, and
/// the part of each cell that lies on the face where a polygon cuts it. The one definition of
/// face names, axes and partial cells for the direct stage, radiosity, outputs and the viewer.

#include <luxgrid/scene.hpp>

#include <array>
#include <string>
#include <vector>

namespace luxgrid {

/// The room's outline counter-clockwise seen from above: as given when it is counter-clockwise,
/// otherwise reversed with its first vertex kept first. For the box room, its floor rectangle
/// (0, 0), (length, 0), (length, width), (0, width).
std::vector<Vec2> room_outline_ccw(const Room& room);

/// The footprint of an obstacle, counter-clockwise seen from above, starting at the corner where
/// its side_0 begins (the box's own (-sx/2, -sy/2)): side_k runs from corner k to corner k + 1.
std::array<Vec2, 4> obstacle_footprint(const Obstacle& obstacle);

/// Signed area of a polygon (positive when counter-clockwise).
double polygon_signed_area(const std::vector<Vec2>& polygon);

/// Whether the point lies inside the polygon (boundary excluded) and its distance to the
/// polygon's boundary.
bool point_in_polygon(const std::vector<Vec2>& polygon, const Vec2& p);
double distance_to_polygon_boundary(const std::vector<Vec2>& polygon, const Vec2& p);

/// Area of the part of `subject` (any simple polygon) inside the convex quadrilateral `quad`
/// (counter-clockwise).
double area_inside_quad(const std::vector<Vec2>& subject, const std::array<Vec2, 4>& quad);

/// How deep two convex quadrilaterals (counter-clockwise) interpenetrate: the smallest overlap
/// of their projections over the axes of both (separating axes); <= 0 when they are apart.
double quad_penetration(const std::array<Vec2, 4>& a, const std::array<Vec2, 4>& b);

/// Signed distance of a point from an obstacle's box: negative inside (the depth), positive
/// outside (the Euclidean distance to the box).
double obstacle_signed_distance(const Obstacle& obstacle, const Vec3& p);
/// Whether p lies strictly inside one of the scene's obstacles (a point on a face is outside).
bool inside_an_obstacle(const Scene& scene, const Vec3& p);

/// Why an outline is not a simple polygon the contract accepts (3 to 64 vertices, no edge
/// shorter than 0.01 m, no two edges meeting except consecutive ones at their shared vertex),
/// with the index of the vertex or edge at fault; `ok` when it is acceptable.
struct OutlineCheck {
  bool ok = true;
  int index = -1;  ///< the vertex (= the edge starting there) at fault, or -1 for the whole outline
  std::string reason;
};
OutlineCheck check_outline(const std::vector<Vec2>& outline);

enum class FaceKind { floor, ceiling, wall, workplane, obstacle_top, obstacle_bottom, obstacle_side };

/// One face of the scene: a planar rectangle [0, size_u] x [0, size_v] in its own (u, v), on
/// the bounding grid the texel rule cuts. Where `region` is not empty, only the part of the
/// rectangle inside that polygon (in (u, v) metres, counter-clockwise) belongs to the face;
/// `holes` (convex, counter-clockwise) are cut out of it (the working plane loses the
/// cross-sections of obstacles that cross it).
struct SceneFace {
  std::string name;        ///< "floor", "wall_3", "wall_x0", "desk-1.top", ...
  FaceKind kind = FaceKind::floor;
  int obstacle = -1;       ///< index into Scene::obstacles, for obstacle faces
  int index = -1;          ///< k of wall_k or side_k (the box room's walls: 0..3 in Face order)
  Vec3 origin{0, 0, 0};    ///< room coordinates of (u, v) = (0, 0)
  Vec3 u_axis{1, 0, 0};
  Vec3 v_axis{0, 1, 0};
  Vec3 normal{0, 0, 1};    ///< into the room, out of an obstacle; up for the working plane
  double size_u = 0.0, size_v = 0.0;
  int nu = 1, nv = 1;      ///< bounding grid (contract's texel rule)
  double du = 0.0, dv = 0.0;
  std::vector<Vec2> region;
  std::vector<std::array<Vec2, 4>> holes;

  std::size_t texel_count() const { return static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv); }
  bool whole_rectangle() const { return region.empty() && holes.empty(); }
  /// Room coordinates of a point given in the face's (u, v) metres.
  Vec3 point(double u, double v) const;
};

/// The part of one cell that belongs to its face: its area (0 for an absent cell) and the
/// centroid of that part in the face's (u, v) metres.
struct CellPart {
  double area_m2 = 0.0;
  Vec2 centroid_uv{0.0, 0.0};
  bool present() const { return area_m2 > 0.0; }
};
CellPart cell_part(const SceneFace& face, int iu, int iv);
/// Every cell's part of a face, v-major; empty when the face is its whole rectangle.
std::vector<CellPart> cell_parts(const SceneFace& face);

/// Every face of a validated scene: the room's (box: floor, ceiling, wall_x0, wall_x1, wall_y0,
/// wall_y1, workplane, the box room's grids exactly; outline: floor, ceiling, wall_0 ..
/// wall_{n-1}, workplane), then each obstacle's top, bottom and side_0 .. side_3, leaving out
/// those that lie flat against a room face or another obstacle's face over their whole area.
/// Throws InputError when the faces would exceed the texel budget.
std::vector<SceneFace> scene_faces(const Scene& scene);

/// The extents [size_u, size_v] of every face scene_faces would make, without their grids.
std::vector<std::array<double, 2>> scene_face_extents(const Scene& scene);

/// Texels of the bounding grids of faces of these extents at this texel size, by the
/// contract's texel rule; never overflows (an absurd request is at worst +inf).
long double texel_count_of(const std::vector<std::array<double, 2>>& extents, double texel_size);

}  // namespace luxgrid
