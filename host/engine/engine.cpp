// The public Engine: scene -> photometry -> device -> solve -> results (one direction only).
#include <luxgrid/areas.hpp>
#include <luxgrid/engine.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "host/cl/cl_runtime.hpp"
#include "host/direct/direct_engine.hpp"
#include "host/direct/direct_reference.hpp"
#include "host/engine/design_checks.hpp"
#include "host/indirect/basic_method.hpp"
#include "host/indirect/indirect_solver.hpp"
#include "host/indirect/radiosity.hpp"
#include "host/indirect/hierarchical.hpp"
#include "host/indirect/radiosity_any.hpp"
#include "host/scene/wall_bands.hpp"

namespace luxgrid {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// The radiosity gather holds a row per point (sensors and the design checks' probes) of a
// value per patch, 8 bytes each on the host and the device together: refuse, before anything is
// allocated, a request over 1 GiB.
void check_gather_budget(const Scene& scene, long long patches) {
  const long double points = static_cast<long double>(scene.sensors.size() + evaluation_point_count(scene));
  const long double bytes = points * static_cast<long double>(patches) * 8.0L;
  constexpr long double limit = 1024.0L * 1024.0L * 1024.0L;
  if (bytes <= limit) return;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.0Lf points gathered from %lld patches need %.1Lf GiB (limit 1 GiB)", points, patches,
                bytes / limit);
  throw InputError(scene.name + ": /sensors, /areas, /observers: " + buf +
                   " in radiosity mode; use fewer sensors or areas, fixed view azimuths, or a larger /patch_size");
}

// The smallest patch size from the scene's that gives at most `limit` patches (in 1 % steps, up
// to the largest patch size allowed).
double smallest_fitting_patch(double from, long long limit, const std::function<long long(double)>& count) {
  double p = from;
  while (count(p) > limit && p < 2.0) p *= 1.01;
  return p;
}

// The dense exchange's matrices grow with the square of the patch count: refuse, before
// anything is allocated, a patch size that would not fit when the scene asks for the dense
// exchange (the message suggests the smallest patch size that does, and the hierarchy).
[[noreturn]] void refuse_dense(const Scene& scene, long long n, const std::function<long long(double)>& count,
                               const char* where_faces) {
  const double suggestion = smallest_fitting_patch(scene.patch_size, detail::k_max_radiosity_patches, count);
  char given[32], buf[32];
  std::snprintf(given, sizeof given, "%g", scene.patch_size);
  std::snprintf(buf, sizeof buf, "%.3g", suggestion);
  throw InputError(scene.name + ": /patch_size: " + given + " m gives " + std::to_string(n) + " patches" + where_faces +
                   "; the dense exchange handles at most " + std::to_string(detail::k_max_radiosity_patches) +
                   " (its matrices grow with the square); use patch_size >= " + buf +
                   ", or the hierarchical exchange (--exchange hierarchical or auto)");
}

