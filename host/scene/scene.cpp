// Scene loading and validation (contract: interfaces.md, "Scene file (JSON)").
//
// Three stages, so that every rule lives in one place:
//   1. read_scene_json: JSON syntax, duplicate and unknown keys, types, required keys and array
//      sizes; builds a Scene with the photometry not yet loaded.
//   2. check_rules: the contract's ranges on a Scene (shared with validate_scene), including the
//      texel budget, which is checked before anything is allocated or any photometry is read.
//   3. load_photometry: resolves and reads each distinct photometry file once.
// Every failure is one InputError line "<file>: <JSON pointer>: <reason>".
#include <luxgrid/error.hpp>
#include <luxgrid/scene.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include <luxgrid/areas.hpp>
#include <luxgrid/geometry.hpp>

#include "host/scene/scene_text.hpp"

namespace luxgrid {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using scene_text::number;

constexpr const char* k_format = "luxgrid-scene/1";
constexpr std::size_t k_max_luminaires = 100000;
constexpr std::size_t k_max_sensors = 100000;
constexpr std::uintmax_t k_max_scene_file_bytes = 64u << 20;
constexpr double k_min_patch_size_m = 0.01;
constexpr double k_max_patch_size_m = 2.0;
// A tolerance below 0.1 % asks the hierarchy for more than its float links hold; above 20 % it
// no longer bounds anything a designer would use.
constexpr double k_min_radiosity_tolerance = 0.001;
constexpr double k_max_radiosity_tolerance = 0.2;
constexpr const char* k_basic_needs_a_box =
    "\"basic\": the CIE Basic Method assumes an empty rectangular room; a room with an outline or obstacles "
    "is computed in \"radiosity\" mode (its default)";

[[noreturn]] void fail(const std::string& where, const std::string& pointer, const std::string& reason) {
  throw InputError(scene_text::one_line(where + ": " + pointer + ": " + reason));
}

std::string index_pointer(const char* array, std::size_t i) { return std::string("/") + array + "/" + std::to_string(i); }

// ---------------------------------------------------------------------------------------------
// Texel budget

using Extents = std::vector<std::array<double, 2>>;

bool texels_fit(const Extents& faces, double texel_size) {
  return texel_count_of(faces, texel_size) <= static_cast<long double>(k_max_texels);
}

/// The smallest texel size with 3 significant digits whose grids fit the budget. The count is a
/// non-increasing step function of the size, so bisection finds the threshold; rounding up to
/// 3 digits then costs at most 1 % of resolution.
double suggested_texel_size(const Extents& r, double too_small) {
  double lo = too_small;
  double hi = 0.0;  // every face is one cell
  for (const auto& e : r) hi = std::max({hi, e[0], e[1]});
  while (!texels_fit(r, hi)) hi *= 2.0;
  for (int i = 0; i < 2000; ++i) {
    const double mid = std::sqrt(lo) * std::sqrt(hi);  // geometric: sizes span many decades
    if (!(mid > lo && mid < hi)) break;
    (texels_fit(r, mid) ? hi : lo) = mid;
  }
  const int exponent = static_cast<int>(std::floor(std::log10(hi))) - 2;
  const double step = std::pow(10.0, exponent);
  if (!(step > 0.0) || !std::isfinite(step)) return hi;
  // Decimal text -> double, so that the value printed is exactly the value checked.
  for (long long digits = std::max(1LL, static_cast<long long>(std::ceil(hi / step)) - 1), end = digits + 10;
       digits < end; ++digits) {
    const double candidate = std::strtod((std::to_string(digits) + "e" + std::to_string(exponent)).c_str(), nullptr);
    if (texels_fit(r, candidate)) return candidate;
  }
  return hi;
}

// ---------------------------------------------------------------------------------------------
// Rules on a Scene (stage 2)

void check_finite(const std::string& where, const std::string& pointer, double v) {
  if (!std::isfinite(v)) fail(where, pointer, "must be a finite number (got " + number(v) + ")");
}

void check_positive(const std::string& where, const std::string& pointer, double v) {
  check_finite(where, pointer, v);
  if (!(v > 0.0)) fail(where, pointer, "must be > 0 (got " + number(v) + ")");
}

void check_reflectance(const std::string& where, const std::string& pointer, double v) {
  check_finite(where, pointer, v);
  if (!(v >= 0.0 && v < 1.0)) fail(where, pointer, "must be in [0, 1) (got " + number(v) + ")");
}

void check_vec3_finite(const std::string& where, const std::string& pointer, const Vec3& v) {
  static constexpr const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(v[k]))
      fail(where, pointer, std::string("must be finite (") + axis[k] + " = " + number(v[k]) + ")");
}

/// `strict`: luminaires lie strictly inside the room; sensors may lie on its faces.
void check_in_room(const std::string& where, const std::string& pointer, const Vec3& p, const Room& room, bool strict) {
  static constexpr const char* axis[3] = {"x", "y", "z"};
  static constexpr const char* extent_name[3] = {"length", "width", "height"};
  const double extent[3] = {room.length, room.width, room.height};
  for (int k = room.has_outline() ? 2 : 0; k < 3; ++k) {
    const std::string coord = std::string(axis[k]) + " = " + number(p[k]);
    const std::string bound = std::string(extent_name[k]) + " " + number(extent[k]);
    if (p[k] < 0.0) fail(where, pointer, "outside the room (" + coord + " < 0)");
    if (p[k] > extent[k]) fail(where, pointer, "outside the room (" + coord + " > " + bound + ")");
    if (strict && p[k] == 0.0)
      fail(where, pointer, "on the room's boundary, must be strictly inside (" + coord + " <= 0)");
    if (strict && p[k] == extent[k])
      fail(where, pointer, "on the room's boundary, must be strictly inside (" + coord + " >= " + bound + ")");
  }
  if (!room.has_outline()) return;
  const Vec2 xy{p[0], p[1]};
  const std::string at = "(x = " + number(p[0]) + ", y = " + number(p[1]) + ")";
  if (distance_to_polygon_boundary(room.outline, xy) == 0.0) {
    if (strict) fail(where, pointer, "on a wall of the room's outline, must be strictly inside " + at);
    return;
  }
  if (!point_in_polygon(room.outline, xy)) fail(where, pointer, "outside the room's outline " + at);
}

