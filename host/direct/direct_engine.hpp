#pragma once
// Device-side orchestration of the direct stage: texel grids, LID atlas and luminaires are
// uploaded once; set_luminaires() rewrites only the luminaire buffer (80 bytes each), so moving
// a luminaire costs one small write and one launch. Results: per-texel direct illuminance,
// the 9 flux channels (7 faces + frieze + walls bands), sensor values, per-stage timings.
#include <luxgrid/geometry.hpp>
#include <luxgrid/results.hpp>

#include <array>
#include <optional>
#include <vector>

#include "host/cl/cl_runtime.hpp"
#include "host/cl/device_types.hpp"
#include "host/direct/lid_atlas.hpp"
#include "host/direct/occlusion_device.hpp"
#include "host/direct/opening.hpp"

#include <memory>

namespace luxgrid::detail {

/// A luminous opening as the direct stage emits it: the parts and the distance bands with
/// their quadrature points.
struct OpeningEmitters {
  OpeningModel model;
  std::vector<EmitterLevel> levels;
};

/// One luminaire as the direct stage sees it.
struct LuminaireInstance {
  LuminaireInstance() = default;
  LuminaireInstance(const Vec3& at, const Vec3& rotation, double scale, int lid_index,
                    std::shared_ptr<const OpeningEmitters> opening_emitters = nullptr)
      : position(at), rotation_deg(rotation), candela_scale(scale), lid(lid_index), opening(std::move(opening_emitters)) {}

  Vec3 position{0, 0, 0};
  Vec3 rotation_deg{0, 0, 0};
  double candela_scale = 1.0;  ///< multiplies the distribution's candela values
  int lid = 0;                 ///< index into the distributions given to the engine
  /// The luminous opening; null for a point source.
  std::shared_ptr<const OpeningEmitters> opening;
};

/// The per-face table of the flat texel index space (kernels/luxgrid_types.h, lg_face).
std::vector<lg_face> make_face_table(const std::array<FaceGrid, k_face_count>& grids, double workplane_height,
                                     double luminaire_plane_height);
/// The luminaire's device entries: one for a point source, else its bands' points in order.
void append_device_luminaires(const LuminaireInstance& l, std::vector<lg_luminaire>& out);
/// How many device entries append_device_luminaires writes for a luminaire with this opening
/// (null: a point source), whatever its pose.
std::size_t device_entry_count(const OpeningEmitters* opening);
/// The emitters of the file's luminous opening; null when it is a point.
std::shared_ptr<const OpeningEmitters> make_opening_emitters(const Photometry& p);

/// A scene of any shape as the direct kernels' occlusion variant sees it (-DLG_OCCLUSION,
/// docs/geometry.md): every face, the exact area of each slot's cell part (0 for absent cells
/// and padding), the outline for the region tests, and the occluders.
struct OccludedGeometry {
  std::vector<lg_face> faces;   ///< first_texel aligned as make_face_table does; normal.w: region flags
  std::vector<float> cell_area; ///< per slot
  std::vector<Vec2> outline;    ///< counter-clockwise, room coordinates (empty: no region test needs it)
  Occluders occluders;
};

/// The device view of scene_faces(): faces in that order, with the region flags (1: inside the
/// outline, 2: outside the boxes the face crosses) and each cell's part area (`parts`: per face,
/// cell_parts(), empty for a whole face).
OccludedGeometry make_occluded_geometry(const Scene& scene, const std::vector<SceneFace>& faces,
                                        const std::vector<std::vector<CellPart>>& parts);

struct DirectRun {
  std::vector<float> direct_lux;                           ///< flat, face table order; initial (no MF)
  std::array<double, LG_FLUX_CHANNELS> channel_flux_lm{};  ///< initial lumens
  std::vector<float> sensor_lux;
  double upload_ms = 0, kernel_ms = 0, reduction_ms = 0, sensors_ms = 0, readback_ms = 0;
  double refine_ms = 0;            ///< part of kernel_ms
  std::size_t refined_texels = 0;  ///< texels lg_direct_refine recomputed
};

/// Overrides of the device-quirk choices (host/device_quirks.hpp), so that tests can run every
/// code path on any device.
struct DirectPathOverride {
  std::optional<bool> lid_in_image;
  std::optional<bool> vector_kernel;
};

class DirectEngine {
 public:
  /// luminaire_capacity: the device entries that set_luminaires may write (device_entry_count).
  DirectEngine(ClRuntime& runtime, const std::array<FaceGrid, k_face_count>& grids, double workplane_height,
               double luminaire_plane_height, const std::vector<const Photometry*>& distributions,
               std::size_t luminaire_capacity, const DirectPathOverride& path = {});
  /// A scene with an outline or obstacles: the occlusion variant of the kernels. The device
  /// computes the texels and sensors; the fluxes come from the texels on the host
  /// (DirectRun::channel_flux_lm stays 0).
  DirectEngine(ClRuntime& runtime, OccludedGeometry geometry, const std::vector<const Photometry*>& distributions,
               std::size_t luminaire_capacity, const DirectPathOverride& path = {});