// The patches of the radiosity mode, and which exchange computes them: the dense one up to
// k_max_radiosity_patches (and where the options ask for it), the hierarchical one beyond.
// Every budget is checked here, before anything is allocated. The scene is validated.
bool hierarchical_exchange(const Scene& scene, const EngineOptions& options) {
  const std::vector<SceneFace> faces = scene_faces(scene);
  Scene probe = scene;
  // Patches of the hierarchy (and of the dense exchange in a room of any shape): blocks of
  // whole texels. The box room's dense exchange cuts its own patches at patch_size.
  const auto any_count = [&](double p) {
    probe.patch_size = p;
    return detail::requested_any_patch_count(probe, faces);
  };
  const auto dense_count = [&](double p) {
    if (!scene.is_empty_box()) return any_count(p);
    return detail::requested_patch_count(scene.room, scene.workplane_height, scene.effective_luminaire_plane_height(), p);
  };
  const char* where_faces = scene.is_empty_box() ? "" : " over the room's and the obstacles' faces";
  const long long n_dense = dense_count(scene.patch_size);
  bool hierarchy = options.exchange == RadiosityExchange::hierarchical;
  if (options.exchange == RadiosityExchange::automatic) hierarchy = n_dense > detail::k_max_radiosity_patches;
  if (!hierarchy) {
    if (n_dense > detail::k_max_radiosity_patches) refuse_dense(scene, n_dense, dense_count, where_faces);
    check_gather_budget(scene, n_dense);
    return false;
  }
  const long long n = any_count(scene.patch_size);
  if (n > detail::k_max_hierarchical_patches) {
    const double suggestion = smallest_fitting_patch(scene.patch_size, detail::k_max_hierarchical_patches, any_count);
    char given[32], buf[96];
    std::snprintf(given, sizeof given, "%g", scene.patch_size);
    const long texels = std::max(1L, std::lround(suggestion / scene.texel_size));
    std::snprintf(buf, sizeof buf, "%.3g (blocks of %ld texels, about %.3g m)", suggestion, texels,
                  static_cast<double>(texels) * scene.texel_size);
    throw InputError(scene.name + ": /patch_size: " + given + " m gives " + std::to_string(n) + " patches" + where_faces +
                     " (blocks of whole texels); the hierarchical exchange handles at most " +
                     std::to_string(detail::k_max_hierarchical_patches) + "; use patch_size >= " + buf);
  }
  return true;
}

// The indirect mode an engine runs (none: direct only); the options override the scene.
std::optional<IndirectMode> effective_mode(const Scene& scene, const EngineOptions& options) {
  if (options.direct_only) return std::nullopt;
  return options.indirect.value_or(scene.indirect);
}

// Every input check happens here, before the engine touches an OpenCL device: an invalid
// scene fails as InputError whether or not a device is present.
Scene validated(Scene scene, const EngineOptions& options) {
  validate_scene(scene);
  const std::optional<IndirectMode> mode = effective_mode(scene, options);
  if (!scene.is_empty_box() && mode == IndirectMode::basic)
    throw InputError(scene.name + ": /indirect: --indirect basic: the CIE Basic Method assumes an empty rectangular "
                                  "room; a room with an outline or obstacles is computed in radiosity mode");
  return scene;
}

// Whether the engine takes the hierarchical exchange (any radiosity mode checks its budgets
// here, before the device is opened).
bool takes_hierarchy(const Scene& scene, const EngineOptions& options) {
  const std::optional<IndirectMode> mode = effective_mode(scene, options);
  return mode && (mode == IndirectMode::radiosity || !scene.is_empty_box()) && hierarchical_exchange(scene, options);
}

}  // namespace

struct Engine::Impl {
  Scene scene;
  EngineOptions options;
  // The radiosity mode's hierarchical exchange (decided, and its budgets checked, before the
  // device is opened). A box room that takes it is computed like a room of any shape (its
  // seven faces are scene_faces(), the same grids).
  bool hierarchy = false;
  detail::ClRuntime runtime;
  std::array<FaceGrid, k_face_count> grids;
  // A room with an outline or obstacles: its faces, their grids and, per face, the cells'
  // parts (empty when every cell is whole).
  bool general = false;
  std::vector<SceneFace> general_faces;
  std::vector<FaceGrid> general_grids;
  std::vector<std::vector<CellPart>> general_parts;
  std::unique_ptr<detail::AnyExchange> any_radiosity;  // radiosity in such a room (or a box on the hierarchy)
  detail::WallBands bands;
  std::vector<const Photometry*> distributions;  // unique, atlas order
  std::vector<int> luminaire_lid;                // per luminaire
  // Per luminaire: its opening's emitters (null for a point, or with "point_source": true).
  std::vector<std::shared_ptr<const detail::OpeningEmitters>> luminaire_opening;
  std::vector<double> distribution_lumens;       // per distribution, integrated once
  std::vector<double> luminaire_lumens;          // per luminaire, after scaling (initial)
  std::unique_ptr<detail::DirectEngine> direct;
  // The scene's sensors, then the design checks' probes: one list for the direct kernels and
  // the indirect gathers.
  std::unique_ptr<detail::DesignChecks> checks;
  std::vector<Sensor> probes;
  detail::BasicMethodSystem system;
  std::map<std::string, double> reflectance_used;
  std::unique_ptr<detail::IndirectSolver> indirect;
  detail::DirectRun last_run;
  // Incremental direct stage (docs/performance.md, "Moving one luminaire"): with more than one
  // luminaire, each one's texels, fluxes and sensor values are kept, and an update recomputes
  // only the luminaires whose pose or flux changed, then sums every contribution in scene
  // order. The sum depends only on the current poses, never on the history of moves.
  bool incremental = false;
  std::vector<detail::LuminaireInstance> instances;
  std::vector<detail::DirectRun> contribution;  // per luminaire
  std::vector<char> stale;                      // per luminaire: its contribution must be recomputed
  detail::IndirectSolution last_solution;
  // The geometry the engine was built for. Later poses may move the implied luminaire plane of
  // `scene`, but not the bands and exchange the engine computed, so set_luminaires_from
  // compares against this, not against the current scene.
  std::string geometry_key;