/// A luminaire's photometric centre keeps k_min_luminaire_face_distance_m from every face of
/// the room and of every obstacle, and lies outside every obstacle.
void check_luminaire_clearance(const std::string& where, const std::string& pointer, const Vec3& p, const Scene& s) {
  const auto too_near = [&](double d, const std::string& face) {
    if (d >= k_min_luminaire_face_distance_m) return;
    char mm[32];
    std::snprintf(mm, sizeof mm, "%.3g", d * 1000.0);
    fail(where, pointer,
         std::string(mm) + " mm from the " + face + "; a luminaire's photometric centre must be at least " +
             number(k_min_luminaire_face_distance_m * 1000.0) + " mm from every face");
  };
  const Room& room = s.room;
  too_near(p[2], "floor");
  too_near(room.height - p[2], "ceiling");
  if (!room.has_outline()) {
    // The near-field integral is accurate down to this distance (docs/direct.md); nearer,
    // a texel's cell mean would rest on float sub-cell solid angles of a few micrometres.
    too_near(p[0], "wall_x0");
    too_near(room.length - p[0], "wall_x1");
    too_near(p[1], "wall_y0");
    too_near(room.width - p[1], "wall_y1");
  } else {
    too_near(distance_to_polygon_boundary(room.outline, {p[0], p[1]}), "nearest wall");
  }
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
    const double d = obstacle_signed_distance(s.obstacles[k], p);
    const std::string which = "obstacle \"" + s.obstacles[k].name + "\" (" + index_pointer("obstacles", k) + ")";
    if (d < 0.0) fail(where, pointer, "inside " + which);
    too_near(d, which);
  }
}

bool usable_as_folder_name(const std::string& name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::none_of(name.begin(), name.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return c == '/' || c == '\\' || u < 0x20 || u == 0x7f;
  });
}

/// The flux rescaling needs a positive denominator; only checkable once photometry is loaded.
void check_photometry(const std::string& where, const LuminaireSpec& l, std::size_t i) {
  const std::string p = index_pointer("luminaires", i);
  if (!l.photometry) fail(where, p + "/photometry", "not loaded ('" + l.photometry_path + "')");
  if (!l.flux_lm) return;
  if (l.photometry->rated_lumens) {
    const double rated = *l.photometry->rated_lumens;
    if (!(rated > 0.0) || !std::isfinite(rated))
      fail(where, p + "/flux_lm", "cannot rescale: the photometry's rated lamp lumens are " + number(rated));
  } else {
    const double total = integrate_flux(*l.photometry).total_lm;
    if (!(total > 0.0) || !std::isfinite(total))
      fail(where, p + "/flux_lm", "cannot rescale absolute photometry whose integrated flux is " + number(total) + " lm");
  }
}

/// An obstacle's own numbers and name (before the texel budget, which counts its faces).
void check_obstacle_numbers(const Scene& s, const std::string& where) {
  if (s.obstacles.size() > k_max_obstacles)
    fail(where, "/obstacles",
         std::to_string(s.obstacles.size()) + " obstacles (limit " + std::to_string(k_max_obstacles) + ")");
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string p = index_pointer("obstacles", i);
    if (!usable_as_folder_name(o.name))
      fail(where, p + "/name", "must be usable in a file name (not empty, \".\" or \"..\"; no '/', '\\' or control characters)");
    if (const auto [it, fresh] = names.emplace(o.name, i); !fresh)
      fail(where, p + "/name", "\"" + o.name + "\" is already the name of " + index_pointer("obstacles", it->second));
    check_vec3_finite(where, p + "/position", o.position);
    check_vec3_finite(where, p + "/size", o.size);
    static constexpr const char* axis[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (!(o.size[static_cast<std::size_t>(k)] >= 0.01))
        fail(where, p + "/size/" + std::to_string(k),
             std::string("must be at least 0.01 m (") + axis[k] + " = " + number(o.size[static_cast<std::size_t>(k)]) + ")");
    check_finite(where, p + "/rotation_z_deg", o.rotation_z_deg);
    check_reflectance(where, p + "/reflectance/top", o.reflectance.top);
    check_reflectance(where, p + "/reflectance/bottom", o.reflectance.bottom);
    check_reflectance(where, p + "/reflectance/sides", o.reflectance.sides);
  }
}

/// Obstacles lie inside the room and do not overlap each other's interior; within
/// k_touch_tolerance_m they touch.
void check_obstacle_placement(const Scene& s, const std::string& where) {
  constexpr double tol = k_touch_tolerance_m;
  const std::vector<Vec2> outline = room_outline_ccw(s.room);
  std::vector<std::array<Vec2, 4>> prints;
  prints.reserve(s.obstacles.size());
  for (const Obstacle& o : s.obstacles) prints.push_back(obstacle_footprint(o));
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& o = s.obstacles[i];
    const std::string p = index_pointer("obstacles", i);
    const double z0 = o.position[2], z1 = o.position[2] + o.size[2];
    if (z0 < -tol) fail(where, p + "/position", "below the floor (z = " + number(z0) + ")");
    if (z1 > s.room.height + tol)
      fail(where, p + "/size", "reaches above the ceiling (top at z = " + number(z1) + " > height " + number(s.room.height) + ")");
    // The footprint shrunk by the tolerance lies wholly inside the outline.
    Obstacle inset = o;
    inset.size[0] -= 2 * tol;
    inset.size[1] -= 2 * tol;
    const std::array<Vec2, 4> q = obstacle_footprint(inset);
    const double full = inset.size[0] * inset.size[1];
    const double inside = area_inside_quad(outline, q);
    if (!(inside >= full * (1.0 - 1e-9))) {
      const double whole = o.size[0] * o.size[1];
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.3g m2 of its %.3g m2 footprint", whole - area_inside_quad(outline, obstacle_footprint(o)),
                    whole);
      fail(where, p + "/position", std::string("the box is not inside the room: ") + buf + " lie outside the room's outline");
    }
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    const Obstacle& a = s.obstacles[i];
    const double ra = 0.5 * std::hypot(a.size[0], a.size[1]);
    for (std::size_t j = 0; j < i; ++j) {
      const Obstacle& b = s.obstacles[j];
      const double rb = 0.5 * std::hypot(b.size[0], b.size[1]);
      if (std::hypot(a.position[0] - b.position[0], a.position[1] - b.position[1]) >= ra + rb) continue;
      const double dz = std::min(a.position[2] + a.size[2], b.position[2] + b.size[2]) - std::max(a.position[2], b.position[2]);
      const double depth = std::min(dz, quad_penetration(prints[i], prints[j]));
      if (depth > tol) {
        char mm[32];
        std::snprintf(mm, sizeof mm, "%.3g", depth * 1000.0);
        fail(where, index_pointer("obstacles", i),
             "\"" + a.name + "\" overlaps \"" + b.name + "\" (" + index_pointer("obstacles", j) + ") by " + mm +
                 " mm; obstacles may touch (within 1 mm) but not overlap");
      }
    }
  }
}

