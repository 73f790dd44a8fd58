// summary.json as an object (contract, "Results in OUTDIR"). Part of the core library:
// embedders and sweeps need the summary without the image stack of luxgrid::io.
#include <luxgrid/colormap.hpp>
#include <luxgrid/results.hpp>

#include <nlohmann/json.hpp>

#include <string>

namespace luxgrid {
namespace {

nlohmann::ordered_json summary_object(const Results& r, const ColorScale& scale) {
  using json = nlohmann::ordered_json;
  json j;
  j["format"] = "luxgrid-results/1";
  j["scene"] = r.scene_name;
  j["device"] = r.device;
  j["indirect"] = r.indirect_mode;
  json refl = json::object();
  for (const auto& [k, v] : r.reflectance_used) refl[k] = v;
  j["reflectance_used"] = refl;
  j["maintenance_factor"] = r.maintenance_factor;

  json surfaces = json::object();
  for (Surface s : k_all_surfaces) {
    const SurfaceResult& x = r.surface(s);
    surfaces[std::string(surface_name(s))] = {{"area_m2", x.area_m2},       {"direct_flux_lm", x.direct_flux_lm},
                                              {"total_flux_lm", x.total_flux_lm}, {"direct_lux", x.direct_lux},
                                              {"indirect_lux", x.indirect_lux},   {"mean_lux", x.mean_lux}};
  }
  j["surfaces"] = surfaces;

  const WorkplaneMetrics& w = r.workplane;
  j["workplane"] = {{"mean_lux", w.mean_lux},           {"min_lux", w.min_lux}, {"max_lux", w.max_lux},
                    {"uniformity_u0", w.uniformity_u0}, {"diversity_ud", w.diversity_ud}, {"nu", w.nu},
                    {"nv", w.nv}};

  json faces = json::object();
  for (const FaceResult& x : r.faces) {
    // A face whose cells are all whole has its grid's area and every cell present.
    const double area = x.whole() ? x.grid.area_m2() : x.area_m2;
    const std::size_t cells = x.whole() ? x.grid.texel_count() : x.cells;
    faces[x.grid.name] = {{"mean_lux", x.mean_lux}, {"min_lux", x.min_lux}, {"max_lux", x.max_lux},
                          {"nu", x.grid.nu},        {"nv", x.grid.nv},      {"cells", cells},
                          {"area_m2", area},        {"direct_flux_lm", x.direct_flux_lm}};
  }
  j["faces"] = faces;
  json obstacles = json::object();
  for (const auto& [name, face_names] : r.obstacles) obstacles[name] = face_names;
  j["obstacles"] = obstacles;
  json items = json::array();
  for (const LuminaireItem& l : r.luminaire_items) {
    items.push_back({{"photometry", l.photometry},
                     {"opening_m",
                      {{"shape", l.opening.shape}, {"length", l.opening.length}, {"width", l.opening.width},
                       {"height", l.opening.height}}},
                     {"point_source", l.point_source},
                     {"luminaire_lumens", l.luminaire_lumens},
                     {"warnings", l.warnings}});
  }
  j["luminaires"] = {{"count", r.luminaire_count}, {"luminaire_lumens", r.luminaire_lumens}, {"items", items}};
  j["utilance"] = r.utilance;

  json sensors = json::array();
  for (const SensorResult& s : r.sensors) {
    sensors.push_back({{"name", s.sensor.name},
                       {"position", s.sensor.position},
                       {"normal", s.sensor.normal},
                       {"direct_lux", s.direct_lux},
                       {"indirect_lux", s.indirect_lux},
                       {"lux", s.lux()}});
  }
  j["sensors"] = sensors;
  const auto optional = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  if (!r.areas.empty()) {
    json areas = json::object();
    for (const AreaResult& a : r.areas) {
      json o = {{"Em", a.Em},     {"Emin", a.Emin},     {"Emax", a.Emax},       {"U0", a.U0},
                {"Ez", a.Ez},     {"Ez_min", a.Ez_min}, {"U0z", a.U0z},         {"modelling", a.modelling},
                {"points", a.points.size()}, {"nx", a.nx}, {"ny", a.ny},         {"spacing_m", a.spacing_m},
                {"cell_m", {a.dx, a.dy}},    {"height", a.height},               {"ez_height", a.ez_height},
                {"kind", a.task ? "task" : "area"}};
      if (a.surrounding.present) {
        const AreaResult::Surrounding& s = a.surrounding;
        o["surrounding"] = {{"Em", s.Em},
                            {"U0", s.U0},
                            {"required_Em", optional(s.required_Em)},
                            {"required_U0", s.required_U0},
                            {"points", s.points.size()},
                            {"nx", s.nx},
                            {"ny", s.ny},
                            {"spacing_m", s.spacing_m}};
      }
      areas[a.name] = o;
    }
    j["areas"] = areas;
  }
  if (!r.observers.empty()) {
    json observers = json::object();
    for (const ObserverResult& o : r.observers) {
      json terms = json::array();
      for (const UgrTerm& t : o.terms) {
        json x = {{"luminaire", t.luminaire},
                  {"luminance_cd_m2", t.luminance_cd_m2},
                  {"solid_angle_sr", t.solid_angle_sr},
                  {"position_index", t.position_index},
                  {"term", t.term}};
        if (!t.warning.empty()) x["warning"] = t.warning;
        terms.push_back(std::move(x));
      }
      json azimuths = json::array();
      for (const auto& [az, ugr] : o.azimuths) azimuths.push_back({{"azimuth_deg", az}, {"UGR", optional(ugr)}});
      observers[o.name] = {{"UGR", optional(o.ugr)},
                           {"azimuth_deg", o.azimuth_deg},
                           {"Lb", o.background_cd_m2},
                           {"position", o.position},
                           {"all_azimuths", o.all_azimuths},
                           {"terms", terms},
                           {"azimuths", azimuths},
                           {"warnings", o.warnings}};
    }
    j["observers"] = observers;
  }
  if (!r.compliance.empty()) {
    json items = json::array();
    for (const ComplianceItem& c : r.compliance) {
      json x = {{"item", c.item}, {"required", c.required}, {"achieved", optional(c.achieved)}, {"pass", c.pass},
                {"relation", c.relation}};
      if (!c.note.empty()) x["note"] = c.note;
      items.push_back(std::move(x));
    }
    j["compliance"] = items;
  }
  const SolverReport& sr = r.solver;
  j["solver"] = {{"method", sr.method},
                 {"iterations", sr.iterations},
                 {"relative_residual", sr.relative_residual},
                 {"tolerance", sr.tolerance},
                 {"converged", sr.converged}};
  if (r.indirect_mode == "radiosity") {
    j["radiosity"] = {{"exchange", sr.exchange},
                      {"patches", sr.patches},
                      {"residual", sr.relative_residual},
                      {"iterations", sr.iterations},
                      {"solver_tolerance", sr.tolerance},
                      {"tolerance", sr.radiosity_tolerance}};
    if (sr.exchange == "hierarchical") j["radiosity"]["links"] = sr.links;
  }
  j["warnings"] = r.warnings;
  j["color_scale"] = {{"min_lux", scale.min_lux},
                      {"max_lux", scale.max_lux},
                      {"tick_step_lux", scale.tick_step},
                      {"map", k_colormap_name}};
  const StageTimings& t = r.timing;
  j["timing_ms"] = {{"total", t.total_ms},         {"upload", t.upload_ms},   {"direct_kernel", t.direct_kernel_ms},
                    {"reduction", t.reduction_ms}, {"sensors", t.sensors_ms}, {"readback", t.readback_ms},
                    {"solve", t.solve_ms},         {"indirect", t.indirect_ms}};
  return j;
}


}  // namespace

std::string results_summary_json(const Results& results) {
  return summary_object(results, make_color_scale(results)).dump(2) + "\n";
}

}  // namespace luxgrid
