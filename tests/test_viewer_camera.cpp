// Camera and picking math of the viewer (viewer/camera.hpp), against values worked out by hand.
// Header-only and free of GL, so it runs in every build, with or without the viewer.
#include "viewer/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using luxgrid::viewer::OrbitCamera;
using luxgrid::viewer::PlaneDrag;
using luxgrid::viewer::Ray;

constexpr double k_eps = 1e-12;

void expect_near(const glm::dvec3& got, const glm::dvec3& want, double eps = 1e-9) {
  EXPECT_NEAR(got.x, want.x, eps);
  EXPECT_NEAR(got.y, want.y, eps);
  EXPECT_NEAR(got.z, want.z, eps);
}

// Looks along +y from y = -d: forward +y, right +x, up +z.
OrbitCamera front_camera() {
  OrbitCamera cam;
  cam.target = glm::dvec3(3.0, 2.0, 1.0);
  cam.yaw_deg = -90.0;
  cam.pitch_deg = 0.0;
  cam.distance = 4.0;
  cam.fov_y_deg = 90.0;  // tan(45 deg) = 1 keeps the arithmetic exact
  return cam;
}

TEST(ViewerCamera, EyeFollowsYawPitchDistance) {
  OrbitCamera cam;
  cam.target = glm::dvec3(1.0, 2.0, 3.0);
  cam.distance = 5.0;
  cam.yaw_deg = 0.0;
  cam.pitch_deg = 0.0;
  expect_near(cam.eye(), {6.0, 2.0, 3.0});
  cam.yaw_deg = 90.0;
  expect_near(cam.eye(), {1.0, 7.0, 3.0});
  cam.yaw_deg = -90.0;
  cam.pitch_deg = 30.0;
  cam.distance = 2.0;
  expect_near(cam.eye(), {1.0, 2.0 - std::sqrt(3.0), 4.0});  // 2 cos 30 = sqrt 3, 2 sin 30 = 1
}

TEST(ViewerCamera, BasisOfAFrontView) {
  const OrbitCamera cam = front_camera();
  expect_near(cam.eye(), {3.0, -2.0, 1.0});
  expect_near(cam.forward(), {0, 1, 0});
  expect_near(cam.right(), {1, 0, 0});
  expect_near(cam.up(), {0, 0, 1});
}

TEST(ViewerCamera, OrbitTurnsAndClampsPitch) {
  OrbitCamera cam = front_camera();
  cam.orbit(10.0, 0.0);  // 0.3 deg per pixel; dragging right turns the camera left
  EXPECT_NEAR(cam.yaw_deg, -93.0, k_eps);
  cam.orbit(0.0, 100.0);  // dragging down raises the camera
  EXPECT_NEAR(cam.pitch_deg, 30.0, k_eps);
  cam.orbit(0.0, 1000.0);
  EXPECT_NEAR(cam.pitch_deg, 89.0, k_eps);
  cam.orbit(0.0, -10000.0);
  EXPECT_NEAR(cam.pitch_deg, -89.0, k_eps);
  expect_near(cam.target, {3.0, 2.0, 1.0});  // orbiting never moves the target
}

TEST(ViewerCamera, PanMovesTheTargetWithTheCursor) {
  OrbitCamera cam = front_camera();
  // At distance 4 with a 90 deg field of view over 100 px: 2 * 4 * tan(45) / 100 = 0.08 m/px.
  EXPECT_NEAR(cam.metres_per_pixel(100), 0.08, k_eps);
  cam.pan(10.0, 0.0, 100);  // the scene follows the cursor to the right: the target moves left
  expect_near(cam.target, {3.0 - 0.8, 2.0, 1.0});
  cam.pan(0.0, 5.0, 100);  // cursor down (window y grows downwards): the target moves up
  expect_near(cam.target, {2.2, 2.0, 1.4});
  EXPECT_NEAR(cam.distance, 4.0, k_eps);
}

TEST(ViewerCamera, ZoomScalesTheDistance) {
  OrbitCamera cam = front_camera();
  cam.zoom(1.0);
  EXPECT_NEAR(cam.distance, 3.6, k_eps);
  cam.zoom(-2.0);
  EXPECT_NEAR(cam.distance, 3.6 / 0.81, 1e-9);
  cam.zoom(1000.0);
  EXPECT_NEAR(cam.distance, OrbitCamera::k_min_distance_m, k_eps);
}

