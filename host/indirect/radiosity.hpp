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
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/indirect/linear_solve.hpp"
#include "host/indirect/patches.hpp"
#include "host/indirect/radiosity_device.hpp"
#include "host/scene/wall_bands.hpp"

namespace luxgrid::detail {

/// The iterative solve stops below this relative residual (contract: "below 1e-6").
inline constexpr double k_radiosity_solve_tolerance = 1e-6;
/// ... or after this many iterations, which the caller reports as not converged.
inline constexpr int k_radiosity_max_iterations = 1000;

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
  int band_rescale_fallbacks = 0;  ///< wall faces whose per-band energy rescale was degenerate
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
  int balance_sweeps() const { return balance_sweeps_; }
  bool balance_converged() const { return balance_sweeps_ < k_balance_max_sweeps; }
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
  static constexpr int k_balance_max_sweeps = 100;
  int balance_sweeps_ = 0;
  double raw_closure_defect_ = 0, precompute_ms_ = 0, exchange_ms_ = 0, gather_operator_ms_ = 0;
};

}  // namespace luxgrid::detail
