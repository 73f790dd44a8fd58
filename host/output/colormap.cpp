#include "host/output/colormap.hpp"

#include <luxgrid/results.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace luxgrid::detail {

namespace {

// Nine equally spaced anchor colours of viridis (t = 0, 1/8, ..., 1), sRGB.
// Relative luminance of the anchors: 0.014, 0.040, 0.083, 0.15, 0.22, 0.32, 0.46, 0.64, 0.79.
constexpr std::array<std::array<int, 3>, 9> k_anchors = {{
    {68, 1, 84},
    {71, 45, 123},
    {59, 82, 139},
    {44, 114, 142},
    {33, 144, 140},
    {39, 173, 129},
    {93, 200, 99},
    {170, 220, 50},
    {253, 231, 37},
}};

std::uint8_t to_u8(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

double srgb_to_linear(int c) {
  const double v = c / 255.0;
  return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
}

double luminance(const Rgb8& c) {
  return 0.2126 * srgb_to_linear(c.r) + 0.7152 * srgb_to_linear(c.g) + 0.0722 * srgb_to_linear(c.b);
}

Rgb8 interpolate(double t) {
  const double x = t * static_cast<double>(k_anchors.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(x), k_anchors.size() - 2);
  const double f = x - static_cast<double>(i);
  const auto& a = k_anchors[i];
  const auto& b = k_anchors[i + 1];
  return Rgb8{to_u8(a[0] + f * (b[0] - a[0])), to_u8(a[1] + f * (b[1] - a[1])), to_u8(a[2] + f * (b[2] - a[2]))};
}

/// 256 entries (8-bit output needs no more). Rounding each channel to 8 bits can make the
/// luminance dip by a hair where one channel falls while the others rise; such an entry keeps
/// the previous entry's value in its falling channels, so the luminance never decreases.
const std::array<Rgb8, 256>& viridis_lut_impl() {
  static const std::array<Rgb8, 256> table = [] {
    std::array<Rgb8, 256> t{};
    for (std::size_t k = 0; k < t.size(); ++k) {
      Rgb8 c = interpolate(static_cast<double>(k) / 255.0);
      if (k > 0 && luminance(c) < luminance(t[k - 1])) {
        const Rgb8& p = t[k - 1];
        c = Rgb8{std::max(c.r, p.r), std::max(c.g, p.g), std::max(c.b, p.b)};
      }
      t[k] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

const std::array<Rgb8, 256>& viridis_lut() { return viridis_lut_impl(); }

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  if (std::abs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;  // no "-0.0"
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  if (res.ec != std::errc()) return "?";
  return std::string(buf, res.ptr);
}

std::string format_short(double value, int max_decimals) {
  std::string s = format_fixed(value, max_decimals);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  return s;
}

}  // namespace luxgrid::detail

namespace luxgrid {

Rgb8 viridis(double t) {
  if (std::isnan(t)) return Rgb8{128, 128, 128};
  t = std::clamp(t, 0.0, 1.0);
  return detail::viridis_lut()[static_cast<std::size_t>(std::lround(t * 255.0))];
}

double ColorScale::normalise(double lux) const {
  if (std::isnan(lux)) return lux;
  const double span = max_lux - min_lux;
  if (!(span > 0.0)) return 0.0;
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
  if (!std::isfinite(max_lux) || max_lux <= 0.0) return s;  // 0..1 lx, step 0.2
  // The smallest step of the form {1, 2, 2.5, 5} x 10^k that covers max_lux in 6 intervals.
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

ColorScale make_color_scale(const Results& r) {
  double max_lux = 0.0;
  for (const FaceResult& f : r.faces) {
    const std::size_t n = std::min(f.direct_lux.size(), f.indirect_lux.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double e = f.total_lux(i);
      if (std::isfinite(e)) max_lux = std::max(max_lux, e);
    }
  }
  return make_color_scale(max_lux);
}


}  // namespace luxgrid
