// The type-C model: symmetry expansion, the unmeasured gamma range, bilinear lookup.
#include <algorithm>
#include <cmath>

#include "photometry/model_build.hpp"

namespace luxgrid {

namespace detail {

namespace {
constexpr double kAngleTolerance = 1e-6;

bool near(double a, double b) { return std::fabs(a - b) <= kAngleTolerance; }

/// One output C plane: a blend of stored planes a and b (weight wb on b).
struct PlaneSource {
  double angle;
  int a;
  int b;
  double wb;
};

/// One output gamma row: a stored row, or -1 for a row of 0 cd.
struct RowSource {
  double angle;
  int index;
};

std::vector<PlaneSource> expand_planes(const std::vector<double>& c, Symmetry symmetry) {
  std::vector<PlaneSource> planes;
  auto add = [&planes](double angle, int index) {
    if (!planes.empty() && near(planes.back().angle, angle)) return;
    planes.push_back({angle, index, index, 0.0});
  };
  const int n = static_cast<int>(c.size());
  switch (symmetry) {
    case Symmetry::rotational:
      add(0.0, 0);
      add(360.0, 0);
      break;
    case Symmetry::quadrant:  // I(C) = I(180 - C) = I(180 + C) = I(360 - C)
      for (int i = 0; i < n; ++i) add(c[i], i);
      for (int i = n - 1; i >= 0; --i) add(180.0 - c[i], i);
      for (int i = 0; i < n; ++i) add(180.0 + c[i], i);
      for (int i = n - 1; i >= 0; --i) add(360.0 - c[i], i);
      break;
    case Symmetry::c0_c180:  // I(C) = I(360 - C)
      for (int i = 0; i < n; ++i) add(c[i], i);
      for (int i = n - 1; i >= 0; --i) add(360.0 - c[i], i);
      break;
    case Symmetry::c90_c270:  // mirror about the 90-270 plane: I(C) = I(180 - C) (mod 360)
      for (int i = n - 1; i >= 0; --i) {
        if (c[i] <= 180.0 + kAngleTolerance) add(180.0 - c[i], i);
      }
      for (int i = 0; i < n; ++i) add(c[i], i);
      for (int i = n - 1; i >= 0; --i) {
        if (c[i] >= 180.0 - kAngleTolerance) add(540.0 - c[i], i);
      }
      break;
    case Symmetry::none:
      for (int i = 0; i < n; ++i) add(c[i], i);
      break;
  }
  // Close the circle: C = 0 and C = 360 are the same direction.
  PlaneSource& front = planes.front();
  if (near(front.angle, 0.0)) {
    front.angle = 0.0;
    if (near(planes.back().angle, 360.0)) planes.pop_back();
  } else {
    PlaneSource zero{0.0, front.a, front.a, 0.0};
    const PlaneSource& back = planes.back();
    if (near(back.angle, 360.0)) {
      zero = {0.0, back.a, back.b, back.wb};
      planes.pop_back();
    } else if (back.a == back.b && front.a == front.b) {
      // Linear across the wrap interval [back - 360, front].
      const double span = front.angle - (back.angle - 360.0);
      zero = {0.0, back.a, front.a, (360.0 - back.angle) / span};
    }
    planes.insert(planes.begin(), zero);
  }
  PlaneSource last = planes.front();
  last.angle = 360.0;
  planes.push_back(last);
  return planes;
}

std::vector<RowSource> expand_rows(const std::vector<double>& g) {
  std::vector<RowSource> rows;
  const int n = static_cast<int>(g.size());
  // The range the file does not measure is 0 cd. The rows of 0 sit at 0 and 180 only, and the
  // lookup cuts at the measured ends (measured_gamma_deg), so no light is invented beyond the
  // last measured angle (docs/photometry.md, "The missing hemisphere").
  if (g.front() > kAngleTolerance) rows.push_back({0.0, -1});
  for (int i = 0; i < n; ++i) rows.push_back({g[i], i});
  if (near(rows.front().angle, 0.0)) rows.front().angle = 0.0;
  if (g.back() < 180.0 - kAngleTolerance) rows.push_back({180.0, -1});
  rows.back().angle = 180.0;
  return rows;
}
}  // namespace

const char* symmetry_name(Symmetry s) {
  switch (s) {
    case Symmetry::rotational: return "rotational";
    case Symmetry::quadrant: return "quadrant";
    case Symmetry::c0_c180: return "c0-c180";
    case Symmetry::c90_c270: return "c90-c270";
    case Symmetry::none: return "none";
  }
  return "none";
}

bool infer_c_symmetry(const std::vector<double>& c, Symmetry& symmetry, std::string& why) {
  if (c.empty()) {
    why = "no horizontal angles";
    return false;
  }
  const double first = c.front();
  const double last = c.back();
  if (first < -kAngleTolerance || last > 360.0 + kAngleTolerance) {
    why = "horizontal angles must lie in 0..360 for photometric type C (found " +
          format_number(first) + ".." + format_number(last) + ")";
    return false;
  }
  if (c.size() == 1) {
    symmetry = Symmetry::rotational;
  } else if (near(first, 0.0) && near(last, 90.0)) {
    symmetry = Symmetry::quadrant;
  } else if (near(first, 0.0) && near(last, 180.0)) {
    symmetry = Symmetry::c0_c180;
  } else if (near(first, 90.0) && near(last, 270.0)) {
    symmetry = Symmetry::c90_c270;
  } else if (last > 180.0 + kAngleTolerance && last - first < 360.0 + kAngleTolerance) {
    symmetry = Symmetry::none;
  } else {
    why = "horizontal angles " + format_number(first) + ".." + format_number(last) +
          " match no LM-63 layout (the last angle must be 0, 90, 180 or above 180; or 90..270)";
    return false;
  }
  return true;
}

void expand_type_c(Photometry& p, const std::vector<double>& c, const std::vector<double>& g,
                   const std::vector<double>& values, Symmetry symmetry) {
  const std::vector<PlaneSource> planes = expand_planes(c, symmetry);
  const std::vector<RowSource> rows = expand_rows(g);
  const std::size_t ng = g.size();
  p.c_deg.clear();
  p.gamma_deg.clear();
  for (const auto& plane : planes) p.c_deg.push_back(plane.angle);
  for (const auto& row : rows) p.gamma_deg.push_back(row.angle);
  // The measured ends after the snapping above, so that both are exact nodes of gamma_deg.
  const auto first = std::find_if(rows.begin(), rows.end(), [](const RowSource& r) { return r.index >= 0; });
  const auto last = std::find_if(rows.rbegin(), rows.rend(), [](const RowSource& r) { return r.index >= 0; });
  p.measured_gamma_deg = {first->angle, last->angle};
  p.candela.assign(planes.size() * rows.size(), 0.0);
  for (std::size_t ic = 0; ic < planes.size(); ++ic) {
    const PlaneSource& plane = planes[ic];
    for (std::size_t ig = 0; ig < rows.size(); ++ig) {
      if (rows[ig].index < 0) continue;
      const std::size_t row = static_cast<std::size_t>(rows[ig].index);
      const double va = values[static_cast<std::size_t>(plane.a) * ng + row];
      const double vb = values[static_cast<std::size_t>(plane.b) * ng + row];
      p.candela[ic * rows.size() + ig] = plane.wb == 0.0 ? va : (1.0 - plane.wb) * va + plane.wb * vb;
    }
  }
}

void clamp_negative_candela(std::vector<double>& values, std::vector<std::string>& warnings) {
  std::size_t negative = 0;
  double most_negative = 0.0;
  for (double& v : values) {
    if (v < 0.0) {
      ++negative;
      most_negative = std::min(most_negative, v);
      v = 0.0;
    }
  }
  if (negative > 0) {
    warnings.push_back(std::to_string(negative) + " negative candela value(s) (down to " +
                       format_number(most_negative) + ") set to 0");
  }
}

void check_declared_flux(Photometry& p, double integrated_lm) {
  if (p.rated_lumens && *p.rated_lumens > 0.0 && integrated_lm > 1.03 * *p.rated_lumens) {
    p.warnings.push_back("declared lumens disagree with the candela data: the table integrates to " +
                         format_number(std::round(integrated_lm * 10.0) / 10.0) + " lm, " +
                         format_number(std::round(integrated_lm / *p.rated_lumens * 1000.0) / 10.0) +
                         " % of the rated " + format_number(*p.rated_lumens) + " lm");
  }
}

}  // namespace detail

namespace {
/// Interval i and fraction t of x in the ascending grid v (x clamped to the grid).
void locate(const std::vector<double>& v, double x, std::size_t& i, double& t) {
  const auto it = std::upper_bound(v.begin(), v.end(), x);
  std::size_t k = it == v.begin() ? 0 : static_cast<std::size_t>(it - v.begin()) - 1;
  if (k > v.size() - 2) k = v.size() - 2;
  i = k;
  t = (x - v[k]) / (v[k + 1] - v[k]);
  t = std::clamp(t, 0.0, 1.0);
}
}  // namespace

double Photometry::intensity_cd(double c_value, double gamma_value) const {
  if (c_deg.size() < 2 || gamma_deg.size() < 2 ||
      candela.size() != c_deg.size() * gamma_deg.size()) {
    return 0.0;
  }
  double c = std::isfinite(c_value) ? std::fmod(c_value, 360.0) : 0.0;
  if (c < 0.0) c += 360.0;
  const double g = std::isnan(gamma_value) ? 0.0 : std::clamp(gamma_value, 0.0, 180.0);
  // No light outside the measured range, and no ramp into it: the file says nothing there.
  if (g < measured_gamma_deg[0] || g > measured_gamma_deg[1]) return 0.0;
  std::size_t ic = 0;
  std::size_t ig = 0;
  double tc = 0.0;
  double tg = 0.0;
  locate(c_deg, c, ic, tc);
  locate(gamma_deg, g, ig, tg);
  const std::size_t ng = gamma_deg.size();
  const double i00 = candela[ic * ng + ig];
  const double i01 = candela[ic * ng + ig + 1];
  const double i10 = candela[(ic + 1) * ng + ig];
  const double i11 = candela[(ic + 1) * ng + ig + 1];
  return (1.0 - tc) * ((1.0 - tg) * i00 + tg * i01) + tc * ((1.0 - tg) * i10 + tg * i11);
}

OpeningShape luminous_opening_shape(const Photometry& p) {
  const LuminousOpening& o = p.luminous_opening_m;
  OpeningShape s;
  double x = 0.0, y = 0.0;  // extents along the luminaire's x (C0) and y (C90)
  bool round = false;
  if (p.format == "EULUMDAT") {
    // Field 16 (stored as `length`) lies along C90, field 17 b1 (`width`) along C0; b1 = 0 is
    // a circular area of diameter `length`.
    round = o.width == 0.0 && o.length != 0.0;
    x = round ? std::fabs(o.length) : std::fabs(o.width);
    y = std::fabs(o.length);
  } else {
    // LM-63: `length` along C0, `width` along C90; a negative value is a round shape whose
    // diameter is its magnitude.
    round = o.width < 0.0 || o.length < 0.0;
    x = std::fabs(o.length);
    y = std::fabs(o.width);
    if (round) x = y = std::max(x, y);
  }
  s.height = std::fabs(o.height);
  s.side_heights = {s.height, s.height, s.height, s.height};
  if (o.other_side_heights && !round) {
    // EULUMDAT's luminous sides: the box is as tall as the tallest.
    for (std::size_t k = 0; k < 3; ++k) s.side_heights[k + 1] = std::fabs((*o.other_side_heights)[k]);
    for (double h : s.side_heights) s.height = std::max(s.height, h);
  }
  if (x == 0.0 && y == 0.0) {
    s.shape = s.height == 0.0 ? "point" : "cylinder";  // a vertical line source is a cylinder of no width
    return s;
  }
  s.length = x;
  s.width = y;
  s.shape = round ? (s.height == 0.0 ? "disk" : "cylinder") : (s.height == 0.0 ? "rectangle" : "box");
  return s;
}

double Photometry::max_cd() const {
  double m = 0.0;
  for (double v : candela) m = std::max(m, v);
  return m;
}

void scale_candela(Photometry& p, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) {
    throw InputError(p.file + ": candela scale factor must be a positive number, got " +
                     detail::format_number(factor));
  }
  for (double& v : p.candela) v *= factor;
}

