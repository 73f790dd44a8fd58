// Patch model of the radiosity mode (host/indirect/patches.hpp).
#include "host/indirect/patches.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace luxgrid::detail {

Vec3 face_point(const FaceGrid& g, double u, double v) {
  return {g.origin[0] + u * g.u_axis[0] + v * g.v_axis[0], g.origin[1] + u * g.u_axis[1] + v * g.v_axis[1],
          g.origin[2] + u * g.u_axis[2] + v * g.v_axis[2]};
}

int face_normal_axis(const FaceGrid& g) {
  for (int a = 0; a < 3; ++a)
    if (std::fabs(g.normal[static_cast<std::size_t>(a)]) > 0.5) return a;
  return 2;
}

double RadPatch::area() const {
  double a = 1.0;
  for (int k = 0; k < 3; ++k)
    if (k != axis) a *= hi[static_cast<std::size_t>(k)] - lo[static_cast<std::size_t>(k)];
  return a;
}

AxisRect RadPatch::rect() const {
  const auto u = static_cast<std::size_t>((axis + 1) % 3), v = static_cast<std::size_t>((axis + 2) % 3);
  return {axis, coord(), {lo[u], hi[u]}, {lo[v], hi[v]}};
}

std::vector<double> rule_cuts(double lo, double hi, double size) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / size - 1e-6)));
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) c[static_cast<std::size_t>(i)] = lo + (hi - lo) * i / n;
  c.back() = hi;
  return c;
}

long long requested_patch_count(const Room& room, double wp, double lum, double patch_size) {
  if (!(patch_size > 0)) return std::numeric_limits<long long>::max();
  auto cells = [&](double extent) {
    const double n = std::ceil(extent / patch_size - 1e-6);
    return std::max(1.0, std::min(n, 1e15));
  };
  double rows = 0;  // wall rows: each band cut on its own
  const double planes[4] = {0.0, wp, lum, room.height};
  for (int k = 0; k < 3; ++k)
    if (planes[k + 1] > planes[k]) rows += cells(planes[k + 1] - planes[k]);
  const double total = 2 * cells(room.length) * cells(room.width) + 2 * rows * (cells(room.length) + cells(room.width));
  return total >= 9e18 ? std::numeric_limits<long long>::max() : static_cast<long long>(total);
}

PatchModel make_room_patches(const std::array<FaceGrid, k_face_count>& grids, const Room& room, double wp, double lum,
                             double patch_size) {
  if (!(patch_size > 0)) throw InputError("patch_size must be > 0");
  PatchModel m;
  for (std::size_t f = 0; f < 6; ++f) {
    const FaceGrid& g = grids[f];
    const double a = g.du * g.nu, b = g.dv * g.nv;
    FacePatchCuts& c = m.faces[f];
    c.first = static_cast<int>(m.patches.size());
    c.u = rule_cuts(0.0, a, patch_size);
    if (is_wall(g.face)) {
      // Rows cut separately in each band: [0, wp], [wp, lum], [lum, H].
      const double planes[4] = {0.0, wp, lum, room.height};
      c.v = {0.0};
      for (int k = 0; k < 3; ++k) {
        if (!(planes[k + 1] > planes[k])) continue;
        const auto part = rule_cuts(planes[k], planes[k + 1], patch_size);
        c.v.insert(c.v.end(), part.begin() + 1, part.end());
      }
    } else {
      c.v = rule_cuts(0.0, b, patch_size);
    }
    const int axis = face_normal_axis(g);
    for (int iv = 0; iv < c.nv(); ++iv) {
      for (int iu = 0; iu < c.nu(); ++iu) {
        RadPatch p;
        p.face = static_cast<int>(f);
        p.axis = axis;
        p.side = g.normal[static_cast<std::size_t>(axis)] > 0 ? 1.0 : -1.0;
        const Vec3 c0 = face_point(g, c.u[static_cast<std::size_t>(iu)], c.v[static_cast<std::size_t>(iv)]);
        const Vec3 c1 = face_point(g, c.u[static_cast<std::size_t>(iu) + 1], c.v[static_cast<std::size_t>(iv) + 1]);
        for (std::size_t k = 0; k < 3; ++k) {
          p.lo[k] = std::min(c0[k], c1[k]);
          p.hi[k] = std::max(c0[k], c1[k]);
        }
        p.lo[static_cast<std::size_t>(axis)] = p.hi[static_cast<std::size_t>(axis)] = g.origin[static_cast<std::size_t>(axis)];
        p.iu = iu;
        p.iv = iv;
        if (g.face == Face::floor) {
          p.band = RadBand::floor;
        } else if (g.face == Face::ceiling) {
          p.band = RadBand::ceiling;
        } else {
          const double zc = 0.5 * (p.lo[2] + p.hi[2]);
          p.band = zc > lum ? RadBand::frieze : (zc > wp ? RadBand::walls : RadBand::lower_walls);
        }
        m.patches.push_back(p);
      }
    }
  }
  return m;
}

double exact_exchange(const RadPatch& p, const RadPatch& q) {
  const auto pa = static_cast<std::size_t>(p.axis), qa = static_cast<std::size_t>(q.axis);
  const double pm = 0.5 * (p.lo[qa] + p.hi[qa]), qm = 0.5 * (q.lo[pa] + q.hi[pa]);
  if (!(q.side * (pm - q.coord()) > 0) || !(p.side * (qm - p.coord()) > 0)) return 0.0;
  const AxisRect rp = p.rect(), rq = q.rect();
  if (pa == qa) return p.area() * parallel_rectangles_ff(rp.u, rp.v, rq.u, rq.v, q.coord() - p.coord());
  const std::size_t ca = 3 - pa - qa;
  const double a0 = std::fabs(p.lo[qa] - q.coord()), a1 = std::fabs(p.hi[qa] - q.coord());
  const double b0 = std::fabs(q.lo[pa] - p.coord()), b1 = std::fabs(q.hi[pa] - p.coord());
  if ((p.lo[qa] - q.coord()) * (p.hi[qa] - q.coord()) < 0 || (q.lo[pa] - p.coord()) * (q.hi[pa] - p.coord()) < 0)
    throw std::invalid_argument("exact_exchange: a patch straddles the other's plane");
  return p.area() * perpendicular_rectangles_ff({p.lo[ca], p.hi[ca]}, {std::min(a0, a1), std::max(a0, a1)},
                                                {q.lo[ca], q.hi[ca]}, {std::min(b0, b1), std::max(b0, b1)});
}

}  // namespace luxgrid::detail
