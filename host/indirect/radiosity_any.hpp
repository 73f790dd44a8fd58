#pragma once
// The radiosity mode in a room of any shape with obstacles (contract: "Rooms of any shape, and
// obstacles", "Indirect modes"; docs/geometry.md, "Radiosity with occlusion"). Every face but
// the working plane is cut into patches of whole texels; the exchange between patches carries
// visibility through the occluders and is balanced to exact closure and reciprocity, once per
// geometry, on the device; each update solves (I - rho F) B = rho E and gathers the indirect
// irradiance to every texel, the working plane and the sensors, with the same visibility.
//
// Everything here works on initial values (no maintenance factor); the engine applies it.
#include <luxgrid/geometry.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <string>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/indirect/linear_solve.hpp"
#include "host/scene/occluders.hpp"

namespace luxgrid::detail {

/// One patch: a block of whole texels of one face.
struct AnyPatch {
  int face = 0;                  ///< index into the scene's faces
  int iu0 = 0, iu1 = 0, iv0 = 0, iv1 = 0;  ///< texel range [iu0, iu1) x [iv0, iv1)
  double area = 0.0;             ///< of the present cells
  double rect_area = 0.0;        ///< of the block's rectangle
  double rho = 0.0;
  Vec3 centre{0, 0, 0};
};

/// Patches the scene's faces cut into, counted without building them (for the budget).
long long requested_any_patch_count(const Scene& scene, const std::vector<SceneFace>& faces);

struct AnyRadiosityRun {
  std::vector<float> indirect_lux;          ///< flat, face order (as the direct texels)
  std::vector<double> sensor_indirect_lux;
  SolveStats solve;
  double gather_ms = 0.0;
};

class AnyRadiosity {
 public:
  /// `parts`: per face, each cell's part (cell_parts(); empty: every cell whole).
  /// `balance_closure` false keeps the exchange as the device computed it (tests of the raw
  /// form factors); the solver always balances.
  /// `points`: the points gathered after the working plane (default: the scene's sensors; the
  /// engine passes its probes, host/scene/probe.hpp).
  AnyRadiosity(ClRuntime& runtime, const Scene& scene, const std::vector<SceneFace>& faces,
               const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders, bool balance_closure = true,
               const std::vector<Sensor>* points = nullptr);

  /// One update from the flat direct texel values (initial lux, face order).
  /// The solve starts from the previous update's radiosities.
  void run(const std::vector<float>& direct_lux, AnyRadiosityRun& out);

  std::size_t patch_count() const { return patches_.size(); }
  const std::vector<AnyPatch>& patches() const { return patches_; }
  const std::vector<float>& exchange() const { return G_; }
  double raw_closure_defect() const { return raw_closure_defect_; }
  double setup_ms() const { return setup_ms_; }

 private:
  std::vector<SceneFace> faces_;
  std::vector<std::vector<CellPart>> parts_;
  std::vector<std::size_t> first_texel_;     // per face, in the flat texel list
  std::vector<std::vector<int>> patch_of_;   // per face, per texel: its patch (-1: absent or none)
  std::vector<AnyPatch> patches_;
  std::vector<double> area_, rho_;
  std::vector<float> G_;
  PackedSymmetric G_packed_;
  std::vector<float> K_;                     // gather: working-plane nodes then sensors (column-major)
  std::size_t points_ = 0;
  std::vector<Vec2> wp_nodes_uv_;            // the working plane's gather nodes, in its (u, v)
  std::size_t workplane_face_ = 0;
  double node_step_u_ = 1.0, node_step_v_ = 1.0;
  int nodes_u_ = 1, nodes_v_ = 1;
  std::vector<int> node_present_;
  std::size_t sensors_ = 0;
  std::vector<double> warm_B_;              // the last update's radiosities (solve start)
  double raw_closure_defect_ = 0.0;
  double setup_ms_ = 0.0;

  double cell_area(std::size_t f, std::size_t i) const {
    return parts_[f].empty() ? faces_[f].du * faces_[f].dv : parts_[f][i].area_m2;
  }
};

}  // namespace luxgrid::detail
