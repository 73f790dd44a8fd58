// The three indirect solvers behind IndirectSolver (host/indirect/indirect_solver.hpp).
#include "host/indirect/indirect_solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "host/indirect/radiosity.hpp"

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::size_t flat_texel_count(const std::array<FaceGrid, k_face_count>& grids) {
  std::size_t n = 0;
  for (const FaceGrid& g : grids) n += g.texel_count();
  return n;
}

std::array<double, k_surface_count> band_direct_flux(const DirectRun& direct) {
  const auto& ch = direct.channel_flux_lm;
  return {ch[LG_FACE_CEILING], ch[LG_CHANNEL_FRIEZE], ch[LG_CHANNEL_WALLS], ch[LG_FACE_WORKPLANE]};
}

std::string format_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------
class DirectOnly final : public IndirectSolver {
 public:
  explicit DirectOnly(const IndirectGeometry& g) : geometry_(g) {}
  const char* mode() const override { return "none"; }

  void solve(const DirectRun& direct, IndirectSolution& out) override {
    out.direct_flux_lm = band_direct_flux(direct);
    for (std::size_t j = 0; j < k_surface_count; ++j)
      if (geometry_.system->area_m2[j] <= 0) out.direct_flux_lm[j] = 0;
    out.total_flux_lm = out.direct_flux_lm;
    out.report = SolverReport{};
  }

  void indirect_values(const std::array<SurfaceResult, k_surface_count>&, float, std::vector<float>& texel_lux,
                       std::vector<double>& sensor_lux) const override {
    texel_lux.assign(flat_texel_count(*geometry_.grids), 0.0f);
    sensor_lux.assign(geometry_.sensors->size(), 0.0);
  }

 private:
  IndirectGeometry geometry_;
};

// ---------------------------------------------------------------------------------------------
class BasicMethod final : public IndirectSolver {
 public:
  BasicMethod(const IndirectGeometry& g, const std::array<double, k_surface_count>& reflectance)
      : geometry_(g), reflectance_(reflectance) {}
  const char* mode() const override { return "basic"; }

  void solve(const DirectRun& direct, IndirectSolution& out) override {
    const auto t0 = Clock::now();
    const std::array<double, k_surface_count> F = band_direct_flux(direct);
    const BasicMethodSolution sol = solve_basic_method(*geometry_.system, reflectance_, F);
    out.direct_flux_lm = sol.direct_flux_lm;
    out.total_flux_lm = sol.total_flux_lm;
    out.solve_ms = ms_since(t0);
    out.report = SolverReport{};
    out.report.method = "basic-lu";
    out.report.relative_residual = relative_residual(sol);
  }

  // Contract: the ceiling's offset on the ceiling, the working plane's on the floor and the
  // working plane, on walls the band that holds the texel row's centre; a sensor on a face
  // takes that face's band, any other sensor the working plane's.
  void indirect_values(const std::array<SurfaceResult, k_surface_count>& surfaces, float, std::vector<float>& texel_lux,
                       std::vector<double>& sensor_lux) const override {
    const auto offset = [&](Surface s) { return static_cast<float>(surfaces[static_cast<std::size_t>(s)].indirect_lux); };
    texel_lux.resize(flat_texel_count(*geometry_.grids));
    std::size_t first = 0;
    for (const FaceGrid& g : *geometry_.grids) {
      for (int iv = 0; iv < g.nv; ++iv) {
        float value = 0.0f;
        if (is_wall(g.face)) {
          value = offset(geometry_.bands.band_at(g.origin[2] + (iv + 0.5) * g.dv));
        } else if (g.face == Face::ceiling) {
          value = offset(Surface::ceiling);
        } else {
          value = offset(Surface::workplane);  // floor and working plane
        }
        std::fill_n(texel_lux.begin() + static_cast<std::ptrdiff_t>(first + static_cast<std::size_t>(iv * g.nu)), g.nu, value);
      }
      first += g.texel_count();
    }
    sensor_lux.clear();
    for (const Sensor& s : *geometry_.sensors) sensor_lux.push_back(offset(sensor_surface(s)));
  }

 private:
  // ||M Phi - F|| / ||F|| of the solved system, M = I - g R A^-1 over the active surfaces.
  double relative_residual(const BasicMethodSolution& sol) const {
    const BasicMethodSystem& sys = *geometry_.system;
    double r2 = 0, f2 = 0;
    for (std::size_t j = 0; j < k_surface_count; ++j) {
      if (!(sys.area_m2[j] > 0)) continue;
      double m_phi = sol.total_flux_lm[j];
      for (std::size_t i = 0; i < k_surface_count; ++i)
        if (sys.area_m2[i] > 0) m_phi -= sys.form_factor[i][j] * reflectance_[i] * sol.total_flux_lm[i];
      r2 += (m_phi - sol.direct_flux_lm[j]) * (m_phi - sol.direct_flux_lm[j]);
      f2 += sol.direct_flux_lm[j] * sol.direct_flux_lm[j];
    }
    return f2 > 0 ? std::sqrt(r2 / f2) : 0.0;
  }

  Surface sensor_surface(const Sensor& s) const {
    const double tol = 1e-3;
    for (std::size_t f = 0; f < 6; ++f) {
      const FaceGrid& g = (*geometry_.grids)[f];
      const double dist = (s.position[0] - g.origin[0]) * g.normal[0] + (s.position[1] - g.origin[1]) * g.normal[1] +
                          (s.position[2] - g.origin[2]) * g.normal[2];
      const double along = s.normal[0] * g.normal[0] + s.normal[1] * g.normal[1] + s.normal[2] * g.normal[2];
      if (std::fabs(dist) > tol || along < 1.0 - 1e-6) continue;
      if (g.face == Face::ceiling) return Surface::ceiling;
      if (g.face == Face::floor) return Surface::workplane;
      return geometry_.bands.band_at(s.position[2]);
    }
    return Surface::workplane;
  }

