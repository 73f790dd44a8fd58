// EN 12464-1 design checks (host/engine/design_checks.hpp; docs/glare.md).
#include "host/engine/design_checks.hpp"

#include <luxgrid/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "host/direct/luminaire_frame.hpp"
#include "host/direct/ugr.hpp"
#include "host/scene/probe.hpp"

namespace luxgrid::detail {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

// EN 12464-1's general requirements on walls and ceiling (contract).
constexpr double k_walls_min_em = 50.0, k_ceiling_min_em = 30.0, k_walls_ceiling_min_u0 = 0.10;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

struct Stats {
  double mean = 0.0, min = 0.0, max = 0.0, u0 = 0.0;
  int count = 0;
};
// Mean, min, max and Emin / Emean of the finite values (the points are equal cells).
Stats stats_of(const std::vector<double>& v) {
  Stats s;
  double sum = 0.0, mn = std::numeric_limits<double>::infinity(), mx = -mn;
  for (double x : v) {
    if (!std::isfinite(x)) continue;
    sum += x;
    mn = std::min(mn, x);
    mx = std::max(mx, x);
    ++s.count;
  }
  if (s.count == 0) return s;
  s.mean = sum / s.count;
  s.min = mn;
  s.max = mx;
  s.u0 = s.mean > 0.0 ? s.min / s.mean : 0.0;
  return s;
}

Vec3 centroid_of(const OpeningModel& m) {
  Vec3 c{0, 0, 0};
  double a = 0.0;
  for (const OpeningPart& p : m.parts) {
    for (std::size_t k = 0; k < 3; ++k) c[k] += p.area * p.centre[k];
    a += p.area;
  }
  if (a > 0.0)
    for (double& x : c) x /= a;
  return c;
}

// Mean (area-weighted) and minimum of a room face's cells that an obstacle does not cover: a
// cabinet against a wall hides the wall behind it, which EN 12464-1's wall figures do not
// count (its cells hold no light and would make every U0 zero).
struct FaceFigures {
  double sum = 0.0, area = 0.0, min = std::numeric_limits<double>::infinity();
};
void add_uncovered(const Scene& scene, const FaceResult& f, FaceFigures& out) {
  const FaceGrid& g = f.grid;
  for (int iv = 0; iv < g.nv; ++iv)
    for (int iu = 0; iu < g.nu; ++iu) {
      const std::size_t i = static_cast<std::size_t>(iv) * static_cast<std::size_t>(g.nu) + static_cast<std::size_t>(iu);
      if (!f.present(i)) continue;
      Vec3 c = g.texel_centre(iu, iv);
      if (!f.centroid_uv.empty())
        for (std::size_t k = 0; k < 3; ++k) c[k] = g.origin[k] + f.centroid_uv[i][0] * g.u_axis[k] + f.centroid_uv[i][1] * g.v_axis[k];
      // 1 mm into the room: a box standing flat against the face contains that point.
      for (std::size_t k = 0; k < 3; ++k) c[k] += 1e-3 * g.normal[k];
      if (inside_an_obstacle(scene, c)) continue;
      const double e = f.total_lux(i), a = f.area_of(i);
      out.sum += e * a;
      out.area += a;
      out.min = std::min(out.min, e);
    }
}

ComplianceItem minimum(std::string item, double required, double achieved) {
  // Compared at the precision printed (one decimal for lux, two for ratios) would hide a
  // shortfall; the raw value decides.
  return {std::move(item), ">=", required, achieved, achieved >= required, ""};
}

}  // namespace

std::vector<double> observer_azimuths(const Observer& observer) {
  if (observer.view_azimuth_deg) return {*observer.view_azimuth_deg};
  std::vector<double> a;
  for (int k = 0; k < 24; ++k) a.push_back(15.0 * k);
  return a;
}

