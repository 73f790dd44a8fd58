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

#include <array>
#include <string>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/cl/device_types.hpp"
#include "host/indirect/linear_solve.hpp"
#include "host/scene/occluders.hpp"

namespace luxgrid::detail {

/// One patch: a block of whole texels of one face.
struct AnyPatch {
  int face = 0;                  ///< index into the scene's faces
  int iu0 = 0, iu1 = 0, iv0 = 0, iv1 = 0;  ///< texel range [iu0, iu1) x [iv0, iv1)
  int bu = 0, bv = 0;            ///< the block's column and row-block index on its face
  double area = 0.0;             ///< of the present cells
  double rect_area = 0.0;        ///< of the block's rectangle
  double rho = 0.0;
  Vec3 centre{0, 0, 0};
};

/// The embedded files of the radiosity program with visibility (-DLG_VISIBILITY), in build order.
const std::vector<std::string>& any_radiosity_program_files();

/// Patches the scene's faces cut into, counted without building them (for the budget).
long long requested_any_patch_count(const Scene& scene, const std::vector<SceneFace>& faces);

/// The patches of a room of any shape and the points gathered after them: the working plane's
/// nodes (its blocks, as if it were cut into patches, each at the centroid of its present
/// cells) and then the sensors. One definition for the dense exchange (AnyRadiosity) and the
/// hierarchical one (HierarchicalRadiosity, host/indirect/hierarchical.hpp).
struct AnyPatchLayout {
  std::vector<SceneFace> faces;
  std::vector<std::vector<CellPart>> parts;  ///< per face (empty: every cell whole)
  std::vector<std::size_t> first_texel;      ///< per face, in the flat texel list
  std::size_t texel_count = 0;
  std::vector<std::vector<int>> patch_of;    ///< per face, per texel: its patch (-1: absent or none)
  std::vector<AnyPatch> patches;
  std::size_t workplane_face = 0;
  int nodes_u = 1, nodes_v = 1;              ///< the working plane's blocks
  int node_step_u = 1, node_step_v = 1;      ///< texels per block
  std::vector<int> node_present;             ///< per block: its point (-1: no present cell)
  std::vector<std::array<int, 2>> node_block;  ///< per working-plane point: its block (bu, bv)
  std::vector<lg_float4> positions, normals; ///< the points: working-plane nodes, then the sensors
  std::size_t sensors = 0;

  double cell_area(std::size_t f, std::size_t i) const {
    return parts[f].empty() ? faces[f].du * faces[f].dv : parts[f][i].area_m2;
  }
  std::size_t workplane_points() const { return positions.size() - sensors; }
  /// The patches as the device kernels read them.
  std::vector<lg_any_patch> device_patches() const;
  /// Each patch's direct irradiance: the area mean of its cells.
  std::vector<double> patch_direct(const std::vector<float>& direct_lux) const;
  /// The flat texel indirect values: each texel its patch's irradiance, each working-plane
  /// texel its block's point (`point_lux`: the points' values, working plane first).
  void scatter(const std::vector<double>& patch_lux, const std::vector<double>& point_lux,
               std::vector<float>& texel_lux) const;
};

/// Builds the layout. `points`: the points gathered after the working plane.
AnyPatchLayout make_any_patch_layout(const Scene& scene, const std::vector<SceneFace>& faces,
                                     const std::vector<std::vector<CellPart>>& parts, const Occluders& occluders,
                                     const std::vector<Sensor>& points);

struct AnyRadiosityRun {
  std::vector<float> indirect_lux;          ///< flat, face order (as the direct texels)
  std::vector<double> sensor_indirect_lux;
  SolveStats solve;
  double gather_ms = 0.0;
  std::size_t links = 0;                    ///< hierarchical exchange: its links (0: dense)
};

/// The radiosity exchange of a room of any shape as the engine runs it: the dense one
/// (AnyRadiosity) or the hierarchical one (HierarchicalRadiosity).
class AnyExchange {
 public:
  virtual ~AnyExchange() = default;
  /// One update from the flat direct texel values (initial lux, face order).
  virtual void run(const std::vector<float>& direct_lux, AnyRadiosityRun& out) = 0;
  virtual std::size_t patch_count() const = 0;
  /// summary.json's `radiosity.exchange`: "dense" or "hierarchical".
  virtual const char* exchange_name() const = 0;
  /// The solver (SolverReport::method).
  virtual const char* method() const = 0;
  /// The radiosity_tolerance the exchange traded (0: exact at its patch size).
  virtual double tolerance() const = 0;
};

class AnyRadiosity : public AnyExchange {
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
  void run(const std::vector<float>& direct_lux, AnyRadiosityRun& out) override;

  std::size_t patch_count() const override { return layout_.patches.size(); }
  const char* exchange_name() const override { return "dense"; }
  const char* method() const override { return "radiosity-pcg"; }
  double tolerance() const override { return 0.0; }
  const std::vector<AnyPatch>& patches() const { return layout_.patches; }
  const std::vector<float>& exchange() const { return G_; }
  double raw_closure_defect() const { return raw_closure_defect_; }
  double setup_ms() const { return setup_ms_; }

 private:
  AnyPatchLayout layout_;
  std::vector<double> area_, rho_;
  std::vector<float> G_;
  PackedSymmetric G_packed_;
  std::vector<float> K_;                     // gather: working-plane nodes then sensors (column-major)
  std::vector<double> warm_B_;              // the last update's radiosities (solve start)
  double raw_closure_defect_ = 0.0;
  double setup_ms_ = 0.0;
};

}  // namespace luxgrid::detail