  IndirectGeometry geometry_;
  std::array<double, k_surface_count> reflectance_;
};

// ---------------------------------------------------------------------------------------------
// Contract ("Indirect modes and the floor"): the band figures are the direct and total flux
// arriving on each band, straddling wall texels split by area; utilance as in the Basic Method.
class Radiosity final : public IndirectSolver {
 public:
  Radiosity(ClRuntime& runtime, const IndirectGeometry& g, const Room& room, double patch_size,
            const RadiosityReflectances& reflectance)
      : geometry_(g),
        solver_(runtime, *g.grids, room, g.bands.workplane_height, g.bands.luminaire_plane_height, patch_size, reflectance,
                *g.sensors) {
    if (!solver_.balance_converged()) {
      setup_warnings_.push_back("radiosity: the closure balancing of the exchange matrix stopped after " +
                                std::to_string(solver_.balance_sweeps()) + " sweeps above its tolerance");
    }
  }
  const char* mode() const override { return "radiosity"; }

  void solve(const DirectRun& direct, IndirectSolution& out) override {
    solver_.run(direct.direct_lux, run_);
    std::array<double, k_surface_count> indirect_flux{};
    std::size_t first = 0;
    for (const FaceGrid& g : *geometry_.grids) {
      for (int iv = 0; iv < g.nv; ++iv) {
        double row = 0;
        for (int iu = 0; iu < g.nu; ++iu) row += run_.indirect_lux[first + static_cast<std::size_t>(iv * g.nu + iu)];
        row *= g.cell_area_m2();
        if (g.face == Face::ceiling) indirect_flux[static_cast<std::size_t>(Surface::ceiling)] += row;
        if (g.face == Face::workplane) indirect_flux[static_cast<std::size_t>(Surface::workplane)] += row;
        if (is_wall(g.face)) {
          const double z0 = g.origin[2] + iv * g.dv, z1 = z0 + g.dv;
          indirect_flux[static_cast<std::size_t>(Surface::frieze)] += row * geometry_.bands.frieze_length(z0, z1) / g.dv;
          indirect_flux[static_cast<std::size_t>(Surface::walls)] += row * geometry_.bands.walls_length(z0, z1) / g.dv;
        }
      }
      first += g.texel_count();
    }
    out.direct_flux_lm = band_direct_flux(direct);
    for (std::size_t j = 0; j < k_surface_count; ++j) out.total_flux_lm[j] = out.direct_flux_lm[j] + indirect_flux[j];
    out.solve_ms = run_.solve.milliseconds;
    out.gather_ms = run_.gather_ms;
    out.report = SolverReport{};
    out.report.method = "radiosity-pcg";
    out.report.iterations = run_.solve.iterations;
    out.report.relative_residual = run_.solve.relative_residual;
    out.report.tolerance = k_radiosity_solve_tolerance;
    out.report.converged = run_.solve.relative_residual < k_radiosity_solve_tolerance;
    out.report.patches = solver_.model().patches.size();
    out.warnings.clear();
    if (!out.report.converged) {
      out.warnings.push_back("radiosity: the solve stopped after " + std::to_string(run_.solve.iterations) +
                             " iterations at relative residual " + format_g(run_.solve.relative_residual) +
                             ", above its tolerance " + format_g(k_radiosity_solve_tolerance) +
                             "; the indirect values are approximate");
    }
    if (run_.band_rescale_fallbacks > 0) {
      out.warnings.push_back("radiosity: on " + std::to_string(run_.band_rescale_fallbacks) +
                             " wall face(s) the per-band energy rescale was degenerate; one factor per face was used");
    }
  }

  void indirect_values(const std::array<SurfaceResult, k_surface_count>&, float maintenance, std::vector<float>& texel_lux,
                       std::vector<double>& sensor_lux) const override {
    texel_lux.resize(run_.indirect_lux.size());
    for (std::size_t i = 0; i < texel_lux.size(); ++i) texel_lux[i] = maintenance * run_.indirect_lux[i];
    sensor_lux.resize(run_.sensor_indirect_lux.size());
    for (std::size_t i = 0; i < sensor_lux.size(); ++i) sensor_lux[i] = maintenance * run_.sensor_indirect_lux[i];
  }

 private:
  IndirectGeometry geometry_;
  RadiositySolver solver_;
  RadiosityRun run_;
};

}  // namespace

std::unique_ptr<IndirectSolver> make_direct_only(const IndirectGeometry& geometry) {
  return std::make_unique<DirectOnly>(geometry);
}

std::unique_ptr<IndirectSolver> make_basic_method(const IndirectGeometry& geometry,
                                                  const std::array<double, k_surface_count>& reflectance) {
  return std::make_unique<BasicMethod>(geometry, reflectance);
}

std::unique_ptr<IndirectSolver> make_radiosity(ClRuntime& runtime, const IndirectGeometry& geometry, const Room& room,
                                               double patch_size, const RadiosityReflectances& reflectance) {
  return std::make_unique<Radiosity>(runtime, geometry, room, patch_size, reflectance);
}

}  // namespace luxgrid::detail
