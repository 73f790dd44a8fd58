#pragma once
// An obstacle box for tests that build scenes in code (every face's reflectance 0.5).
#include <luxgrid/scene.hpp>

#include <string>

namespace luxgrid::test {

inline Obstacle box(const std::string& name, Vec3 position, Vec3 size, double rotation_z_deg = 0.0) {
  Obstacle o;
  o.name = name;
  o.position = position;
  o.size = size;
  o.rotation_z_deg = rotation_z_deg;
  o.reflectance = {0.5, 0.5, 0.5};
  return o;
}

}  // namespace luxgrid::test
