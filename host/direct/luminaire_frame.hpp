#pragma once
// The luminaire's photometric frame (contract: "rotation_deg"): R = Rz * Ry * Rx maps the
// luminaire's local axes to the room; gamma = 0 is local -z, C = 0 local +x, C = 90 local +y.
#include <luxgrid/scene.hpp>

#include <array>
#include <cmath>

namespace luxgrid::detail {

using luxgrid::Mat3;

inline Mat3 rotation_matrix(const Vec3& rotation_deg) { return luminaire_rotation_matrix(rotation_deg); }

/// Direction d (room frame) expressed in the luminaire frame: R^T d.
inline Vec3 to_local(const Mat3& r, const Vec3& d) {
  return {r[0][0] * d[0] + r[1][0] * d[1] + r[2][0] * d[2], r[0][1] * d[0] + r[1][1] * d[1] + r[2][1] * d[2],
          r[0][2] * d[0] + r[1][2] * d[1] + r[2][2] * d[2]};
}

/// Vector a of the luminaire frame expressed in the room: R a.
inline Vec3 to_room(const Mat3& r, const Vec3& a) {
  return {r[0][0] * a[0] + r[0][1] * a[1] + r[0][2] * a[2], r[1][0] * a[0] + r[1][1] * a[1] + r[1][2] * a[2],
          r[2][0] * a[0] + r[2][1] * a[1] + r[2][2] * a[2]};
}

/// Photometric angles (degrees) of a local direction: C in [0, 360), gamma in [0, 180].
inline std::array<double, 2> photometric_angles_deg(const Vec3& local) {
  const double rad = 180.0 / 3.14159265358979323846;
  const double gamma = std::atan2(std::hypot(local[0], local[1]), -local[2]) * rad;
  double c = std::atan2(local[1], local[0]) * rad;
  if (c < 0.0) c += 360.0;
  if (c >= 360.0) c -= 360.0;
  return {c, gamma};
}

}  // namespace luxgrid::detail
