// The public Engine: scene -> photometry -> device -> solve -> results (one direction only).
#include <luxgrid/engine.hpp>
#include <luxgrid/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "host/indirect/basic_method.hpp"
#include "host/cl/cl_runtime.hpp"
#include "host/direct/direct_engine.hpp"
#include "host/direct/direct_reference.hpp"
#include "host/indirect/radiosity.hpp"  // radiosity mode (issue 9)

namespace luxgrid {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

struct Engine::Impl {
  Scene scene;
  EngineOptions options;
  std::string mode;  // "basic", "radiosity", "none"
  detail::ClRuntime runtime;
  std::array<FaceGrid, k_face_count> grids;
  double workplane_height = 0.0;
  double luminaire_plane_height = 0.0;
  std::vector<const Photometry*> distributions;  // unique, atlas order
  std::vector<int> luminaire_lid;                // per luminaire
  std::vector<double> distribution_lumens;       // per distribution, integrated once
  std::vector<double> luminaire_lumens;          // per luminaire, after scaling (initial)
  std::unique_ptr<detail::DirectEngine> direct;
  detail::BasicMethodSystem system;
  std::array<double, k_surface_count> reflectance{};
  std::map<std::string, double> reflectance_used;
  detail::DirectRun last_run;
  // --- radiosity mode (issue 9) ---
  std::unique_ptr<detail::RadiositySolver> radiosity;
  detail::RadiosityRun last_radiosity;
  // --- end radiosity mode ---

  Impl(Scene s, const EngineOptions& o) : scene(std::move(s)), options(o), runtime(o.device) {
    validate_scene(scene);
    const IndirectMode m = options.indirect.value_or(scene.indirect);
    mode = options.direct_only ? "none" : std::string(indirect_mode_name(m));
    workplane_height = scene.workplane_height;
    luminaire_plane_height = scene.effective_luminaire_plane_height();
    grids = make_face_grids(scene.room, workplane_height, scene.texel_size);

    for (const auto& l : scene.luminaires) {
      const Photometry* p = l.photometry.get();
      auto it = std::find(distributions.begin(), distributions.end(), p);
      if (it == distributions.end()) {
        distributions.push_back(p);
        distribution_lumens.push_back(integrate_flux(*p).total_lm);
        it = distributions.end() - 1;
      }
      luminaire_lid.push_back(static_cast<int>(it - distributions.begin()));
    }
    direct = std::make_unique<detail::DirectEngine>(runtime, grids, workplane_height, luminaire_plane_height,
                                                     distributions, scene.luminaires.size());
    direct->set_sensors(scene.sensors);
    upload_luminaires();

    system = detail::basic_method_system({scene.room.length, scene.room.width, scene.room.height, workplane_height,
                                          luminaire_plane_height});
    resolve_reflectances();
    // --- radiosity mode (issue 9): geometry stage, once per engine ---
    if (mode == "radiosity") {
      const Reflectances& r = scene.reflectance;
      detail::RadiosityReflectances rr;
      rr.floor = r.floor ? *r.floor : reflectance[static_cast<std::size_t>(Surface::workplane)];  // contract
      rr.ceiling = r.ceiling;
      rr.frieze = reflectance[static_cast<std::size_t>(Surface::frieze)];
      rr.walls = r.walls;
      reflectance_used["floor"] = rr.floor;
      check_patch_budget();
      radiosity = std::make_unique<detail::RadiositySolver>(runtime, grids, scene.room, workplane_height,
                                                            luminaire_plane_height, scene.patch_size, rr, scene.sensors);
    }
    // --- end radiosity mode ---
  }