// Areas, observers (contract, "Calculation areas, cylindrical illuminance and glare").
void check_design_checks(const Scene& s, const std::string& where) {
  const Room& room = s.room;
  const std::vector<Vec2> room_polygon = room_outline_ccw(room);
  const auto outside_room = [&](const Vec2& v) {
    return !point_in_polygon(room_polygon, v) && distance_to_polygon_boundary(room_polygon, v) > k_touch_tolerance_m;
  };
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < s.areas.size(); ++i) {
    const CalculationArea& a = s.areas[i];
    const std::string p = index_pointer("areas", i);
    if (a.name.empty() || !usable_as_folder_name(a.name))
      fail(where, p + "/name", "must be a non-empty name usable in a file name (area_<name>.csv)");
    if (const auto [it, fresh] = names.emplace(a.name, i); !fresh)
      fail(where, p + "/name", "\"" + a.name + "\" is already the name of " + index_pointer("areas", it->second));
    std::string shape = p + "/outline";
    if (a.rect) {
      shape = p + "/rect";
      const auto& r = *a.rect;
      for (std::size_t k = 0; k < 4; ++k) check_finite(where, shape + "/" + std::to_string(k), r[k]);
      if (!(r[2] > r[0]) || !(r[3] > r[1]))
        fail(where, shape, "has zero size: needs x0 < x1 and y0 < y1 (got [" + number(r[0]) + ", " + number(r[1]) + ", " +
                               number(r[2]) + ", " + number(r[3]) + "])");
    } else {
      const OutlineCheck c = check_outline(a.outline);
      if (!c.ok) fail(where, c.index >= 0 ? shape + "/" + std::to_string(c.index) : shape, c.reason);
    }
    const std::vector<Vec2> polygon = a.polygon();
    for (std::size_t k = 0; k < polygon.size(); ++k) {
      // The vertices and points along each edge (a non-convex room's notch between two
      // vertices would otherwise pass).
      const Vec2& v0 = polygon[k];
      const Vec2& v1 = polygon[(k + 1) % polygon.size()];
      for (int t = 0; t < 64; ++t) {
        const Vec2 q{v0[0] + (v1[0] - v0[0]) * t / 64.0, v0[1] + (v1[1] - v0[1]) * t / 64.0};
        if (outside_room(q))
          fail(where, shape, "outside the room (at x = " + number(q[0]) + ", y = " + number(q[1]) + ")");
      }
    }
    check_finite(where, p + "/height", a.height);
    if (!(a.height >= 0.0 && a.height < room.height))
      fail(where, p + "/height", "must lie in [0, room height " + number(room.height) + ") (got " + number(a.height) + ")");
    check_finite(where, p + "/ez_height", a.ez_height);
    if (!(a.ez_height > 0.0 && a.ez_height < room.height))
      fail(where, p + "/ez_height",
           "must lie in (0, room height " + number(room.height) + ") (got " + number(a.ez_height) + ")");
    check_finite(where, p + "/border", a.border);
    if (a.border < 0.0) fail(where, p + "/border", "must be >= 0 (got " + number(a.border) + ")");
    check_finite(where, p + "/surrounding", a.surrounding);
    if (a.surrounding < 0.0) fail(where, p + "/surrounding", "must be >= 0 (got " + number(a.surrounding) + ")");
    const AreaRequirements& r = a.requirements;
    const std::string pr = p + "/requirements";
    const auto positive = [&](const std::optional<double>& v, const char* key) {
      if (v && !(std::isfinite(*v) && *v > 0.0)) fail(where, pr + "/" + key, "must be a number > 0 (got " + number(*v) + ")");
    };
    const auto fraction = [&](const std::optional<double>& v, const char* key) {
      if (v && !(*v > 0.0 && *v <= 1.0)) fail(where, pr + "/" + key, "must lie in (0, 1] (got " + number(*v) + ")");
    };
    positive(r.Em, "Em");
    fraction(r.U0, "U0");
    positive(r.UGR_L, "UGR_L");
    positive(r.Ez, "Ez");
    fraction(r.U0z, "U0z");
    const AreaGrid g = area_grid(s, a);
    if (g.points.empty())
      fail(where, a.border > 0.0 ? p + "/border" : shape,
           g.nx == 0 ? "the border of " + number(a.border) + " m leaves no area"
                     : "holds no calculation point (the area lies inside an obstacle, or its border leaves none)");
  }
  // Every point is a device probe and, in radiosity mode, a row of the gather: bounded here,
  // before anything is allocated (the engine also budgets the gather's memory).
  if (const std::size_t points = evaluation_point_count(s); points > k_max_evaluation_points)
    fail(where, s.areas.empty() ? "/observers" : "/areas",
         "the areas and observers ask for " + scene_text::count(static_cast<long double>(points)) +
             " evaluation points (limit " + std::to_string(k_max_evaluation_points) +
             "); use fewer or smaller areas, or fixed view azimuths instead of \"all\"");
  std::map<std::string, std::size_t> observer_names;
  for (std::size_t i = 0; i < s.observers.size(); ++i) {
    const Observer& o = s.observers[i];
    const std::string p = index_pointer("observers", i);
    if (o.name.empty()) fail(where, p + "/name", "must not be empty");
    if (const auto [it, fresh] = observer_names.emplace(o.name, i); !fresh)
      fail(where, p + "/name", "\"" + o.name + "\" is already the name of " + index_pointer("observers", it->second));
    check_vec3_finite(where, p + "/position", o.position);
    check_in_room(where, p + "/position", o.position, room, /*strict=*/true);
    for (std::size_t k = 0; k < s.obstacles.size(); ++k)
      if (obstacle_signed_distance(s.obstacles[k], o.position) <= 0.0)
        fail(where, p + "/position",
             "inside obstacle \"" + s.obstacles[k].name + "\" (" + index_pointer("obstacles", k) + ")");
    if (o.view_azimuth_deg) check_finite(where, p + "/view_azimuth_deg", *o.view_azimuth_deg);
  }
}

