#pragma once
// Point receivers inside the engine ("probes"): the scene's sensors, then the points of the
// design checks (area grids, cylindrical points, the observers' vertical planes). They travel
// as Sensor values through the direct kernels and the indirect gathers; a probe with a zero
// normal is a very small vertical cylinder (kernels/luxgrid_types.h, LG_SENSOR_CYLINDRICAL).
#include <luxgrid/scene.hpp>

namespace luxgrid::detail {

inline bool is_cylindrical(const Sensor& s) { return s.normal[0] == 0.0 && s.normal[1] == 0.0 && s.normal[2] == 0.0; }

inline Sensor cylindrical_probe(const Vec3& position) {
  Sensor s;
  s.position = position;
  s.normal = {0.0, 0.0, 0.0};
  return s;
}

inline Sensor planar_probe(const Vec3& position, const Vec3& normal) {
  Sensor s;
  s.position = position;
  s.normal = normal;
  return s;
}

}  // namespace luxgrid::detail
