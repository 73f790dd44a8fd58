/* Occlusion on the device (host/scene/occluders.hpp is the same test in double on the host):
 * a segment is blocked where it runs LG_OCCLUSION_EPS or more inside an obstacle box, or
 * crosses a wall of a non-convex outline further than that from its ends. The items come from a
 * uniform grid over the floor plan, walked cell by cell along the segment's projection
 * (Amanatides and Woo), so a segment tests only the boxes and walls near it. */
#ifndef LUXGRID_OCCLUSION_H
#define LUXGRID_OCCLUSION_H

/* The direct kernels' occlusion variant (-DLG_OCCLUSION, scenes with an outline or obstacles)
 * takes these extra arguments after its own, so that the box room's kernels keep theirs. Faces
 * live in global memory there (a scene may have thousands). */
#ifdef LG_OCCLUSION
#define LG_FACE_SPACE __global
#define LG_OCC_PARAMS                                                                                                 \
  , const int face_total, const lg_occlusion occ, __global const lg_box* boxes, __global const lg_wall* walls,        \
      __global const int* cell_start, __global const int* cell_items, __global const float* cell_area,               \
      __global const float2* outline, const int outline_count
#define LG_OCC_ARGS occ, boxes, walls, cell_start, cell_items
#define LG_FACE_TOTAL face_total
#else
#define LG_FACE_SPACE __constant
#define LG_OCC_PARAMS
#define LG_FACE_TOTAL LG_FACE_COUNT
#endif

#if defined(LG_OCCLUSION) || defined(LG_VISIBILITY)

/* The part [t0, t1] of the segment a + t d, t in [0, 1], inside box o grown by `grow` on every
 * side (the slab test in the box's own frame); false when it misses the box. */
inline bool lg_box_span(const lg_box o, float3 a, float3 d, float grow, float* t0_out, float* t1_out) {
  const float c = o.centre.w, s = o.halves.w;
  const float rx = a.x - o.centre.x, ry = a.y - o.centre.y;
  const float p[3] = {c * rx + s * ry, -s * rx + c * ry, a.z - o.centre.z};
  const float q[3] = {c * d.x + s * d.y, -s * d.x + c * d.y, d.z};
  const float h[3] = {o.halves.x + grow, o.halves.y + grow, o.halves.z + grow};
  float t0 = 0.0f, t1 = 1.0f;
  for (int i = 0; i < 3; ++i) {
    if (fabs(q[i]) < 1e-30f) {
      if (fabs(p[i]) >= h[i]) return false;
      continue;
    }
    const float inv = 1.0f / q[i];
    const float ta = (-h[i] - p[i]) * inv, tb = (h[i] - p[i]) * inv;
    t0 = fmax(t0, fmin(ta, tb));
    t1 = fmin(t1, fmax(ta, tb));
    if (t0 > t1) return false;
  }
  *t0_out = t0;
  *t1_out = t1;
  return true;
}

inline bool lg_item_blocks(int k, float3 a, float3 d, float len, __global const lg_box* boxes,
                           __global const lg_wall* walls) {
  if (k >= 0) {
    float t0, t1;
    return lg_box_span(boxes[k], a, d, 0.0f, &t0, &t1) && (t1 - t0) * len > LG_OCCLUSION_EPS;
  }
  const float4 w = walls[-1 - k].ends;
  const float ex = w.z - w.x, ey = w.w - w.y;
  const float denom = d.x * ey - d.y * ex;
  const float lxy = hypot(d.x, d.y);
  if (!(fabs(denom) > 1e-7f * lxy * hypot(ex, ey))) return false;
  const float px = w.x - a.x, py = w.y - a.y;
  const float t = (px * ey - py * ex) / denom;
  const float sw = (px * d.y - py * d.x) / denom;
  return sw >= 0.0f && sw <= 1.0f && t * lxy > LG_OCCLUSION_EPS && (1.0f - t) * lxy > LG_OCCLUSION_EPS;
}

