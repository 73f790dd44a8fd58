#pragma once
/// \file results.hpp
/// What a computation produces: per-texel grids of every face and the working plane, the CIE
/// Basic Method surface figures, EN 12464-1 working-plane metrics and sensor values.
/// All illuminances and fluxes are maintained values (times the maintenance factor), except
/// `utilance` and `luminaire_lumens` (contract, "Results in OUTDIR").

#include <luxgrid/photometry.hpp>
#include <luxgrid/scene.hpp>
#include <luxgrid/surfaces.hpp>

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <string>
#include <vector>

namespace luxgrid {

/// The texel grid of one face (contract: "Texel grid of a face", "Axes of the grids").
struct FaceGrid {
  Face face = Face::floor;  ///< for the box room's seven faces; a face of another room keeps the default
  std::string name;         ///< the contract's name: "floor", "wall_x0", "wall_3", "desk-1.top", ...
  int nu = 1;
  int nv = 1;
  Vec3 origin{0, 0, 0};  ///< room coordinates of the cell corner at (u, v) = (0, 0)
  Vec3 u_axis{1, 0, 0};  ///< unit vector along u
  Vec3 v_axis{0, 1, 0};  ///< unit vector along v
  Vec3 normal{0, 0, 1};  ///< unit normal pointing into the room (up for the working plane)
  double du = 0.0;       ///< cell size along u (m)
  double dv = 0.0;       ///< cell size along v (m)

  std::size_t texel_count() const { return static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv); }
  double area_m2() const { return du * nu * dv * nv; }
  double cell_area_m2() const { return du * dv; }
  /// Room coordinates of the centre of texel (iu, iv).
  Vec3 texel_centre(int iu, int iv) const;
};

/// The contract's grids for a room: six faces and the working plane, in Face order.
std::array<FaceGrid, k_face_count> make_face_grids(const Room& room, double workplane_height, double texel_size);

/// Per-texel values of one face, v-major (index iv * nu + iu), in lux (maintained).
/// A face of a room of any shape may have partial and absent cells (contract, "Rooms of any
/// shape, and obstacles"): `cell_area_m2` then holds each cell's area on the face (0: absent)
/// and `centroid_uv` the centroid of that part in the face's (u, v) metres. Both are empty
/// when every cell is whole (the box room).
struct FaceResult {
  FaceGrid grid;
  std::vector<float> direct_lux;
  std::vector<float> indirect_lux;
  std::vector<double> cell_area_m2;
  std::vector<Vec2> centroid_uv;
  /// The polygon that cuts the face's cells (floor, ceiling, working plane of an outline room),
  /// in the face's (u, v) metres; empty when the face is its rectangle.
  std::vector<Vec2> outline_uv;
  double mean_lux = 0.0, min_lux = 0.0, max_lux = 0.0;  ///< of the total (direct + indirect), area-weighted over present cells
  double direct_flux_lm = 0.0;                           ///< sum over texels of direct E * cell area
  double area_m2 = 0.0;                                  ///< of the present cells
  std::size_t cells = 0;                                 ///< present cells
  float total_lux(std::size_t i) const { return direct_lux[i] + indirect_lux[i]; }
  bool whole() const { return cell_area_m2.empty(); }
  bool present(std::size_t i) const { return cell_area_m2.empty() || cell_area_m2[i] > 0.0; }
  double area_of(std::size_t i) const { return cell_area_m2.empty() ? grid.cell_area_m2() : cell_area_m2[i]; }
};

/// Basic Method figures of one surface (contract: summary.json "surfaces").
struct SurfaceResult {
  double area_m2 = 0.0;
  double direct_flux_lm = 0.0;  ///< F_j
  double total_flux_lm = 0.0;   ///< Phi_j
  double direct_lux = 0.0;      ///< F_j / A_j
  double indirect_lux = 0.0;    ///< (Phi_j - F_j) / A_j
  double mean_lux = 0.0;        ///< Phi_j / A_j
};

/// EN 12464-1 working-plane metrics (maintained values).
struct WorkplaneMetrics {
  double mean_lux = 0.0;
  double min_lux = 0.0;
  double max_lux = 0.0;
  double uniformity_u0 = 0.0;  ///< Emin / Emean
  double diversity_ud = 0.0;   ///< Emin / Emax
  int nu = 0, nv = 0;
};

