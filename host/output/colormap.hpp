#pragma once
// Number formatting for the result images; the colour map and scale themselves are public.
#include <luxgrid/colormap.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace luxgrid::detail {

// The colour map and scale are public (include/luxgrid/colormap.hpp): the viewer uses them too.
using luxgrid::ColorScale;
using luxgrid::k_colormap_name;
using luxgrid::make_color_scale;
using luxgrid::Rgb8;
using luxgrid::viridis;

/// `value` with `decimals` digits after the point, locale-independent ("-" for negatives).
std::string format_fixed(double value, int decimals);

/// `value` with at most `max_decimals` decimals and trailing zeros removed ("0.85", "6", "2.5").
std::string format_short(double value, int max_decimals = 2);

}  // namespace luxgrid::detail
