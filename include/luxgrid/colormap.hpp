#pragma once
/// \file colormap.hpp
/// The false-colour scale of luxgrid's images (result PNGs and the viewer): a viridis-like,
/// perceptually ordered colour map (dark violet -> blue -> green -> yellow, luminance rising
/// monotonically) and the "nice" illuminance scale shared by every image of a result set.

#include <cstdint>
#include <vector>

namespace luxgrid {

struct Results;

struct Rgb8 {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Colour of t in [0, 1] (clamped; NaN gives mid grey), one of 256 levels. Piecewise-linear in
/// sRGB between nine anchor colours of the viridis map; relative luminance never decreases
/// with t (and rises from 0.014 to 0.79 over the range).
Rgb8 viridis(double t);

/// Name written to summary.json "color_scale.map".
inline constexpr const char* k_colormap_name = "viridis";

/// The illuminance scale of every image: 0 lx to a rounded maximum, with tick marks.
struct ColorScale {
  double min_lux = 0.0;
  double max_lux = 1.0;    ///< >= the largest value shown, a multiple of tick_step
  double tick_step = 0.2;  ///< 1, 2, 2.5 or 5 times a power of ten; 3 to 6 intervals
  int tick_decimals = 1;   ///< decimals needed to print every tick exactly

  /// t in [0, 1] for an illuminance (clamped).
  double normalise(double lux) const;
  std::vector<double> ticks() const;  ///< min_lux, min_lux + step, ..., max_lux
};

/// Scale from 0 to a nice value >= max_lux (a non-positive or non-finite maximum gives 0..1).
ColorScale make_color_scale(double max_lux);

/// The scale of a result set's images: 0 to a nice value at or above the largest finite total
/// illuminance of any face or the working plane (the PNGs, summary.json and the viewer).
ColorScale make_color_scale(const Results& results);

}  // namespace luxgrid
