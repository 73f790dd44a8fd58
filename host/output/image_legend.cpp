#include "host/output/image_legend.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace luxgrid::detail {

namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Index of the largest |component| (0 = x, 1 = y, 2 = z).
int main_axis(const Vec3& a) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(a[static_cast<std::size_t>(i)]) > std::abs(a[static_cast<std::size_t>(k)])) k = i;
  return k;
}

char axis_letter(int k) { return static_cast<char>('x' + k); }

/// "+x" or "-x" for an axis-aligned direction.
std::string signed_axis(const Vec3& a) {
  const int k = main_axis(a);
  return std::string(a[static_cast<std::size_t>(k)] < 0 ? "-" : "+") + axis_letter(k);
}

/// Illuminance for the stats line: enough digits to read, none to spare.
std::string format_lux(double v) {
  const double a = std::abs(v);
  return format_short(v, a < 10 ? 2 : (a < 100 ? 1 : 0));
}

/// The box room's seven faces carry their Face; every other face (a room of any shape, an
/// obstacle) only its name.
bool is_box_face(const FaceGrid& g) { return g.name.empty() || g.name == face_name(g.face); }

std::string face_title(const FaceGrid& g) {
  const int k = main_axis(g.normal);
  const std::string where = std::string(1, axis_letter(k)) + " = " + format_short(g.origin[static_cast<std::size_t>(k)], 3) + " m";
  if (!is_box_face(g)) {
    if (std::abs(g.normal[2]) > 0.5) return g.name + " (z = " + format_short(g.origin[2], 3) + " m): plan view from above";
    return g.name + ": seen from the side it faces, +z up";
  }
  const std::string name(face_name(g.face));
  switch (g.face) {
    case Face::floor:
    case Face::workplane:
      return name + " (" + where + "): plan view from above";
    case Face::ceiling:
      return name + " (" + where + "): reflected ceiling plan (as from above)";
    default:
      return name + " (" + where + "): seen from inside, looking " + signed_axis(Vec3{-g.normal[0], -g.normal[1], -g.normal[2]});
  }
}

const Rgb8 k_white{255, 255, 255};
const Rgb8 k_ink{25, 25, 25};
const Rgb8 k_frame{0, 0, 0};

}  // namespace

void face_view(Face face, Vec3& right, Vec3& up) {
  // A viewer's frame is right-handed with right x up = the direction back towards the viewer
  // (the opposite of the viewing direction). Each view below is checked that way.
  switch (face) {
    case Face::wall_y0:
      // (-x) x (+z) = -(x cross z) = -(-y) = +y points back to the viewer: looking toward -y,
      // i.e. from inside the room at the wall y = 0.
      right = {-1, 0, 0};
      up = {0, 0, 1};
      return;
    case Face::wall_y1:
      // (+x) x (+z) = -y back to the viewer: looking toward +y, at the wall y = W from inside.
      right = {1, 0, 0};
      up = {0, 0, 1};
      return;
    case Face::wall_x0:
      // (+y) x (+z) = +x back to the viewer: looking toward -x, at the wall x = 0 from inside.
      right = {0, 1, 0};
      up = {0, 0, 1};
      return;
    case Face::wall_x1:
      // (-y) x (+z) = -(+x) = -x back to the viewer: looking toward +x, at the wall x = L.
      right = {0, -1, 0};
      up = {0, 0, 1};
      return;
    default:
      // floor, ceiling, workplane: (+x) x (+y) = +z back to the viewer: a plan seen from above
      // (for the ceiling: the reflected ceiling plan, the contract's "as a plan from above").
      right = {1, 0, 0};
      up = {0, 1, 0};
      return;
  }
}

void face_view(const FaceGrid& g, Vec3& right, Vec3& up) {
  if (is_box_face(g)) {
    face_view(g.face, right, up);
    return;
  }
  if (std::abs(g.normal[2]) > 0.5) {
    // A horizontal face of a room of any shape or of a box: a plan from above in its own axes
    // (a bottom, like the ceiling, as the reflected plan).
    right = g.u_axis;
    up = g.v_axis;
    return;
  }
  // A vertical face, seen from the side it faces with +z up: right x up = the normal, so
  // right = z x n (a room's wall from inside, an obstacle's side from outside).
  up = {0, 0, 1};
  right = {-g.normal[1], g.normal[0], 0};
}