void check_rules(const Scene& s, const std::string& where, bool photometry_loaded) {
  if (s.format != k_format)
    fail(where, "/format", "unsupported format \"" + s.format + "\" (expected \"" + k_format + "\")");
  // Empty is allowed for scenes built in code (messages then say "scene"); the loader always
  // sets a name.
  if (!s.name.empty() && !usable_as_folder_name(s.name))
    fail(where, "/name", "must be usable as a folder name (not \".\" or \"..\"; no '/', '\\' or control characters)");

  const Room& room = s.room;
  if (room.has_outline()) {
    const OutlineCheck c = check_outline(room.outline);
    if (!c.ok) fail(where, c.index >= 0 ? "/room/outline/" + std::to_string(c.index) : "/room/outline", c.reason);
  } else {
    check_positive(where, "/room/length", room.length);
    check_positive(where, "/room/width", room.width);
  }
  check_positive(where, "/room/height", room.height);
  check_obstacle_numbers(s, where);

  // The budget comes first among the sizes: nothing below allocates per texel, and the caller
  // allocates grids only after validation. It counts every face, obstacles' too.
  check_positive(where, "/texel_size", s.texel_size);
  {
    const Extents faces = scene_face_extents(s);
    if (!texels_fit(faces, s.texel_size)) {
      fail(where, "/texel_size",
           number(s.texel_size) + " m asks for " + scene_text::count(texel_count_of(faces, s.texel_size)) +
               " texels (limit " + std::to_string(k_max_texels) + "); use texel_size >= " +
               number(suggested_texel_size(faces, s.texel_size)));
    }
  }

  check_obstacle_placement(s, where);

  // 0 <= workplane_height < luminaire_plane_height <= room height
  const double wp = s.workplane_height;
  check_finite(where, "/workplane_height", wp);
  if (wp < 0.0) fail(where, "/workplane_height", "must be >= 0 (got " + number(wp) + ")");
  if (wp >= room.height)
    fail(where, "/workplane_height",
         "must be below the room height " + number(room.height) + " (got " + number(wp) + ")");
  if (s.luminaire_plane_height) {
    const double lp = *s.luminaire_plane_height;
    check_finite(where, "/luminaire_plane_height", lp);
    if (lp > room.height)
      fail(where, "/luminaire_plane_height",
           "must be <= the room height " + number(room.height) + " (got " + number(lp) + ")");
    if (lp <= wp)
      fail(where, "/luminaire_plane_height",
           "must be above /workplane_height (" + number(lp) + " <= " + number(wp) + ")");
  }

  const Reflectances& r = s.reflectance;
  check_reflectance(where, "/reflectance/ceiling", r.ceiling);
  if (r.frieze) check_reflectance(where, "/reflectance/frieze", *r.frieze);
  check_reflectance(where, "/reflectance/walls", r.walls);
  if (r.workplane) check_reflectance(where, "/reflectance/workplane", *r.workplane);
  if (r.floor) check_reflectance(where, "/reflectance/floor", *r.floor);
  if (!r.workplane && !r.floor) fail(where, "/reflectance", "needs workplane or floor (at least one of them)");

  check_finite(where, "/maintenance_factor", s.maintenance_factor);
  if (!(s.maintenance_factor > 0.0 && s.maintenance_factor <= 1.0))
    fail(where, "/maintenance_factor", "must be in (0, 1] (got " + number(s.maintenance_factor) + ")");

  if (s.indirect != IndirectMode::basic && s.indirect != IndirectMode::radiosity)
    fail(where, "/indirect", "must be \"basic\" or \"radiosity\"");
  if (s.indirect == IndirectMode::basic && !s.is_empty_box())
    fail(where, "/indirect", k_basic_needs_a_box);
  check_finite(where, "/patch_size", s.patch_size);
  if (!(s.patch_size >= k_min_patch_size_m && s.patch_size <= k_max_patch_size_m))
    fail(where, "/patch_size", "must be in [0.01, 2] m (got " + number(s.patch_size) + ")");
  check_finite(where, "/radiosity_tolerance", s.radiosity_tolerance);
  if (!(s.radiosity_tolerance >= k_min_radiosity_tolerance && s.radiosity_tolerance <= k_max_radiosity_tolerance))
    fail(where, "/radiosity_tolerance", "must be in [0.001, 0.2] (a relative error in illuminance; got " +
                                            number(s.radiosity_tolerance) + ")");

  if (s.luminaires.empty()) fail(where, "/luminaires", "must hold at least one luminaire");
  if (s.luminaires.size() > k_max_luminaires)
    fail(where, "/luminaires",
         std::to_string(s.luminaires.size()) + " luminaires (limit " + std::to_string(k_max_luminaires) + ")");
  for (std::size_t i = 0; i < s.luminaires.size(); ++i) {
    const LuminaireSpec& l = s.luminaires[i];
    const std::string p = index_pointer("luminaires", i);
    if (l.photometry_path.empty()) fail(where, p + "/photometry", "must not be empty");
    check_vec3_finite(where, p + "/position", l.position);
    check_in_room(where, p + "/position", l.position, room, /*strict=*/true);
    check_luminaire_clearance(where, p + "/position", l.position, s);
    if (l.position[2] <= wp)
      fail(where, p + "/position",
           "not above the working plane (z = " + number(l.position[2]) + " <= workplane_height " + number(wp) + ")");
    check_vec3_finite(where, p + "/rotation_deg", l.rotation_deg);
    if (l.flux_lm) {
      check_finite(where, p + "/flux_lm", *l.flux_lm);
      if (!(*l.flux_lm > 0.0)) fail(where, p + "/flux_lm", "must be > 0 or null (got " + number(*l.flux_lm) + ")");
    }
    check_positive(where, p + "/multiplier", l.multiplier);
    if (photometry_loaded) check_photometry(where, l, i);
  }
  if (!s.luminaire_plane_height) {
    // Unreachable while every luminaire passes the checks above, kept for the stated rule.
    const double lp = s.effective_luminaire_plane_height();
    if (!(lp > wp && lp <= room.height))
      fail(where, "/luminaires",
           "the mean luminaire height " + number(lp) +
               " (the default luminaire_plane_height) must be above /workplane_height " + number(wp) +
               " and at most the room height " + number(room.height));
  }

  if (s.sensors.size() > k_max_sensors)
    fail(where, "/sensors", std::to_string(s.sensors.size()) + " sensors (limit " + std::to_string(k_max_sensors) + ")");
  for (std::size_t i = 0; i < s.sensors.size(); ++i) {
    const Sensor& sensor = s.sensors[i];
    const std::string p = index_pointer("sensors", i);
    check_vec3_finite(where, p + "/position", sensor.position);
    check_in_room(where, p + "/position", sensor.position, room, /*strict=*/false);
    for (std::size_t k = 0; k < s.obstacles.size(); ++k) {
      if (obstacle_signed_distance(s.obstacles[k], sensor.position) < 0.0)
        fail(where, p + "/position",
             "inside obstacle \"" + s.obstacles[k].name + "\" (" + index_pointer("obstacles", k) + ")");
    }
    check_vec3_finite(where, p + "/normal", sensor.normal);
    const double len = std::hypot(sensor.normal[0], sensor.normal[1], sensor.normal[2]);
    if (!(std::abs(len - 1.0) <= 1e-6))
      fail(where, p + "/normal", "must be a unit vector (length " + number(len) + ")");
  }
  check_design_checks(s, where);
}

// ---------------------------------------------------------------------------------------------
// JSON (stage 1)

