#include "viewer/color_scale.hpp"

#include <sstream>

namespace luxgrid::viewer {

std::array<float, 3> viridis(double t) {
  const Rgb8 c = luxgrid::viridis(t);
  return {c.r / 255.0f, c.g / 255.0f, c.b / 255.0f};
}

std::string viridis_glsl() {
  std::ostringstream s;
  s << "const vec3 k_viridis[256] = vec3[](\n";
  for (int i = 0; i < 256; ++i) {
    const Rgb8 c = luxgrid::viridis(i / 255.0);
    s << "  vec3(" << int(c.r) << ".0, " << int(c.g) << ".0, " << int(c.b) << ".0) / 255.0" << (i < 255 ? ",\n" : ");\n");
  }
  s << "vec3 lg_viridis(float t) {\n"
       "  return k_viridis[int(floor(clamp(t, 0.0, 1.0) * 255.0 + 0.5))];\n"
       "}\n";
  return s.str();
}

}  // namespace luxgrid::viewer