Photometry photometry_from_table(std::vector<double> c_deg, std::vector<double> gamma_deg,
                                 std::vector<double> candela, std::string name) {
  const FileLocation where{name, 0};
  if (c_deg.empty() || gamma_deg.size() < 2) {
    throw_input_error(where, "a table needs at least one C angle and two gamma angles");
  }
  if (static_cast<long long>(c_deg.size()) > detail::kMaxAnglesPerAxis ||
      static_cast<long long>(gamma_deg.size()) > detail::kMaxAnglesPerAxis ||
      candela.size() != c_deg.size() * gamma_deg.size()) {
    throw_input_error(where, "table has " + std::to_string(candela.size()) + " candela values for " +
                                 std::to_string(c_deg.size()) + " C x " +
                                 std::to_string(gamma_deg.size()) + " gamma angles");
  }
  for (double v : c_deg) {
    if (!std::isfinite(v)) throw_input_error(where, "C angles must be finite");
  }
  for (double v : gamma_deg) {
    if (!std::isfinite(v) || v < 0.0 || v > 180.0) {
      throw_input_error(where, "gamma angles must lie in 0..180");
    }
  }
  for (double v : candela) {
    if (!std::isfinite(v)) throw_input_error(where, "candela values must be finite");
    if (v < 0.0) throw_input_error(where, "candela values must not be negative");
  }
  detail::require_ascending(c_deg, "C angles", name, [](std::size_t) { return 0; });
  detail::require_ascending(gamma_deg, "gamma angles", name, [](std::size_t) { return 0; });
  detail::Symmetry symmetry{};
  std::string why;
  if (!detail::infer_c_symmetry(c_deg, symmetry, why)) throw_input_error(where, why);

  Photometry p;
  p.file = name;
  p.format = "table";
  p.photometric_type = 'C';
  p.n_c = static_cast<int>(c_deg.size());
  p.n_gamma = static_cast<int>(gamma_deg.size());
  p.symmetry = detail::symmetry_name(symmetry);
  p.c_range_deg = {c_deg.front(), c_deg.back()};
  p.gamma_range_deg = {gamma_deg.front(), gamma_deg.back()};
  p.lumens_per_lamp.reset();
  p.rated_lumens.reset();
  detail::expand_type_c(p, c_deg, gamma_deg, candela, symmetry);
  return p;
}

}  // namespace luxgrid