int line_of(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

/// nlohmann's what() is "[json.exception.parse_error.101] parse error at line 3, column 5: REASON".
std::string parser_reason(const char* what) {
  const std::string w = what;
  const auto at = w.find("parse error");
  const auto colon = w.find(": ", at == std::string::npos ? 0 : at);
  if (colon != std::string::npos) return w.substr(colon + 2);
  const auto bracket = w.find("] ");
  return bracket == std::string::npos ? w : w.substr(bracket + 2);
}

/// Finds the first duplicate key (nlohmann keeps the last one silently, which would hide a
/// mistaken edit). A SAX pass of its own: nlohmann's DOM callback parser is quadratic in the
/// length of an array, this is linear.
class DuplicateKeyFinder : public nlohmann::json_sax<json> {
 public:
  /// The pointer of the first duplicate key, or empty.
  const std::string& duplicate() const { return duplicate_; }

  bool null() override { return element(); }
  bool boolean(bool) override { return element(); }
  bool number_integer(number_integer_t) override { return element(); }
  bool number_unsigned(number_unsigned_t) override { return element(); }
  bool number_float(number_float_t, const string_t&) override { return element(); }
  bool string(string_t&) override { return element(); }
  bool binary(binary_t&) override { return element(); }
  bool start_object(std::size_t) override {
    stack_.push_back(Frame{});
    return true;
  }
  bool key(string_t& k) override {
    Frame& top = stack_.back();
    top.key = k;
    if (top.keys.insert(k).second) return true;
    duplicate_ = pointer();
    return false;
  }
  bool end_object() override { return end_container(); }
  bool start_array(std::size_t) override {
    stack_.push_back(Frame{true, 0, {}, {}});
    return true;
  }
  bool end_array() override { return end_container(); }
  bool parse_error(std::size_t, const std::string&, const json::exception&) override { return false; }

 private:
  struct Frame {
    bool is_array = false;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };
  bool element() {
    if (!stack_.empty() && stack_.back().is_array) ++stack_.back().index;
    return true;
  }
  bool end_container() {
    stack_.pop_back();
    return element();
  }
  std::string pointer() const {
    std::string p;
    for (const Frame& f : stack_) p += "/" + (f.is_array ? std::to_string(f.index) : scene_text::pointer_token(f.key));
    return p;
  }
  std::vector<Frame> stack_;
  std::string duplicate_;
};

json parse_json(const std::string& text, const std::string& where) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the last character read; at the end of the input, name
    // the last line that holds something.
    std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    if (offset >= text.size()) {
      const auto last = text.find_last_not_of(" \t\r\n");
      offset = last == std::string::npos ? 0 : last;
    }
    throw InputError(scene_text::one_line(
        where + ":" + std::to_string(line_of(text, offset)) + ": invalid JSON: " + parser_reason(e.what()), true));
  } catch (const json::exception& e) {
    // Number overflow ("number overflow parsing '1e400'") carries no offset: find the literal.
    std::string reason = parser_reason(e.what());
    const auto q1 = reason.find('\''), q2 = reason.rfind('\'');
    std::string location = where;
    if (q1 != std::string::npos && q2 > q1 + 1) {
      const auto found = text.find(reason.substr(q1 + 1, q2 - q1 - 1));
      if (found != std::string::npos) location += ":" + std::to_string(line_of(text, found));
    }
    throw InputError(scene_text::one_line(location + ": invalid JSON: " + reason, true));
  }
  DuplicateKeyFinder finder;
  json::sax_parse(text, &finder);
  if (!finder.duplicate().empty()) fail(where, finder.duplicate(), "duplicate key");
  return doc;
}

/// Reads typed values with messages that name the pointer.
class JsonReader {
 public:
  explicit JsonReader(const std::string& where) : where_(where) {}

  /// `j` must be an object whose keys are all in `allowed`.
  void object(const json& j, const std::string& pointer, std::initializer_list<std::string_view> allowed) const {
    if (!j.is_object()) fail(where_, pointer, std::string("expected an object, got ") + j.type_name());
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
      std::string expected;
      for (std::string_view a : allowed) expected += (expected.empty() ? "" : ", ") + std::string(a);
      fail(where_, pointer + "/" + scene_text::pointer_token(it.key()), "unknown key (expected one of " + expected + ")");
    }
  }

  const json& required(const json& obj, const std::string& pointer, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(where_, pointer + "/" + key, "required key is missing");
    return *it;
  }

  double number(const json& v, const std::string& pointer) const {
    if (!v.is_number()) fail(where_, pointer, std::string("expected a number, got ") + v.type_name());
    return v.get<double>();
  }

  std::string string(const json& v, const std::string& pointer) const {
    if (!v.is_string()) fail(where_, pointer, std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }

  Vec3 vec3(const json& v, const std::string& pointer) const {
    if (!v.is_array()) fail(where_, pointer, std::string("expected an array of 3 numbers, got ") + v.type_name());
    if (v.size() != 3)
      fail(where_, pointer, "expected an array of 3 numbers, got an array of " + std::to_string(v.size()));
    return {number(v[0], pointer + "/0"), number(v[1], pointer + "/1"), number(v[2], pointer + "/2")};
  }

  /// Sets `out` when `key` is present.
  void number_if(const json& obj, const std::string& pointer, const char* key, double& out) const {
    if (const auto it = obj.find(key); it != obj.end()) out = number(*it, pointer + "/" + key);
  }
  /// Absent or null leaves `out` empty.
  void optional_number(const json& obj, const std::string& pointer, const char* key, std::optional<double>& out) const {
    const auto it = obj.find(key);
    if (it == obj.end() || it->is_null()) {
      out.reset();
      return;
    }
    if (!it->is_number())
      fail(where_, pointer + "/" + key, std::string("expected a number or null, got ") + it->type_name());
    out = it->get<double>();
  }

  /// A polygon [[x, y], ...] of at most k_max_outline_vertices vertices (the shape rules are
  /// validate_scene's, check_outline).
  std::vector<Vec2> polygon(const json& v, const std::string& pointer) const {
    const json& points = array(v, pointer, k_max_outline_vertices, "vertices");
    std::vector<Vec2> out;
    for (std::size_t k = 0; k < points.size(); ++k) {
      const std::string pk = pointer + "/" + std::to_string(k);
      const json& p = points[k];
      if (!p.is_array() || p.size() != 2)
        fail(where_, pk, std::string("expected an array of 2 numbers [x, y], got ") +
                             (p.is_array() ? "an array of " + std::to_string(p.size()) : std::string(p.type_name())));
      out.push_back({number(p[0], pk + "/0"), number(p[1], pk + "/1")});
    }
    if (out.empty()) fail(where_, pointer, "needs 3 to 64 vertices (got 0)");
    return out;
  }

  /// Checks the size before anything iterates over it.
  const json& array(const json& v, const std::string& pointer, std::size_t limit, const char* what) const {
    if (!v.is_array()) fail(where_, pointer, std::string("expected an array, got ") + v.type_name());
    if (v.size() > limit)
      fail(where_, pointer, std::to_string(v.size()) + " " + what + " (limit " + std::to_string(limit) + ")");
    return v;
  }

 private:
  const std::string& where_;
};

/// A normal as given may have any non-zero length; the loader normalises it.
Vec3 normalised(const std::string& where, const std::string& pointer, Vec3 n) {
  const double scale = std::max({std::abs(n[0]), std::abs(n[1]), std::abs(n[2])});
  if (!(scale > 0.0)) fail(where, pointer, "must not be the zero vector");
  for (double& c : n) c /= scale;  // first scale, so tiny or huge components neither under- nor overflow
  const double len = std::hypot(n[0], n[1], n[2]);
  for (double& c : n) c /= len;
  return n;
}

std::string default_name(const std::string& file_name) {
  const std::string stem = fs::path(file_name).stem().string();
  return usable_as_folder_name(stem) ? stem : "scene";
}

