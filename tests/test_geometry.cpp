// Faces of rooms of any shape and of obstacles (contract: interfaces.md, "Rooms of any shape,
// and obstacles"). Every expected value is worked out by hand in the comment beside it.
#include <luxgrid/engine.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>
#include <luxgrid/results.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "support/obstacle_box.hpp"

namespace luxgrid {
namespace {

// The contract's L: 8 x 4 along the bottom, 4 x 3 more on the left, counter-clockwise.
const std::vector<Vec2> k_l_ccw = {{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}};

Scene scene_over(std::vector<Vec2> outline, double texel) {
  Scene s;
  s.room = Room(std::move(outline), 3.0);
  s.texel_size = texel;
  return s;
}

const SceneFace& named(const std::vector<SceneFace>& faces, const std::string& name) {
  const auto it = std::find_if(faces.begin(), faces.end(), [&](const SceneFace& f) { return f.name == name; });
  if (it == faces.end()) throw std::runtime_error("no face " + name);
  return *it;
}

bool has(const std::vector<SceneFace>& faces, const std::string& name) {
  return std::any_of(faces.begin(), faces.end(), [&](const SceneFace& f) { return f.name == name; });
}

double present_area(const SceneFace& f, int* present = nullptr) {
  double a = 0.0;
  int n = 0;
  for (int iv = 0; iv < f.nv; ++iv)
    for (int iu = 0; iu < f.nu; ++iu) {
      const CellPart c = cell_part(f, iu, iv);
      a += c.area_m2;
      n += c.present() ? 1 : 0;
    }
  if (present) *present = n;
  return a;
}

void expect_vec(const Vec3& got, const Vec3& want, const char* what) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[static_cast<std::size_t>(k)], want[static_cast<std::size_t>(k)], 1e-12) << what << " [" << k << "]";
}

using test::box;

// ---- Outlines --------------------------------------------------------------------------------

TEST(Geometry, ClockwiseOutlineIsReversedKeepingItsFirstVertex) {
  // The same L given clockwise: (0,0), (0,7), (4,7), (4,4), (8,4), (8,0).
  const Room cw({{0, 0}, {0, 7}, {4, 7}, {4, 4}, {8, 4}, {8, 0}}, 3.0);
  EXPECT_LT(polygon_signed_area(cw.outline), 0.0);
  EXPECT_EQ(room_outline_ccw(cw), k_l_ccw);
  EXPECT_DOUBLE_EQ(polygon_signed_area(k_l_ccw), 44.0);  // 8 * 4 + 4 * 3
}

TEST(Geometry, WallsRunAlongTheCounterClockwiseOutlineFacingIn) {
  const std::vector<SceneFace> faces = scene_faces(scene_over(k_l_ccw, 0.5));
  // floor, ceiling, wall_0 .. wall_5, workplane.
  ASSERT_EQ(faces.size(), 9u);
  EXPECT_EQ(faces[0].name, "floor");
  EXPECT_EQ(faces[1].name, "ceiling");
  EXPECT_EQ(faces[8].name, "workplane");
  // wall_0 from (0,0) to (8,0): u = +x, length 8, inward normal +y.
  const SceneFace& w0 = named(faces, "wall_0");
  expect_vec(w0.origin, {0, 0, 0}, "wall_0 origin");
  expect_vec(w0.u_axis, {1, 0, 0}, "wall_0 u");
  expect_vec(w0.v_axis, {0, 0, 1}, "wall_0 v");
  expect_vec(w0.normal, {0, 1, 0}, "wall_0 normal");
  EXPECT_DOUBLE_EQ(w0.size_u, 8.0);
  EXPECT_EQ(w0.nu, 16);
  EXPECT_EQ(w0.nv, 6);
  // wall_3 from (4,4) to (4,7): the inner corner's wall, u = +y, inward normal -x (the room
  // lies at x < 4 there).
  const SceneFace& w3 = named(faces, "wall_3");
  expect_vec(w3.origin, {4, 4, 0}, "wall_3 origin");
  expect_vec(w3.u_axis, {0, 1, 0}, "wall_3 u");
  expect_vec(w3.normal, {-1, 0, 0}, "wall_3 normal");
  EXPECT_DOUBLE_EQ(w3.size_u, 3.0);
}