  // Refuses, before anything is allocated, a patch size whose radiosity matrices would not fit
  // (the message suggests the smallest patch size that does).
  void check_patch_budget() const {
    const auto count = [&](double p) {
      return detail::requested_patch_count(scene.room, workplane_height, luminaire_plane_height, p);
    };
    const long long n = count(scene.patch_size);
    if (n <= detail::k_max_radiosity_patches) return;
    double lo = scene.patch_size, hi = 2.0;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (lo + hi);
      (count(mid) <= detail::k_max_radiosity_patches ? hi : lo) = mid;
    }
    // Round up to 3 significant digits, then step until it fits.
    const double scale = std::pow(10.0, std::floor(std::log10(hi)) - 2);
    double suggestion = std::ceil(hi / scale) * scale;
    while (count(suggestion) > detail::k_max_radiosity_patches) suggestion += scale;
    char given[32], buf[32];
    std::snprintf(given, sizeof given, "%g", scene.patch_size);
    std::snprintf(buf, sizeof buf, "%.3g", suggestion);
    throw InputError(scene.name + ": /patch_size: " + given + " m gives " +
                     std::to_string(n) + " patches; the radiosity mode handles at most " +
                     std::to_string(detail::k_max_radiosity_patches) + " (its matrices grow with the square); use patch_size >= " + buf);
  }

  void resolve_reflectances() {
    const Reflectances& r = scene.reflectance;
    const double frieze = r.frieze.value_or(r.walls);
    double workplane = 0.0;
    if (r.workplane) {
      workplane = *r.workplane;
    } else {
      // Contract: without reflectance.workplane the Basic Method uses the floor cavity's
      // effective reflectance (floor + walls below the working plane).
      workplane = detail::floor_cavity_reflectance(r.floor.value_or(0.0), r.walls, scene.room.length, scene.room.width,
                                                   workplane_height);
    }
    reflectance = {r.ceiling, frieze, r.walls, workplane};
    reflectance_used = {{"ceiling", r.ceiling}, {"frieze", frieze}, {"walls", r.walls}, {"workplane", workplane}};
    if (r.floor) reflectance_used["floor"] = *r.floor;
  }