/// Illuminance at one of the scene's sensors (maintained).
struct SensorResult {
  Sensor sensor;
  double direct_lux = 0.0;
  double indirect_lux = 0.0;
  double lux() const { return direct_lux + indirect_lux; }
};

/// A calculation area's figures (summary.json "areas.<name>"; contract, "Calculation areas,
/// cylindrical illuminance and glare"). Illuminances are maintained values.
struct AreaResult {
  std::string name;
  bool task = false;
  double height = 0.0;     ///< of the E points (m)
  double ez_height = 0.0;  ///< of the Ez and Eh points (m)
  int nx = 0, ny = 0;      ///< the grid's cells
  double spacing_m = 0.0;  ///< the rule's p; the cells are dx x dy
  double dx = 0.0, dy = 0.0;
  std::vector<Vec2> points;     ///< the kept points' x, y
  std::vector<double> E_lux;    ///< horizontal illuminance at `height`, per point
  std::vector<double> Ez_lux;   ///< cylindrical illuminance at `ez_height`; NaN where that point is inside an obstacle
  std::vector<double> Eh_lux;   ///< horizontal illuminance at `ez_height` (the modelling ratio's Eh); NaN likewise
  double Em = 0.0, Emin = 0.0, Emax = 0.0, U0 = 0.0;
  double Ez = 0.0, Ez_min = 0.0, U0z = 0.0;
  double modelling = 0.0;  ///< mean of Ez / Eh over the points
  /// A task's immediate surrounding band.
  struct Surrounding {
    bool present = false;
    std::vector<Vec2> points;
    std::vector<double> E_lux;
    double Em = 0.0, U0 = 0.0;
    std::optional<double> required_Em;  ///< from the task's requirement Em (EN 12464-1's relation)
    double required_U0 = 0.40;
    int nx = 0, ny = 0;
    double spacing_m = 0.0;
  } surrounding;
};

/// One luminaire's term in an observer's UGR sum.
struct UgrTerm {
  int luminaire = 0;          ///< index in the scene
  double luminance_cd_m2 = 0.0;  ///< L = I / A_p toward the eye (initial)
  double solid_angle_sr = 0.0;   ///< omega = A_p / r^2
  double position_index = 0.0;   ///< Guth p
  double term = 0.0;             ///< L^2 omega / p^2
  std::string warning;           ///< the validity warning, when omega lies outside [0.0003, 0.1] sr
};

/// An observer's UGR (summary.json "observers.<name>"), for a new installation: intensities and
/// the background are initial values (no maintenance factor).
struct ObserverResult {
  std::string name;
  Vec3 position{0.0, 0.0, 0.0};
  bool all_azimuths = false;          ///< "view_azimuth_deg": "all": the largest over every 15 degrees
  std::optional<double> ugr;          ///< empty when no luminaire is in the field of view
  double azimuth_deg = 0.0;           ///< the line of sight reported (the worst one for "all")
  double background_cd_m2 = 0.0;      ///< Lb = E_ind / pi at that azimuth
  std::vector<UgrTerm> terms;         ///< at that azimuth
  /// Every azimuth evaluated, with its UGR (one entry unless all_azimuths).
  std::vector<std::pair<double, std::optional<double>>> azimuths;
  std::vector<std::string> warnings;  ///< luminaires left out (no luminous area, hidden), validity
};

/// One line of the EN 12464-1 compliance table (summary.json "compliance").
struct ComplianceItem {
  std::string item;      ///< "<area>.Em", "walls.U0", ...
  std::string relation;  ///< ">=" (a minimum) or "<=" (a maximum, UGR_L)
  double required = 0.0;
  std::optional<double> achieved;  ///< empty when there is no value (see note)
  bool pass = false;
  std::string note;                ///< why achieved is empty, or what it was taken over
};

/// Per-stage wall-clock and device times of one update, in milliseconds.
struct StageTimings {
  double upload_ms = 0.0;
  double direct_kernel_ms = 0.0;
  double reduction_ms = 0.0;
  double sensors_ms = 0.0;
  double readback_ms = 0.0;
  double solve_ms = 0.0;
  double indirect_ms = 0.0;  ///< radiosity gather (0 in basic mode)
  double total_ms = 0.0;
  double direct_refine_ms = 0.0;   ///< part of direct_kernel_ms: the texels recomputed with sub-cells
  std::size_t refined_texels = 0;  ///< how many texels that was (near a source, or where the table curves)
};

