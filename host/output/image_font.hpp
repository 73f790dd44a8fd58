#pragma once
// A tiny RGB canvas with a built-in 5x7 bitmap font (no font files: CI machines have none).
// Text is UTF-8; besides printable ASCII the font has the arrows → ← ↑ ↓ and ². Characters
// without a glyph are drawn as '?'.
#include "host/output/colormap.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace luxgrid::detail {

class Canvas {
 public:
  Canvas(int width, int height, Rgb8 background);
  int width() const { return width_; }
  int height() const { return height_; }
  /// Interleaved RGB, rows top to bottom.
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }

  void set(int x, int y, Rgb8 c);  ///< ignored outside the canvas
  void fill_rect(int x, int y, int w, int h, Rgb8 c);
  void frame_rect(int x, int y, int w, int h, Rgb8 c);  ///< 1-pixel outline
  /// An axis-parallel arrow from (x0, y0) to its tip (x1, y1): a shaft `thickness` pixels wide
  /// and a triangular head. Diagonal arrows are not supported (drawn as nothing).
  void draw_arrow(int x0, int y0, int x1, int y1, int thickness, Rgb8 c);
  /// Draws `text` with its top-left corner at (x, y), each font pixel a scale x scale block.
  void draw_text(int x, int y, const std::string& text, int scale, Rgb8 c);

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

/// Font metrics in font pixels: every glyph advances 6 columns (5 + 1 gap); a line is 9 rows
/// (7 above the baseline, 2 for descenders).
inline constexpr int k_glyph_advance = 6;
inline constexpr int k_glyph_height = 9;

/// Width in canvas pixels of `text` drawn at `scale` (no trailing gap).
int text_width(const std::string& text, int scale);
/// Height in canvas pixels of one line at `scale`.
inline int text_height(int scale) { return k_glyph_height * scale; }

}  // namespace luxgrid::detail
