#pragma once
// What every photometry fuzz target checks on a model that parsed: the invariants of
// photometry.hpp, a finite flux, and JSON that parses back (valid UTF-8).
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "luxgrid/photometry.hpp"

namespace luxgrid::fuzz {

inline void check_model(const Photometry& p) {
  if (p.c_deg.size() < 2 || p.c_deg.front() != 0.0 || p.c_deg.back() != 360.0) std::abort();
  if (p.gamma_deg.size() < 2 || p.gamma_deg.front() != 0.0 || p.gamma_deg.back() != 180.0) std::abort();
  if (p.candela.size() != p.c_deg.size() * p.gamma_deg.size()) std::abort();
  for (std::size_t i = 1; i < p.c_deg.size(); ++i) {
    if (!(p.c_deg[i] > p.c_deg[i - 1])) std::abort();
  }
  for (std::size_t i = 1; i < p.gamma_deg.size(); ++i) {
    if (!(p.gamma_deg[i] > p.gamma_deg[i - 1])) std::abort();
  }
  for (double v : p.candela) {
    if (!(v >= 0.0)) std::abort();
  }
  // The measured gamma range is two nodes of the grid, in order, so the flux and the device
  // cut never split a cell.
  const auto is_node = [&p](double g) {
    for (double n : p.gamma_deg) {
      if (n == g) return true;
    }
    return false;
  };
  if (!(p.measured_gamma_deg[0] < p.measured_gamma_deg[1]) || !is_node(p.measured_gamma_deg[0]) ||
      !is_node(p.measured_gamma_deg[1])) {
    std::abort();
  }
  const FluxSummary flux = integrate_flux(p);
  if (std::isnan(flux.total_lm) || flux.total_lm < 0.0) std::abort();
  (void)p.intensity_cd(123.0, 45.0);
  (void)nlohmann::json::parse(photometry_to_json(p));  // throws (and aborts) on invalid UTF-8
  (void)photometry_to_text(p);
}

}  // namespace luxgrid::fuzz
