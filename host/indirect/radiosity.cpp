// The radiosity mode's geometry stage and per-update solve + gather
// (host/indirect/radiosity.hpp, docs/method.md "Radiosity mode").
#include "host/indirect/radiosity.hpp"
#include "host/scene/probe.hpp"

#include <luxgrid/error.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "host/indirect/radiosity_device.hpp"

namespace luxgrid::detail {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }


// 1-D overlaps of the uniform texel cells (n cells of size d) with the patch cuts.
template <class Overlap>
std::vector<Overlap> overlaps(int n, double d, const std::vector<double>& cuts) {
  std::vector<Overlap> out;
  std::size_t k = 0;
  for (int t = 0; t < n; ++t) {
    const double a = t * d, b = (t + 1 == n) ? cuts.back() : (t + 1) * d;
    while (k + 2 < cuts.size() && cuts[k + 1] <= a) ++k;
    for (std::size_t p = k; p + 1 < cuts.size() && cuts[p] < b; ++p) {
      const double len = interval_overlap(a, b, cuts[p], cuts[p + 1]);
      if (len > 0) out.push_back({t, static_cast<int>(p), len});
    }
  }
  return out;
}

// Solves the small dense system M s = r in place (partial pivoting); false if singular.
bool solve_small(std::vector<std::vector<double>> M, std::vector<double>& r) {
  const std::size_t n = r.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t i = c + 1; i < n; ++i)
      if (std::fabs(M[i][c]) > std::fabs(M[piv][c])) piv = i;
    if (!(std::fabs(M[piv][c]) > 0)) return false;
    std::swap(M[c], M[piv]);
    std::swap(r[c], r[piv]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = M[i][c] / M[c][c];
      for (std::size_t k = c; k < n; ++k) M[i][k] -= f * M[c][k];
      r[i] -= f * r[c];
    }
  }
  for (std::size_t c = n; c-- > 0;) {
    for (std::size_t k = c + 1; k < n; ++k) r[c] -= M[c][k] * r[k];
    r[c] /= M[c][c];
  }
  return true;
}

}  // namespace

RadiositySolver::RadiositySolver(ClRuntime& runtime, const std::array<FaceGrid, k_face_count>& grids, const Room& room,
                                 double wp, double lum, double patch_size, const RadiosityReflectances& refl,
                                 const std::vector<Sensor>& sensors)
    : grids_(grids), workplane_height_(wp), luminaire_plane_height_(lum), height_(room.height) {
  const auto t0 = Clock::now();
  model_ = make_room_patches(grids, room, wp, lum, patch_size);
  const auto& P = model_.patches;
  const std::size_t n = P.size();
  area_.resize(n);
  rho_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    area_[i] = P[i].area();
    switch (P[i].band) {
      case RadBand::floor: rho_[i] = refl.floor; break;
      case RadBand::ceiling: rho_[i] = refl.ceiling; break;
      case RadBand::frieze: rho_[i] = refl.frieze; break;
      case RadBand::walls:
      case RadBand::lower_walls: rho_[i] = refl.walls; break;
    }
  }

  // Exchange matrix on the device, then exact closure by symmetric balancing.
  G_ = device_exchange_matrix(runtime, P, &exchange_ms_);
  raw_closure_defect_ = max_closure_defect(G_, area_);
  balance_sweeps_ = balance_exchange(G_, area_, 1e-10, k_balance_max_sweeps);

  // Gather nodes per face: the patch centres plus one node just inside each border (never on
  // the edge: a point on an edge sees the adjacent face edge-on). The working plane uses the
  // floor's cuts.
  std::vector<GatherPoint> points;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    const FaceGrid& g = grids[f];
    const FacePatchCuts& cuts = model_.faces[f == 6 ? 0 : f];
    FaceTables& t = tables_[f];
    auto nodes = [](const std::vector<double>& c) {
      double min_size = c.back() - c.front();
      for (std::size_t k = 0; k + 1 < c.size(); ++k) min_size = std::min(min_size, c[k + 1] - c[k]);
      const double eps = std::min(1e-3, 0.01 * min_size);
      std::vector<double> x = {c.front() + eps};
      for (std::size_t k = 0; k + 1 < c.size(); ++k) x.push_back(0.5 * (c[k] + c[k + 1]));
      x.push_back(c.back() - eps);
      return x;
    };
    const auto nu = nodes(cuts.u), nv = nodes(cuts.v);
    t.first_node = points.size();
    t.nodes_u = static_cast<int>(nu.size());
    t.nodes_v = static_cast<int>(nv.size());
    const int axis = face_normal_axis(g);
    for (double v : nv)
      for (double u : nu) points.push_back({face_point(g, u, v), g.normal, axis, g.origin[static_cast<std::size_t>(axis)]});
    auto interp = [](int n, double d, const std::vector<double>& x) {
      Axis1D a;
      for (int i = 0; i < n; ++i) {
        const double s = (i + 0.5) * d;
        std::size_t k = 0;
        while (k + 2 < x.size() && x[k + 1] <= s) ++k;
        const double w = std::clamp((s - x[k]) / (x[k + 1] - x[k]), 0.0, 1.0);  // flat beyond the end nodes
        a.node.push_back(static_cast<int>(k));
        a.weight.push_back(w);
      }
      return a;
    };
    t.iu = interp(g.nu, g.du, nu);
    t.iv = interp(g.nv, g.dv, nv);
    if (f < 6) {
      t.ou = overlaps<Overlap>(g.nu, g.du, cuts.u);
      t.ov = overlaps<Overlap>(g.nv, g.dv, cuts.v);
    }
    if (is_wall(g.face)) {
      const double planes[4] = {0.0, wp, lum, room.height};
      for (int b = 0; b < 3; ++b) {
        t.band_fraction[static_cast<std::size_t>(b)].resize(static_cast<std::size_t>(g.nv));
        for (int iv = 0; iv < g.nv; ++iv)
          t.band_fraction[static_cast<std::size_t>(b)][static_cast<std::size_t>(iv)] =
              interval_overlap(iv * g.dv, (iv + 1) * g.dv, planes[b], planes[b + 1]) / g.dv;
      }
    }
  }
  std::size_t first_texel = 0;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    tables_[f].first_texel = first_texel;
    first_texel += grids[f].texel_count();
  }
  points_ = points.size();
  KT_ = device_gather_operator(runtime, points, P, &gather_operator_ms_);
  G_packed_ = PackedSymmetric(G_, n);

  // Exact flux factors from each patch to the working plane (only patches above it see it).
  RadPatch wpp;
  wpp.face = -1;
  wpp.axis = 2;
  wpp.side = 1.0;
  wpp.lo = {0.0, 0.0, wp};
  wpp.hi = {room.length, room.width, wp};
  workplane_weight_.assign(n, 0.0);
  for (std::size_t j = 0; j < n; ++j) {
    if (P[j].lo[2] >= wp && !(P[j].axis == 2 && P[j].coord() == wp)) workplane_weight_[j] = exact_exchange(P[j], wpp);
  }

  // Sensors (and the engine's other probes): gathered at their own position and normal, or as
  // a cylinder, from every patch in front of them.
  for (const Sensor& s : sensors) {
    std::vector<double> row(n, 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      if (std::fabs(s.position[static_cast<std::size_t>(P[j].axis)] - P[j].coord()) < 1e-9) continue;  // its own plane
      row[j] = is_cylindrical(s) ? point_to_rectangle_cylinder(s.position, P[j].rect())
                                 : point_to_rectangle_ff(s.position, s.normal, P[j].rect());
    }
    sensor_rows_.push_back(std::move(row));
  }
  precompute_ms_ = ms_since(t0);
}