/// One luminaire of the scene as computed (summary.json "luminaires.items").
struct LuminaireItem {
  std::string photometry;              ///< the scene's path of its photometric file
  double luminaire_lumens = 0.0;       ///< integrated from its candela table after scaling (initial)
  bool point_source = true;            ///< computed as a point (no opening, or "point_source": true)
  OpeningShape opening;                ///< the file's luminous opening (summary.json "opening_m")
  std::vector<std::string> warnings;   ///< what the reader found odd in the file, one sentence each
};

/// How the indirect stage solved its system (summary.json "solver").
struct SolverReport {
  std::string method = "none";     ///< "none", "basic-lu" (the 4 x 4 LU solve) or "radiosity-pcg"
  int iterations = 0;              ///< iterations of an iterative method (0 for a direct solve)
  double relative_residual = 0.0;  ///< ||b - M x||_2 / ||b||_2 of the solved system, after the solve
  double tolerance = 0.0;          ///< stopping tolerance of an iterative method (0 for a direct solve)
  bool converged = true;           ///< false when an iterative method stopped above its tolerance
  std::size_t patches = 0;         ///< radiosity patches (0 in the other modes)
  std::string exchange;            ///< radiosity mode: "dense" or "hierarchical" (empty in the other modes)
  std::size_t links = 0;           ///< hierarchical exchange: its links (0 for the dense exchange)
  double radiosity_tolerance = 0.0;  ///< hierarchical exchange: the scene's radiosity_tolerance (0: dense, exact)
};

/// Everything one Engine::compute() produces: a plain, copyable value that stays valid after
/// the engine is gone.
struct Results {
  std::string scene_name;
  std::string device;                ///< "name (platform)"
  std::string indirect_mode;         ///< "basic", "radiosity" or "none"
  double maintenance_factor = 1.0;
  std::array<SurfaceResult, k_surface_count> surfaces{};
  /// Every face: the box room's seven in Face order (workplane last); a room of any shape's in
  /// scene_faces() order (floor, ceiling, walls, workplane, then the obstacles' faces).
  std::vector<FaceResult> faces;
  /// Each obstacle's name with the names of its faces (summary.json "obstacles").
  std::vector<std::pair<std::string, std::vector<std::string>>> obstacles;
  WorkplaneMetrics workplane;
  std::vector<SensorResult> sensors;
  std::vector<AreaResult> areas;            ///< in scene order
  std::vector<ObserverResult> observers;    ///< in scene order
  std::vector<ComplianceItem> compliance;   ///< the requirements of the areas, then walls and ceiling
  int luminaire_count = 0;
  double luminaire_lumens = 0.0;     ///< integrated from the candela tables after scaling (initial)
  std::vector<LuminaireItem> luminaire_items;  ///< one per luminaire, in scene order
  double utilance = 0.0;             ///< workplane total flux / luminaire lumens (initial fluxes)
  std::map<std::string, double> reflectance_used;  ///< e.g. {"ceiling":0.7, ..., "workplane":0.2}
  SolverReport solver;
  /// Conditions the user should know about (a solve that did not converge, a fallback taken);
  /// each is also printed by `luxgrid compute` and written to summary.json "warnings".
  std::vector<std::string> warnings;
  StageTimings timing;

  /// Whether every compliance item passes (true when there are none).
  bool compliant() const {
    for (const ComplianceItem& c : compliance)
      if (!c.pass) return false;
    return true;
  }
  /// The face of that name, or null.
  const FaceResult* find_face(std::string_view name) const {
    for (const FaceResult& f : faces)
      if (f.grid.name == name) return &f;
    return nullptr;
  }
  /// A face the room has by this name (floor, ceiling and workplane in every room; the wall_x0 ..
  /// wall_y1 of the box room); throws std::out_of_range when absent.
  const FaceResult& face(Face f) const {
    if (const FaceResult* r = find_face(face_name(f))) return *r;
    throw std::out_of_range("no face " + std::string(face_name(f)));
  }
  const SurfaceResult& surface(Surface s) const { return surfaces[static_cast<std::size_t>(s)]; }
};

/// summary.json as text (the same object write_results writes; in the core library).
std::string results_summary_json(const Results& results);

}  // namespace luxgrid