TEST(Geometry, LShapedFloorKeepsOnlyItsCells) {
  const std::vector<SceneFace> faces = scene_faces(scene_over(k_l_ccw, 0.5));
  const SceneFace& floor = named(faces, "floor");
  // Bounding box 8 x 7 at 0.5 m: 16 x 14 cells.
  EXPECT_EQ(floor.nu, 16);
  EXPECT_EQ(floor.nv, 14);
  int present = 0;
  EXPECT_NEAR(present_area(floor, &present), 44.0, 1e-12);
  // 16 x 8 cells below y = 4 plus 8 x 6 cells of the upper wing: 176 of 224.
  EXPECT_EQ(present, 176);
  EXPECT_FALSE(cell_part(floor, 10, 10).present());  // centre (5.25, 5.25) lies in the notch
  const CellPart inner = cell_part(floor, 7, 7);       // [3.5, 4] x [3.5, 4]: whole
  EXPECT_DOUBLE_EQ(inner.area_m2, 0.25);
  EXPECT_DOUBLE_EQ(inner.centroid_uv[0], 3.75);
  EXPECT_DOUBLE_EQ(inner.centroid_uv[1], 3.75);
}

TEST(Geometry, CutCornerGivesAPartialCellWithItsOwnAreaAndCentroid) {
  // A 3 x 3 square whose corner is cut from (3, 2) to (2, 3); 1 m cells. Cell (2, 2) keeps the
  // triangle (2,2), (3,2), (2,3) below x + y = 5: area 1/2, centroid (7/3, 7/3).
  const std::vector<SceneFace> faces = scene_faces(scene_over({{0, 0}, {3, 0}, {3, 2}, {2, 3}, {0, 3}}, 1.0));
  const SceneFace& ceiling = named(faces, "ceiling");
  const CellPart c = cell_part(ceiling, 2, 2);
  EXPECT_NEAR(c.area_m2, 0.5, 1e-14);
  EXPECT_NEAR(c.centroid_uv[0], 7.0 / 3.0, 1e-14);
  EXPECT_NEAR(c.centroid_uv[1], 7.0 / 3.0, 1e-14);
  EXPECT_NEAR(present_area(ceiling), 8.5, 1e-13);
  // The cut wall, wall_2 from (3,2) to (2,3): length sqrt 2, u = (-1, 1)/sqrt 2, normal
  // (-1, -1)/sqrt 2 into the room.
  const SceneFace& cut = named(faces, "wall_2");
  const double r = 1.0 / std::sqrt(2.0);
  EXPECT_NEAR(cut.size_u, std::sqrt(2.0), 1e-15);
  expect_vec(cut.u_axis, {-r, r, 0}, "wall_2 u");
  EXPECT_NEAR(cut.normal[0], -r, 1e-15);
  EXPECT_NEAR(cut.normal[1], -r, 1e-15);
}

TEST(Geometry, OutlinesThatAreNotSimplePolygonsAreRefused) {
  EXPECT_FALSE(check_outline({{0, 0}, {1, 0}}).ok);
  // A bow tie: edges 0 (0,0)-(2,0)... no: edge 1 (2,0)-(0,2) crosses edge 3 (2,2)-(0,0).
  const OutlineCheck bow = check_outline({{0, 0}, {2, 0}, {0, 2}, {2, 2}});
  EXPECT_FALSE(bow.ok);
  EXPECT_NE(bow.reason.find("not a simple polygon"), std::string::npos) << bow.reason;
  // An edge of 5 mm from vertex 1 to vertex 2.
  const OutlineCheck short_edge = check_outline({{0, 0}, {4, 0}, {4, 0.005}, {4, 3}, {0, 3}});
  EXPECT_FALSE(short_edge.ok);
  EXPECT_EQ(short_edge.index, 1);
  // A spike that folds back along itself: (4,0) -> (6,0) -> (5,0).
  EXPECT_FALSE(check_outline({{0, 0}, {4, 0}, {6, 0}, {5, 0}, {5, 3}, {0, 3}}).ok);
  // A vertex touching another edge (the polygon pinches): (2, 0) lies on edge 0.
  EXPECT_FALSE(check_outline({{0, 0}, {4, 0}, {4, 3}, {2, 0}, {0, 3}}).ok);
  // Collinear consecutive edges are fine, and so is the L.
  EXPECT_TRUE(check_outline({{0, 0}, {2, 0}, {4, 0}, {4, 3}, {0, 3}}).ok);
  EXPECT_TRUE(check_outline(k_l_ccw).ok);
}