// Areas, observers and walls_ceiling_check (contract, "Calculation areas, cylindrical
// illuminance and glare"): the types here, the rules in check_design_checks.
void read_design_checks(const json& doc, Scene& s, const JsonReader& in, const std::string& where) {
  if (const auto it = doc.find("areas"); it != doc.end()) {
    const json& areas = in.array(*it, "/areas", k_max_areas, "areas");
    for (std::size_t i = 0; i < areas.size(); ++i) {
      const std::string p = index_pointer("areas", i);
      const json& j = areas[i];
      in.object(j, p, {"name", "kind", "rect", "outline", "height", "border", "ez_height", "surrounding", "requirements"});
      CalculationArea a;
      a.name = in.string(in.required(j, p, "name"), p + "/name");
      a.height = s.workplane_height;
      if (const auto k = j.find("kind"); k != j.end()) {
        const std::string kind = in.string(*k, p + "/kind");
        if (kind != "task" && kind != "area")
          fail(where, p + "/kind", "must be \"task\" or \"area\" (got \"" + kind + "\")");
        a.task = kind == "task";
      }
      const auto rect = j.find("rect");
      const auto outline = j.find("outline");
      if ((rect == j.end()) == (outline == j.end()))
        fail(where, p, "needs exactly one of \"rect\" [x0, y0, x1, y1] and \"outline\" [[x, y], ...]");
      if (rect != j.end()) {
        if (!rect->is_array() || rect->size() != 4)
          fail(where, p + "/rect", "expected an array of 4 numbers [x0, y0, x1, y1]");
        std::array<double, 4> r{};
        for (std::size_t k = 0; k < 4; ++k) r[k] = in.number((*rect)[k], p + "/rect/" + std::to_string(k));
        a.rect = r;
      } else {
        a.outline = in.polygon(*outline, p + "/outline");
      }
      in.number_if(j, p, "height", a.height);
      in.number_if(j, p, "border", a.border);
      in.number_if(j, p, "ez_height", a.ez_height);
      if (const auto sr = j.find("surrounding"); sr != j.end()) {
        if (!a.task) fail(where, p + "/surrounding", "only an area of kind \"task\" has an immediate surrounding");
        a.surrounding = in.number(*sr, p + "/surrounding");
      }
      if (const auto rq = j.find("requirements"); rq != j.end()) {
        const std::string pr = p + "/requirements";
        if (!rq->is_object()) fail(where, pr, std::string("expected an object, got ") + rq->type_name());
        for (auto r = rq->begin(); r != rq->end(); ++r) {
          const std::string pk = pr + "/" + scene_text::pointer_token(r.key());
          std::optional<double>* slot = r.key() == "Em"      ? &a.requirements.Em
                                        : r.key() == "U0"    ? &a.requirements.U0
                                        : r.key() == "UGR_L" ? &a.requirements.UGR_L
                                        : r.key() == "Ez"    ? &a.requirements.Ez
                                        : r.key() == "U0z"   ? &a.requirements.U0z
                                                             : nullptr;
          if (!slot) fail(where, pk, "unknown requirement (expected one of Em, U0, UGR_L, Ez, U0z)");
          *slot = in.number(r.value(), pk);
        }
      }
      s.areas.push_back(std::move(a));
    }
  }
  if (const auto it = doc.find("observers"); it != doc.end()) {
    const json& observers = in.array(*it, "/observers", k_max_observers, "observers");
    for (std::size_t i = 0; i < observers.size(); ++i) {
      const std::string p = index_pointer("observers", i);
      const json& j = observers[i];
      in.object(j, p, {"name", "position", "view_azimuth_deg"});
      Observer o;
      o.name = in.string(in.required(j, p, "name"), p + "/name");
      o.position = in.vec3(in.required(j, p, "position"), p + "/position");
      const json& az = in.required(j, p, "view_azimuth_deg");
      if (az.is_number()) {
        o.view_azimuth_deg = az.get<double>();
      } else if (!(az.is_string() && az.get<std::string>() == "all")) {
        fail(where, p + "/view_azimuth_deg",
             std::string("must be a number (degrees, 0 = +x, 90 = +y) or \"all\", got ") +
                 (az.is_string() ? "\"" + az.get<std::string>() + "\"" : std::string(az.type_name())));
      }
      s.observers.push_back(std::move(o));
    }
  }
  if (const auto it = doc.find("walls_ceiling_check"); it != doc.end()) {
    if (!it->is_boolean()) fail(where, "/walls_ceiling_check", "must be true or false");
    s.walls_ceiling_check = it->get<bool>();
  }
}