  void upload_luminaires() {
    std::vector<detail::LuminaireInstance> instances;
    luminaire_lumens.clear();
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      const auto& l = scene.luminaires[i];
      const double scale = luminaire_candela_scale(l);
      instances.push_back({l.position, l.rotation_deg, scale, luminaire_lid[i]});
      luminaire_lumens.push_back(scale * distribution_lumens[static_cast<std::size_t>(luminaire_lid[i])]);
    }
    direct->set_luminaires(instances);
  }

  // Band of a wall point at height z (contract: the band that holds the texel centre; below
  // the working plane the working plane's offset applies).
  Surface wall_band(double z) const {
    if (z > luminaire_plane_height) return Surface::frieze;
    if (z >= workplane_height) return Surface::walls;
    return Surface::workplane;
  }

  Results compute() {
    const auto t0 = Clock::now();
    Results res;
    res.scene_name = scene.name;
    res.device = runtime.display_name();
    res.indirect_mode = mode;
    res.maintenance_factor = scene.maintenance_factor;
    res.luminaire_count = static_cast<int>(scene.luminaires.size());
    res.reflectance_used = reflectance_used;
    for (double lm : luminaire_lumens) res.luminaire_lumens += lm;

    direct->run(last_run, true);
    if (mode == "radiosity") return compute_radiosity(t0, std::move(res));  // issue 9
    const auto& ch = last_run.channel_flux_lm;

    // Basic Method (paper eqs. 5-11), on initial fluxes.
    const auto t_solve = Clock::now();
    const std::array<double, k_surface_count> F = {ch[LG_FACE_CEILING], ch[LG_CHANNEL_FRIEZE], ch[LG_CHANNEL_WALLS],
                                                   ch[LG_FACE_WORKPLANE]};
    detail::BasicMethodSolution sol;
    if (mode == "none") {
      sol.direct_flux_lm = F;
      sol.total_flux_lm = F;
      for (std::size_t j = 0; j < k_surface_count; ++j) {
        if (system.area_m2[j] <= 0) sol.direct_flux_lm[j] = sol.total_flux_lm[j] = 0;
      }
    } else {
      sol = detail::solve_basic_method(system, reflectance, F);
    }
    res.timing.solve_ms = ms_since(t_solve);

    fill_surfaces(res, sol.direct_flux_lm, sol.total_flux_lm);
    // Basic Method offsets (contract): the ceiling's on the ceiling, the working plane's on the
    // floor and the working plane, on walls the band that holds the texel row's centre.
    auto offset = [&](Surface s) { return static_cast<float>(res.surfaces[static_cast<std::size_t>(s)].indirect_lux); };
    std::array<float, k_face_count> face_offset{};
    face_offset[static_cast<std::size_t>(Face::ceiling)] = offset(Surface::ceiling);
    face_offset[static_cast<std::size_t>(Face::floor)] = offset(Surface::workplane);
    face_offset[static_cast<std::size_t>(Face::workplane)] = offset(Surface::workplane);
    fill_faces(res, [&](std::size_t, const FaceGrid& g, int iv) {
      return is_wall(g.face) ? offset(wall_band(g.origin[2] + (iv + 0.5) * g.dv)) : face_offset[static_cast<std::size_t>(g.face)];
    });
    // Utilance: a ratio of initial fluxes (CIE 52), so without the maintenance factor.
    res.utilance = utilance(sol.total_flux_lm, res.luminaire_lumens);
    for (std::size_t i = 0; i < scene.sensors.size(); ++i) {
      add_sensor(res, i, offset(sensor_surface(scene.sensors[i])));
    }
    finish_timings(res, t0);
    return res;
  }

  // Area means and fluxes of the four surfaces from initial fluxes (maintained figures).
  void fill_surfaces(Results& res, const std::array<double, k_surface_count>& direct_flux,
                     const std::array<double, k_surface_count>& total_flux) const {
    const double mf = scene.maintenance_factor;
    for (std::size_t j = 0; j < k_surface_count; ++j) {
      SurfaceResult& s = res.surfaces[j];
      s.area_m2 = system.area_m2[j];
      if (s.area_m2 <= 0) continue;  // a zero-area surface stays, with every figure 0
      s.direct_flux_lm = mf * direct_flux[j];
      s.total_flux_lm = mf * total_flux[j];
      s.direct_lux = s.direct_flux_lm / s.area_m2;
      s.mean_lux = s.total_flux_lm / s.area_m2;
      s.indirect_lux = s.mean_lux - s.direct_lux;
    }
  }

  // Every face's texels: the maintained direct value of the last run, the maintained indirect
  // value `indirect_at(flat index, grid, iv)`, and the face statistics; then the EN 12464-1
  // working-plane metrics.
  template <class IndirectAt>
  void fill_faces(Results& res, IndirectAt indirect_at) const {
    const auto mf = static_cast<float>(scene.maintenance_factor);
    std::size_t first = 0;
    for (std::size_t f = 0; f < k_face_count; ++f) {
      FaceResult& fr = res.faces[f];
      fr.grid = grids[f];
      const std::size_t n = fr.grid.texel_count();
      fr.direct_lux.resize(n);
      fr.indirect_lux.resize(n);
      double sum = 0, direct_sum = 0, mn = std::numeric_limits<double>::infinity(), mx = 0;
      for (int iv = 0; iv < fr.grid.nv; ++iv) {
        for (int iu = 0; iu < fr.grid.nu; ++iu) {
          const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(fr.grid.nu) + static_cast<std::size_t>(iu);
          const float e = mf * last_run.direct_lux[first + i];
          const float ie = indirect_at(first + i, fr.grid, iv);
          fr.direct_lux[i] = e;
          fr.indirect_lux[i] = ie;
          const double total = static_cast<double>(e) + ie;
          sum += total;
          direct_sum += e;
          mn = std::min(mn, total);
          mx = std::max(mx, total);
        }
      }
      fr.mean_lux = sum / static_cast<double>(n);
      fr.min_lux = mn;
      fr.max_lux = mx;
      fr.direct_flux_lm = direct_sum * fr.grid.cell_area_m2();
      first += n;
    }
    const FaceResult& wp = res.face(Face::workplane);
    res.workplane.mean_lux = wp.mean_lux;
    res.workplane.min_lux = wp.min_lux;
    res.workplane.max_lux = wp.max_lux;
    res.workplane.uniformity_u0 = wp.mean_lux > 0 ? wp.min_lux / wp.mean_lux : 0.0;
    res.workplane.diversity_ud = wp.max_lux > 0 ? wp.min_lux / wp.max_lux : 0.0;
    res.workplane.nu = wp.grid.nu;
    res.workplane.nv = wp.grid.nv;
  }

  static double utilance(const std::array<double, k_surface_count>& total_flux, double lumens) {
    return lumens > 0 ? total_flux[static_cast<std::size_t>(Surface::workplane)] / lumens : 0.0;
  }

  void add_sensor(Results& res, std::size_t i, double indirect_lux) const {
    SensorResult sr;
    sr.sensor = scene.sensors[i];
    sr.direct_lux = scene.maintenance_factor * last_run.sensor_lux[i];
    sr.indirect_lux = indirect_lux;
    res.sensors.push_back(sr);
  }

  void finish_timings(Results& res, Clock::time_point t0) const {
    res.timing.upload_ms = last_run.upload_ms;
    res.timing.direct_kernel_ms = last_run.kernel_ms;
    res.timing.reduction_ms = last_run.reduction_ms;
    res.timing.sensors_ms = last_run.sensors_ms;
    res.timing.readback_ms = last_run.readback_ms;
    res.timing.total_ms = ms_since(t0);
  }

  // --- radiosity mode (issue 9): per-texel indirect from the patch solution ---
  // Contract ("Indirect modes and the floor"): the band figures are the direct and total flux
  // arriving on each band, straddling wall texels split by area; their lux figures are area
  // means; utilance = workplane total flux / luminaire lumens (initial).
  Results compute_radiosity(Clock::time_point t0, Results res) {
    const auto& ch = last_run.channel_flux_lm;
    radiosity->run(last_run.direct_lux, last_radiosity);
    const detail::RadiosityRun& rad = last_radiosity;
    const auto mf = static_cast<float>(scene.maintenance_factor);
    fill_faces(res, [&](std::size_t flat, const FaceGrid&, int) { return mf * rad.indirect_lux[flat]; });
    // Indirect flux on each band (initial lumens), straddling wall rows split by area.
    std::array<double, k_surface_count> indirect_flux{};
    std::size_t first = 0;
    for (const FaceGrid& g : grids) {
      for (int iv = 0; iv < g.nv; ++iv) {
        double row = 0;
        for (int iu = 0; iu < g.nu; ++iu) row += rad.indirect_lux[first + static_cast<std::size_t>(iv * g.nu + iu)];
        row *= g.cell_area_m2();
        if (g.face == Face::ceiling) indirect_flux[static_cast<std::size_t>(Surface::ceiling)] += row;
        if (g.face == Face::workplane) indirect_flux[static_cast<std::size_t>(Surface::workplane)] += row;
        if (is_wall(g.face)) {
          const double z0 = g.origin[2] + iv * g.dv, z1 = z0 + g.dv;
          indirect_flux[static_cast<std::size_t>(Surface::frieze)] +=
              row * std::max(0.0, z1 - std::max(z0, luminaire_plane_height)) / g.dv;
          indirect_flux[static_cast<std::size_t>(Surface::walls)] +=
              row * std::max(0.0, std::min(z1, luminaire_plane_height) - std::max(z0, workplane_height)) / g.dv;
        }
      }
      first += g.texel_count();
    }
    const std::array<double, k_surface_count> direct_flux = {ch[LG_FACE_CEILING], ch[LG_CHANNEL_FRIEZE],
                                                             ch[LG_CHANNEL_WALLS], ch[LG_FACE_WORKPLANE]};
    std::array<double, k_surface_count> total_flux{};
    for (std::size_t j = 0; j < k_surface_count; ++j) total_flux[j] = direct_flux[j] + indirect_flux[j];
    fill_surfaces(res, direct_flux, total_flux);
    res.utilance = utilance(total_flux, res.luminaire_lumens);
    for (std::size_t i = 0; i < scene.sensors.size(); ++i) add_sensor(res, i, mf * rad.sensor_indirect_lux[i]);
    finish_timings(res, t0);
    res.timing.solve_ms = rad.solve.milliseconds;
    res.timing.indirect_ms = rad.gather_ms;
    return res;
  }
  // --- end radiosity mode ---

  // Contract: a sensor on a face (within 1 mm of its plane, normal along the face normal) takes
  // that face's band; any other sensor takes the working plane's offset.
  Surface sensor_surface(const Sensor& s) const {
    const double tol = 1e-3;
    for (std::size_t f = 0; f < 6; ++f) {
      const FaceGrid& g = grids[f];
      const double dist = (s.position[0] - g.origin[0]) * g.normal[0] + (s.position[1] - g.origin[1]) * g.normal[1] +
                          (s.position[2] - g.origin[2]) * g.normal[2];
      const double along = s.normal[0] * g.normal[0] + s.normal[1] * g.normal[1] + s.normal[2] * g.normal[2];
      if (std::fabs(dist) > tol || along < 1.0 - 1e-6) continue;
      if (g.face == Face::ceiling) return Surface::ceiling;
      if (g.face == Face::floor) return Surface::workplane;
      return wall_band(s.position[2]);
    }
    return Surface::workplane;
  }

  // Applies `change` to a copy of luminaire `index`, validates the scene with it (the luminaire
  // plane stays the one the engine was built with: it defines the bands and exchange factors),
  // and only then commits and re-uploads the luminaire table. A refused change leaves the
  // engine as it was.
  template <class Change>
  void update_luminaire(std::size_t index, Change change) {
    check_index(index);
    Scene candidate = scene;
    change(candidate.luminaires[index]);
    if (!candidate.luminaire_plane_height) candidate.luminaire_plane_height = luminaire_plane_height;
    validate_scene(candidate);
    change(scene.luminaires[index]);
    upload_luminaires();
  }

  void check_index(std::size_t index) const {
    if (index >= scene.luminaires.size()) {
      throw InputError("luminaire index " + std::to_string(index) + " out of range (the scene has " +
                       std::to_string(scene.luminaires.size()) + ")");
    }
  }
};

