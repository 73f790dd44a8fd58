#pragma once
// The radiosity mode (contract: "Indirect modes and the floor"; docs/method.md, "Radiosity
// mode"): the room's floor, ceiling and wall bands cut into patches, the patch-to-patch
// exchange matrix computed on the device once per geometry, the per-update solve of
// (I - rho F) B = rho E_direct, and the gather of the indirect irradiance to every texel, the
// working plane and the sensors.
//
// Everything here works on initial values (no maintenance factor); the engine applies it.
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "host/cl_runtime.hpp"
#include "host/form_factors.hpp"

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

/// The exchange matrix G (n x n, row-major, G_ij = A_i F_ij, G_ii = 0, symmetric) computed on
/// the device by kernels/radiosity.cl. `milliseconds` gets the kernel + readback time.
std::vector<float> device_exchange_matrix(ClRuntime& runtime, const std::vector<RadPatch>& patches,
                                          double* milliseconds = nullptr);

/// A point where the indirect irradiance is gathered: position and unit normal; patches in
/// the plane x[plane_axis] == plane_coord are skipped (plane_axis < 0: none).
struct GatherPoint {
  Vec3 position{0, 0, 0};
  Vec3 normal{0, 0, 1};
  int plane_axis = -1;
  double plane_coord = 0.0;
};

/// KT[j * points + p] = F(point p -> patch j), on the device.
std::vector<float> device_gather_operator(ClRuntime& runtime, const std::vector<GatherPoint>& points,
                                          const std::vector<RadPatch>& patches, double* milliseconds = nullptr);

/// Largest |sum_j G_ij / A_i - 1| over the rows.
double max_closure_defect(const std::vector<float>& G, const std::vector<double>& area);

/// Symmetric balancing G_ij <- s_i s_j G_ij so that every row sums to A_i (exact closure of
/// the closed box) while keeping reciprocity. Returns the number of sweeps.
int balance_exchange(std::vector<float>& G, const std::vector<double>& area, double tolerance = 1e-10,
                     int max_sweeps = 100);

struct SolveStats {
  int iterations = 0;
  double relative_residual = 0.0;  ///< ||rho E - (I - rho F) B||_2 / ||rho E||_2
  double milliseconds = 0.0;
};

enum class RadSolver { conjugate_gradients, gauss_seidel, jacobi };

/// Solves (I - rho F) B = rho E with F_ij = G_ij / A_i, until the relative residual is below
/// `tolerance`. Conjugate gradients work on the symmetric positive definite form
/// (A / rho - G) B = A E over the patches with rho > 0 (those with rho = 0 have B = 0), with
/// the Jacobi preconditioner A / rho. `B` is the start value when it has the right size.
SolveStats solve_radiosity(const std::vector<float>& G, const std::vector<double>& area, const std::vector<double>& rho,
                           const std::vector<double>& E, std::vector<double>& B, RadSolver solver = RadSolver::conjugate_gradients,
                           double tolerance = 1e-6, int max_iterations = 1000);

/// y = G x, supplied by the caller (e.g. on the device).
using ExchangeProduct = std::function<void(const std::vector<double>& x, std::vector<double>& y)>;

/// The same with G applied by `product` (Gauss-Seidel still reads the rows of `G`).
SolveStats solve_radiosity(const ExchangeProduct& product, const std::vector<float>& G, const std::vector<double>& area,
                           const std::vector<double>& rho, const std::vector<double>& E, std::vector<double>& B,
                           RadSolver solver, double tolerance, int max_iterations);

/// The upper triangle of a symmetric float matrix, packed by columns (column j holds rows
/// 0..j-1; the diagonal is 0), applied on the host: half the memory traffic of the full matrix.
class PackedSymmetric {
 public:
  PackedSymmetric() = default;
  explicit PackedSymmetric(const std::vector<float>& full, std::size_t n);
  void apply(const std::vector<double>& x, std::vector<double>& y) const;

 private:
  std::size_t n_ = 0;
  std::vector<float> data_;
};

/// y = M x for a column-major (n_out x n_in) float matrix, double accumulation.
void column_matvec(const std::vector<float>& M, std::size_t n_out, const std::vector<double>& x, std::vector<double>& y);

struct RadiosityReflectances {
  double floor = 0.0, ceiling = 0.0, frieze = 0.0, walls = 0.0;
};

/// What one update produces (initial values, no maintenance factor).
struct RadiosityRun {
  std::vector<float> indirect_lux;  ///< flat, face order (as DirectRun::direct_lux)
  std::vector<double> sensor_indirect_lux;
  std::vector<double> patch_direct_lux;      ///< E_i: area mean of the direct texels over patch i
  std::vector<double> patch_radiosity;       ///< B_i (lm/m^2)
  std::vector<double> patch_irradiance_lux;  ///< H_i = sum_j F_ij B_j
  double workplane_indirect_flux_lm = 0.0;   ///< exact flux through the working plane from above
  SolveStats solve;
  double gather_ms = 0.0;
};

/// The geometry stage (patches, exchange matrix, gather operator, sensor rows), built once,
/// and the per-update solve + gather.
class RadiositySolver {
 public:
  RadiositySolver(ClRuntime& runtime, const std::array<FaceGrid, k_face_count>& grids, const Room& room,
                  double workplane_height, double luminaire_plane_height, double patch_size,
                  const RadiosityReflectances& reflectance, const std::vector<Sensor>& sensors);

  /// One update from the flat direct texel values (initial lux, face order).
  void run(const std::vector<float>& direct_lux, RadiosityRun& out, RadSolver solver = RadSolver::conjugate_gradients) const;

  const PatchModel& model() const { return model_; }
  const std::vector<float>& exchange() const { return G_; }
  const std::vector<double>& areas() const { return area_; }
  const std::vector<double>& reflectances() const { return rho_; }
  double raw_closure_defect() const { return raw_closure_defect_; }
  double precompute_ms() const { return precompute_ms_; }
  double exchange_ms() const { return exchange_ms_; }
  double gather_operator_ms() const { return gather_operator_ms_; }
  std::size_t gather_point_count() const { return points_; }

 private:
  struct Axis1D {  // interpolation of texel centres between gather nodes
    std::vector<int> node;
    std::vector<double> weight;
  };
  struct Overlap {
    int texel;
    int patch;
    double length;
  };
  struct FaceTables {
    std::size_t first_texel = 0;
    std::size_t first_node = 0;
    int nodes_u = 0, nodes_v = 0;
    Axis1D iu, iv;
    std::vector<Overlap> ou, ov;  // texel/patch overlaps along u and v (faces 0..5)
    std::array<std::vector<double>, 3> band_fraction;  // walls: per texel row, lower/walls/frieze
  };

  std::array<FaceGrid, k_face_count> grids_;
  double workplane_height_ = 0, luminaire_plane_height_ = 0, height_ = 0;
  PatchModel model_;
  std::vector<double> area_, rho_;
  std::vector<float> G_;
  std::vector<float> KT_;  // gather operator, patch-major
  PackedSymmetric G_packed_;
  std::size_t points_ = 0;
  std::array<FaceTables, k_face_count> tables_;
  std::vector<double> workplane_weight_;  // A_j F_{j -> working plane}
  std::vector<std::vector<double>> sensor_rows_;
  double raw_closure_defect_ = 0, precompute_ms_ = 0, exchange_ms_ = 0, gather_operator_ms_ = 0;
};

}  // namespace luxgrid::detail
