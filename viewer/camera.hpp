#pragma once
// The viewer's camera and picking math, kept free of GL, GLFW and ImGui so that
// tests/test_viewer_camera.cpp can check it against values worked out by hand.
//
// Conventions: room frame of the contract (x along the length, y along the width, z up).
// Window pixels have their origin at the top-left corner, x to the right, y down, and a pixel's
// centre at (i + 0.5, j + 0.5); the projection is the usual OpenGL one (glm::perspective and
// glm::lookAt with z up), so a ray from ray_from_pixel passes exactly through what is drawn there.
#include <luxgrid/scene.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace luxgrid::viewer {

struct Ray {
  glm::dvec3 origin{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  ///< unit length
  glm::dvec3 at(double t) const { return origin + t * direction; }
};

/// A turntable camera: it looks at `target` from `distance` metres away, from the azimuth
/// `yaw_deg` (0 = from +x, 90 = from +y) and the elevation `pitch_deg` (positive = from above).
struct OrbitCamera {
  glm::dvec3 target{0.0};
  double yaw_deg = -90.0;
  double pitch_deg = 20.0;
  double distance = 8.0;
  double fov_y_deg = 50.0;  ///< vertical field of view
  double near_m = 0.02;
  double far_m = 200.0;

  static constexpr double k_orbit_deg_per_px = 0.3;
  static constexpr double k_max_pitch_deg = 89.0;  // keeps the view direction off the z axis
  static constexpr double k_min_distance_m = 0.1;
  static constexpr double k_max_distance_m = 150.0;
  static constexpr double k_zoom_per_step = 0.9;  // distance factor per wheel step

  glm::dvec3 eye() const {
    const double yaw = glm::radians(yaw_deg), pitch = glm::radians(pitch_deg);
    return target + distance * glm::dvec3(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
  }
  glm::dvec3 forward() const { return glm::normalize(target - eye()); }
  glm::dvec3 right() const { return glm::normalize(glm::cross(forward(), glm::dvec3(0, 0, 1))); }
  glm::dvec3 up() const { return glm::cross(right(), forward()); }

  glm::dmat4 view() const { return glm::lookAt(eye(), target, glm::dvec3(0, 0, 1)); }
  glm::dmat4 projection(double aspect) const {
    return glm::perspective(glm::radians(fov_y_deg), aspect, near_m, far_m);
  }

  /// Grabs the scene: dragging right turns it right (the camera moves left), dragging down
  /// tilts its top towards the viewer (the camera rises).
  void orbit(double dx_px, double dy_px) {
    yaw_deg = std::fmod(yaw_deg - k_orbit_deg_per_px * dx_px, 360.0);
    pitch_deg = std::clamp(pitch_deg + k_orbit_deg_per_px * dy_px, -k_max_pitch_deg, k_max_pitch_deg);
  }

  /// Metres per pixel in the plane through the target facing the camera.
  double metres_per_pixel(int viewport_height_px) const {
    return 2.0 * distance * std::tan(glm::radians(fov_y_deg) / 2.0) / std::max(1, viewport_height_px);
  }

  /// Moves the camera and its target in the view plane so that the point at the target follows
  /// the cursor.
  void pan(double dx_px, double dy_px, int viewport_height_px) {
    const double m = metres_per_pixel(viewport_height_px);
    target += -dx_px * m * right() + dy_px * m * up();
  }

  /// Positive steps (wheel forward) move closer.
  void zoom(double wheel_steps) {
    distance = std::clamp(distance * std::pow(k_zoom_per_step, wheel_steps), k_min_distance_m, k_max_distance_m);
  }
};

/// The ray from the eye through window point (px, py) of a viewport `width` x `height` pixels
/// whose top-left corner is the window's.
inline Ray ray_from_pixel(const OrbitCamera& cam, double px, double py, int width, int height) {
  const double ndc_x = 2.0 * px / std::max(1, width) - 1.0;
  const double ndc_y = 1.0 - 2.0 * py / std::max(1, height);
  const double tan_half = std::tan(glm::radians(cam.fov_y_deg) / 2.0);
  const double aspect = static_cast<double>(std::max(1, width)) / std::max(1, height);
  const glm::dvec3 d = cam.forward() + ndc_x * tan_half * aspect * cam.right() + ndc_y * tan_half * cam.up();
  return Ray{cam.eye(), glm::normalize(d)};
}

/// Window pixel where `point` appears, or nothing when it lies behind the eye.
inline std::optional<glm::dvec2> project_to_pixel(const OrbitCamera& cam, const glm::dvec3& point, int width, int height) {
  const double aspect = static_cast<double>(std::max(1, width)) / std::max(1, height);
  const glm::dvec4 clip = cam.projection(aspect) * cam.view() * glm::dvec4(point, 1.0);
  if (clip.w <= 0.0) return std::nullopt;
  const double ndc_x = clip.x / clip.w, ndc_y = clip.y / clip.w;
  return glm::dvec2((ndc_x + 1.0) * 0.5 * width, (1.0 - ndc_y) * 0.5 * height);
}

/// The smallest distance (within [k_min_distance_m, k_max_distance_m]) at which every point
/// appears in front of the camera and at least `margin_px` inside a `width` x `height` viewport,
/// keeping the camera's target and direction; the largest distance when none fits.
template <class Points>
double fit_distance(OrbitCamera cam, const Points& points, int width, int height, double margin_px) {
  const auto fits = [&](double d) {
    cam.distance = d;
    for (const glm::dvec3& p : points) {
      const auto px = project_to_pixel(cam, p, width, height);
      if (!px || glm::dot(p - cam.eye(), cam.forward()) <= cam.near_m) return false;
      if (px->x < margin_px || px->x > width - margin_px || px->y < margin_px || px->y > height - margin_px) return false;
    }
    return true;
  };
  double lo = OrbitCamera::k_min_distance_m, hi = OrbitCamera::k_max_distance_m;
  if (!fits(hi)) return hi;
  for (int i = 0; i < 60; ++i) {  // fits() is monotonic in d once every point is in front
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? hi : lo) = mid;
  }
  return hi;
}

/// Ray parameter t >= 0 where the ray meets the plane through `point` with normal `normal`;
/// nothing when it runs parallel to the plane or meets it behind its origin.
inline std::optional<double> intersect_plane(const Ray& ray, const glm::dvec3& point, const glm::dvec3& normal) {
  const double denom = glm::dot(ray.direction, normal);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = glm::dot(point - ray.origin, normal) / denom;
  if (t < 0.0) return std::nullopt;
  return t;
}

/// Smallest ray parameter t >= 0 on the sphere, or nothing when the ray misses it.
inline std::optional<double> intersect_sphere(const Ray& ray, const glm::dvec3& centre, double radius) {
  const glm::dvec3 oc = ray.origin - centre;
  const double b = glm::dot(oc, ray.direction);
  const double c = glm::dot(oc, oc) - radius * radius;
  const double disc = b * b - c;
  if (disc < 0.0) return std::nullopt;
  const double s = std::sqrt(disc);
  if (-b - s >= 0.0) return -b - s;
  if (-b + s >= 0.0) return -b + s;  // the origin is inside the sphere
  return std::nullopt;
}

/// Index of the nearest sphere (centres[i], radius) the ray hits, or -1.
template <class Centres>
int pick_nearest_sphere(const Ray& ray, const Centres& centres, double radius) {
  int best = -1;
  double best_t = 0.0;
  int i = 0;
  for (const glm::dvec3& c : centres) {
    if (const auto t = intersect_sphere(ray, c, radius); t && (best < 0 || *t < best_t)) {
      best = i;
      best_t = *t;
    }
    ++i;
  }
  return best;
}

/// Rotation of a luminaire: luxgrid::luminaire_rotation_matrix (the host's one definition) as
/// a glm matrix (glm is column-major: m[column][row]).
inline glm::dmat3 luminaire_rotation(const std::array<double, 3>& rotation_deg) {
  const Mat3 r = luminaire_rotation_matrix(rotation_deg);
  glm::dmat3 m;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) m[col][row] = r[static_cast<std::size_t>(row)][static_cast<std::size_t>(col)];
  return m;
}

