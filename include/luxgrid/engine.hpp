#pragma once
/// \file engine.hpp
/// The computing engine: scene -> photometry -> device -> solve -> results.
///
/// An Engine owns one OpenCL device context, the uploaded texel grids and intensity tables,
/// and the precomputed exchange factors of the room. Moving a luminaire or changing its flux
/// only rewrites the luminaire table on the device, so compute() after an update costs one
/// kernel launch, one reduction and a 4 x 4 solve.
///
/// Thread safety: an Engine is not thread-safe; use one engine per thread (each has its own
/// context and queue) or guard one with a mutex. Engines are movable, not copyable. There is no
/// global state beyond the on-disk kernel cache.

#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>

#include <memory>
#include <optional>
#include <string>

namespace luxgrid {

/// How the radiosity mode exchanges light between patches (docs/method.md).
enum class RadiosityExchange {
  automatic,     ///< dense up to 8192 patches, hierarchical beyond
  dense,         ///< every pair of patches (refused above 8192 patches)
  hierarchical,  ///< links between quadtree nodes at scene.radiosity_tolerance
};

/// How an Engine picks its OpenCL device and its indirect method (the CLI's compute options).
struct EngineOptions {
  std::string device;                   ///< `--device` spec; empty = $LUXGRID_DEVICE or the default rule
  bool direct_only = false;             ///< no interreflections: every indirect figure is 0
  std::optional<IndirectMode> indirect; ///< overrides the scene's "indirect"
  RadiosityExchange exchange = RadiosityExchange::automatic;  ///< `--exchange`
};

/// Timing and agreement of the single-threaded scalar C++ loop (no OpenCL) computing the same
/// direct values as the device, for `luxgrid bench --baseline scalar`.
struct ScalarBaseline {
  double milliseconds = 0.0;
  double max_rel_diff = 0.0;  ///< max |device - scalar| / scalar over texels above 1 % of the max
};

/// What the kernel build did when the engine was created.
struct KernelBuildInfo {
  bool from_cache = false;
  double milliseconds = 0.0;
};

/// Computes one scene on one OpenCL device (see the file comment for the cost of an update
/// and the thread-safety rules). Every method may throw DeviceError; the setters throw
/// InputError for an index out of range or a pose/flux the scene rules refuse, and then leave
/// the engine unchanged.
class Engine {
 public:
  /// Validates the scene (validate_scene), opens the device and uploads everything.
  /// Throws InputError for an invalid scene or device spec, RuntimeError when there is no
  /// OpenCL platform, DeviceError when the kernels do not build (with the build log).
  explicit Engine(Scene scene, const EngineOptions& options = {});
  ~Engine();
  Engine(Engine&&) noexcept;
  Engine& operator=(Engine&&) noexcept;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// The engine's own copy of the scene, with the current luminaire poses and fluxes.
  const Scene& scene() const;
  /// "name (platform)" of the OpenCL device.
  std::string device_name() const;
  /// "basic", "radiosity" or "none" (direct only).
  std::string indirect_mode() const;
  /// Texels over the six faces and the working plane.
  std::size_t texel_count() const;
  KernelBuildInfo kernel_build() const;

  /// One full update: direct kernel, reductions, solve, readback of every texel. The Results
  /// are a plain value, independent of the engine.
  Results compute();

  /// Moves/turns luminaire `index` (validated like the scene file). Cheap: no re-upload of
  /// grids or intensity tables.
  void set_luminaire_pose(std::size_t index, const Vec3& position, const Vec3& rotation_deg);
  /// Changes the flux scaling of luminaire `index` (flux_lm as in the scene; multiplier > 0).
  void set_luminaire_flux(std::size_t index, std::optional<double> flux_lm, double multiplier);

  /// Takes the luminaire poses and fluxes of `scene`, which must have the geometry this engine
  /// was built for (scene_geometry_key equal to the constructor's scene; else InputError, and
  /// the engine is unchanged): what a sweep does between variants. Only the luminaires that
  /// differ are updated.
  void set_luminaires_from(const Scene& scene);
  /// scene_geometry_key of the scene the engine was built for.
  const std::string& geometry_key() const;

  /// Times the scalar host loop on the same tables and compares it with the last compute().
  ScalarBaseline run_scalar_baseline();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Convenience: load, compute once, return the results.
Results compute_scene(const std::string& scene_path, const EngineOptions& options = {});

}  // namespace luxgrid