Scene read_scene_json(const json& doc, const std::string& where) {
  const JsonReader in(where);
  if (!doc.is_object())
    throw InputError(scene_text::one_line(where + ": expected a JSON object at the top level, got " + doc.type_name()));
  // The format first: another version's keys would otherwise read as unknown keys.
  Scene s;
  if (const auto it = doc.find("format"); it != doc.end()) {
    s.format = in.string(*it, "/format");
    if (s.format != k_format)
      fail(where, "/format", "unsupported format \"" + s.format + "\" (expected \"" + k_format + "\")");
  }
  in.object(doc, "",
            {"format", "name", "room", "workplane_height", "luminaire_plane_height", "reflectance",
             "maintenance_factor", "texel_size", "indirect", "patch_size", "radiosity_tolerance", "luminaires", "sensors", "obstacles",
             "areas", "observers", "walls_ceiling_check"});

  const auto name = doc.find("name");
  s.name = name != doc.end() ? in.string(*name, "/name") : default_name(where);
  if (s.name.empty()) fail(where, "/name", "must not be empty");

  const json& room = in.required(doc, "", "room");
  in.object(room, "/room", {"length", "width", "height", "outline"});
  if (const auto outline = room.find("outline"); outline != room.end()) {
    for (const char* key : {"length", "width"})
      if (room.contains(key))
        fail(where, std::string("/room/") + key, "not allowed with /room/outline (the outline gives the floor plan)");
    s.room.outline = in.polygon(*outline, "/room/outline");
  } else {
    s.room.length = in.number(in.required(room, "/room", "length"), "/room/length");
    s.room.width = in.number(in.required(room, "/room", "width"), "/room/width");
  }
  s.room.height = in.number(in.required(room, "/room", "height"), "/room/height");

  in.number_if(doc, "", "workplane_height", s.workplane_height);
  in.optional_number(doc, "", "luminaire_plane_height", s.luminaire_plane_height);

  const json& refl = in.required(doc, "", "reflectance");
  in.object(refl, "/reflectance", {"ceiling", "frieze", "walls", "workplane", "floor"});
  s.reflectance.ceiling = in.number(in.required(refl, "/reflectance", "ceiling"), "/reflectance/ceiling");
  s.reflectance.walls = in.number(in.required(refl, "/reflectance", "walls"), "/reflectance/walls");
  in.optional_number(refl, "/reflectance", "frieze", s.reflectance.frieze);
  in.optional_number(refl, "/reflectance", "workplane", s.reflectance.workplane);
  in.optional_number(refl, "/reflectance", "floor", s.reflectance.floor);

  in.number_if(doc, "", "maintenance_factor", s.maintenance_factor);
  in.number_if(doc, "", "texel_size", s.texel_size);
  if (const auto it = doc.find("indirect"); it != doc.end()) {
    const std::string mode = in.string(*it, "/indirect");
    if (mode == "basic") s.indirect = IndirectMode::basic;
    else if (mode == "radiosity") s.indirect = IndirectMode::radiosity;
    else fail(where, "/indirect", "must be \"basic\" or \"radiosity\" (got \"" + mode + "\")");
  }
  in.number_if(doc, "", "patch_size", s.patch_size);
  in.number_if(doc, "", "radiosity_tolerance", s.radiosity_tolerance);

  const json& lums = in.array(in.required(doc, "", "luminaires"), "/luminaires", k_max_luminaires, "luminaires");
  if (lums.empty()) fail(where, "/luminaires", "must hold at least one luminaire");
  s.luminaires.reserve(lums.size());
  for (std::size_t i = 0; i < lums.size(); ++i) {
    const std::string p = index_pointer("luminaires", i);
    const json& j = lums[i];
    in.object(j, p, {"photometry", "position", "rotation_deg", "flux_lm", "multiplier", "point_source"});
    LuminaireSpec l;
    l.photometry_path = in.string(in.required(j, p, "photometry"), p + "/photometry");
    l.position = in.vec3(in.required(j, p, "position"), p + "/position");
    if (const auto it = j.find("rotation_deg"); it != j.end()) l.rotation_deg = in.vec3(*it, p + "/rotation_deg");
    in.optional_number(j, p, "flux_lm", l.flux_lm);
    in.number_if(j, p, "multiplier", l.multiplier);
    if (const auto it = j.find("point_source"); it != j.end()) {
      if (!it->is_boolean()) fail(where, p + "/point_source", "must be true or false");
      l.point_source = it->get<bool>();
    }
    s.luminaires.push_back(std::move(l));
  }

  if (const auto it = doc.find("obstacles"); it != doc.end()) {
    const json& boxes = in.array(*it, "/obstacles", k_max_obstacles, "obstacles");
    s.obstacles.reserve(boxes.size());
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string p = index_pointer("obstacles", i);
      const json& j = boxes[i];
      in.object(j, p, {"name", "position", "size", "rotation_z_deg", "reflectance"});
      Obstacle o;
      o.name = in.string(in.required(j, p, "name"), p + "/name");
      o.position = in.vec3(in.required(j, p, "position"), p + "/position");
      o.size = in.vec3(in.required(j, p, "size"), p + "/size");
      in.number_if(j, p, "rotation_z_deg", o.rotation_z_deg);
      const json& r = in.required(j, p, "reflectance");
      if (r.is_number()) {
        o.reflectance.top = o.reflectance.bottom = o.reflectance.sides = r.get<double>();
      } else if (r.is_object()) {
        const std::string pr = p + "/reflectance";
        in.object(r, pr, {"top", "bottom", "sides"});
        o.reflectance.top = in.number(in.required(r, pr, "top"), pr + "/top");
        o.reflectance.bottom = in.number(in.required(r, pr, "bottom"), pr + "/bottom");
        o.reflectance.sides = in.number(in.required(r, pr, "sides"), pr + "/sides");
      } else {
        fail(where, p + "/reflectance", std::string("expected a number or an object {top, bottom, sides}, got ") + r.type_name());
      }
      s.obstacles.push_back(std::move(o));
    }
  }
  // The Basic Method assumes the empty box: any other room defaults to radiosity (contract).
  if (doc.find("indirect") == doc.end() && !s.is_empty_box()) s.indirect = IndirectMode::radiosity;

  if (const auto it = doc.find("sensors"); it != doc.end()) {
    const json& sensors = in.array(*it, "/sensors", k_max_sensors, "sensors");
    s.sensors.reserve(sensors.size());
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      const std::string p = index_pointer("sensors", i);
      const json& j = sensors[i];
      in.object(j, p, {"name", "position", "normal"});
      Sensor sensor;
      sensor.name = in.string(in.required(j, p, "name"), p + "/name");
      sensor.position = in.vec3(in.required(j, p, "position"), p + "/position");
      if (const auto n = j.find("normal"); n != j.end())
        sensor.normal = normalised(where, p + "/normal", in.vec3(*n, p + "/normal"));
      s.sensors.push_back(std::move(sensor));
    }
  }
  read_design_checks(doc, s, in, where);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Photometry (stage 3)