/// The luminaire's gamma = 0 axis (its aiming direction) in room coordinates.
inline glm::dvec3 aiming_direction(const std::array<double, 3>& rotation_deg) {
  return luminaire_rotation(rotation_deg) * glm::dvec3(0, 0, -1);
}

/// The luminaire's C = 0 direction in room coordinates.
inline glm::dvec3 c0_direction(const std::array<double, 3>& rotation_deg) {
  return luminaire_rotation(rotation_deg) * glm::dvec3(1, 0, 0);
}

/// Dragging a luminaire in its horizontal plane z = const: the point grabbed under the cursor
/// stays under the cursor, and the luminaire keeps `margin_m` from the walls.
class PlaneDrag {
 public:
  /// Starts a drag of a luminaire at `position`; false when the ray misses the plane.
  bool begin(const Ray& ray, const glm::dvec3& position) {
    const auto t = intersect_plane(ray, position, glm::dvec3(0, 0, 1));
    if (!t) return false;
    plane_z_ = position.z;
    offset_ = position - ray.at(*t);
    offset_.z = 0.0;
    active_ = true;
    return true;
  }
  /// New position for the cursor ray, clamped to [margin, L - margin] x [margin, W - margin];
  /// nothing when the ray misses the plane (cursor above the horizon).
  std::optional<glm::dvec3> update(const Ray& ray, double room_length, double room_width, double margin_m) const {
    return update(ray, 0.0, room_length, 0.0, room_width, margin_m);
  }
  /// The same within the floor plan [x0, x1] x [y0, y1].
  std::optional<glm::dvec3> update(const Ray& ray, double x0, double x1, double y0, double y1, double margin_m) const {
    if (!active_) return std::nullopt;
    const auto t = intersect_plane(ray, glm::dvec3(0, 0, plane_z_), glm::dvec3(0, 0, 1));
    if (!t) return std::nullopt;
    glm::dvec3 p = ray.at(*t) + offset_;
    p.x = std::clamp(p.x, x0 + margin_m, x1 - margin_m);
    p.y = std::clamp(p.y, y0 + margin_m, y1 - margin_m);
    p.z = plane_z_;
    return p;
  }
  void end() { active_ = false; }
  bool active() const { return active_; }

 private:
  bool active_ = false;
  double plane_z_ = 0.0;
  glm::dvec3 offset_{0.0};
};

}  // namespace luxgrid::viewer