TEST(ViewerCamera, RayFromPixel) {
  const OrbitCamera cam = front_camera();
  // 200 x 100 viewport: aspect 2, tan(fov/2) = 1.
  const Ray centre = luxgrid::viewer::ray_from_pixel(cam, 100.0, 50.0, 200, 100);
  expect_near(centre.origin, {3.0, -2.0, 1.0});
  expect_near(centre.direction, {0, 1, 0});
  // Right edge: forward + 1 * 2 * right = (2, 1, 0) / sqrt 5.
  expect_near(luxgrid::viewer::ray_from_pixel(cam, 200.0, 50.0, 200, 100).direction, glm::dvec3(2, 1, 0) / std::sqrt(5.0));
  // Top edge (window y = 0): forward + up = (0, 1, 1) / sqrt 2.
  expect_near(luxgrid::viewer::ray_from_pixel(cam, 100.0, 0.0, 200, 100).direction, glm::dvec3(0, 1, 1) / std::sqrt(2.0));
  // Bottom-left corner: forward - 2 right - up = (-2, 1, -1) / sqrt 6.
  expect_near(luxgrid::viewer::ray_from_pixel(cam, 0.0, 100.0, 200, 100).direction, glm::dvec3(-2, 1, -1) / std::sqrt(6.0));
}

TEST(ViewerCamera, ProjectionInvertsTheRay) {
  OrbitCamera cam = front_camera();
  cam.yaw_deg = -70.0;
  cam.pitch_deg = 35.0;
  cam.fov_y_deg = 50.0;
  // A point 4 m in front, straight ahead: on the viewport's centre.
  const auto c = luxgrid::viewer::project_to_pixel(cam, cam.eye() + 4.0 * cam.forward(), 640, 480);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x, 320.0, 1e-9);
  EXPECT_NEAR(c->y, 240.0, 1e-9);
  // Any pixel's ray, followed for 3 m, projects back onto that pixel (GL matrices agree with
  // the ray construction).
  const Ray r = luxgrid::viewer::ray_from_pixel(cam, 123.25, 401.5, 640, 480);
  const auto p = luxgrid::viewer::project_to_pixel(cam, r.at(3.0), 640, 480);
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 123.25, 1e-7);
  EXPECT_NEAR(p->y, 401.5, 1e-7);
  EXPECT_FALSE(luxgrid::viewer::project_to_pixel(cam, cam.eye() - cam.forward(), 640, 480));  // behind the eye
}

TEST(ViewerPicking, RayPlaneIntersection) {
  const Ray r{{0, 0, 3}, glm::normalize(glm::dvec3(1, 0, -1))};
  const auto t = luxgrid::viewer::intersect_plane(r, {0, 0, 1}, {0, 0, 1});
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 2.0 * std::sqrt(2.0), 1e-12);
  expect_near(r.at(*t), {2, 0, 1});
  EXPECT_FALSE(luxgrid::viewer::intersect_plane(Ray{{0, 0, 3}, {1, 0, 0}}, {0, 0, 1}, {0, 0, 1}));  // parallel
  EXPECT_FALSE(luxgrid::viewer::intersect_plane(Ray{{0, 0, 3}, {0, 0, 1}}, {0, 0, 1}, {0, 0, 1}));  // behind
}

TEST(ViewerPicking, RaySphereAndNearestMarker) {
  const Ray r{{0, 0, 0}, {1, 0, 0}};
  EXPECT_NEAR(*luxgrid::viewer::intersect_sphere(r, {5, 0, 0}, 1.0), 4.0, k_eps);
  EXPECT_NEAR(*luxgrid::viewer::intersect_sphere(r, {5, 0.6, 0}, 1.0), 5.0 - 0.8, 1e-12);  // sqrt(1 - 0.36) = 0.8
  EXPECT_FALSE(luxgrid::viewer::intersect_sphere(r, {5, 2, 0}, 1.0));
  EXPECT_FALSE(luxgrid::viewer::intersect_sphere(r, {-5, 0, 0}, 1.0));  // behind
  EXPECT_NEAR(*luxgrid::viewer::intersect_sphere(r, {0.5, 0, 0}, 1.0), 1.5, k_eps);  // from inside: the far side
  const std::vector<glm::dvec3> markers = {{5, 0, 0}, {3, 0.05, 0}, {2, 1, 0}};
  EXPECT_EQ(luxgrid::viewer::pick_nearest_sphere(r, markers, 0.1), 1);
  EXPECT_EQ(luxgrid::viewer::pick_nearest_sphere(Ray{{0, 0, 0}, {0, 0, 1}}, markers, 0.1), -1);
}