DesignChecks::DesignChecks(const Scene& scene) {
  const auto add = [&](const Sensor& s) {
    probes_.push_back(s);
    return static_cast<long>(probes_.size() - 1);
  };
  for (const CalculationArea& a : scene.areas) {
    AreaProbes ap;
    ap.grid = area_grid(scene, a);
    ap.first_e = probes_.size();
    for (const Vec2& p : ap.grid.points) add(planar_probe({p[0], p[1], a.height}, {0, 0, 1}));
    for (const Vec2& p : ap.grid.points) {
      const Vec3 q{p[0], p[1], a.ez_height};
      const bool hidden = inside_an_obstacle(scene, q);
      ap.ez.push_back(hidden ? -1 : add(cylindrical_probe(q)));
      ap.eh.push_back(hidden ? -1 : add(planar_probe(q, {0, 0, 1})));
    }
    if (a.task) ap.surrounding = surrounding_grid(scene, a);
    ap.first_s = probes_.size();
    for (const Vec2& p : ap.surrounding.points) add(planar_probe({p[0], p[1], a.height}, {0, 0, 1}));
    areas_.push_back(std::move(ap));
  }
  for (const Observer& o : scene.observers) {
    ObserverProbes op;
    op.azimuths = observer_azimuths(o);
    op.first = probes_.size();
    for (double az : op.azimuths) {
      const double t = az * k_pi / 180.0;
      add(planar_probe(o.position, {std::cos(t), std::sin(t), 0.0}));
    }
    observers_.push_back(std::move(op));
  }
  if (!scene.observers.empty()) {
    for (const LuminaireSpec& l : scene.luminaires) {
      openings_.push_back(opening_model(luminous_opening_shape(*l.photometry)));
      opening_centre_.push_back(centroid_of(openings_.back()));
    }
    occluded_ = !scene.is_empty_box();
    if (occluded_) occluders_ = make_occluders(scene);
  }
}

ObserverResult DesignChecks::glare(const Scene& scene, std::size_t oi, const std::vector<double>& indirect_lux) const {
  const Observer& obs = scene.observers[oi];
  const ObserverProbes& op = observers_[oi];
  ObserverResult r;
  r.name = obs.name;
  r.position = obs.position;
  r.all_azimuths = !obs.view_azimuth_deg;
  const Vec3& eye = obs.position;
  std::vector<std::string> pointless;  // luminaires without a luminous area, reported once
  for (std::size_t i = 0; i < scene.luminaires.size(); ++i)
    if (openings_[i].is_point())
      pointless.push_back("luminaire " + std::to_string(i) + " (" + scene.luminaires[i].photometry_path +
                          ") has no luminous area in its file: UGR leaves it out");

  bool first = true;
  double worst = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < op.azimuths.size(); ++k) {
    const double az = op.azimuths[k];
    const double t = az * k_pi / 180.0;
    const Vec3 v{std::cos(t), std::sin(t), 0.0};  // line of sight
    const Vec3 w{v[1], -v[0], 0.0};               // v x up: the lateral axis (only |T| is used)
    std::vector<UgrTerm> terms;
    std::vector<std::string> hidden;
    double sum = 0.0;
    for (std::size_t i = 0; i < scene.luminaires.size(); ++i) {
      if (openings_[i].is_point()) continue;
      const LuminaireSpec& l = scene.luminaires[i];
      const Mat3 rot = rotation_matrix(l.rotation_deg);
      const Vec3 c = to_room(rot, opening_centre_[i]);
      const Vec3 centre{l.position[0] + c[0], l.position[1] + c[1], l.position[2] + c[2]};
      const Vec3 d{centre[0] - eye[0], centre[1] - eye[1], centre[2] - eye[2]};
      const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const double ahead = d[0] * v[0] + d[1] * v[1];  // R
      const double above = d[2];                        // H
      const double lateral = std::fabs(d[0] * w[0] + d[1] * w[1]);
      if (!(ahead > 0.0) || above < 0.0 || !(dist > 0.0)) continue;  // behind or below the line of sight
      const std::optional<double> p = guth_position_index(above / ahead, lateral / ahead);
      if (!p) continue;  // outside the field of CIE 117's table
      if (occluded_ && occluders_.blocked(eye, centre)) {
        hidden.push_back(std::to_string(i));
        continue;
      }
      const Vec3 toward_eye = to_local(rot, {-d[0] / dist, -d[1] / dist, -d[2] / dist});
      const std::array<double, 2> cg = photometric_angles_deg(toward_eye);
      const double intensity = luminaire_candela_scale(l) * l.photometry->intensity_cd(cg[0], cg[1]);
      const double projected = projected_luminous_area(openings_[i], toward_eye);
      if (!(intensity > 0.0) || !(projected > 0.0)) continue;
      UgrTerm term;
      term.luminaire = static_cast<int>(i);
      term.luminance_cd_m2 = intensity / projected;
      term.solid_angle_sr = projected / (dist * dist);
      term.position_index = *p;
      term.term = term.luminance_cd_m2 * term.luminance_cd_m2 * term.solid_angle_sr / (*p * *p);
      if (term.solid_angle_sr < k_ugr_min_solid_angle_sr || term.solid_angle_sr > k_ugr_max_solid_angle_sr)
        term.warning = "solid angle " + fixed(term.solid_angle_sr, 5) +
                       " sr lies outside UGR's range 0.0003 to 0.1 sr: counted, but the formula is not validated there";
      sum += term.term;
      terms.push_back(std::move(term));
    }
    // The background: the indirect illuminance on the vertical plane facing the line of sight,
    // as for a new installation (the probes are maintained values).
    const double mf = scene.maintenance_factor;
    const double e_ind = indirect_lux[op.first + k] / mf;
    const double lb = e_ind / k_pi;
    std::optional<double> ugr;
    if (sum > 0.0 && lb > 0.0) ugr = ugr_from_sum(sum, lb);
    r.azimuths.push_back({az, ugr});
    const double rank = ugr ? *ugr : (sum > 0.0 ? std::numeric_limits<double>::infinity() : -1e300);
    if (first || rank > worst) {
      first = false;
      worst = rank;
      r.ugr = ugr;
      r.azimuth_deg = az;
      r.background_cd_m2 = lb;
      r.terms = std::move(terms);
      r.warnings = pointless;
      if (!hidden.empty()) {
        std::string list;
        for (const std::string& h : hidden) list += (list.empty() ? "" : ", ") + h;
        r.warnings.push_back("luminaires hidden from the eye by an obstacle or a wall, not counted: " + list);
      }
      if (sum > 0.0 && !(lb > 0.0))
        r.warnings.push_back("no indirect light reaches the eye (Lb = 0): UGR is unbounded");
      for (const UgrTerm& tm : r.terms)
        if (!tm.warning.empty()) r.warnings.push_back("luminaire " + std::to_string(tm.luminaire) + ": " + tm.warning);
    }
  }
  return r;
}

