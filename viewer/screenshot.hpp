#pragma once
// `--screenshot`: the default framebuffer's back buffer, read after glFinish, written as an
// 8-bit RGB PNG through OpenImageIO (rows flipped: GL's first row is the bottom one).
#include <string>

namespace luxgrid::viewer {

/// Reads the back buffer (call before swapping) and writes it to `path`. Throws RuntimeError
/// when the file cannot be written.
void write_back_buffer_png(const std::string& path, int width, int height);

}  // namespace luxgrid::viewer
