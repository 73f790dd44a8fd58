#include "viewer/color_scale.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace luxgrid::viewer {

std::array<float, 3> viridis(double t) {
  if (std::isnan(t)) return {0.5f, 0.5f, 0.5f};
  t = std::round(std::clamp(t, 0.0, 1.0) * 255.0) / 255.0;  // the PNGs' 256 levels
  const double x = t * static_cast<double>(k_viridis_anchors.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), k_viridis_anchors.size() - 2);
  const double f = x - static_cast<double>(i);
  std::array<float, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double a = k_viridis_anchors[i][k], b = k_viridis_anchors[i + 1][k];
    c[k] = static_cast<float>(std::round(a + f * (b - a)) / 255.0);
  }
  return c;
}

std::string viridis_glsl() {
  std::ostringstream s;
  s << "const vec3 k_viridis[" << k_viridis_anchors.size() << "] = vec3[](\n";
  for (std::size_t i = 0; i < k_viridis_anchors.size(); ++i) {
    const auto& a = k_viridis_anchors[i];
    s << "  vec3(" << a[0] << ".0, " << a[1] << ".0, " << a[2] << ".0)" << (i + 1 < k_viridis_anchors.size() ? ",\n" : ");\n");
  }
  const int last = static_cast<int>(k_viridis_anchors.size()) - 1;
  s << "vec3 lg_viridis(float t) {\n"
       "  t = floor(clamp(t, 0.0, 1.0) * 255.0 + 0.5) / 255.0;\n"
       "  float x = t * " << last << ".0;\n"
       "  int i = min(int(x), " << last - 1 << ");\n"
       "  float f = x - float(i);\n"
       "  return floor(mix(k_viridis[i], k_viridis[i + 1], f) + 0.5) / 255.0;\n"
       "}\n";
  return s.str();
}

double ColorScale::normalise(double lux) const {
  const double span = max_lux - min_lux;
  if (!(span > 0.0) || std::isnan(lux)) return 0.0;
  return std::clamp((lux - min_lux) / span, 0.0, 1.0);
}

std::vector<double> ColorScale::ticks() const {
  std::vector<double> t;
  const long n = std::lround((max_lux - min_lux) / tick_step);
  for (long i = 0; i <= n; ++i) t.push_back(min_lux + static_cast<double>(i) * tick_step);
  return t;
}

ColorScale make_color_scale(double max_lux) {
  ColorScale s;
  if (!std::isfinite(max_lux) || max_lux <= 0.0) return s;
  // The smallest step {1, 2, 2.5, 5} x 10^k that covers max_lux in at most 6 intervals.
  const double target = max_lux / 6.0;
  double p = std::pow(10.0, std::floor(std::log10(target)));
  double step = 0.0;
  for (int guard = 0; guard < 4 && step == 0.0; ++guard, p *= 10.0) {
    for (double m : {1.0, 2.0, 2.5, 5.0}) {
      if (m * p >= target * (1.0 - 1e-12)) {
        step = m * p;
        break;
      }
    }
  }
  s.tick_step = step;
  s.max_lux = std::ceil(max_lux / step * (1.0 - 1e-12)) * step;
  if (s.max_lux < max_lux) s.max_lux += step;
  s.tick_decimals = 0;
  while (s.tick_decimals < 9) {
    const double scaled = step * std::pow(10.0, s.tick_decimals);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
    ++s.tick_decimals;
  }
  return s;
}

}  // namespace luxgrid::viewer
