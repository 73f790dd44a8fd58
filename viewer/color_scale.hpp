#pragma once
// The viewer's false colour: the public colour map and scale of the result PNGs
// (include/luxgrid/colormap.hpp), as floats for ImGui and as a GLSL table for the faces, so the
// legend, the faces and the PNGs share one definition.
#include <luxgrid/colormap.hpp>

#include <array>
#include <string>

namespace luxgrid::viewer {

using luxgrid::ColorScale;
using luxgrid::make_color_scale;

/// luxgrid::viridis(t) with each channel in [0, 1].
std::array<float, 3> viridis(double t);

/// GLSL source of `vec3 lg_viridis(float t)`: the 256 levels of luxgrid::viridis as a table.
std::string viridis_glsl();

}  // namespace luxgrid::viewer