FaceImageLayout face_image_layout(const FaceGrid& g) {
  FaceImageLayout l;
  face_view(g, l.right, l.up);
  l.nu = g.nu;
  l.transposed = std::abs(dot(g.v_axis, l.right)) > std::abs(dot(g.u_axis, l.right));
  const Vec3& h_axis = l.transposed ? g.v_axis : g.u_axis;  // grid axis along image x
  const Vec3& w_axis = l.transposed ? g.u_axis : g.v_axis;  // grid axis along image y
  const int hn = l.transposed ? g.nv : g.nu;
  const int wn = l.transposed ? g.nu : g.nv;
  const double hd = l.transposed ? g.dv : g.du;
  const double wd = l.transposed ? g.du : g.dv;
  l.width = hn;
  l.height = wn;
  l.flip_x = dot(h_axis, l.right) < 0;
  l.flip_y = dot(w_axis, l.up) > 0;  // rows run downwards: an upward grid axis is read backwards
  const auto kr = static_cast<std::size_t>(main_axis(l.right));
  const auto ku = static_cast<std::size_t>(main_axis(l.up));
  const double h0 = g.origin[kr], h1 = g.origin[kr] + hn * hd * h_axis[kr];
  const double w0 = g.origin[ku], w1 = g.origin[ku] + wn * wd * w_axis[ku];
  l.left_value = l.flip_x ? h1 : h0;
  l.right_value = l.flip_x ? h0 : h1;
  l.top_value = l.flip_y ? w1 : w0;
  l.bottom_value = l.flip_y ? w0 : w1;
  return l;
}

std::size_t FaceImageLayout::texel_index(int x, int y) const {
  const int a = flip_x ? width - 1 - x : x;
  const int b = flip_y ? height - 1 - y : y;
  const int iu = transposed ? b : a;
  const int iv = transposed ? a : b;
  return static_cast<std::size_t>(iv) * static_cast<std::size_t>(nu) + static_cast<std::size_t>(iu);
}