void DesignChecks::evaluate(const Scene& scene, const std::vector<double>& direct_lux,
                            const std::vector<double>& indirect_lux, Results& res) const {
  const auto total = [&](long i) { return i < 0 ? k_nan : direct_lux[static_cast<std::size_t>(i)] + indirect_lux[static_cast<std::size_t>(i)]; };
  res.areas.clear();
  res.observers.clear();
  res.compliance.clear();
  for (std::size_t o = 0; o < scene.observers.size(); ++o) res.observers.push_back(glare(scene, o, indirect_lux));

  for (std::size_t ai = 0; ai < scene.areas.size(); ++ai) {
    const CalculationArea& a = scene.areas[ai];
    const AreaProbes& ap = areas_[ai];
    AreaResult r;
    r.name = a.name;
    r.task = a.task;
    r.height = a.height;
    r.ez_height = a.ez_height;
    r.nx = ap.grid.nx;
    r.ny = ap.grid.ny;
    r.spacing_m = ap.grid.spacing_m;
    r.dx = ap.grid.dx;
    r.dy = ap.grid.dy;
    r.points = ap.grid.points;
    std::vector<double> ratio;
    for (std::size_t k = 0; k < ap.grid.points.size(); ++k) {
      r.E_lux.push_back(total(static_cast<long>(ap.first_e + k)));
      r.Ez_lux.push_back(total(ap.ez[k]));
      r.Eh_lux.push_back(total(ap.eh[k]));
      ratio.push_back(r.Eh_lux.back() > 0.0 ? r.Ez_lux.back() / r.Eh_lux.back() : k_nan);
    }
    const Stats e = stats_of(r.E_lux), z = stats_of(r.Ez_lux), m = stats_of(ratio);
    r.Em = e.mean;
    r.Emin = e.min;
    r.Emax = e.max;
    r.U0 = e.u0;
    r.Ez = z.mean;
    r.Ez_min = z.min;
    r.U0z = z.u0;
    r.modelling = m.mean;
    if (a.task && !ap.surrounding.points.empty()) {
      AreaResult::Surrounding& s = r.surrounding;
      s.present = true;
      s.points = ap.surrounding.points;
      s.nx = ap.surrounding.nx;
      s.ny = ap.surrounding.ny;
      s.spacing_m = ap.surrounding.spacing_m;
      for (std::size_t k = 0; k < s.points.size(); ++k) s.E_lux.push_back(total(static_cast<long>(ap.first_s + k)));
      const Stats st = stats_of(s.E_lux);
      s.Em = st.mean;
      s.U0 = st.u0;
      if (a.requirements.Em) s.required_Em = surrounding_required_em(*a.requirements.Em);
      s.required_U0 = k_surrounding_required_u0;
    }

    // Compliance items of this area, in the contract's order.
    const AreaRequirements& q = a.requirements;
    if (q.Em) res.compliance.push_back(minimum(a.name + ".Em", *q.Em, r.Em));
    if (q.U0) res.compliance.push_back(minimum(a.name + ".U0", *q.U0, r.U0));
    if (q.UGR_L) {
      // The observers whose eye lies over the area's outline, else all of them.
      const std::vector<Vec2> polygon = a.polygon();
      std::vector<const ObserverResult*> over, all;
      for (const ObserverResult& o : res.observers) {
        all.push_back(&o);
        const Vec2 xy{o.position[0], o.position[1]};
        if (point_in_polygon(polygon, xy) || distance_to_polygon_boundary(polygon, xy) == 0.0) over.push_back(&o);
      }
      const std::vector<const ObserverResult*>& chosen = over.empty() ? all : over;
      ComplianceItem c{a.name + ".UGR_L", "<=", *q.UGR_L, std::nullopt, false, ""};
      if (chosen.empty()) {
        c.note = "no observer in the scene: UGR not evaluated";
      } else {
        bool unbounded = false;
        std::string worst;
        for (const ObserverResult* o : chosen) {
          if (!o->ugr) {
            unbounded = unbounded || !o->terms.empty();
            continue;
          }
          if (!c.achieved || *o->ugr > *c.achieved) {
            c.achieved = *o->ugr;
            worst = o->name;
          }
        }
        if (unbounded) {
          c.achieved.reset();
          c.note = "an observer sees luminaires with no background luminance";
        } else if (!c.achieved) {
          c.pass = true;
          c.note = "no luminaire in any observer's field of view";
        } else {
          c.pass = *c.achieved <= c.required;
          c.note = "observer " + worst + (over.empty() ? " (no observer over the area: all observers)" : "");
        }
      }
      res.compliance.push_back(std::move(c));
    }
    if (q.Ez) res.compliance.push_back(minimum(a.name + ".Ez", *q.Ez, r.Ez));
    if (q.U0z) res.compliance.push_back(minimum(a.name + ".U0z", *q.U0z, r.U0z));
    if (r.surrounding.present && r.surrounding.required_Em) {
      res.compliance.push_back(minimum(a.name + ".surrounding.Em", *r.surrounding.required_Em, r.surrounding.Em));
      res.compliance.push_back(minimum(a.name + ".surrounding.U0", r.surrounding.required_U0, r.surrounding.U0));
    }
    res.areas.push_back(std::move(r));
  }

  if (scene.walls_ceiling_check) {
    // Over the room's wall faces together (area-weighted) and over the ceiling face, leaving
    // out the cells obstacles cover.
    FaceFigures walls, ceiling;
    for (const FaceResult& f : res.faces) {
      const std::string& name = f.grid.name;
      if (name == "ceiling") add_uncovered(scene, f, ceiling);
      if (name.rfind("wall_", 0) == 0) add_uncovered(scene, f, walls);
    }
    const auto item = [&](const char* name, const FaceFigures& x, double min_em) {
      const double em = x.area > 0.0 ? x.sum / x.area : 0.0;
      res.compliance.push_back(minimum(std::string(name) + ".Em", min_em, em));
      res.compliance.push_back(minimum(std::string(name) + ".U0", k_walls_ceiling_min_u0, em > 0.0 ? x.min / em : 0.0));
    };
    item("walls", walls, k_walls_min_em);
    item("ceiling", ceiling, k_ceiling_min_em);
  }
}

}  // namespace luxgrid::detail
