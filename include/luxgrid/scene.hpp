#pragma once
/// \file scene.hpp
/// A room with luminaires and sensors (the contract's `luxgrid-scene/1`), loaded from JSON or
/// built in code. Validation follows the contract exactly; every rule violation is an
/// InputError whose message names the JSON pointer ("office.json: /texel_size: must be > 0").

#include <luxgrid/photometry.hpp>

#include <array>
#include <cstddef>
#include <map>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace luxgrid {

using Vec3 = std::array<double, 3>;
using Vec2 = std::array<double, 2>;
using Mat3 = std::array<std::array<double, 3>, 3>;  ///< row-major

/// The rotation of a luminaire's photometric frame (contract, "rotation_deg"): extrinsic X,
/// then Y, then Z, so R = Rz * Ry * Rx maps the luminaire's local axes to the room (gamma = 0
/// is local -z, C = 0 local +x, C = 90 local +y). The one definition: the direct stage, the
/// scalar reference and the viewer's markers all use it.
inline Mat3 luminaire_rotation_matrix(const Vec3& rotation_deg) {
  const double k = 3.14159265358979323846 / 180.0;
  const double cx = std::cos(rotation_deg[0] * k), sx = std::sin(rotation_deg[0] * k);
  const double cy = std::cos(rotation_deg[1] * k), sy = std::sin(rotation_deg[1] * k);
  const double cz = std::cos(rotation_deg[2] * k), sz = std::sin(rotation_deg[2] * k);
  const Mat3 rx{{{1, 0, 0}, {0, cx, -sx}, {0, sx, cx}}};
  const Mat3 ry{{{cy, 0, sy}, {0, 1, 0}, {-sy, 0, cy}}};
  const Mat3 rz{{{cz, -sz, 0}, {sz, cz, 0}, {0, 0, 1}}};
  const auto mul = [](const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int m = 0; m < 3; ++m) c[i][j] += a[i][m] * b[m][j];
    return c;
  };
  return mul(rz, mul(ry, rx));
}

/// The smallest distance (m) of a luminaire's photometric centre from any room face: nearer is
/// refused as bad input. The direct stage integrates the cell mean exactly down to it
/// (docs/direct.md: tested at 1, 2 and 5 mm).
inline constexpr double k_min_luminaire_face_distance_m = 0.0005;

/// How interreflections are computed: the CIE 171 Basic Method (one indirect offset per
/// surface) or patch-to-patch radiosity (an indirect value per texel).
enum class IndirectMode { basic, radiosity };
std::string_view indirect_mode_name(IndirectMode m);  // "basic" / "radiosity"

/// The room: either the box [0, length] x [0, width] x [0, height] (origin at a floor corner,
/// z up), or, when `outline` is not empty, the prism over that simple polygon from z = 0 to
/// `height` (contract, "Rooms of any shape, and obstacles"; length and width are then unused).
struct Room {
  Room() = default;
  /// The box room.
  Room(double length_m, double width_m, double height_m) : length(length_m), width(width_m), height(height_m) {}
  /// A room over an outline.
  Room(std::vector<Vec2> outline_xy, double height_m) : height(height_m), outline(std::move(outline_xy)) {}

  double length = 0.0;  ///< along x (m)
  double width = 0.0;   ///< along y (m)
  double height = 0.0;  ///< along z (m)
  /// The outline's vertices in the xy plane, as given (either orientation); empty for the box.
  std::vector<Vec2> outline;
  bool has_outline() const { return !outline.empty(); }
};

/// Reflectances of an obstacle's faces, each in [0, 1).
struct ObstacleReflectance {
  double top = 0.0;
  double bottom = 0.0;
  double sides = 0.0;
};