void load_photometry(Scene& s, const std::string& where, const std::string& base_dir, PhotometryCache* cache) {
  PhotometryCache local;
  std::map<std::string, std::shared_ptr<const Photometry>>& loaded = (cache ? cache : &local)->by_path;  // canonical path
  std::map<std::string, std::shared_ptr<const Photometry>> as_written;  // spares the file system
  for (std::size_t i = 0; i < s.luminaires.size(); ++i) {
    LuminaireSpec& l = s.luminaires[i];
    if (const auto it = as_written.find(l.photometry_path); it != as_written.end()) {
      l.photometry = it->second;
      continue;
    }
    const std::string pointer = index_pointer("luminaires", i) + "/photometry";
    const fs::path written(l.photometry_path);
    const fs::path resolved = (written.is_absolute() ? written : fs::path(base_dir) / written).lexically_normal();
    std::error_code ec;
    fs::path key = fs::weakly_canonical(resolved, ec);
    if (ec) key = resolved;
    if (const auto it = loaded.find(key.string()); it != loaded.end()) {
      l.photometry = it->second;
      as_written.emplace(l.photometry_path, l.photometry);
      continue;
    }
    const fs::path absolute = fs::absolute(resolved, ec).lexically_normal();
    const std::string cannot_open = "cannot open '" + l.photometry_path + "' (resolved to " + absolute.string() + ")";
    if (fs::is_directory(resolved, ec)) fail(where, pointer, cannot_open + ": is a directory");
    if (!std::ifstream(resolved, std::ios::binary)) fail(where, pointer, cannot_open);
    try {
      auto photometry = std::make_shared<const Photometry>(read_photometry_file(resolved.string()));
      loaded.emplace(key.string(), photometry);
      as_written.emplace(l.photometry_path, photometry);
      l.photometry = std::move(photometry);
    } catch (const InputError& e) {
      fail(where, pointer, e.what());
    } catch (const RuntimeError& e) {
      throw RuntimeError(scene_text::one_line(where + ": " + pointer + ": " + e.what()));
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

std::string_view indirect_mode_name(IndirectMode m) {
  switch (m) {
    case IndirectMode::basic: return "basic";
    case IndirectMode::radiosity: return "radiosity";
  }
  return "unknown";
}

double Scene::effective_luminaire_plane_height() const {
  if (luminaire_plane_height) return *luminaire_plane_height;
  if (luminaires.empty()) return room.height;
  double sum = 0.0;
  for (const LuminaireSpec& l : luminaires) sum += l.position[2];
  return sum / static_cast<double>(luminaires.size());
}

long long requested_texel_count(const Room& room, double texel_size) {
  Scene box;
  box.room = room;
  const long double n = texel_count_of(scene_face_extents(box), texel_size);
  if (!(n < static_cast<long double>(std::numeric_limits<long long>::max())))
    return std::numeric_limits<long long>::max();
  return static_cast<long long>(n);
}

Scene parse_scene(const std::string& json_text, const std::string& file_name, const std::string& base_dir,
                  PhotometryCache* cache) {
  const std::string& where = file_name;
  Scene s = read_scene_json(parse_json(json_text, where), where);
  s.source_file = file_name;
  check_rules(s, where, /*photometry_loaded=*/false);
  load_photometry(s, where, base_dir, cache);
  for (std::size_t i = 0; i < s.luminaires.size(); ++i) check_photometry(where, s.luminaires[i], i);
  return s;
}

Scene load_scene(const std::string& path) {
  const fs::path p(path);
  std::error_code ec;
  const std::string resolved = fs::absolute(p, ec).lexically_normal().string();
  if (fs::is_directory(p, ec)) throw InputError(path + ": is a directory, not a scene file");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the scene file (resolved to " + resolved + ")");
  const auto size = fs::file_size(p, ec);
  if (!ec && size > k_max_scene_file_bytes)
    throw InputError(path + ": the scene file has " + std::to_string(size) + " bytes (limit " +
                     std::to_string(k_max_scene_file_bytes) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw RuntimeError(path + ": cannot read the scene file");
  return parse_scene(text.str(), path, p.parent_path().string());
}

void validate_scene(const Scene& scene) {
  check_rules(scene, scene.name.empty() ? std::string("scene") : scene.name, /*photometry_loaded=*/true);
}

std::string scene_to_json(const Scene& s) {
  using ordered = nlohmann::ordered_json;
  const auto optional = [](const std::optional<double>& v) { return v ? ordered(*v) : ordered(nullptr); };
  const auto vec3 = [](const Vec3& v) { return ordered::array({v[0], v[1], v[2]}); };

  ordered j = ordered::object();
  j["format"] = s.format;
  j["name"] = s.name;
  j["room"] = ordered::object();
  if (s.room.has_outline()) {
    ordered& outline = j["room"]["outline"] = ordered::array();
    for (const Vec2& v : s.room.outline) outline.push_back(ordered::array({v[0], v[1]}));
  } else {
    j["room"]["length"] = s.room.length;
    j["room"]["width"] = s.room.width;
  }
  j["room"]["height"] = s.room.height;
  j["workplane_height"] = s.workplane_height;
  j["luminaire_plane_height"] = optional(s.luminaire_plane_height);  // null: mean luminaire z
  ordered& r = j["reflectance"] = ordered::object();
  r["ceiling"] = s.reflectance.ceiling;
  r["frieze"] = optional(s.reflectance.frieze);  // null: = walls
  r["walls"] = s.reflectance.walls;
  r["workplane"] = optional(s.reflectance.workplane);  // null: derived from the floor cavity
  r["floor"] = optional(s.reflectance.floor);          // null: = workplane
  j["maintenance_factor"] = s.maintenance_factor;
  j["texel_size"] = s.texel_size;
  j["indirect"] = std::string(indirect_mode_name(s.indirect));
  j["patch_size"] = s.patch_size;
  j["radiosity_tolerance"] = s.radiosity_tolerance;
  ordered& lums = j["luminaires"] = ordered::array();
  for (const LuminaireSpec& l : s.luminaires) {
    ordered o = ordered::object();
    o["photometry"] = l.photometry_path;
    o["position"] = vec3(l.position);
    o["rotation_deg"] = vec3(l.rotation_deg);
    o["flux_lm"] = optional(l.flux_lm);
    o["multiplier"] = l.multiplier;
    o["point_source"] = l.point_source;
    lums.push_back(std::move(o));
  }
  if (!s.obstacles.empty()) {
    ordered& boxes = j["obstacles"] = ordered::array();
    for (const Obstacle& o : s.obstacles) {
      ordered b = ordered::object();
      b["name"] = o.name;
      b["position"] = vec3(o.position);
      b["size"] = vec3(o.size);
      b["rotation_z_deg"] = o.rotation_z_deg;
      b["reflectance"] = {{"top", o.reflectance.top}, {"bottom", o.reflectance.bottom}, {"sides", o.reflectance.sides}};
      boxes.push_back(std::move(b));
    }
  }
  ordered& sensors = j["sensors"] = ordered::array();
  for (const Sensor& sensor : s.sensors) {
    ordered o = ordered::object();
    o["name"] = sensor.name;
    o["position"] = vec3(sensor.position);
    o["normal"] = vec3(sensor.normal);
    sensors.push_back(std::move(o));
  }
  if (!s.areas.empty()) {
    ordered& areas = j["areas"] = ordered::array();
    for (const CalculationArea& a : s.areas) {
      ordered o = ordered::object();
      o["name"] = a.name;
      o["kind"] = a.task ? "task" : "area";
      if (a.rect) {
        o["rect"] = ordered::array({(*a.rect)[0], (*a.rect)[1], (*a.rect)[2], (*a.rect)[3]});
      } else {
        ordered& outline = o["outline"] = ordered::array();
        for (const Vec2& v : a.outline) outline.push_back(ordered::array({v[0], v[1]}));
      }
      o["height"] = a.height;
      o["border"] = a.border;
      o["ez_height"] = a.ez_height;
      if (a.task) o["surrounding"] = a.surrounding;
      if (!a.requirements.empty()) {
        ordered& r = o["requirements"] = ordered::object();
        const AreaRequirements& q = a.requirements;
        if (q.Em) r["Em"] = *q.Em;
        if (q.U0) r["U0"] = *q.U0;
        if (q.UGR_L) r["UGR_L"] = *q.UGR_L;
        if (q.Ez) r["Ez"] = *q.Ez;
        if (q.U0z) r["U0z"] = *q.U0z;
      }
      areas.push_back(std::move(o));
    }
  }
  if (!s.observers.empty()) {
    ordered& observers = j["observers"] = ordered::array();
    for (const Observer& o : s.observers) {
      ordered b = ordered::object();
      b["name"] = o.name;
      b["position"] = vec3(o.position);
      b["view_azimuth_deg"] = o.view_azimuth_deg ? ordered(*o.view_azimuth_deg) : ordered("all");
      observers.push_back(std::move(b));
    }
  }
  if (s.walls_ceiling_check) j["walls_ceiling_check"] = true;
  return j.dump(2) + "\n";
}

double luminaire_candela_scale(const LuminaireSpec& l) {
  if (!l.flux_lm) return l.multiplier;
  if (!l.photometry) throw InputError(l.photometry_path + ": photometry not loaded");
  const double denominator =
      l.photometry->rated_lumens ? *l.photometry->rated_lumens : integrate_flux(*l.photometry).total_lm;
  if (!(denominator > 0.0) || !std::isfinite(denominator))
    throw InputError(l.photometry_path + ": cannot rescale to flux_lm " + number(*l.flux_lm) +
                     ": the photometry's flux is " + number(denominator) + " lm");
  return l.multiplier * (*l.flux_lm / denominator);
}

std::string scene_geometry_key(const Scene& s) {
  nlohmann::json j = nlohmann::json::parse(scene_to_json(s));
  for (auto& l : j["luminaires"]) {
    l.erase("position");
    l.erase("rotation_deg");
    l.erase("flux_lm");
    l.erase("multiplier");
  }
  // The implied luminaire plane (mean luminaire z) moves with the poses and sets the bands.
  j["effective_luminaire_plane_height"] = s.effective_luminaire_plane_height();
  return j.dump();
}

}  // namespace luxgrid
