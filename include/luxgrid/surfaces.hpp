#pragma once
/// \file surfaces.hpp
/// The one definition of the room's faces and of the CIE Basic Method surfaces, with the
/// names the contract uses in files and JSON.

#include <array>
#include <cstddef>
#include <string_view>

namespace luxgrid {

/// The six faces of the room plus the working plane, in the order of every per-face array.
/// The numeric values equal the LG_FACE_* constants of kernels/luxgrid_types.h.
enum class Face : int { floor = 0, ceiling = 1, wall_x0 = 2, wall_x1 = 3, wall_y0 = 4, wall_y1 = 5, workplane = 6 };
inline constexpr std::size_t k_face_count = 7;
inline constexpr std::array<Face, k_face_count> k_all_faces = {
    Face::floor, Face::ceiling, Face::wall_x0, Face::wall_x1, Face::wall_y0, Face::wall_y1, Face::workplane};

constexpr std::string_view face_name(Face f) {
  constexpr std::array<std::string_view, k_face_count> names = {
      "floor", "ceiling", "wall_x0", "wall_x1", "wall_y0", "wall_y1", "workplane"};
  return names[static_cast<std::size_t>(f)];
}
constexpr bool is_wall(Face f) {
  return f == Face::wall_x0 || f == Face::wall_x1 || f == Face::wall_y0 || f == Face::wall_y1;
}

/// The four surfaces of the CIE Basic Method, in the order of every per-surface array.
enum class Surface : int { ceiling = 0, frieze = 1, walls = 2, workplane = 3 };
inline constexpr std::size_t k_surface_count = 4;
inline constexpr std::array<Surface, k_surface_count> k_all_surfaces = {
    Surface::ceiling, Surface::frieze, Surface::walls, Surface::workplane};

constexpr std::string_view surface_name(Surface s) {
  constexpr std::array<std::string_view, k_surface_count> names = {"ceiling", "frieze", "walls", "workplane"};
  return names[static_cast<std::size_t>(s)];
}

}  // namespace luxgrid