/* Whether the segment from a to b is blocked. */
inline bool lg_segment_blocked(float3 a, float3 b, const lg_occlusion g, __global const lg_box* boxes,
                               __global const lg_wall* walls, __global const int* cell_start,
                               __global const int* cell_items) {
  if (g.boxes + g.walls == 0) return false;
  const float3 d = b - a;
  const float len = length(d);
  const float cell = g.origin.z, inv = g.origin.w;
  int ix = clamp((int)floor((a.x - g.origin.x) * inv), 0, g.nx - 1);
  int iy = clamp((int)floor((a.y - g.origin.y) * inv), 0, g.ny - 1);
  const int ex = clamp((int)floor((b.x - g.origin.x) * inv), 0, g.nx - 1);
  const int ey = clamp((int)floor((b.y - g.origin.y) * inv), 0, g.ny - 1);
  const int sx = d.x > 0.0f ? 1 : -1, sy = d.y > 0.0f ? 1 : -1;
  const float dtx = d.x != 0.0f ? cell / fabs(d.x) : INFINITY;
  const float dty = d.y != 0.0f ? cell / fabs(d.y) : INFINITY;
  float tx = d.x != 0.0f ? (g.origin.x + (float)(ix + (sx > 0 ? 1 : 0)) * cell - a.x) / d.x : INFINITY;
  float ty = d.y != 0.0f ? (g.origin.y + (float)(iy + (sy > 0 ? 1 : 0)) * cell - a.y) / d.y : INFINITY;
  for (int steps = 0; steps <= g.nx + g.ny + 2; ++steps) {
    const int c = iy * g.nx + ix;
    for (int i = cell_start[c]; i < cell_start[c + 1]; ++i)
      if (lg_item_blocks(cell_items[i], a, d, len, boxes, walls)) return true;
    if (ix == ex && iy == ey) break;
    if (tx < ty) {
      if (tx > 1.0f) break;
      ix += sx;
      tx += dtx;
    } else {
      if (ty > 1.0f) break;
      iy += sy;
      ty += dty;
    }
    if (ix < 0 || ix >= g.nx || iy < 0 || iy >= g.ny) break;
  }
  return false;
}

/* The direct kernels' fast path (docs/geometry.md, "Occlusion in the direct stage"): in a
 * scene of at most LG_MASK_BOXES boxes and no occluding walls, every segment from a point of a
 * cell to a source stays within rho (the cell's half diagonal) of the segment from the cell's
 * centre: a point a' + t (b - a') and a + t (b - a) differ by (1 - t) |a' - a|. So only boxes
 * that come within rho of that one segment can shade any part of the cell (lg_box_touches),
 * and the segments of the cell are tested against those boxes alone, with no grid walk. Most
 * cells have none: they are lit without a single box test. */
#define LG_MASK_ITEMS 64
inline bool lg_mask_mode(const lg_occlusion g) { return g.boxes + g.walls <= LG_MASK_ITEMS; }

/* Squared distance from p to the segment a-b, and whether two segments cross (floor plan). */
inline float lg_point_segment_d2(float2 p, float2 a, float2 b) {
  const float2 ab = b - a;
  const float l2 = dot(ab, ab);
  const float t = l2 > 0.0f ? clamp(dot(p - a, ab) / l2, 0.0f, 1.0f) : 0.0f;
  const float2 d = p - (a + t * ab);
  return dot(d, d);
}
inline float lg_cross2(float2 u, float2 v) { return u.x * v.y - u.y * v.x; }

/* Whether the floor-plan segment a-b comes within `grow` of wall w. A wall stands over the
 * room's whole height, so a segment that stays within `grow` of a-b can cross it only then. */
inline bool lg_wall_near(const lg_wall w, float3 a, float3 b, float grow) {
  const float2 p0 = a.xy, p1 = b.xy, q0 = w.ends.xy, q1 = w.ends.zw;
  const float d1 = lg_cross2(p1 - p0, q0 - p0), d2 = lg_cross2(p1 - p0, q1 - p0);
  const float d3 = lg_cross2(q1 - q0, p0 - q0), d4 = lg_cross2(q1 - q0, p1 - q0);
  if (d1 * d2 <= 0.0f && d3 * d4 <= 0.0f) return true;
  const float g2 = grow * grow;
  return lg_point_segment_d2(p0, q0, q1) < g2 || lg_point_segment_d2(p1, q0, q1) < g2 ||
         lg_point_segment_d2(q0, p0, p1) < g2 || lg_point_segment_d2(q1, p0, p1) < g2;
}