Canvas render_face_png(const FaceResult& face, const ColorScale& scale, FacePngLayout* layout_out) {
  const FaceGrid& g = face.grid;
  const FaceImageLayout l = face_image_layout(g);
  const int ts = 2;                        // text scale: 10 x 14 pixel glyphs
  const int th = text_height(ts);          // 18
  const int cap = 7 * ts;                  // height of a capital
  const int line = th + 6;
  const int margin = 14;

  // Texel magnification (nearest neighbour): long side >= 480 px, short side >= 200 px,
  // long side <= 2000 px unless the grid itself is larger.
  const int longest = std::max(l.width, l.height), shortest = std::min(l.width, l.height);
  int s = std::max({1, (480 + longest - 1) / longest, (200 + shortest - 1) / shortest});
  s = std::max(1, std::min(s, 2000 / longest));
  const int img_w = l.width * s, img_h = l.height * s;

  // Texts.
  const std::string title = face_title(g);
  const std::string subtitle = "total illuminance E in lx (maintained), one scale for all faces";
  std::string stats = "mean " + format_lux(face.mean_lux) + " lx   min " + format_lux(face.min_lux) + " lx   max " +
                      format_lux(face.max_lux) + " lx";
  if (g.name == face_name(Face::workplane) && face.mean_lux > 0)
    stats += "   U0 = " + format_fixed(face.min_lux / face.mean_lux, 2);
  const std::string caption = "E (lx)";
  const char hl = axis_letter(main_axis(l.right));
  const char vl = axis_letter(main_axis(l.up));
  const std::string h_left = std::string(1, hl) + " = " + format_short(l.left_value) + " m";
  const std::string h_right = std::string(1, hl) + " = " + format_short(l.right_value) + " m";
  // The axis name with a drawn arrow along +axis: "+x ---->" or "<---- +x".
  const bool right_positive = l.right[static_cast<std::size_t>(main_axis(l.right))] > 0;
  const bool up_positive = l.up[static_cast<std::size_t>(main_axis(l.up))] > 0;
  const std::string h_name = std::string("+") + hl;
  const int arrow_len = 44, arrow_gap = 8;
  const std::string v_top = std::string(1, vl) + " = " + format_short(l.top_value) + " m";
  const std::string v_bottom = std::string(1, vl) + " = " + format_short(l.bottom_value) + " m";
  const std::string v_name = std::string("+") + vl;

  std::vector<double> ticks = scale.ticks();
  std::vector<std::string> tick_labels;
  int tick_w = 0;
  for (double t : ticks) {
    tick_labels.push_back(format_fixed(t, scale.tick_decimals));
    tick_w = std::max(tick_w, text_width(tick_labels.back(), ts));
  }

  // Horizontal geometry.
  const int left_col = std::max({text_width(v_top, ts), text_width(v_bottom, ts), text_width(v_name, ts)});
  const int img_x = margin + left_col + 10;
  const int bar_w = 28;
  const int bar_x = img_x + img_w + 28;
  const int tick_x = bar_x + bar_w + 1;
  const int label_x = tick_x + 9;
  int canvas_w = std::max(label_x + tick_w, bar_x + text_width(caption, ts)) + margin;
  canvas_w = std::max({canvas_w, 2 * margin + text_width(title, ts), 2 * margin + text_width(subtitle, ts),
                       2 * margin + text_width(stats, ts)});

  // Vertical geometry.
  const int title_y = margin;
  const int caption_y = title_y + 3 * line + 6;
  const int img_y = caption_y + line;
  const int bar_h = std::max(img_h, 220);
  const int bar_y = img_y;
  const int wl = text_width(h_left, ts), wr = text_width(h_right, ts);
  const int wc = text_width(h_name, ts) + arrow_gap + arrow_len;
  int bottom_lines = 1;
  if (wl + wc + wr + 32 > img_w) bottom_lines = (wl + wr + 16 <= img_w) ? 2 : 3;
  const int bottom_y = img_y + img_h + 8;
  const int canvas_h = std::max(bottom_y + bottom_lines * line, bar_y + bar_h + cap) + margin;

  Canvas c(canvas_w, canvas_h, k_white);
  c.draw_text(margin, title_y, title, ts, k_ink);
  c.draw_text(margin, title_y + line, subtitle, ts, k_ink);
  c.draw_text(margin, title_y + 2 * line, stats, ts, k_ink);

  // The face, nearest-neighbour magnified, framed.
  for (int y = 0; y < l.height; ++y)
    for (int x = 0; x < l.width; ++x) {
      const std::size_t i = l.texel_index(x, y);
      if (!face.present(i)) continue;  // an absent cell keeps the background
      const double e = static_cast<double>(face.direct_lux[i]) + static_cast<double>(face.indirect_lux[i]);
      c.fill_rect(img_x + x * s, img_y + y * s, s, s, viridis(scale.normalise(e)));
    }
  c.frame_rect(img_x - 1, img_y - 1, img_w + 2, img_h + 2, k_frame);
  // The outline of a face cut by a polygon (contract: PNGs of outline faces draw the polygon).
  if (!face.outline_uv.empty()) {
    const auto to_pixel = [&](const Vec2& q) {
      const double cu = q[0] / g.du, cv = q[1] / g.dv;  // texel units
      const double a = l.transposed ? cv : cu, b = l.transposed ? cu : cv;
      const double x = l.flip_x ? l.width - a : a, y = l.flip_y ? l.height - b : b;
      return std::array<double, 2>{img_x + x * s, img_y + y * s};
    };
    const std::size_t n = face.outline_uv.size();
    for (std::size_t k = 0; k < n; ++k) {
      const auto p = to_pixel(face.outline_uv[k]), q = to_pixel(face.outline_uv[(k + 1) % n]);
      const int steps = std::max(1, static_cast<int>(std::ceil(std::max(std::abs(q[0] - p[0]), std::abs(q[1] - p[1])))));
      for (int t = 0; t <= steps; ++t) {
        const double f = static_cast<double>(t) / steps;
        const int x = static_cast<int>(std::lround(p[0] + f * (q[0] - p[0]))), y = static_cast<int>(std::lround(p[1] + f * (q[1] - p[1])));
        for (int dy = -1; dy <= 0; ++dy)
          for (int dx = -1; dx <= 0; ++dx) c.set(x + dx, y + dy, k_ink);  // 2 px wide
      }
    }
  }

  // Orientation: coordinates of the edges and the axis directions.
  const auto draw_h_axis = [&](int x, int y) {
    const int ay = y + cap / 2;
    if (right_positive) {
      c.draw_text(x, y, h_name, ts, k_ink);
      const int ax = x + text_width(h_name, ts) + arrow_gap;
      c.draw_arrow(ax, ay, ax + arrow_len, ay, 2, k_ink);
    } else {
      c.draw_arrow(x + arrow_len, ay, x, ay, 2, k_ink);
      c.draw_text(x + arrow_len + arrow_gap, y, h_name, ts, k_ink);
    }
  };
  if (bottom_lines == 1) {
    c.draw_text(img_x, bottom_y, h_left, ts, k_ink);
    draw_h_axis(img_x + (img_w - wc) / 2, bottom_y);
    c.draw_text(img_x + img_w - wr, bottom_y, h_right, ts, k_ink);
  } else if (bottom_lines == 2) {
    c.draw_text(img_x, bottom_y, h_left, ts, k_ink);
    c.draw_text(img_x + img_w - wr, bottom_y, h_right, ts, k_ink);
    draw_h_axis(img_x + (img_w - wc) / 2, bottom_y + line);
  } else {
    c.draw_text(img_x, bottom_y, h_left, ts, k_ink);
    c.draw_text(img_x + img_w - wr, bottom_y + line, h_right, ts, k_ink);
    draw_h_axis(img_x + (img_w - wc) / 2, bottom_y + 2 * line);
  }
  if (img_h >= 2 * (cap + arrow_gap + arrow_len) + 2 * line) {
    c.draw_text(margin, img_y, v_top, ts, k_ink);
    c.draw_text(margin, img_y + img_h - cap, v_bottom, ts, k_ink);
    // "+z" with an arrow along +z above (below for a downward axis) it.
    const int mid = img_y + img_h / 2;
    const int ax = margin + text_width(v_name, ts) / 2;
    c.draw_text(margin, mid - cap / 2, v_name, ts, k_ink);
    if (up_positive)
      c.draw_arrow(ax, mid - cap / 2 - arrow_gap, ax, mid - cap / 2 - arrow_gap - arrow_len, 2, k_ink);
    else
      c.draw_arrow(ax, mid + cap / 2 + arrow_gap, ax, mid + cap / 2 + arrow_gap + arrow_len, 2, k_ink);
  } else {
    c.draw_text(margin, img_y + (img_h - cap) / 2, v_name, ts, k_ink);
  }

  // Colour bar, maximum at the top, with ticks in lux.
  c.draw_text(bar_x, caption_y, caption, ts, k_ink);
  for (int y = 0; y < bar_h; ++y) {
    const double t = bar_h > 1 ? 1.0 - static_cast<double>(y) / (bar_h - 1) : 1.0;
    c.fill_rect(bar_x, bar_y + y, bar_w, 1, viridis(t));
  }
  c.frame_rect(bar_x - 1, bar_y - 1, bar_w + 2, bar_h + 2, k_frame);
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    const double t = scale.normalise(ticks[k]);
    const int y = bar_y + static_cast<int>(std::lround((1.0 - t) * (bar_h - 1)));
    c.fill_rect(tick_x, y, 6, 2, k_ink);
    c.draw_text(label_x, y + 1 - cap / 2, tick_labels[k], ts, k_ink);
  }

  if (layout_out != nullptr) {
    layout_out->canvas_width = canvas_w;
    layout_out->canvas_height = canvas_h;
    layout_out->pixel_scale = s;
    layout_out->image_x = img_x;
    layout_out->image_y = img_y;
    layout_out->image_width = img_w;
    layout_out->image_height = img_h;
    layout_out->bar_x = bar_x;
    layout_out->bar_y = bar_y;
    layout_out->bar_width = bar_w;
    layout_out->bar_height = bar_h;
  }
  return c;
}

}  // namespace luxgrid::detail