  Impl(Scene s, const EngineOptions& o)
      : scene(validated(std::move(s), o)), options(o), hierarchy(takes_hierarchy(scene, o)), runtime(o.device) {
    geometry_key = scene_geometry_key(scene);
    bands = {scene.workplane_height, scene.effective_luminaire_plane_height()};
    const std::optional<IndirectMode> mode = effective_mode(scene, options);
    general = !scene.is_empty_box() || hierarchy;
    checks = std::make_unique<detail::DesignChecks>(scene);
    probes = scene.sensors;
    probes.insert(probes.end(), checks->probes().begin(), checks->probes().end());
    if (!general) grids = make_face_grids(scene.room, bands.workplane_height, scene.texel_size);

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
    // Openings, once per distribution that some luminaire emits from its opening.
    std::map<int, std::shared_ptr<const detail::OpeningEmitters>> opening_of_lid;
    std::size_t entries = 0;
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      std::shared_ptr<const detail::OpeningEmitters> e;
      if (!scene.luminaires[i].point_source) {
        const int lid = luminaire_lid[i];
        auto found = opening_of_lid.find(lid);
        if (found == opening_of_lid.end()) {
          found = opening_of_lid.emplace(lid, detail::make_opening_emitters(*distributions[static_cast<std::size_t>(lid)])).first;
        }
        e = found->second;
      }
      luminaire_opening.push_back(e);
      entries += detail::device_entry_count(e.get());
    }
    if (general) {
      general_faces = scene_faces(scene);
      for (const SceneFace& f : general_faces) {
        FaceGrid g;
        g.name = f.name;
        if (f.kind == FaceKind::floor) g.face = Face::floor;
        if (f.kind == FaceKind::ceiling) g.face = Face::ceiling;
        if (f.kind == FaceKind::workplane) g.face = Face::workplane;
        g.nu = f.nu;
        g.nv = f.nv;
        g.origin = f.origin;
        g.u_axis = f.u_axis;
        g.v_axis = f.v_axis;
        g.normal = f.normal;
        g.du = f.du;
        g.dv = f.dv;
        general_grids.push_back(g);
        general_parts.push_back(cell_parts(f));
      }
      detail::OccludedGeometry geometry = detail::make_occluded_geometry(scene, general_faces, general_parts);
      if (hierarchy)
        any_radiosity = std::make_unique<detail::HierarchicalRadiosity>(runtime, scene, general_faces, general_parts,
                                                                        geometry.occluders, &probes, scene.radiosity_tolerance);
      else if (mode)
        any_radiosity = std::make_unique<detail::AnyRadiosity>(runtime, scene, general_faces, general_parts,
                                                               geometry.occluders, true, &probes);
      direct = std::make_unique<detail::DirectEngine>(runtime, std::move(geometry), distributions, entries);
    } else {
      direct = std::make_unique<detail::DirectEngine>(runtime, grids, bands.workplane_height, bands.luminaire_plane_height,
                                                       distributions, entries);
    }
    direct->set_sensors(probes);
    // The kept contributions cost a float per texel and sensor per luminaire: up to 512 MiB.
    const long double kept = static_cast<long double>(direct->texel_count() + probes.size()) *
                             static_cast<long double>(scene.luminaires.size()) * sizeof(float);
    incremental = scene.luminaires.size() > 1 && kept <= 512.0L * 1024.0L * 1024.0L;
    upload_luminaires();
    if (general) {
      const Reflectances& r = scene.reflectance;
      reflectance_used = {{"ceiling", r.ceiling}, {"frieze", r.frieze.value_or(r.walls)}, {"walls", r.walls}};
      if (r.workplane) reflectance_used["workplane"] = *r.workplane;
      if (r.floor) reflectance_used["floor"] = *r.floor;
      return;
    }