  void set_luminaires(const std::vector<LuminaireInstance>& luminaires);
  void set_sensors(const std::vector<Sensor>& sensors);
  /// One full direct update. With read_texels false only the fluxes and sensors come back.
  void run(DirectRun& out, bool read_texels = true);

  std::size_t texel_count() const { return texel_count_; }
  bool uses_vector_kernel() const { return vector_kernel_; }
  const std::vector<lg_face>& face_table() const { return faces_; }
  const LidAtlas& atlas() const { return atlas_; }
  const std::vector<lg_luminaire>& device_luminaires() const { return luminaires_; }
  const BuildReport& build_report() const { return build_report_; }
  std::size_t work_group_size() const { return local_size_; }
  bool luminaires_in_constant_memory() const { return luminaires_constant_; }
  bool lid_in_image() const { return lid_image_; }
  bool occlusion() const { return occluded_ != nullptr; }

 private:
  void setup(const std::vector<const Photometry*>& distributions, const DirectPathOverride& path);
  void bind_occlusion(cl::Kernel& k, cl_uint first);
  ClRuntime* runtime_;
  std::vector<lg_face> faces_;
  LidAtlas atlas_;
  std::size_t texel_count_ = 0;
  std::size_t slot_count_ = 0;  // texels plus the padding that aligns each face (LG_TEXEL_ALIGN)
  std::size_t far_items_ = 0;
  std::size_t far_local_ = 64;
  std::size_t flux_items_ = 1;
  std::size_t flux_local_ = 64;
  bool vector_kernel_ = false;
  std::vector<float> slots_;
  std::size_t local_size_ = 64;
  std::size_t group_count_ = 1;
  std::size_t luminaire_capacity_ = 1;
  bool luminaires_constant_ = true;
  bool luminaires_dirty_ = true;
  bool lid_image_ = true;
  std::vector<lg_luminaire> luminaires_;
  std::vector<lg_sensor> sensors_;
  BuildReport build_report_;
  cl::Program program_;
  cl::Kernel far_kernel_, face_max_kernel_, select_kernel_, refine_kernel_, flux_kernel_, reduce_kernel_, sensor_kernel_;
  cl::Buffer faces_buf_, lids_buf_, angles_buf_, luts_buf_, luminaires_buf_, direct_buf_, bound_buf_, face_max_buf_,
      refine_list_buf_, refine_count_buf_, partial_buf_, channel_buf_, sensors_buf_, sensor_lux_buf_, atlas_buf_;
  cl::Image2D atlas_image_;

  // Declared after faces_: the occlusion constructor copies the faces before it moves the rest.
  std::unique_ptr<OccludedGeometry> occluded_;
  std::unique_ptr<DeviceOccluders> device_occluders_;
  cl::Buffer cell_area_buf_, outline_buf_;

  void set_lid_args(cl::Kernel& k, int first);
};

/// Build options of the engine's program (also used by the cache tests).
std::string direct_program_options(bool luminaires_in_constant_memory, bool lid_in_image);
/// The embedded files of the engine's program, in build order.
const std::vector<std::string>& direct_program_files();

}  // namespace luxgrid::detail
