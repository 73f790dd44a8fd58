// Photometric types A and B, resampled onto a type-C grid.
//
// Frame (docs/photometry.md, "Types A and B"): H is the latitude and V the longitude, as in
// Radiance's source model. The photometric axis H = V = 0 is the luminaire's aiming axis, -z
// (gamma = 0) in the luminaire frame, as in CIE 121 / EN 13032-1 and in the LM-75 conversion
//   type B:  tan V = cos C tan gamma,  sin H = sin C sin gamma
// so a type-B direction is d = (cos H sin V, sin H, -cos H cos V): V turns about the
// luminaire's y axis (positive towards C = 0), H leans towards +y (C = 90). Type A is type B
// turned 90 degrees counter-clockwise about z: d = (-sin H, cos H sin V, -cos H cos V).
// A table covers only the angles it lists; outside them the intensity is 0.
#include <algorithm>
#include <cmath>

#include "photometry/model_build.hpp"

namespace luxgrid::detail {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRangeTolerance = 1e-7;
/// Resampling step of the type-C grid, in degrees.
constexpr double kStepDeg = 0.5;
/// Nodes this close to each multiple of 90 degrees keep the edge of a table's coverage (which
/// falls on C = 90/270 or gamma = 90 for the usual tables) from smearing over a whole step.
constexpr double kEdgeDeg = 0.01;

std::vector<double> grid(double end_deg) {
  std::vector<double> out;
  const int steps = static_cast<int>(std::lround(end_deg / kStepDeg));
  for (int i = 0; i <= steps; ++i) {
    const double a = i * kStepDeg;
    const bool quarter = std::fmod(a, 90.0) == 0.0;
    if (quarter && a > 0.0) out.push_back(a - kEdgeDeg);
    out.push_back(a);
    if (quarter && a < end_deg) out.push_back(a + kEdgeDeg);
  }
  return out;
}

class TableAB {
 public:
  TableAB(const std::vector<double>& h, const std::vector<double>& v,
          const std::vector<double>& values)
      : h_(h), v_(v), values_(values), lateral_(h.size() > 1 && h.front() == 0.0) {}

  bool lateral() const { return lateral_; }

  double at(double h_deg, double v_deg) const {
    if (lateral_) h_deg = std::fabs(h_deg);
    double th = 0.0;
    double tv = 0.0;
    std::size_t ih = 0;
    std::size_t iv = 0;
    if (!locate(h_, h_deg, ih, th) || !locate(v_, v_deg, iv, tv)) return 0.0;
    const std::size_t nv = v_.size();
    const auto value = [&](std::size_t a, std::size_t b) { return values_[a * nv + b]; };
    if (h_.size() == 1) {
      return (1.0 - tv) * value(0, iv) + tv * value(0, iv + 1);
    }
    return (1.0 - th) * ((1.0 - tv) * value(ih, iv) + tv * value(ih, iv + 1)) +
           th * ((1.0 - tv) * value(ih + 1, iv) + tv * value(ih + 1, iv + 1));
  }

 private:
  static bool locate(const std::vector<double>& grid, double x, std::size_t& i, double& t) {
    if (x < grid.front() - kRangeTolerance || x > grid.back() + kRangeTolerance) return false;
    if (grid.size() == 1) {
      i = 0;
      t = 0.0;
      return true;
    }
    x = std::clamp(x, grid.front(), grid.back());
    const auto it = std::upper_bound(grid.begin(), grid.end(), x);
    std::size_t k = it == grid.begin() ? 0 : static_cast<std::size_t>(it - grid.begin()) - 1;
    if (k > grid.size() - 2) k = grid.size() - 2;
    i = k;
    t = std::clamp((x - grid[k]) / (grid[k + 1] - grid[k]), 0.0, 1.0);
    return true;
  }

  const std::vector<double>& h_;
  const std::vector<double>& v_;
  const std::vector<double>& values_;
  bool lateral_;
};
}  // namespace

Symmetry convert_type_ab(Photometry& p, char type, const std::vector<double>& h,
                         const std::vector<double>& v, const std::vector<double>& values) {
  const TableAB table(h, v, values);
  p.c_deg = grid(360.0);
  p.gamma_deg = grid(180.0);
  // The resampled grid covers the whole sphere and holds the table's zeros itself (with the
  // 0.01 degree cells at the coverage edges), so nothing is cut.
  p.measured_gamma_deg = {0.0, 180.0};
  const std::size_t ng = p.gamma_deg.size();
  p.candela.assign(p.c_deg.size() * ng, 0.0);
  for (std::size_t ic = 0; ic < p.c_deg.size(); ++ic) {
    const double c = p.c_deg[ic] * kDegToRad;
    for (std::size_t ig = 0; ig < ng; ++ig) {
      const double g = p.gamma_deg[ig] * kDegToRad;
      const double x = std::sin(g) * std::cos(c);
      const double y = std::sin(g) * std::sin(c);
      const double z = -std::cos(g);
      // Coordinates in the type-B frame (for type A, undo the 90-degree turn first).
      const double bx = type == 'A' ? y : x;
      const double by = type == 'A' ? -x : y;
      const double h_deg = std::asin(std::clamp(by, -1.0, 1.0)) / kDegToRad;
      const double v_deg = std::atan2(bx, -z) / kDegToRad;
      p.candela[ic * ng + ig] = table.at(h_deg, v_deg);
    }
  }
  // Keep the seam exact: C = 360 is C = 0.
  for (std::size_t ig = 0; ig < ng; ++ig) {
    p.candela[(p.c_deg.size() - 1) * ng + ig] = p.candela[ig];
  }
  return table.lateral() ? Symmetry::c0_c180 : Symmetry::none;
}

}  // namespace luxgrid::detail