    system = detail::basic_method_system({scene.room.length, scene.room.width, scene.room.height, bands.workplane_height,
                                          bands.luminaire_plane_height});
    const std::array<double, k_surface_count> reflectance = resolve_reflectances();
    const detail::IndirectGeometry geometry{&grids, bands, &system, &probes};
    if (!mode) {
      indirect = detail::make_direct_only(geometry);
    } else if (*mode == IndirectMode::basic) {
      indirect = detail::make_basic_method(geometry, reflectance);
    } else {
      const Reflectances& r = scene.reflectance;
      detail::RadiosityReflectances rr;
      rr.floor = r.floor ? *r.floor : reflectance[static_cast<std::size_t>(Surface::workplane)];  // contract
      rr.ceiling = r.ceiling;
      rr.frieze = reflectance[static_cast<std::size_t>(Surface::frieze)];
      rr.walls = r.walls;
      reflectance_used["floor"] = rr.floor;
      indirect = detail::make_radiosity(runtime, geometry, scene.room, scene.patch_size, rr);
    }
  }

  // The four Basic Method reflectances (and reflectance_used for summary.json).
  std::array<double, k_surface_count> resolve_reflectances() {
    const Reflectances& r = scene.reflectance;
    const double frieze = r.frieze.value_or(r.walls);
    double workplane = 0.0;
    if (r.workplane) {
      workplane = *r.workplane;
    } else {
      // Contract: without reflectance.workplane the Basic Method uses the floor cavity's
      // effective reflectance (floor + walls below the working plane).
      workplane = detail::floor_cavity_reflectance(r.floor.value_or(0.0), r.walls, scene.room.length, scene.room.width,
                                                   bands.workplane_height);
    }
    reflectance_used = {{"ceiling", r.ceiling}, {"frieze", frieze}, {"walls", r.walls}, {"workplane", workplane}};
    if (r.floor) reflectance_used["floor"] = *r.floor;
    return {r.ceiling, frieze, r.walls, workplane};
  }

  void upload_luminaires() {
    std::vector<detail::LuminaireInstance> now;
    luminaire_lumens.clear();
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      const auto& l = scene.luminaires[i];
      const double scale = luminaire_candela_scale(l);
      now.push_back({l.position, l.rotation_deg, scale, luminaire_lid[i], luminaire_opening[i]});
      luminaire_lumens.push_back(scale * distribution_lumens[static_cast<std::size_t>(luminaire_lid[i])]);
    }
    if (!incremental) {
      direct->set_luminaires(now);
    } else {
      stale.resize(now.size(), 1);
      contribution.resize(now.size());
      for (std::size_t i = 0; i < now.size() && i < instances.size(); ++i) {
        const detail::LuminaireInstance &a = now[i], &b = instances[i];
        if (a.position != b.position || a.rotation_deg != b.rotation_deg || a.candela_scale != b.candela_scale) stale[i] = 1;
      }
    }
    instances = std::move(now);
  }

  // The direct stage of one update into last_run: every luminaire at once, or (incremental)
  // the stale ones one by one and then the sum of all contributions.
  void run_direct() {
    if (!incremental) {
      direct->run(last_run, true);
      return;
    }
    detail::DirectRun sum;
    for (std::size_t k = 0; k < instances.size(); ++k) {
      if (!stale[k]) continue;
      direct->set_luminaires({instances[k]});
      detail::DirectRun& c = contribution[k];
      direct->run(c, true);
      stale[k] = 0;
      sum.upload_ms += c.upload_ms;
      sum.kernel_ms += c.kernel_ms;
      sum.reduction_ms += c.reduction_ms;
      sum.sensors_ms += c.sensors_ms;
      sum.readback_ms += c.readback_ms;
      sum.refine_ms += c.refine_ms;
      sum.refined_texels += c.refined_texels;
    }
    sum.direct_lux = contribution.front().direct_lux;
    sum.sensor_lux = contribution.front().sensor_lux;
    sum.channel_flux_lm = contribution.front().channel_flux_lm;
    for (std::size_t k = 1; k < contribution.size(); ++k) {
      const detail::DirectRun& c = contribution[k];
      for (std::size_t i = 0; i < sum.direct_lux.size(); ++i) sum.direct_lux[i] += c.direct_lux[i];
      for (std::size_t i = 0; i < sum.sensor_lux.size(); ++i) sum.sensor_lux[i] += c.sensor_lux[i];
      for (std::size_t i = 0; i < sum.channel_flux_lm.size(); ++i) sum.channel_flux_lm[i] += c.channel_flux_lm[i];
    }
    last_run = std::move(sum);
  }

  Results compute() {
    if (general) return compute_general();
    const auto t0 = Clock::now();
    Results res;
    res.indirect_mode = indirect->mode();
    fill_header(res);

    run_direct();
    indirect->solve(last_run, last_solution);
    const detail::IndirectSolution& sol = last_solution;
    fill_surfaces(res, sol.direct_flux_lm, sol.total_flux_lm);

    std::vector<float> texel_indirect;
    std::vector<double> sensor_indirect;
    indirect->indirect_values(res.surfaces, static_cast<float>(scene.maintenance_factor), texel_indirect, sensor_indirect);
    fill_faces(res, texel_indirect);
    // Utilance: a ratio of initial fluxes (CIE 52), so without the maintenance factor.
    const double wp_flux = sol.total_flux_lm[static_cast<std::size_t>(Surface::workplane)];
    res.utilance = res.luminaire_lumens > 0 ? wp_flux / res.luminaire_lumens : 0.0;
    fill_sensors(res, sensor_indirect);
    res.solver = sol.report;
    if (res.indirect_mode == std::string("radiosity")) res.solver.exchange = "dense";
    res.warnings = runtime.warnings();
    res.warnings.insert(res.warnings.end(), indirect->setup_warnings().begin(), indirect->setup_warnings().end());
    res.warnings.insert(res.warnings.end(), sol.warnings.begin(), sol.warnings.end());
    fill_timing(res, sol.solve_ms, sol.gather_ms, t0);
    return res;
  }

  // A room with an outline or obstacles: every face from the texels (direct, and the indirect
  // of AnyRadiosity in radiosity mode), the fluxes summed on the host over each cell's part
  // (the device's flux channels are the box's).
  Results compute_general() {
    const auto t0 = Clock::now();
    Results res;
    const bool radiosity = any_radiosity != nullptr;
    res.indirect_mode = radiosity ? "radiosity" : "none";
    fill_header(res);
    run_direct();
    const double mf = scene.maintenance_factor;
    detail::AnyRadiosityRun rad;
    if (radiosity) any_radiosity->run(last_run.direct_lux, rad);
    std::size_t first = 0;
    // Every obstacle, in scene order, with the faces it kept (none when all lie flat against others).
    for (const Obstacle& o : scene.obstacles) res.obstacles.push_back({o.name, {}});
    double wall_frieze = 0, wall_band = 0;
    double frieze_flux[2] = {0, 0}, walls_flux[2] = {0, 0};  // direct, total (maintained)
    for (std::size_t f = 0; f < general_faces.size(); ++f) {
      const SceneFace& sf = general_faces[f];
      const std::vector<CellPart>& parts = general_parts[f];
      FaceResult fr;
      fr.grid = general_grids[f];
      const std::size_t n = fr.grid.texel_count();
      fr.direct_lux.resize(n);
      fr.indirect_lux.assign(n, 0.0f);
      if (radiosity)
        for (std::size_t i = 0; i < n; ++i) fr.indirect_lux[i] = static_cast<float>(mf) * rad.indirect_lux[first + i];
      fr.outline_uv = sf.region;
      if (!parts.empty()) {
        fr.cell_area_m2.resize(n);
        fr.centroid_uv.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
          fr.cell_area_m2[i] = parts[i].area_m2;
          fr.centroid_uv[i] = parts[i].centroid_uv;
        }
      }
      double sum = 0, direct_sum = 0, area = 0, mn = std::numeric_limits<double>::infinity(), mx = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const float e = static_cast<float>(mf) * last_run.direct_lux[first + i];
        fr.direct_lux[i] = e;
        if (!fr.present(i)) {
          // An absent cell holds no value (NaN, as in its EXR); outputs and statistics skip it.
          fr.direct_lux[i] = fr.indirect_lux[i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        const double a = fr.area_of(i);
        const double total = static_cast<double>(e) + fr.indirect_lux[i];
        sum += total * a;
        direct_sum += e * a;
        area += a;
        ++fr.cells;
        mn = std::min(mn, total);
        mx = std::max(mx, total);
        if (sf.kind == FaceKind::wall) {
          // The Basic Method bands of the room's walls (summary.json "surfaces"), by the
          // fraction of the row in each band.
          const double z0 = sf.origin[2] + static_cast<double>(i / static_cast<std::size_t>(sf.nu)) * sf.dv;
          frieze_flux[0] += e * a * bands.frieze_length(z0, z0 + sf.dv) / sf.dv;
          walls_flux[0] += e * a * bands.walls_length(z0, z0 + sf.dv) / sf.dv;
          frieze_flux[1] += total * a * bands.frieze_length(z0, z0 + sf.dv) / sf.dv;
          walls_flux[1] += total * a * bands.walls_length(z0, z0 + sf.dv) / sf.dv;
        }
      }
      if (sf.kind == FaceKind::wall) {
        wall_frieze += sf.size_u * bands.frieze_length(0.0, sf.size_v);
        wall_band += sf.size_u * bands.walls_length(0.0, sf.size_v);
      }
      fr.area_m2 = area;
      fr.direct_flux_lm = direct_sum;
      fr.mean_lux = area > 0 ? sum / area : 0.0;
      fr.min_lux = fr.cells > 0 ? mn : 0.0;
      fr.max_lux = mx;
      if (sf.obstacle >= 0) res.obstacles[static_cast<std::size_t>(sf.obstacle)].second.push_back(sf.name);
      res.faces.push_back(std::move(fr));
      first += n;
    }
    const auto band = [&](Surface s, double area_m2, double direct_flux, double total_flux) {
      SurfaceResult& x = res.surfaces[static_cast<std::size_t>(s)];
      x.area_m2 = area_m2;
      if (area_m2 <= 0) return;
      x.direct_flux_lm = direct_flux;
      x.total_flux_lm = total_flux;
      x.direct_lux = direct_flux / area_m2;
      x.mean_lux = total_flux / area_m2;
      x.indirect_lux = x.mean_lux - x.direct_lux;
    };
    const FaceResult& ceiling = res.face(Face::ceiling);
    const FaceResult& wp = res.face(Face::workplane);
    band(Surface::ceiling, ceiling.area_m2, ceiling.direct_flux_lm, ceiling.mean_lux * ceiling.area_m2);
    band(Surface::frieze, wall_frieze, frieze_flux[0], frieze_flux[1]);
    band(Surface::walls, wall_band, walls_flux[0], walls_flux[1]);
    band(Surface::workplane, wp.area_m2, wp.direct_flux_lm, wp.mean_lux * wp.area_m2);
    fill_workplane_metrics(res);
    // Utilance: a ratio of initial fluxes (CIE 52), so without the maintenance factor.
    res.utilance = res.luminaire_lumens > 0 ? wp.mean_lux * wp.area_m2 / mf / res.luminaire_lumens : 0.0;
    std::vector<double> sensor_indirect(probes.size(), 0.0);
    if (radiosity)
      for (std::size_t i = 0; i < sensor_indirect.size(); ++i) sensor_indirect[i] = mf * rad.sensor_indirect_lux[i];
    fill_sensors(res, sensor_indirect);
    res.solver = SolverReport{};
    if (radiosity) {
      res.solver.method = any_radiosity->method();
      res.solver.iterations = rad.solve.iterations;
      res.solver.relative_residual = rad.solve.relative_residual;
      res.solver.tolerance = detail::k_radiosity_solve_tolerance;
      res.solver.converged = rad.solve.relative_residual <= detail::k_radiosity_solve_tolerance;
      res.solver.patches = any_radiosity->patch_count();
      res.solver.exchange = any_radiosity->exchange_name();
      res.solver.links = rad.links;
      res.solver.radiosity_tolerance = any_radiosity->tolerance();
    }
    res.warnings = runtime.warnings();
    if (radiosity && !res.solver.converged)
      res.warnings.push_back("the radiosity solve stopped at relative residual " + std::to_string(rad.solve.relative_residual) +
                             " above its tolerance");
    fill_timing(res, rad.solve.milliseconds, rad.gather_ms, t0);
    return res;
  }

  void fill_header(Results& res) const {
    res.scene_name = scene.name;
    res.device = runtime.display_name();
    res.maintenance_factor = scene.maintenance_factor;
    res.luminaire_count = static_cast<int>(scene.luminaires.size());
    res.reflectance_used = reflectance_used;
    for (double lm : luminaire_lumens) res.luminaire_lumens += lm;
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      const LuminaireSpec& l = scene.luminaires[i];
      res.luminaire_items.push_back({l.photometry_path, luminaire_lumens[i], luminaire_opening[i] == nullptr,
                                     luminous_opening_shape(*l.photometry), l.photometry->warnings});
    }
  }

  // The scene's sensors, then the design checks from the other probes (maintained values).
  void fill_sensors(Results& res, const std::vector<double>& sensor_indirect) const {
    for (std::size_t i = 0; i < scene.sensors.size(); ++i) {
      SensorResult sr;
      sr.sensor = scene.sensors[i];
      sr.direct_lux = scene.maintenance_factor * last_run.sensor_lux[i];
      sr.indirect_lux = sensor_indirect[i];
      res.sensors.push_back(sr);
    }
    const std::size_t first = scene.sensors.size();
    if (probes.size() == first && scene.areas.empty() && scene.observers.empty() && !scene.walls_ceiling_check) return;
    std::vector<double> direct_lux, indirect_lux;
    for (std::size_t i = first; i < probes.size(); ++i) {
      direct_lux.push_back(scene.maintenance_factor * last_run.sensor_lux[i]);
      indirect_lux.push_back(sensor_indirect[i]);
    }
    checks->evaluate(scene, direct_lux, indirect_lux, res);
  }

  void fill_timing(Results& res, double solve_ms, double gather_ms, Clock::time_point t0) const {
    res.timing.upload_ms = last_run.upload_ms;
    res.timing.direct_kernel_ms = last_run.kernel_ms;
    res.timing.direct_refine_ms = last_run.refine_ms;
    res.timing.refined_texels = last_run.refined_texels;
    res.timing.reduction_ms = last_run.reduction_ms;
    res.timing.sensors_ms = last_run.sensors_ms;
    res.timing.readback_ms = last_run.readback_ms;
    res.timing.solve_ms = solve_ms;
    res.timing.indirect_ms = gather_ms;
    res.timing.total_ms = ms_since(t0);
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

  // Every face's texels: the maintained direct value of the last run plus the maintained
  // indirect value of the solver, and the face statistics; then the EN 12464-1 working-plane
  // metrics.
  void fill_faces(Results& res, const std::vector<float>& indirect_lux) const {
    const auto mf = static_cast<float>(scene.maintenance_factor);
    std::size_t first = 0;
    res.faces.resize(k_face_count);
    for (std::size_t f = 0; f < k_face_count; ++f) {
      FaceResult& fr = res.faces[f];
      fr.grid = grids[f];
      const std::size_t n = fr.grid.texel_count();
      fr.direct_lux.resize(n);
      fr.indirect_lux.resize(n);
      double sum = 0, direct_sum = 0, mn = std::numeric_limits<double>::infinity(), mx = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const float e = mf * last_run.direct_lux[first + i];
        const float ie = indirect_lux[first + i];
        fr.direct_lux[i] = e;
        fr.indirect_lux[i] = ie;
        const double total = static_cast<double>(e) + ie;
        sum += total;
        direct_sum += e;
        mn = std::min(mn, total);
        mx = std::max(mx, total);
      }
      fr.mean_lux = sum / static_cast<double>(n);
      fr.min_lux = mn;
      fr.max_lux = mx;
      fr.direct_flux_lm = direct_sum * fr.grid.cell_area_m2();
      fr.area_m2 = fr.grid.area_m2();
      fr.cells = n;
      first += n;
    }
    fill_workplane_metrics(res);
  }

  void fill_workplane_metrics(Results& res) const {
    const FaceResult& wp = res.face(Face::workplane);
    res.workplane.mean_lux = wp.mean_lux;
    res.workplane.min_lux = wp.min_lux;
    res.workplane.max_lux = wp.max_lux;
    res.workplane.uniformity_u0 = wp.mean_lux > 0 ? wp.min_lux / wp.mean_lux : 0.0;
    res.workplane.diversity_ud = wp.max_lux > 0 ? wp.min_lux / wp.max_lux : 0.0;
    res.workplane.nu = wp.grid.nu;
    res.workplane.nv = wp.grid.nv;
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
    if (!candidate.luminaire_plane_height) candidate.luminaire_plane_height = bands.luminaire_plane_height;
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
std::string Engine::indirect_mode() const {
  if (impl_->indirect) return impl_->indirect->mode();
  return impl_->any_radiosity ? "radiosity" : "none";
}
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

const std::string& Engine::geometry_key() const { return impl_->geometry_key; }

void Engine::set_luminaires_from(const Scene& other) {
  if (scene_geometry_key(other) != impl_->geometry_key)
    throw InputError("the scene differs from the engine's in more than luminaire poses and fluxes");
  for (std::size_t i = 0; i < other.luminaires.size(); ++i) {
    const LuminaireSpec& want = other.luminaires[i];
    const LuminaireSpec& have = impl_->scene.luminaires[i];
    if (want.position != have.position || want.rotation_deg != have.rotation_deg)
      set_luminaire_pose(i, want.position, want.rotation_deg);
    if (want.flux_lm != have.flux_lm || want.multiplier != have.multiplier)
      set_luminaire_flux(i, want.flux_lm, want.multiplier);
  }
}

ScalarBaseline Engine::run_scalar_baseline() {
  auto& d = *impl_->direct;
  if (d.occlusion())
    throw RuntimeError(impl_->scene.name + ": the scalar baseline computes the empty box only; a room with an outline or "
                                           "obstacles has none yet");
  if (impl_->last_run.direct_lux.size() != d.texel_count()) impl_->compute();
  // The incremental stage leaves one luminaire on the device; the baseline needs them all.
  if (impl_->incremental) d.set_luminaires(impl_->instances);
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