TEST(Geometry, PointsAgainstTheL) {
  EXPECT_TRUE(point_in_polygon(k_l_ccw, {2, 5}));
  EXPECT_FALSE(point_in_polygon(k_l_ccw, {5, 5}));  // the notch
  EXPECT_FALSE(point_in_polygon(k_l_ccw, {4, 5}));  // on wall_3
  EXPECT_DOUBLE_EQ(distance_to_polygon_boundary(k_l_ccw, {4, 5}), 0.0);
  EXPECT_DOUBLE_EQ(distance_to_polygon_boundary(k_l_ccw, {3, 5}), 1.0);  // 1 m from wall_3
}

// ---- The box room ----------------------------------------------------------------------------

TEST(Geometry, BoxRoomFacesAreTheBoxGrids) {
  Scene s;
  s.room = Room(6.0, 4.0, 3.0);
  s.workplane_height = 0.85;
  s.texel_size = 0.07;
  const std::vector<SceneFace> faces = scene_faces(s);
  const auto grids = make_face_grids(s.room, s.workplane_height, s.texel_size);
  ASSERT_EQ(faces.size(), grids.size());
  for (std::size_t i = 0; i < grids.size(); ++i) {
    EXPECT_EQ(faces[i].name, face_name(grids[i].face));
    EXPECT_EQ(faces[i].nu, grids[i].nu) << faces[i].name;
    EXPECT_EQ(faces[i].nv, grids[i].nv) << faces[i].name;
    EXPECT_EQ(faces[i].du, grids[i].du) << faces[i].name;  // bit for bit
    EXPECT_EQ(faces[i].dv, grids[i].dv) << faces[i].name;
    expect_vec(faces[i].origin, grids[i].origin, "origin");
    expect_vec(faces[i].u_axis, grids[i].u_axis, "u");
    expect_vec(faces[i].normal, grids[i].normal, "normal");
    EXPECT_TRUE(faces[i].whole_rectangle());
  }
}

// ---- Obstacles -------------------------------------------------------------------------------

TEST(Geometry, DeskFacesAndTheirAxes) {
  Scene s;
  s.room = Room(6.0, 4.0, 3.0);
  s.texel_size = 0.1;
  s.obstacles = {box("desk", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75})};
  const std::vector<SceneFace> faces = scene_faces(s);
  EXPECT_FALSE(has(faces, "desk.bottom"));  // on the floor
  const SceneFace& top = named(faces, "desk.top");
  expect_vec(top.origin, {1.2, 1.1, 0.75}, "top origin");  // the corner (-sx/2, -sy/2)
  expect_vec(top.normal, {0, 0, 1}, "top normal");
  EXPECT_EQ(top.nu, 16);
  EXPECT_EQ(top.nv, 8);
  // side_0 faces -y and runs along +x; side_1 faces +x and runs along +y.
  const SceneFace& s0 = named(faces, "desk.side_0");
  expect_vec(s0.origin, {1.2, 1.1, 0.0}, "side_0 origin");
  expect_vec(s0.u_axis, {1, 0, 0}, "side_0 u");
  expect_vec(s0.normal, {0, -1, 0}, "side_0 normal");
  const SceneFace& s1 = named(faces, "desk.side_1");
  expect_vec(s1.origin, {2.8, 1.1, 0.0}, "side_1 origin");
  expect_vec(s1.u_axis, {0, 1, 0}, "side_1 u");
  expect_vec(s1.normal, {1, 0, 0}, "side_1 normal");
  EXPECT_DOUBLE_EQ(s1.size_v, 0.75);
}