void RadiositySolver::run(const std::vector<float>& direct_lux, RadiosityRun& out, RadSolver solver) const {
  const auto& P = model_.patches;
  const std::size_t n = P.size();
  const auto t0 = Clock::now();

  // Patch direct irradiance: area mean of the texel cells over the patch (exact flux split).
  out.patch_direct_lux.assign(n, 0.0);
  for (std::size_t f = 0; f < 6; ++f) {
    const FaceTables& t = tables_[f];
    const FaceGrid& g = grids_[f];
    const FacePatchCuts& c = model_.faces[f];
    for (const Overlap& ov : t.ov) {
      for (const Overlap& ou : t.ou) {
        const std::size_t texel = t.first_texel + static_cast<std::size_t>(ov.texel) * static_cast<std::size_t>(g.nu) +
                                  static_cast<std::size_t>(ou.texel);
        const std::size_t patch = static_cast<std::size_t>(c.first + ov.patch * c.nu() + ou.patch);
        out.patch_direct_lux[patch] += static_cast<double>(direct_lux[texel]) * ou.length * ov.length;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) out.patch_direct_lux[i] /= area_[i];

  std::vector<double> GB;  // the product of the last residual evaluation: G B for the final B
  const ExchangeProduct product = [this, &GB](const std::vector<double>& x, std::vector<double>& y) {
    G_packed_.apply(x, y);
    GB = y;
  };
  out.patch_radiosity.clear();  // cold start: each update is solved from B = 0
  out.solve = solve_radiosity(product, G_, area_, rho_, out.patch_direct_lux, out.patch_radiosity, solver,
                              k_radiosity_solve_tolerance, k_radiosity_max_iterations);
  out.band_rescale_fallbacks = 0;

  const bool zero = std::all_of(out.patch_radiosity.begin(), out.patch_radiosity.end(), [](double v) { return v == 0.0; });
  if (GB.size() != n || zero) G_packed_.apply(out.patch_radiosity, GB);
  out.patch_irradiance_lux.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.patch_irradiance_lux[i] = GB[i] / area_[i];
  std::vector<double> H;
  column_matvec(KT_, points_, out.patch_radiosity, H);
  out.workplane_indirect_flux_lm = 0;
  for (std::size_t j = 0; j < n; ++j) out.workplane_indirect_flux_lm += workplane_weight_[j] * out.patch_radiosity[j];

  out.indirect_lux.assign(tables_[6].first_texel + grids_[6].texel_count(), 0.0f);
  std::vector<double> field;
  for (std::size_t f = 0; f < k_face_count; ++f) {
    const FaceTables& t = tables_[f];
    const FaceGrid& g = grids_[f];
    field.resize(g.texel_count());
    for (int iv = 0; iv < g.nv; ++iv) {
      const std::size_t kv = static_cast<std::size_t>(t.iv.node[static_cast<std::size_t>(iv)]);
      const double wv = t.iv.weight[static_cast<std::size_t>(iv)];
      const double* row0 = H.data() + t.first_node + kv * static_cast<std::size_t>(t.nodes_u);
      const double* row1 = row0 + t.nodes_u;
      for (int iu = 0; iu < g.nu; ++iu) {
        const std::size_t ku = static_cast<std::size_t>(t.iu.node[static_cast<std::size_t>(iu)]);
        const double wu = t.iu.weight[static_cast<std::size_t>(iu)];
        const double a = row0[ku] + wu * (row0[ku + 1] - row0[ku]);
        const double b = row1[ku] + wu * (row1[ku + 1] - row1[ku]);
        field[static_cast<std::size_t>(iv) * static_cast<std::size_t>(g.nu) + static_cast<std::size_t>(iu)] = a + wv * (b - a);
      }
    }
    // Energy: rescale so that the texel integral of each band equals the patch-level flux
    // (straddling wall texels split by area, as the contract's band figures).
    const double cell = g.cell_area_m2();
    std::vector<double> row_factor(static_cast<std::size_t>(g.nv), 1.0);
    if (is_wall(g.face)) {
      std::vector<double> target(3, 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        if (P[i].face != static_cast<int>(f)) continue;
        const int b = P[i].band == RadBand::lower_walls ? 0 : (P[i].band == RadBand::walls ? 1 : 2);
        target[static_cast<std::size_t>(b)] += GB[i];
      }
      std::vector<double> row_sum(static_cast<std::size_t>(g.nv), 0.0);
      for (std::size_t k = 0; k < field.size(); ++k) row_sum[k / static_cast<std::size_t>(g.nu)] += field[k] * cell;
      std::vector<int> active;
      for (int b = 0; b < 3; ++b) {
        double band_integral = 0;
        for (int iv = 0; iv < g.nv; ++iv)
          band_integral += row_sum[static_cast<std::size_t>(iv)] * t.band_fraction[static_cast<std::size_t>(b)][static_cast<std::size_t>(iv)];
        if (band_integral > 0) active.push_back(b);
      }
      std::vector<std::vector<double>> M(active.size(), std::vector<double>(active.size(), 0.0));
      std::vector<double> s(active.size());
      for (std::size_t x = 0; x < active.size(); ++x) {
        s[x] = target[static_cast<std::size_t>(active[x])];
        for (std::size_t y = 0; y < active.size(); ++y)
          for (int iv = 0; iv < g.nv; ++iv)
            M[x][y] += row_sum[static_cast<std::size_t>(iv)] *
                       t.band_fraction[static_cast<std::size_t>(active[x])][static_cast<std::size_t>(iv)] *
                       t.band_fraction[static_cast<std::size_t>(active[y])][static_cast<std::size_t>(iv)];
      }
      bool ok = solve_small(M, s);
      for (double v : s) ok = ok && v > 0.5 && v < 2.0;
      if (ok) {
        for (int iv = 0; iv < g.nv; ++iv) {
          double fct = 0;
          for (std::size_t x = 0; x < active.size(); ++x)
            fct += s[x] * t.band_fraction[static_cast<std::size_t>(active[x])][static_cast<std::size_t>(iv)];
          row_factor[static_cast<std::size_t>(iv)] = fct;
        }
      } else {  // degenerate bands: one factor for the face (reported as a warning)
        ++out.band_rescale_fallbacks;
        double total = 0, integral = 0;
        for (double v : target) total += v;
        for (double v : row_sum) integral += v;
        std::fill(row_factor.begin(), row_factor.end(), integral > 0 ? total / integral : 0.0);
      }
    } else {
      double target = 0;
      if (f == 6) {
        target = out.workplane_indirect_flux_lm;
      } else {
        for (std::size_t i = 0; i < n; ++i)
          if (P[i].face == static_cast<int>(f)) target += GB[i];
      }
      double integral = 0;
      for (double v : field) integral += v * cell;
      std::fill(row_factor.begin(), row_factor.end(), integral > 0 ? target / integral : 0.0);
    }
    for (std::size_t k = 0; k < field.size(); ++k)
      out.indirect_lux[t.first_texel + k] = static_cast<float>(field[k] * row_factor[k / static_cast<std::size_t>(g.nu)]);
  }

  out.sensor_indirect_lux.assign(sensor_rows_.size(), 0.0);
  for (std::size_t s = 0; s < sensor_rows_.size(); ++s)
    for (std::size_t j = 0; j < n; ++j) out.sensor_indirect_lux[s] += sensor_rows_[s][j] * out.patch_radiosity[j];
  out.gather_ms = ms_since(t0) - out.solve.milliseconds;  // everything but the solve
}

}  // namespace luxgrid::detail
