// `luxgrid photometry FILE [--json]`: the contract's JSON object and a readable summary.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "luxgrid/photometry.hpp"
#include "photometry/text_scan.hpp"

namespace luxgrid {

namespace {
struct Figures {
  FluxSummary flux;
  std::optional<double> lor;
  double dlor = 0.0;
  double ulor = 0.0;
};

Figures figures(const Photometry& p) {
  Figures f;
  f.flux = integrate_flux(p);
  const double base = p.rated_lumens && *p.rated_lumens > 0.0 ? *p.rated_lumens : f.flux.total_lm;
  if (p.rated_lumens && *p.rated_lumens > 0.0) f.lor = f.flux.total_lm / *p.rated_lumens;
  if (base > 0.0) {
    f.dlor = f.flux.downward_lm / base;
    f.ulor = f.flux.upward_lm / base;
  }
  return f;
}

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

std::string photometry_to_json(const Photometry& p) {
  const Figures f = figures(p);
  nlohmann::ordered_json j;
  j["file"] = detail::to_valid_utf8(p.file);
  j["format"] = detail::to_valid_utf8(p.format);
  j["photometric_type"] = std::string(1, p.photometric_type);
  j["n_c"] = p.n_c;
  j["n_gamma"] = p.n_gamma;
  j["symmetry"] = p.symmetry;
  j["c_range_deg"] = {p.c_range_deg[0], p.c_range_deg[1]};
  j["gamma_range_deg"] = {p.gamma_range_deg[0], p.gamma_range_deg[1]};
  j["lamps"] = p.lamps;
  j["lumens_per_lamp"] = optional_number(p.lumens_per_lamp);
  j["rated_lumens"] = optional_number(p.rated_lumens);
  j["luminaire_lumens"] = f.flux.total_lm;
  j["lor"] = optional_number(f.lor);
  j["dlor"] = f.dlor;
  j["ulor"] = f.ulor;
  j["max_cd"] = p.max_cd();
  j["multiplier"] = p.multiplier;
  j["tilt"] = detail::to_valid_utf8(p.tilt);
  j["luminous_opening_m"] = {{"width", p.luminous_opening_m.width},
                             {"length", p.luminous_opening_m.length},
                             {"height", p.luminous_opening_m.height}};
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (const auto& w : p.warnings) warnings.push_back(detail::to_valid_utf8(w));
  j["warnings"] = warnings;
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string photometry_to_text(const Photometry& p) {
  const Figures f = figures(p);
  std::ostringstream out;
  char line[256];
  out << detail::to_valid_utf8(p.file) << "\n";
  out << "  format            " << p.format << ", photometric type " << p.photometric_type
      << (p.photometric_type == 'C' ? "" : " (converted to type C)") << "\n";
  std::snprintf(line, sizeof line, "  angles            %d horizontal (%g..%g deg) x %d vertical (%g..%g deg), symmetry %s\n",
                p.n_c, p.c_range_deg[0], p.c_range_deg[1], p.n_gamma, p.gamma_range_deg[0],
                p.gamma_range_deg[1], p.symmetry.c_str());
  out << line;
  if (p.rated_lumens) {
    std::snprintf(line, sizeof line, "  lamps             %d x %g lm = %g lm rated\n", p.lamps,
                  p.lumens_per_lamp.value_or(0.0), *p.rated_lumens);
  } else {
    std::snprintf(line, sizeof line, "  lamps             %d, absolute photometry (no rated lumens)\n", p.lamps);
  }
  out << line;
  std::snprintf(line, sizeof line, "  luminaire lumens  %.1f lm (down %.1f, up %.1f)\n", f.flux.total_lm,
                f.flux.downward_lm, f.flux.upward_lm);
  out << line;
  if (f.lor) {
    std::snprintf(line, sizeof line, "  LOR               %.3f (DLOR %.3f, ULOR %.3f)\n", *f.lor, f.dlor, f.ulor);
  } else {
    std::snprintf(line, sizeof line, "  down / up         %.3f / %.3f of the luminaire lumens\n", f.dlor, f.ulor);
  }
  out << line;
  std::snprintf(line, sizeof line, "  max intensity     %.1f cd\n  multiplier        %g\n", p.max_cd(), p.multiplier);
  out << line;
  out << "  tilt              " << detail::to_valid_utf8(p.tilt) << "\n";
  std::snprintf(line, sizeof line, "  luminous opening  %g x %g x %g m (width x length x height)\n",
                p.luminous_opening_m.width, p.luminous_opening_m.length, p.luminous_opening_m.height);
  out << line;
  for (const auto& w : p.warnings) out << "  warning: " << detail::to_valid_utf8(w) << "\n";
  return out.str();
}

}  // namespace luxgrid
