// The contract's texel grids (interfaces.md, "Texel grid of a face" and "Axes of the grids").
#include <luxgrid/results.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace luxgrid {
namespace {

int cells(double extent, double texel_size) {
  // nu = ceil(a / texel_size - 1e-6): the 1e-6 keeps 6.0 / 0.05 at 120 cells despite rounding.
  const double n = std::ceil(extent / texel_size - 1e-6);
  return std::max(1, static_cast<int>(n));
}

FaceGrid grid(Face f, Vec3 origin, Vec3 u, double a, Vec3 v, double b, Vec3 normal, double t) {
  FaceGrid g;
  g.face = f;
  g.name = std::string(face_name(f));
  g.origin = origin;
  g.u_axis = u;
  g.v_axis = v;
  g.normal = normal;
  g.nu = cells(a, t);
  g.nv = cells(b, t);
  g.du = a / g.nu;
  g.dv = b / g.nv;
  return g;
}

}  // namespace

Vec3 FaceGrid::texel_centre(int iu, int iv) const {
  const double su = (iu + 0.5) * du, sv = (iv + 0.5) * dv;
  return {origin[0] + su * u_axis[0] + sv * v_axis[0], origin[1] + su * u_axis[1] + sv * v_axis[1],
          origin[2] + su * u_axis[2] + sv * v_axis[2]};
}

std::array<FaceGrid, k_face_count> make_face_grids(const Room& r, double wp, double t) {
  const Vec3 ex{1, 0, 0}, ey{0, 1, 0}, ez{0, 0, 1};
  const Vec3 nx{-1, 0, 0}, ny{0, -1, 0}, nz{0, 0, -1};
  return {
      grid(Face::floor, {0, 0, 0}, ex, r.length, ey, r.width, ez, t),
      grid(Face::ceiling, {0, 0, r.height}, ex, r.length, ey, r.width, nz, t),
      grid(Face::wall_x0, {0, 0, 0}, ey, r.width, ez, r.height, ex, t),
      grid(Face::wall_x1, {r.length, 0, 0}, ey, r.width, ez, r.height, nx, t),
      grid(Face::wall_y0, {0, 0, 0}, ex, r.length, ez, r.height, ey, t),
      grid(Face::wall_y1, {0, r.width, 0}, ex, r.length, ez, r.height, ny, t),
      grid(Face::workplane, {0, 0, wp}, ex, r.length, ey, r.width, ez, t),
  };
}

}  // namespace luxgrid
