#pragma once
// Patches of the radiosity mode (contract: "Indirect modes and the floor"): the room's faces
// cut by the texel rule at patch_size, wall rows cut at the luminaire and working planes, and
// the exact exchange of two patches by the closed forms of host/indirect/form_factors.hpp.
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <array>
#include <vector>

#include "host/indirect/form_factors.hpp"

namespace luxgrid::detail {

/// The band of a patch, which sets its reflectance.
enum class RadBand : int { floor = 0, ceiling = 1, lower_walls = 2, walls = 3, frieze = 4 };

/// One axis-aligned rectangular patch: the box [lo, hi] with lo[axis] == hi[axis] (its plane),
/// normal `side` * e_axis (into the room).
struct RadPatch {
  int face = 0;  ///< Face index 0..5 (floor .. wall_y1); -1 for patches outside a room
  RadBand band = RadBand::floor;
  int axis = 2;
  double side = 1.0;
  Vec3 lo{0, 0, 0};
  Vec3 hi{0, 0, 0};
  int iu = 0, iv = 0;  ///< position in the face's patch grid (face u/v axes)

  double coord() const { return lo[static_cast<std::size_t>(axis)]; }
  double area() const;
  AxisRect rect() const;  ///< as host/form_factors.hpp sees it
};

/// Cuts of one face's patch grid, as distances along the face grid's u and v axes.
struct FacePatchCuts {
  std::vector<double> u;  ///< nu + 1 ascending values from 0 to the face's extent
  std::vector<double> v;
  int first = 0;  ///< index of patch (0, 0) in the patch list
  int nu() const { return static_cast<int>(u.size()) - 1; }
  int nv() const { return static_cast<int>(v.size()) - 1; }
};

struct PatchModel {
  std::vector<RadPatch> patches;       ///< face by face, v-major within a face
  std::array<FacePatchCuts, 6> faces;  ///< floor .. wall_y1
};

/// Cuts `extent` into ceil(extent / size - 1e-6) equal parts (at least 1): the texel rule.
std::vector<double> rule_cuts(double lo, double hi, double size);

/// Most patches the radiosity mode accepts: its exchange matrix and gather operator grow with
/// the square of the patch count (about 8 n^2 bytes: 540 MB at this limit).
inline constexpr long long k_max_radiosity_patches = 8192;

/// Patches make_room_patches would cut, computed without allocating (saturating).
long long requested_patch_count(const Room& room, double workplane_height, double luminaire_plane_height,
                                double patch_size);

/// The room's patches: every face cut by the texel rule at `patch_size`; wall rows cut
/// separately in [0, wp], [wp, lum] and [lum, H] (empty bands skipped), so no patch straddles
/// a band boundary.
PatchModel make_room_patches(const std::array<FaceGrid, k_face_count>& grids, const Room& room, double workplane_height,
                             double luminaire_plane_height, double patch_size);

/// A_P F_PQ by the exact closed forms (double): parallel or perpendicular rectangles, 0 for
/// coplanar patches or patches that do not face each other. Throws std::invalid_argument for a
/// perpendicular pair where one straddles the other's plane (not a box configuration).
double exact_exchange(const RadPatch& p, const RadPatch& q);

/// Room coordinates of the point (u, v) metres along a face grid's axes from its origin.
Vec3 face_point(const FaceGrid& g, double u, double v);

/// Index (0, 1, 2) of the room axis along a face grid's normal.
int face_normal_axis(const FaceGrid& g);

}  // namespace luxgrid::detail