TEST(Geometry, RotatedBoxTurnsItsSides) {
  Scene s;
  s.room = Room(6.0, 4.0, 3.0);
  s.texel_size = 0.1;
  // Turned 90 degrees counter-clockwise: its own -y now faces +x.
  s.obstacles = {box("col", {3.0, 2.0, 0.0}, {0.4, 0.2, 3.0}, 90.0)};
  const std::vector<SceneFace> faces = scene_faces(s);
  EXPECT_FALSE(has(faces, "col.top"));     // up to the ceiling
  EXPECT_FALSE(has(faces, "col.bottom"));  // on the floor
  const SceneFace& s0 = named(faces, "col.side_0");
  EXPECT_NEAR(s0.normal[0], 1.0, 1e-15);
  EXPECT_NEAR(s0.normal[1], 0.0, 1e-15);
  // Its first corner, own (-0.2, -0.1), turned: (0.1, -0.2) from the centre.
  EXPECT_NEAR(s0.origin[0], 3.1, 1e-15);
  EXPECT_NEAR(s0.origin[1], 1.8, 1e-15);
  EXPECT_DOUBLE_EQ(s0.size_u, 0.4);
}

TEST(Geometry, FacesFlatAgainstWallsAndOtherBoxesAreLeftOut) {
  Scene s;
  s.room = Room(6.0, 4.0, 3.0);
  s.texel_size = 0.1;
  s.obstacles = {
      box("cab", {2.0, 3.7, 0.0}, {1.0, 0.6, 2.0}),     // its +y side (side_2) against wall_y1
      box("a", {0.5, 1.0, 0.0}, {1.0, 1.0, 2.0}),       // against wall_x0 (side_3) ...
      box("b", {1.5, 1.0, 0.0}, {1.0, 1.0, 1.0}),       // ... and b, lower, beside it
      box("base", {4.5, 1.5, 0.0}, {1.0, 1.0, 1.0}),    // with "small" standing on it
      box("small", {4.5, 1.5, 1.0}, {0.5, 0.5, 0.5}),
  };
  const std::vector<SceneFace> faces = scene_faces(s);
  EXPECT_FALSE(has(faces, "cab.side_2"));
  EXPECT_TRUE(has(faces, "cab.side_0"));
  EXPECT_FALSE(has(faces, "a.side_3"));
  // a's +x side (x = 1) is 2 m tall and b covers only its lower metre: kept. b's -x side lies
  // wholly against a: left out.
  EXPECT_TRUE(has(faces, "a.side_1"));
  EXPECT_FALSE(has(faces, "b.side_3"));
  // "small" stands inside base's top: its bottom is left out, base's top is not covered whole.
  EXPECT_FALSE(has(faces, "small.bottom"));
  EXPECT_TRUE(has(faces, "base.top"));
  EXPECT_TRUE(has(faces, "small.top"));
}

TEST(Geometry, WorkingPlaneLosesTheCrossSectionsOfObstacles) {
  Scene s;
  s.room = Room(4.0, 4.0, 3.0);
  s.workplane_height = 0.85;
  s.texel_size = 1.0;
  // A cabinet crossing the working plane, and a desk whose top is level with it (not strictly
  // above: no hole).
  s.obstacles = {box("cab", {2.0, 2.0, 0.0}, {1.0, 1.0, 2.0}), box("desk", {0.6, 3.4, 0.0}, {1.0, 1.0, 0.85})};
  const std::vector<SceneFace> faces = scene_faces(s);
  const SceneFace& wp = named(faces, "workplane");
  ASSERT_EQ(wp.holes.size(), 1u);
  // Cell (1, 1) = [1,2]^2 loses [1.5,2]^2: area 0.75. Its centroid: (1 * 1.5 - 0.25 * 1.75) / 0.75
  // = 1.0625 / 0.75 in both u and v.
  const CellPart c = cell_part(wp, 1, 1);
  EXPECT_NEAR(c.area_m2, 0.75, 1e-15);
  EXPECT_NEAR(c.centroid_uv[0], 1.0625 / 0.75, 1e-14);
  EXPECT_NEAR(c.centroid_uv[1], 1.0625 / 0.75, 1e-14);
  EXPECT_NEAR(present_area(wp), 15.0, 1e-13);

  // Turned 30 degrees, the hole still takes exactly its 1 m^2.
  s.obstacles[0].rotation_z_deg = 30.0;
  EXPECT_NEAR(present_area(named(scene_faces(s), "workplane")), 15.0, 1e-13);
}