/// A box inside the room (a desk, a cabinet, a column, a baffle).
struct Obstacle {
  std::string name;                   ///< unique, usable in a file name: faces are "<name>.top" ...
  Vec3 position{0.0, 0.0, 0.0};       ///< centre of the box's base (m)
  Vec3 size{0.0, 0.0, 0.0};           ///< extent along the box's own x, y, z, each >= 0.01 m
  double rotation_z_deg = 0.0;        ///< about the vertical axis through position, counter-clockwise
  ObstacleReflectance reflectance;
};

/// Reflectances of the room's surfaces, each in [0, 1).
struct Reflectances {
  double ceiling = 0.0;
  std::optional<double> frieze;     ///< defaults to walls
  double walls = 0.0;
  std::optional<double> workplane;  ///< when absent: derived from the floor cavity
  std::optional<double> floor;      ///< radiosity mode; defaults to workplane
};

/// One luminaire: a photometry, a pose and its flux scaling (see luminaire_candela_scale).
struct LuminaireSpec {
  std::string photometry_path;                    ///< as written in the scene (relative to the scene file)
  std::shared_ptr<const Photometry> photometry;   ///< loaded data (shared between identical paths)
  Vec3 position{0.0, 0.0, 0.0};                   ///< photometric centre, room coordinates (m)
  Vec3 rotation_deg{0.0, 0.0, 0.0};               ///< extrinsic X, then Y, then Z (R = Rz*Ry*Rx)
  std::optional<double> flux_lm;                  ///< rescales relative photometry to this lamp flux
  double multiplier = 1.0;
  bool point_source = false;                      ///< "point_source": keep the point model for it
};

/// A named point where luxgrid reports the illuminance on a plane of the given normal.
struct Sensor {
  std::string name;
  Vec3 position{0.0, 0.0, 0.0};
  Vec3 normal{0.0, 0.0, 1.0};  ///< normalised by the loader
};

/// EN 12464-1 requirements of a calculation area (contract, "Calculation areas, cylindrical
/// illuminance and glare"); each one that is set becomes an item of Results::compliance.
struct AreaRequirements {
  std::optional<double> Em;     ///< maintained mean illuminance, lx (minimum)
  std::optional<double> U0;     ///< uniformity Emin / Em (minimum)
  std::optional<double> UGR_L;  ///< unified glare rating limit (maximum)
  std::optional<double> Ez;     ///< mean cylindrical illuminance, lx (minimum)
  std::optional<double> U0z;    ///< uniformity of the cylindrical illuminance (minimum)
  bool empty() const { return !Em && !U0 && !UGR_L && !Ez && !U0z; }
};

/// A horizontal calculation grid: over `rect` or over a polygon `outline`, shrunk inwards by
/// `border`, at `height`; its points follow EN 12464-1's grid rule (include/luxgrid/areas.hpp).
struct CalculationArea {
  std::string name;                  ///< unique, usable in a file name (area_<name>.csv)
  bool task = false;                 ///< kind "task": adds the immediate surrounding band
  std::optional<std::array<double, 4>> rect;  ///< [x0, y0, x1, y1], when given as a rectangle
  std::vector<Vec2> outline;         ///< when given as a polygon (either orientation)
  double height = 0.85;              ///< of the grid (m); defaults to the scene's workplane_height
  double border = 0.0;               ///< inward shrink (m)
  double ez_height = 1.2;            ///< of the cylindrical-illuminance points (m)
  double surrounding = 0.5;          ///< width of a task's immediate surrounding band (m)
  AreaRequirements requirements;
  /// The area's polygon before the border, counter-clockwise (the rectangle's four corners).
  std::vector<Vec2> polygon() const;
};

/// A UGR observer: an eye and a horizontal line of sight (contract; ../shared/spec/ugr.md).
struct Observer {
  std::string name;
  Vec3 position{0.0, 0.0, 1.2};        ///< the eye (m)
  std::optional<double> view_azimuth_deg;  ///< 0 = +x, 90 = +y; empty: "all" (every 15 degrees)
};