/* Whether the segment a + t d, t in [0, 1], meets box k grown by `grow` on every side (its
 * own frame: the slab test of lg_item_blocks). The grown box holds every point within `grow`
 * of the box, so a segment that stays within `grow` of this one can only enter the box if this
 * one enters the grown box. */
inline bool lg_box_touches(const lg_box o, float3 a, float3 d, float grow) {
  float t0, t1;
  return lg_box_span(o, a, d, grow, &t0, &t1);
}

/* The items among `within` (a mask: bit k for box k, bit boxes + j for wall j) that come within
 * rho of the segment a-b. */
inline ulong lg_candidates_in(float3 a, float3 b, float rho, ulong within, const lg_occlusion g,
                              __global const lg_box* boxes, __global const lg_wall* walls) {
  ulong m = 0;
  const float3 d = b - a;
  const float grow = rho + 1e-3f; /* a margin for float rounding */
  for (int k = 0; within != 0; ++k, within >>= 1) {
    if (!(within & 1)) continue;
    if (k < g.boxes ? lg_box_touches(boxes[k], a, d, grow) : lg_wall_near(walls[k - g.boxes], a, b, grow))
      m |= (ulong)1 << k;
  }
  return m;
}

inline ulong lg_candidates(float3 a, float3 b, float rho, const lg_occlusion g, __global const lg_box* boxes,
                           __global const lg_wall* walls) {
  const int items = g.boxes + g.walls;
  return lg_candidates_in(a, b, rho, items >= 64 ? ~(ulong)0 : (((ulong)1 << items) - 1), g, boxes, walls);
}

/* Whether the segment a-b is blocked: by the candidate boxes of `mask` in mask mode, else by the
 * grid walk. */
inline bool lg_blocked_by(float3 a, float3 b, ulong mask, const lg_occlusion g, __global const lg_box* boxes,
                          __global const lg_wall* walls, __global const int* cell_start, __global const int* cell_items) {
  if (!lg_mask_mode(g)) return lg_segment_blocked(a, b, g, boxes, walls, cell_start, cell_items);
  if (mask == 0) return false;
  const float3 d = b - a;
  const float len = length(d);
  for (int k = 0; mask != 0; ++k, mask >>= 1)
    if ((mask & 1) && lg_item_blocks(k < g.boxes ? k : -1 - (k - g.boxes), a, d, len, boxes, walls)) return true;
  return false;
}

/* Whether p lies strictly inside one of the boxes (the grid cell under p lists them). */
inline bool lg_in_a_box(float3 p, const lg_occlusion g, __global const lg_box* boxes, __global const int* cell_start,
                        __global const int* cell_items) {
  if (g.boxes == 0) return false;
  const int ix = clamp((int)floor((p.x - g.origin.x) * g.origin.w), 0, g.nx - 1);
  const int iy = clamp((int)floor((p.y - g.origin.y) * g.origin.w), 0, g.ny - 1);
  const int c = iy * g.nx + ix;
  for (int i = cell_start[c]; i < cell_start[c + 1]; ++i) {
    const int k = cell_items[i];
    if (k < 0) continue;
    const lg_box o = boxes[k];
    const float rx = p.x - o.centre.x, ry = p.y - o.centre.y;
    if (fabs(o.centre.w * rx + o.halves.w * ry) < o.halves.x && fabs(-o.halves.w * rx + o.centre.w * ry) < o.halves.y &&
        fabs(p.z - o.centre.z) < o.halves.z)
      return true;
  }
  return false;
}

/* Even-odd test of (x, y) against a polygon of n vertices. */
inline bool lg_in_polygon(float x, float y, __global const float2* poly, int n) {
  bool inside = false;
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const float2 a = poly[i], b = poly[j];
    if ((a.y > y) != (b.y > y) && x < (b.x - a.x) * (y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

#endif
#endif
