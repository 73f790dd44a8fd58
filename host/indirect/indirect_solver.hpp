#pragma once
// The indirect stage behind one interface: what the engine asks of "none" (direct only), the
// CIE Basic Method and the radiosity mode. A solver is built once per engine (its geometry
// work), then solve() runs on every update from the direct stage's output.
//
// Everything a solver computes is in initial values (no maintenance factor) except
// indirect_values(), whose output goes straight into the results.
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/direct/direct_engine.hpp"
#include "host/indirect/basic_method.hpp"
#include "host/scene/wall_bands.hpp"

namespace luxgrid::detail {

/// One update's band fluxes and how the solve went.
struct IndirectSolution {
  std::array<double, k_surface_count> direct_flux_lm{};  ///< F_j per Basic Method band (initial lm)
  std::array<double, k_surface_count> total_flux_lm{};   ///< Phi_j, direct + indirect (initial lm)
  SolverReport report;
  double solve_ms = 0.0;
  double gather_ms = 0.0;              ///< radiosity gather to texels and sensors
  std::vector<std::string> warnings;   ///< this update's
};

class IndirectSolver {
 public:
  virtual ~IndirectSolver() = default;

  /// "none", "basic" or "radiosity" (summary.json "indirect").
  virtual const char* mode() const = 0;

  /// Solves for the current direct run.
  virtual void solve(const DirectRun& direct, IndirectSolution& out) = 0;

  /// The maintained indirect illuminance of every flat texel (face order, as DirectRun) and of
  /// every sensor, after solve(). `surfaces` are the maintained band figures of that solution
  /// (the Basic Method's offsets are defined from them); `maintenance` is the factor as float.
  virtual void indirect_values(const std::array<SurfaceResult, k_surface_count>& surfaces, float maintenance,
                               std::vector<float>& texel_lux, std::vector<double>& sensor_lux) const = 0;

  /// Conditions found while building the solver (e.g. a closure balancing that stopped early).
  const std::vector<std::string>& setup_warnings() const { return setup_warnings_; }

 protected:
  std::vector<std::string> setup_warnings_;
};

/// What every solver is built from.
struct IndirectGeometry {
  const std::array<FaceGrid, k_face_count>* grids = nullptr;
  WallBands bands;
  const BasicMethodSystem* system = nullptr;  ///< band areas (and exchange, for the Basic Method)
  const std::vector<Sensor>* sensors = nullptr;
};

/// Direct light only: every indirect figure is 0.
std::unique_ptr<IndirectSolver> make_direct_only(const IndirectGeometry& geometry);

/// The CIE Basic Method with the four band reflectances (ceiling, frieze, walls, workplane).
std::unique_ptr<IndirectSolver> make_basic_method(const IndirectGeometry& geometry,
                                                  const std::array<double, k_surface_count>& reflectance);

struct RadiosityReflectances;

/// The radiosity mode: patches at `patch_size`, exchange and gather operators on the device.
std::unique_ptr<IndirectSolver> make_radiosity(ClRuntime& runtime, const IndirectGeometry& geometry, const Room& room,
                                               double patch_size, const RadiosityReflectances& reflectance);

}  // namespace luxgrid::detail
