#pragma once
// Image layout of the result grids (contract, "Results in OUTDIR": floor, ceiling and workplane
// as a plan seen from above, walls seen from inside the room with +z up) and the false-colour
// PNG with its legend.
#include "host/output/colormap.hpp"
#include "host/output/image_font.hpp"

#include <luxgrid/results.hpp>

#include <cstddef>
#include <string>

namespace luxgrid::detail {

/// How the texels of a face map onto image pixels (one pixel per texel, row 0 at the top).
struct FaceImageLayout {
  int width = 1;           ///< pixels
  int height = 1;          ///< pixels
  bool transposed = false; ///< image x runs along the grid's v axis
  bool flip_x = false;     ///< image x runs against the grid axis it follows
  bool flip_y = false;     ///< image y (downwards) runs along the grid axis it follows
  Vec3 right{1, 0, 0};     ///< room direction of image right
  Vec3 up{0, 1, 0};        ///< room direction of image up
  /// Room coordinate (along `right` / `up`'s axis) of the image's left, right, bottom, top edges.
  double left_value = 0, right_value = 0, bottom_value = 0, top_value = 0;
  int nu = 1;

  /// Index (iv * nu + iu) of the texel shown at pixel (x, y).
  std::size_t texel_index(int x, int y) const;
};

/// The contract's view of each face: image right and up in room coordinates.
///   floor, ceiling, workplane: right +x, up +y (plan from above);
///   wall_y0: right -x, wall_y1: right +x, wall_x0: right +y, wall_x1: right -y; walls up +z.
void face_view(Face face, Vec3& right, Vec3& up);
/// The same for any face: the box room's by its Face; a horizontal face of another room or of
/// an obstacle as a plan in its own (u, v); a vertical one seen from the side it faces, +z up.
void face_view(const FaceGrid& grid, Vec3& right, Vec3& up);

FaceImageLayout face_image_layout(const FaceGrid& grid);

/// Where things sit on a face's PNG (canvas pixels).
struct FacePngLayout {
  int canvas_width = 0, canvas_height = 0;
  int pixel_scale = 1;                       ///< canvas pixels per texel (nearest neighbour)
  int image_x = 0, image_y = 0, image_width = 0, image_height = 0;
  int bar_x = 0, bar_y = 0, bar_width = 0, bar_height = 0;  ///< colour bar, max at the top
};

/// Renders the false-colour picture of a face's total illuminance with title, orientation
/// labels and a colour bar in lux, on `scale`.
Canvas render_face_png(const FaceResult& face, const ColorScale& scale, FacePngLayout* layout = nullptr);

}  // namespace luxgrid::detail