TEST(Geometry, BoxGeometryHelpers) {
  const std::array<Vec2, 4> a = obstacle_footprint(box("a", {0, 0, 0}, {1, 1, 1}));
  const std::array<Vec2, 4> b = obstacle_footprint(box("b", {0.5, 0.25, 0}, {1, 1, 1}));
  EXPECT_NEAR(quad_penetration(a, b), 0.5, 1e-15);  // x overlap 0.5, y overlap 0.75
  const std::array<Vec2, 4> apart = obstacle_footprint(box("c", {1.25, 0, 0}, {1, 1, 1}));
  EXPECT_NEAR(quad_penetration(a, apart), -0.25, 1e-15);
  // The L's notch corner: a unit square centred on (4, 4) has a quarter in the notch.
  const std::array<Vec2, 4> corner = obstacle_footprint(box("d", {4, 4, 0}, {1, 1, 1}));
  EXPECT_NEAR(area_inside_quad(k_l_ccw, corner), 0.75, 1e-15);
  // Signed distance: 0.2 m above a 1 m cube standing on the floor; 0.1 m deep inside it.
  const Obstacle cube = box("e", {0, 0, 0}, {1, 1, 1});
  EXPECT_NEAR(obstacle_signed_distance(cube, {0, 0, 1.2}), 0.2, 1e-15);
  EXPECT_NEAR(obstacle_signed_distance(cube, {0.4, 0, 0.5}), -0.1, 1e-15);
  EXPECT_NEAR(obstacle_signed_distance(cube, {0.8, 0.9, 0.5}), std::hypot(0.3, 0.4), 1e-15);
}

TEST(Geometry, TexelBudgetCountsEveryFace) {
  // L at 0.5 m: floor, ceiling and working plane 16 x 14 each; walls (8, 4, 4, 3, 4, 7 m long)
  // 16, 8, 8, 6, 8, 14 cells along, 6 up: 3 * 224 + 60 * 6 = 1032.
  const Scene l = scene_over(k_l_ccw, 0.5);
  EXPECT_EQ(texel_count_of(scene_face_extents(l), 0.5), 1032.0L);
  // A desk adds its top (16 x 8 at 0.1 m) and four sides (16, 8, 16, 8 cells by 8 up).
  Scene s;
  s.room = Room(6.0, 4.0, 3.0);
  const long double room = texel_count_of(scene_face_extents(s), 0.1);
  EXPECT_EQ(room, 3.0L * 60 * 40 + 2.0L * 60 * 30 + 2.0L * 40 * 30);
  s.obstacles = {box("desk", {2.0, 1.5, 0.0}, {1.6, 0.8, 0.75})};
  EXPECT_EQ(texel_count_of(scene_face_extents(s), 0.1), room + 128 + 8 * 48);
}

TEST(Geometry, EngineRefusesTheBasicMethodForAnL) {
  Scene s = scene_over(k_l_ccw, 0.25);
  s.name = "l-room";
  s.reflectance.ceiling = 0.7;
  s.reflectance.walls = 0.5;
  s.reflectance.workplane = 0.2;
  s.indirect = IndirectMode::radiosity;
  LuminaireSpec l;
  l.photometry_path = "isotropic";
  const double cd = 1000.0 / (4.0 * 3.14159265358979323846);
  l.photometry = std::make_shared<const Photometry>(photometry_from_table({0.0}, {0.0, 90.0, 180.0}, {cd, cd, cd}, "iso"));
  l.position = {2.0, 2.0, 2.5};
  s.luminaires.push_back(l);
  // The refusal comes before any OpenCL device is asked for.
  EngineOptions basic;
  basic.indirect = IndirectMode::basic;
  try {
    Engine e(s, basic);
    FAIL() << "the Basic Method was accepted for an L-shaped room";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("l-room: /indirect: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace luxgrid