Engine::Engine(Scene scene, const EngineOptions& options) : impl_(std::make_unique<Impl>(std::move(scene), options)) {}
Engine::~Engine() = default;
Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;

const Scene& Engine::scene() const { return impl_->scene; }
std::string Engine::device_name() const { return impl_->runtime.display_name(); }
std::string Engine::indirect_mode() const { return impl_->mode; }
std::size_t Engine::texel_count() const { return impl_->direct->texel_count(); }
KernelBuildInfo Engine::kernel_build() const {
  const auto& r = impl_->direct->build_report();
  return {r.source == detail::BuildReport::Source::cache_hit, r.milliseconds};
}

Results Engine::compute() { return impl_->compute(); }

void Engine::set_luminaire_pose(std::size_t index, const Vec3& position, const Vec3& rotation_deg) {
  impl_->update_luminaire(index, [&](LuminaireSpec& l) {
    l.position = position;
    l.rotation_deg = rotation_deg;
  });
}

void Engine::set_luminaire_flux(std::size_t index, std::optional<double> flux_lm, double multiplier) {
  impl_->update_luminaire(index, [&](LuminaireSpec& l) {
    l.flux_lm = flux_lm;
    l.multiplier = multiplier;
  });
}

ScalarBaseline Engine::run_scalar_baseline() {
  auto& d = *impl_->direct;
  if (impl_->last_run.direct_lux.size() != d.texel_count()) impl_->compute();
  const auto t0 = Clock::now();
  const auto scalar = detail::scalar_direct_lux(d.face_table(), d.device_luminaires(), d.atlas());
  ScalarBaseline b;
  b.milliseconds = ms_since(t0);
  float max = 0;
  for (float v : scalar) max = std::max(max, v);
  for (std::size_t i = 0; i < scalar.size(); ++i) {
    if (scalar[i] <= 0.01f * max) continue;
    b.max_rel_diff = std::max(b.max_rel_diff, std::fabs(static_cast<double>(impl_->last_run.direct_lux[i]) - scalar[i]) / scalar[i]);
  }
  return b;
}

Results compute_scene(const std::string& scene_path, const EngineOptions& options) {
  Engine engine(load_scene(scene_path), options);
  return engine.compute();
}

}  // namespace luxgrid
