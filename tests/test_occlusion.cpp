// Visibility between points (contract: "Light travels in straight lines inside the room"), on
// the host (host/scene/occluders.cpp, double) and on the device (kernels/occlusion.h, float).
// References: shadows worked out by hand from similar triangles, and the L's reflex corner.
#include <luxgrid/geometry.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "host/direct/occlusion_device.hpp"
#include "host/scene/occluders.hpp"
#include "support/device_fixture.hpp"

#include "support/obstacle_box.hpp"

namespace luxgrid {
namespace {

using detail::Occluders;
using Segments = std::vector<std::array<Vec3, 2>>;

using test::box;

Scene box_room_with(std::vector<Obstacle> obstacles) {
  Scene s;
  s.room = Room(4.0, 4.0, 3.0);
  s.obstacles = std::move(obstacles);
  return s;
}

// A 1 m cube on the floor at [1, 2]^2 and a light 3 m above its centre: the shadow on the floor
// is the top face projected from the light, scaled by 3 / (3 - 1) = 1.5 about (1.5, 1.5), i.e.
// [0.75, 2.25]^2. Floor points are sampled on a 2 cm lattice away from the shadow's edge.
struct ShadowCase {
  Segments segments;
  std::vector<int> expected;
};

ShadowCase cube_shadow(double rotation_deg) {
  ShadowCase c;
  const Vec3 light{1.5, 1.5, 3.0};
  const double a = rotation_deg * 3.14159265358979323846 / 180.0;
  for (double x = 0.01; x < 4.0; x += 0.02) {
    for (double y = 0.01; y < 4.0; y += 0.02) {
      // In the cube's own frame the shadow is |x'|, |y'| <= 0.75 around the centre.
      const double rx = x - 1.5, ry = y - 1.5;
      const double u = std::cos(a) * rx + std::sin(a) * ry, v = -std::sin(a) * rx + std::cos(a) * ry;
      const double margin = 0.75 - std::max(std::abs(u), std::abs(v));
      if (std::abs(margin) < 2e-3) continue;
      c.segments.push_back({Vec3{x, y, 0.0}, light});
      c.expected.push_back(margin > 0 ? 1 : 0);
    }
  }
  return c;
}

TEST(Occlusion, ShadowOfACubeOnTheFloorIsItsTopProjectedFromTheLight) {
  for (const double rotation : {0.0, 30.0}) {
    const Occluders o = detail::make_occluders(box_room_with({box("cube", {1.5, 1.5, 0.0}, {1, 1, 1}, rotation)}));
    EXPECT_TRUE(o.walls.empty());  // the box room is convex
    const ShadowCase c = cube_shadow(rotation);
    int wrong = 0, shadowed = 0;
    for (std::size_t i = 0; i < c.segments.size(); ++i) {
      wrong += (o.blocked(c.segments[i][0], c.segments[i][1]) ? 1 : 0) != c.expected[i];
      shadowed += c.expected[i];
    }
    EXPECT_EQ(wrong, 0) << "rotation " << rotation;
    EXPECT_GT(shadowed, 5000);  // 1.5^2 m^2 / (0.02 m)^2 = 5625 lattice points, less the edge
  }
}

TEST(Occlusion, PointsOnAFaceSeeOutOfIt) {
  const Occluders o = detail::make_occluders(box_room_with({box("desk", {2.0, 2.0, 0.0}, {1.6, 0.8, 0.75})}));
  const Vec3 light{2.0, 2.0, 2.8};
  EXPECT_FALSE(o.blocked({2.3, 2.1, 0.75}, light));   // on the top
  EXPECT_TRUE(o.blocked({2.3, 2.1, 0.0}, light));     // on the floor under it
  EXPECT_FALSE(o.blocked({2.8, 2.0, 0.4}, {3.9, 2.0, 2.8}));  // on side_1 (x = 2.8), looking out
  EXPECT_TRUE(o.blocked({2.8, 2.0, 0.4}, {1.0, 2.0, 2.8}));   // the same point, looking through
}

TEST(Occlusion, TheWingsOfAnLSeeEachOtherOnlyPastTheCorner) {
  Scene s;
  s.room = Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0);
  const Occluders o = detail::make_occluders(s);
  ASSERT_EQ(o.walls.size(), 6u);  // not convex: every wall may hide
  // From (7, 3) to (1, 6) the line is y = 3 + (7 - x) / 2: at x = 4 it is at y = 4.5, in the
  // notch (x > 4, y > 4) just before: it crosses wall_3.
  EXPECT_TRUE(o.blocked({7, 3, 1}, {1, 6, 2.5}));
  // From (7, 1) to (1, 6): y = 1 + 5 (7 - x) / 6 is 3.5 at x = 4, below the corner: visible.
  EXPECT_FALSE(o.blocked({7, 1, 1}, {1, 6, 2.5}));
  // A point on wall_3 sees into the wing in front of it.
  EXPECT_FALSE(o.blocked({4, 5, 1}, {1, 6, 2.5}));
  // A convex outline (a square with a cut corner) has no walls to test.
  Scene cut;
  cut.room = Room({{0, 0}, {3, 0}, {3, 2}, {2, 3}, {0, 3}}, 3.0);
  EXPECT_TRUE(detail::make_occluders(cut).walls.empty());
}

// Random segments among 300 boxes: the grid walk must find exactly what testing every item
// finds (a consistency check of the grid, whose per-item test is the one above).
Scene crowded_room() {
  Scene s;
  s.room = Room(20.0, 15.0, 3.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(0.5, 19.5), y(0.5, 14.5), z(0.0, 2.0), size(0.05, 1.0), rot(0.0, 90.0);
  for (int k = 0; k < 300; ++k)
    s.obstacles.push_back(box("b" + std::to_string(k), {x(rng), y(rng), z(rng)}, {size(rng), size(rng), size(rng)}, rot(rng)));
  return s;
}

Segments random_segments(int n) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> x(0.0, 20.0), y(0.0, 15.0), z(0.0, 3.0);
  Segments out;
  for (int i = 0; i < n; ++i) out.push_back({Vec3{x(rng), y(rng), z(rng)}, Vec3{x(rng), y(rng), z(rng)}});
  return out;
}

TEST(Occlusion, GridWalkFindsWhatEveryItemFinds) {
  const Occluders o = detail::make_occluders(crowded_room());
  EXPECT_GT(o.nx * o.ny, 100);
  int blocked = 0, disagree = 0;
  for (const auto& s : random_segments(5000)) {
    bool brute = false;
    for (int k = 0; k < static_cast<int>(o.boxes.size()) && !brute; ++k) brute = o.item_blocks(k, s[0], s[1]);
    disagree += brute != o.blocked(s[0], s[1]);
    blocked += brute;
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(blocked, 1000);  // the room is crowded: a good share of the segments is hidden
  EXPECT_LT(blocked, 4900);
}

class OcclusionDevice : public test::DeviceTest {};

TEST_F(OcclusionDevice, ShadowOfACubeAndTheLOnTheDevice) {
  for (const double rotation : {0.0, 30.0}) {
    const Occluders o = detail::make_occluders(box_room_with({box("cube", {1.5, 1.5, 0.0}, {1, 1, 1}, rotation)}));
    const ShadowCase c = cube_shadow(rotation);
    const std::vector<int> got = detail::device_segments_blocked(runtime(), o, c.segments);
    int wrong = 0;
    for (std::size_t i = 0; i < got.size(); ++i) wrong += got[i] != c.expected[i];
    EXPECT_EQ(wrong, 0) << "rotation " << rotation;
  }
  Scene s;
  s.room = Room({{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 7}, {0, 7}}, 3.0);
  const std::vector<int> l = detail::device_segments_blocked(
      runtime(), detail::make_occluders(s),
      {{Vec3{7, 3, 1}, Vec3{1, 6, 2.5}}, {Vec3{7, 1, 1}, Vec3{1, 6, 2.5}}, {Vec3{4, 5, 1}, Vec3{1, 6, 2.5}}});
  EXPECT_EQ(l, (std::vector<int>{1, 0, 0}));
}

// Port check: the float kernel against the double host test on the crowded room. They may
// differ only for segments that graze a box within float rounding; on this sample, none do.
TEST_F(OcclusionDevice, PortCheckDeviceFloatAgainstHostDouble) {
  const Occluders o = detail::make_occluders(crowded_room());
  const Segments segments = random_segments(5000);
  const std::vector<int> got = detail::device_segments_blocked(runtime(), o, segments);
  int disagree = 0;
  for (std::size_t i = 0; i < segments.size(); ++i) disagree += got[i] != (o.blocked(segments[i][0], segments[i][1]) ? 1 : 0);
  EXPECT_EQ(disagree, 0);
}

}  // namespace
}  // namespace luxgrid