/// A whole scene: what load_scene returns, or what a program builds in code and hands to
/// Engine (which validates it). Defaults are the contract's. A plain, copyable value.
struct Scene {
  std::string format = "luxgrid-scene/1";
  std::string name;          ///< defaults to the file stem
  std::string source_file;   ///< the JSON file it came from (empty when built in code)
  Room room;
  double workplane_height = 0.85;
  std::optional<double> luminaire_plane_height;  ///< defaults to the mean z of the luminaires
  Reflectances reflectance;
  double maintenance_factor = 1.0;
  double texel_size = 0.05;
  IndirectMode indirect = IndirectMode::basic;
  double patch_size = 0.25;
  /// Radiosity mode: the relative error in illuminance the hierarchical exchange may trade for
  /// speed (docs/method.md, "Hierarchical exchange"); patch_size stays the finest patch.
  double radiosity_tolerance = 0.01;
  std::vector<LuminaireSpec> luminaires;
  std::vector<Sensor> sensors;
  std::vector<Obstacle> obstacles;
  std::vector<CalculationArea> areas;
  std::vector<Observer> observers;
  bool walls_ceiling_check = false;  ///< EN 12464-1's general wall and ceiling requirements

  /// The empty rectangular room of the CIE Basic Method: no outline and no obstacles.
  bool is_empty_box() const { return !room.has_outline() && obstacles.empty(); }

  /// luminaire_plane_height, or the mean luminaire z when it is not given.
  double effective_luminaire_plane_height() const;
};

/// Hard limit of the contract: at most 2^24 texels over all faces and the working plane.
inline constexpr long long k_max_texels = 1LL << 24;

/// Texel count the scene asks for (six faces plus the working plane), computed without
/// allocating; saturates instead of overflowing.
long long requested_texel_count(const Room& room, double texel_size);

/// Limits of the contract on geometry.
inline constexpr std::size_t k_max_outline_vertices = 64;
inline constexpr std::size_t k_max_obstacles = 4096;
/// Obstacles, room faces and other obstacles within this distance (m) touch; they overlap only
/// beyond it (contract).
inline constexpr double k_touch_tolerance_m = 0.001;
/// Limits on design checks (each area has at most 41 x 41 points by the grid rule).
inline constexpr std::size_t k_max_areas = 1024;
inline constexpr std::size_t k_max_observers = 4096;

/// Loads and validates a scene file, including its photometry files (resolved relative to the
/// scene file). Throws InputError naming the file and the JSON pointer.
Scene load_scene(const std::string& path);

/// Photometric files already read, by canonical path: hand the same cache to several
/// parse_scene calls (a sweep's variants) and each file is read once.
struct PhotometryCache {
  std::map<std::string, std::shared_ptr<const Photometry>> by_path;
};

/// Parses scene JSON text; `file_name` is used in messages and `base_dir` resolves photometry.
/// With `cache`, photometric files already in it are not read again, and new ones are added.
Scene parse_scene(const std::string& json_text, const std::string& file_name, const std::string& base_dir,
                  PhotometryCache* cache = nullptr);

/// Checks every contract rule on a scene built in code (photometry must be loaded).
/// Messages use the JSON pointer of the offending value, prefixed by `scene.name`.
void validate_scene(const Scene& scene);

/// The scene as `luxgrid-scene/1` JSON text (what the viewer's "save" writes).
std::string scene_to_json(const Scene& scene);

/// Everything of a scene that an Engine's geometry, grids, reflectances and photometry depend
/// on: two scenes with the same key differ at most in luminaire poses and fluxes, so one
/// Engine serves both through set_luminaire_pose and set_luminaire_flux (sweeps use this).
std::string scene_geometry_key(const Scene& scene);

/// The photometry of luminaire `i` with the scene's flux scaling and multiplier applied:
/// candela times multiplier, times flux_lm / rated_lumens when flux_lm is given
/// (for absolute photometry: flux_lm / integrated luminaire lumens).
double luminaire_candela_scale(const LuminaireSpec& luminaire);

}  // namespace luxgrid
