#include "viewer/screenshot.hpp"

#include <luxgrid/error.hpp>

#include <epoxy/gl.h>
#include <OpenImageIO/imageio.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace luxgrid::viewer {

void write_back_buffer_png(const std::string& path, int width, int height) {
  glFinish();
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadBuffer(GL_BACK);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    throw RuntimeError("viewer: glReadPixels failed (GL error " + std::to_string(e) + ")");
  }
  const std::size_t row = static_cast<std::size_t>(width) * 3;
  std::vector<std::uint8_t> flipped(pixels.size());
  for (int y = 0; y < height; ++y) {
    std::memcpy(flipped.data() + static_cast<std::size_t>(y) * row,
                pixels.data() + static_cast<std::size_t>(height - 1 - y) * row, row);
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw RuntimeError("cannot write screenshot " + path + ": " + OIIO::geterror());
  const OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, flipped.data()) || !out->close()) {
    throw RuntimeError("cannot write screenshot " + path + ": " + out->geterror());
  }
}

}  // namespace luxgrid::viewer
