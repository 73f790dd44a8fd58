#pragma once
// The false-colour scale of the viewer: the same viridis-like map and the same "nice" 0..max
// illuminance scale as the result PNGs (docs/viewer.md, "Colour map"). The viewer may use only
// the public API, so this re-implements the rule from the same nine anchor colours; the GLSL
// function is generated from this table, so the legend (drawn on the CPU) and the faces (drawn
// by the fragment shader) share one definition.
#include <array>
#include <string>
#include <vector>

namespace luxgrid::viewer {

/// Nine equally spaced anchors (t = 0, 1/8, ..., 1) of viridis, in 8-bit sRGB; the colour is
/// piecewise linear between them, quantised to 256 levels as in the PNGs.
inline constexpr std::array<std::array<int, 3>, 9> k_viridis_anchors = {{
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

/// sRGB colour of t in [0, 1] (clamped), each channel in [0, 1].
std::array<float, 3> viridis(double t);

/// GLSL source of `vec3 lg_viridis(float t)` built from k_viridis_anchors.
std::string viridis_glsl();

/// 0 lx to a rounded maximum >= the largest value, with 3 to 6 intervals of 1, 2, 2.5 or 5
/// times a power of ten (the rule of the result PNGs).
struct ColorScale {
  double min_lux = 0.0;
  double max_lux = 1.0;
  double tick_step = 0.2;
  int tick_decimals = 1;

  double normalise(double lux) const;
  std::vector<double> ticks() const;
};

/// A non-positive or non-finite maximum gives 0..1 lx.
ColorScale make_color_scale(double max_lux);

}  // namespace luxgrid::viewer