TEST(ViewerPicking, LuminaireRotationIsRzRyRx) {
  using luxgrid::viewer::aiming_direction;
  using luxgrid::viewer::c0_direction;
  expect_near(aiming_direction({0, 0, 0}), {0, 0, -1});
  expect_near(c0_direction({0, 0, 0}), {1, 0, 0});
  expect_near(c0_direction({0, 0, 90}), {0, 1, 0});           // C = 0 turns to room +y
  expect_near(aiming_direction({0, 0, 90}), {0, 0, -1});
  expect_near(aiming_direction({90, 0, 0}), {0, 1, 0});       // Rx(90) (0,0,-1) = (0, sin, -cos)
  expect_near(aiming_direction({0, 90, 0}), {-1, 0, 0});      // Ry(90) (0,0,-1) = (-sin, 0, -cos)
  // First about x, then about z: Rz(90) (0, 1, 0) = (-1, 0, 0). The other order would give (0, 1, 0).
  expect_near(aiming_direction({90, 0, 90}), {-1, 0, 0});
  // 30 deg about y tilts gamma = 0 towards -x: (-sin 30, 0, -cos 30).
  expect_near(aiming_direction({0, 30, 0}), {-0.5, 0, -std::sqrt(3.0) / 2});
}

TEST(ViewerPicking, DragKeepsTheGrabOffsetInTheLuminairePlane) {
  PlaneDrag drag;
  EXPECT_FALSE(drag.update(Ray{{0, 0, 5}, {0, 0, -1}}, 6, 4, 0.01));  // not started
  // From (0, 0, 5) along (1, 1, -2): z = 2.6 after 1.2 steps, at (1.2, 1.2); the luminaire at
  // (1.6, 1.4) was grabbed 0.4 m / 0.2 m away from that point.
  ASSERT_TRUE(drag.begin(Ray{{0, 0, 5}, glm::normalize(glm::dvec3(1, 1, -2))}, {1.6, 1.4, 2.6}));
  EXPECT_TRUE(drag.active());
  const auto moved = drag.update(Ray{{0, 0, 5}, glm::normalize(glm::dvec3(2, 1, -2))}, 6, 4, 0.01);
  ASSERT_TRUE(moved);
  expect_near(*moved, {2.4 + 0.4, 1.2 + 0.2, 2.6});
  // A point far outside the room is clamped to the margin from the walls.
  const auto clamped = drag.update(Ray{{0, 0, 5}, glm::normalize(glm::dvec3(20, -1, -2))}, 6, 4, 0.01);
  ASSERT_TRUE(clamped);
  expect_near(*clamped, {5.99, 0.01, 2.6});
  EXPECT_FALSE(drag.update(Ray{{0, 0, 5}, {0, 0.6, 0.8}}, 6, 4, 0.01));  // above the horizon
  drag.end();
  EXPECT_FALSE(drag.active());
}

TEST(ViewerPicking, ClickOnAMarkerAndDragItUnderTheCursor) {
  OrbitCamera cam;
  cam.target = {3, 2, 1};
  cam.yaw_deg = -90;
  cam.pitch_deg = 45;
  cam.distance = 9;
  const glm::dvec3 luminaire(1.5, 1.0, 2.6);
  const auto px = luxgrid::viewer::project_to_pixel(cam, luminaire, 400, 480);
  ASSERT_TRUE(px);
  const Ray click = luxgrid::viewer::ray_from_pixel(cam, px->x, px->y, 400, 480);
  EXPECT_EQ(luxgrid::viewer::pick_nearest_sphere(click, std::vector<glm::dvec3>{{4.5, 3.0, 2.6}, luminaire}, 0.08), 1);
  PlaneDrag drag;
  ASSERT_TRUE(drag.begin(click, luminaire));
  const glm::dvec3 goal(4.0, 2.5, 2.6);
  const auto goal_px = luxgrid::viewer::project_to_pixel(cam, goal, 400, 480);
  ASSERT_TRUE(goal_px);
  const auto moved = drag.update(luxgrid::viewer::ray_from_pixel(cam, goal_px->x, goal_px->y, 400, 480), 6, 4, 0.01);
  ASSERT_TRUE(moved);
  expect_near(*moved, goal, 1e-7);
}

TEST(ViewerCamera, FitDistanceShowsEveryCorner) {
  OrbitCamera cam;
  cam.target = {3, 2, 0.9};
  cam.yaw_deg = -90;
  cam.pitch_deg = 45;
  std::vector<glm::dvec3> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1 ? 6.0 : 0.0, i & 2 ? 4.0 : 0.0, i & 4 ? 3.0 : 0.0);
  cam.distance = luxgrid::viewer::fit_distance(cam, corners, 400, 480, 10.0);
  const auto inside = [&](const OrbitCamera& c) {
    for (const auto& p : corners) {
      const auto px = luxgrid::viewer::project_to_pixel(c, p, 400, 480);
      if (!px || px->x < 10 || px->x > 390 || px->y < 10 || px->y > 470) return false;
    }
    return true;
  };
  EXPECT_TRUE(inside(cam));
  OrbitCamera closer = cam;
  closer.distance *= 0.98;
  EXPECT_FALSE(inside(closer));
}

}  // namespace
