/* Direct illuminance of every texel of every face from every luminaire. One launch covers all
 * faces: the flat texel index is mapped to its face by the face table.
 *
 * A texel's value is the mean illuminance over its cell (contract). Far from a source
 * (s/r < LG_NEAR_FIELD_RATIO, s the larger cell side, r the distance to the cell centre) the
 * centre value I cos(theta) / r^2 times a second-order mean of the geometric term stands for
 * the mean, as long as the intensity does not vary too much across the cell: a bound of that
 * error comes from the distribution's curvature tables (lg_curvature_bound). Where it exceeds
 * the texel's tolerance, or nearer a source, the cell is cut into n_u x n_v sub-cells and
 * E = sum I(sub-cell centre) * Omega(sub-cell) / cell area, where Omega is the exact solid
 * angle of the sub-cell (two triangles, Van Oosterom and Strackee 1983); for an isotropic
 * source that sum is exact for any n.
 *
 * Four kernels, in order: lg_direct_far evaluates every texel with the centre formula in a
 * branch-free loop (so CPU devices can vectorise across work items) and writes each texel's
 * bound; lg_face_max takes each face's maximum; lg_refine_select lists the texels whose bound
 * exceeds their tolerance (or that are near a source); lg_direct_refine recomputes those with
 * the full rule and overwrites them (no subtraction, so no float cancellation), down to the
 * scene's minimum distance of a luminaire from a face. */

/* Exact solid angle of the axis-aligned rectangle [x0,x1] x [y0,y1] on a plane at distance h
 * from the observer, coordinates relative to the observer's foot point. */
LG_INLINE float lg_rectangle_solid_angle(float x0, float x1, float y0, float y1, float h) {
  const float h2 = h * h;
  const float l00 = sqrt(x0 * x0 + y0 * y0 + h2);
  const float l10 = sqrt(x1 * x1 + y0 * y0 + h2);
  const float l11 = sqrt(x1 * x1 + y1 * y1 + h2);
  const float l01 = sqrt(x0 * x0 + y1 * y1 + h2);
  /* |A . (B x C)| is h times twice the projected triangle area: h (x1-x0)(y1-y0) for both. */
  const float num = h * (x1 - x0) * (y1 - y0);
  const float d00_10 = x0 * x1 + y0 * y0 + h2;
  const float d00_11 = x0 * x1 + y0 * y1 + h2;
  const float d10_11 = x1 * x1 + y0 * y1 + h2;
  const float d00_01 = x0 * x0 + y0 * y1 + h2;
  const float d11_01 = x1 * x0 + y1 * y1 + h2;
  const float den1 = l00 * l10 * l11 + d00_10 * l11 + d00_11 * l10 + d10_11 * l00;
  const float den2 = l00 * l11 * l01 + d00_11 * l01 + d00_01 * l11 + d11_01 * l00;
  return 2.0f * (lg_atan2(num, den1) + lg_atan2(num, den2));
}

/* Second-order correction of the geometric factor h / r^3 over a cell of du x dv whose centre
 * is offset (a, b) in-plane from the source's foot point (LG_NEAR_FIELD_RATIO comment).
 * Device copy of far_cell_mean_factor in host/direct/cell_mean_rule.hpp. */
LG_INLINE float lg_cell_mean_factor(float a, float b, float r2, float du, float dv) {
  return 1.0f + (du * du * (5.0f * a * a - r2) + dv * dv * (5.0f * b * b - r2)) / (8.0f * r2 * r2);
}

/* True when the cell (larger side s) is in the near field of a source at squared distance r2.
 * Device copy of is_near_field in host/direct/cell_mean_rule.hpp. */
LG_INLINE bool lg_is_near(float s, float r2) {
  return s * s >= (LG_NEAR_FIELD_RATIO * LG_NEAR_FIELD_RATIO) * r2;
}

/* Prefix-table sum over the bins of [lo, hi] (C, in degrees, may wrap around 360). */
LG_INLINE float lg_curv_c_sum(__global const float* pc, float lo, float hi) {
  if (hi - lo >= 360.0f) return pc[LG_CURV_C_BINS];
  float extra = 0.0f;
  if (lo < 0.0f) {
    extra = pc[LG_CURV_C_BINS] - pc[clamp((int)(lo + 360.0f), 0, LG_CURV_C_BINS - 1)];
    lo = 0.0f;
  }
  if (hi >= 360.0f) {
    extra = pc[clamp((int)(hi - 360.0f), 0, LG_CURV_C_BINS - 1) + 1];
    hi = 359.999f;
  }
  return extra + pc[clamp((int)hi, 0, LG_CURV_C_BINS - 1) + 1] - pc[clamp((int)lo, 0, LG_CURV_C_BINS - 1)];
}

/* Midpoint error of a kink of unit strength at distance x from the centre of a span delta
 * (1-D: the mean of max(y - x, 0) over the span minus its centre value). */
LG_INLINE float lg_kink_at(float x, float delta) {
  const float m = fmax(0.5f * delta - x, 0.0f);
  return delta > 0.0f ? m * m / (2.0f * delta) : 0.0f;
}

/* Bound of the error of a cell's centre intensity against its mean (in the file's candela;
 * docs/direct.md, "The intensity's variation across a cell"). w: unit direction to the cell
 * centre and eu, ev: the cell axes, all in the luminaire's frame; qu, qv: the cell sides over
 * the distance (radians); c, gamma at the centre (degrees) and where they lie on the table's
 * axes (interval, fraction, width). Returns the bound for the cell as it is, with each kink at
 * its place; *split gets the worst case per axis for sub-cells (kink_u, kink_v: kinks and the
 * map's curvature, falling as 1/n^2 with n sub-cells along the axis; step_u, step_v: the step
 * at an end of the measured range, falling as 1/n).
 * Device copy of curvature_bound in host/direct/cell_mean_rule.hpp. */
LG_INLINE float lg_curvature_bound(lg_lid L, __global const float* angles, float3 w, float3 eu, float3 ev, float qu,
                                   float qv, float c, float gamma, int ic, float tc, float wc, int ig, float tg, float wg,
                                   float4* split) {
  __global const float* t = angles + L.curv;
  const float sin2 = w.x * w.x + w.y * w.y;
  const float sin_g = fmax(sqrt(sin2), 1e-6f);
  /* |d gamma / d e| <= 1 / r for any unit displacement e; the arc along C is the rest of it. */
  const float gu = fmin(fabs(eu.z - w.z * dot(w, eu)) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG;
  const float gv = fmin(fabs(ev.z - w.z * dot(w, ev)) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
  const float span_g = gu + gv;
  const float lo = fmax(gamma - 0.5f * span_g, 0.0f), hi = fmin(gamma + 0.5f * span_g, 180.0f);
  const float kg = t[LG_CURV_KINK_G + clamp((int)(hi * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1) + 1] -
                   t[LG_CURV_KINK_G + clamp((int)(lo * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1)];
  /* Where the span holds no more than the two nodes around the centre, each kink at its place. */
  const float eg = 0.5f * span_g < t[LG_CURV_MIN_STEP]
                       ? t[LG_CURV_NODES + ig] * lg_kink_at(tg * wg, span_g) +
                             t[LG_CURV_NODES + ig + 1] * lg_kink_at((1.0f - tg) * wg, span_g)
                       : 0.125f * kg * span_g;
  /* A linear I along a curved map: |d2 gamma / de2| <= 2 / r^2, so slope q^2 2 deg / 24. */
  const float map = t[LG_CURV_SLOPE_G + clamp((int)(gamma * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1)] *
                    (LG_RAD_TO_DEG / 12.0f);
  float kc = 0.0f, au = 0.0f, av = 0.0f, ec = 0.0f;
  if (L.n_c > 2) {
    au = fmin(fabs(w.x * eu.y - w.y * eu.x) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG; /* degrees of arc */
    av = fmin(fabs(w.x * ev.y - w.y * ev.x) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
    const float span_a = au + av;
    const float span_c = fmin(span_a / sin_g, 360.0f); /* degrees of C */
    const int band = 0.5f * span_g > 10.0f ? LG_CURV_BANDS - 1 : min((int)(gamma * 0.1f), LG_CURV_BANDS - 2);
    kc = lg_curv_c_sum(t + LG_CURV_KINK_C + band * (LG_CURV_C_BINS + 1), c - 0.5f * span_c, c + 0.5f * span_c);
    __global const float* kn = t + LG_CURV_NODES + L.n_gamma + band * L.n_c;
    ec = 0.5f * span_c < t[LG_CURV_MIN_STEP + 1]
             ? kn[ic] * lg_kink_at(tc * wc * sin_g, span_a) + kn[ic + 1] * lg_kink_at((1.0f - tc) * wc * sin_g, span_a)
             : 0.125f * kc * span_a;
  }
  float jump = 0.0f, step = 0.0f;
  if (lo < L.g_lit_lo && hi > L.g_lit_lo) {
    jump += L.jump_lo;
    step += L.jump_lo * fmax(0.5f * span_g - fabs(L.g_lit_lo - gamma), 0.0f) / span_g;
  }
  if (lo < L.g_lit_hi && hi > L.g_lit_hi) {
    jump += L.jump_hi;
    step += L.jump_hi * fmax(0.5f * span_g - fabs(L.g_lit_hi - gamma), 0.0f) / span_g;
  }
  const float share = span_g > 0.0f ? 0.5f * jump / span_g : 0.0f;
  *split = (float4)(0.125f * (kg * gu + kc * au) + map * qu * qu, 0.125f * (kg * gv + kc * av) + map * qv * qv, gu * share,
                    gv * share);
  return eg + ec + map * (qu * qu + qv * qv) + step;
}

/* Far-field mean illuminance of a cell (without the luminaire's candela scale). *screen gets
 * lg_curvature_bound's bound for the cell and *split its worst case per axis, both times the
 * geometric factor (lux per candela scale). */
LG_INLINE float lg_far_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                   __global const float* angles, __global const int* luts, float3 centre, float3 u,
                                   float3 v, float3 n, float du, float dv, float* screen, float4* split) {
  const float3 d = centre - lum->position.xyz;
  const float h = fmax(-dot(d, n), 0.0f); /* 0 when the source is behind the face */
  const float r2 = dot(d, d);
  const float inv_r = rsqrt(r2);
  const float mean = lg_cell_mean_factor(dot(d, u), dot(d, v), r2, du, dv);
  const float3 ldir = lg_to_local(lum, centre);
  float c, gamma;
  lg_photometric_angles(ldir, &c, &gamma);
  int ic, ig;
  float tc, tg;
  lg_locate(angles + L.c_angles, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, &ic, &tc);
  lg_locate(angles + L.g_angles, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, &ig, &tg);
  const float geometric = h * inv_r * inv_r * inv_r * mean;
  const float3 eu = (float3)(dot(lum->to_local0.xyz, u), dot(lum->to_local1.xyz, u), dot(lum->to_local2.xyz, u));
  const float3 ev = (float3)(dot(lum->to_local0.xyz, v), dot(lum->to_local1.xyz, v), dot(lum->to_local2.xyz, v));
  *screen = fabs(geometric) *
            lg_curvature_bound(L, angles, ldir * inv_r, eu, ev, du * inv_r, dv * inv_r, c, gamma, ic, tc,
                               lg_interval_width(angles + L.c_angles, ic, L.c_inv_step), ig, tg,
                               lg_interval_width(angles + L.g_angles, ig, L.g_inv_step), split);
  *split *= fabs(geometric);
  return lg_intensity_at(L, LG_LID_TABLE_ARGS, angles, luts, c, gamma) * geometric;
}

/* Mean illuminance of the cell with corner `corner` over n_u x n_v sub-cells weighted by their
 * exact solid angle (without the luminaire's candela scale). */
LG_INLINE float lg_subcell_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                       __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                       float3 v, float3 n, float du, float dv, int n_u, int n_v) {
  const float3 lp = lum->position.xyz;
  const float h = dot(lp - corner, n);
  if (h <= 0.0f) return 0.0f;
  const float3 foot = lp - h * n; /* foot of the perpendicular from the source */
  const float a = dot(foot - corner, u);
  const float b = dot(foot - corner, v);
  const float sx = du / (float)n_u, sy = dv / (float)n_v;
  float flux_per_cd = 0.0f; /* sum of I * Omega, in cd sr */
  for (int j = 0; j < n_v; ++j) {
    const float y0 = (float)j * sy - b;
    for (int i = 0; i < n_u; ++i) {
      const float x0 = (float)i * sx - a;
      const float omega = lg_rectangle_solid_angle(x0, x0 + sx, y0, y0 + sy, h);
      const float3 p = foot + (x0 + 0.5f * sx) * u + (y0 + 0.5f * sy) * v;
      flux_per_cd += lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, lg_to_local(lum, p)) * omega;
    }
  }
  return flux_per_cd / (du * dv);
}

/* Sub-cells along one axis for a share `tol` of the tolerance: kink errors fall as 1/n^2 and
 * a step's as 1/n (half the share each). Device copy of refine_count in
 * host/direct/cell_mean_rule.hpp. */
LG_INLINE int lg_refine_count(float kink, float step, float tol) {
  if (!(tol > 0.0f)) return 1;
  const float n = fmax(sqrt(4.0f * kink / tol), 4.0f * step / tol);
  return (int)clamp(ceil(n), 1.0f, (float)LG_MAX_REFINE);
}

/* Mean illuminance of one luminaire over the cell (without its candela scale), to within `tol`
 * (same unit) by adaptive quadrature: a part of the cell whose curvature bound exceeds tol is
 * halved along the axes that carry its bound (both when neither dominates) and each half
 * checked again, down to LG_REFINE_DEPTH halvings and at most LG_REFINE_BUDGET parts. The error of the mean is the area-weighted
 * mean of the parts' errors, so each part only has to meet tol itself. A part in a source's
 * near field takes the near rule: n x n sub-parts by exact solid angle (n from its s / r), more
 * along an axis when its worst-case bound asks for them. Device copy of adaptive_value in
 * host/direct/direct_reference.cpp. */
LG_INLINE float lg_adaptive_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                        __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                        float3 v, float3 n, float du, float dv, float tol) {
  float4 stack[LG_REFINE_STACK]; /* x0, y0 (offsets from the corner), width, height */
  int depth[LG_REFINE_STACK];
  stack[0] = (float4)(0.0f, 0.0f, du, dv);
  depth[0] = 0;
  int top = 1, evaluations = 0;
  float sum = 0.0f; /* value times area */
  while (top > 0) {
    --top;
    ++evaluations;
    const float4 p = stack[top];
    const int level = depth[top];
    const float3 part_corner = corner + p.x * u + p.y * v;
    const float3 centre = part_corner + (0.5f * p.z) * u + (0.5f * p.w) * v;
    const float3 d = centre - lum->position.xyz;
    const float r2 = dot(d, d);
    const float s = fmax(p.z, p.w);
    float screen;
    float4 split;
    const float value = lg_far_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, p.z, p.w, &screen, &split);
    if (lg_is_near(s, r2)) {
      const int n_geo = min((int)ceil(LG_SUBCELLS_PER_RATIO * s * rsqrt(r2)), LG_MAX_SUBCELLS);
      const int n_u = max(n_geo, lg_refine_count(split.x, split.z, 0.5f * tol));
      const int n_v = max(n_geo, lg_refine_count(split.y, split.w, 0.5f * tol));
      sum += lg_subcell_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, part_corner, u, v, n, p.z, p.w, n_u, n_v) *
             (p.z * p.w);
      continue;
    }
    if (!(screen > tol) || level >= LG_REFINE_DEPTH || evaluations + top >= LG_REFINE_BUDGET) {
      sum += value * (p.z * p.w);
      continue;
    }
    const float along_u = split.x + split.z, along_v = split.y + split.w;
    const int cut_u = along_u >= 0.3f * along_v ? 2 : 1;
    const int cut_v = along_v >= 0.3f * along_u ? 2 : 1;
    const float w = p.z / (float)cut_u, h = p.w / (float)cut_v;
    for (int j = 0; j < cut_v; ++j) {
      for (int i = 0; i < cut_u; ++i) {
        stack[top] = (float4)(p.x + (float)i * w, p.y + (float)j * h, w, h);
        depth[top] = level + 1;
        ++top;
      }
    }
  }
  return sum / (du * dv);
}

/* Face of a slot index, without a data-dependent loop. */
LG_INLINE int lg_face_of(__constant const lg_face* faces, int slot) {
  int f = 0;
  for (int k = 1; k < LG_FACE_COUNT; ++k) f += slot >= faces[k].first_texel ? 1 : 0;
  return f;
}

LG_INLINE float3 lg_cell_corner(lg_face F, int slot) {
  const int local_index = slot - F.first_texel;
  const int iv = local_index / F.nu;
  const int iu = local_index - iv * F.nu;
  return F.origin.xyz + ((float)iu * F.du) * F.u_axis.xyz + ((float)iv * F.dv) * F.v_axis.xyz;
}

/* One work item per slot: the centre formula for every luminaire (GPUs). A luminaire whose near
 * field holds the cell adds nothing here (its far value is meaningless that close) and marks
 * the texel for lg_direct_refine with an infinite bound. */
__kernel void lg_direct_far(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                            const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                            __global const float* angles, __global const int* luts, const int slot_count,
                            __global float* direct_lux, __global float* bound_lux) {
  const int t = (int)get_global_id(0);
  if (t >= slot_count) return;
  const lg_face F = faces[lg_face_of(faces, t)];
  if (t - F.first_texel >= F.nu * F.nv) {
    direct_lux[t] = 0.0f; /* padding slot */
    bound_lux[t] = 0.0f;
    return;
  }
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz;
  const float3 centre = lg_cell_corner(F, t) + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  const float s = fmax(F.du, F.dv);
  float e = 0.0f, err = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    float screen;
    float4 split;
    const float value = lg_far_illuminance(&lums[k], lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, centre, u, v,
                                           F.normal.xyz, F.du, F.dv, &screen, &split);
    const float3 d = centre - lums[k].position.xyz;
    const bool near = lg_is_near(s, dot(d, d));
    e += near ? 0.0f : lums[k].position.w * value;
    err += near ? INFINITY : lums[k].position.w * screen;
  }
  direct_lux[t] = e;
  bound_lux[t] = err;
}

/* float8 lg_curvature_bound (same operations, lane by lane; the table reads are gathers). */
LG_INLINE float8 lg_gather8(__global const float* t, int8 index) {
  int iv[8];
  float out[8];
  vstore8(index, 0, iv);
  for (int j = 0; j < 8; ++j) out[j] = t[iv[j]];
  return vload8(0, out);
}

LG_INLINE float8 lg_kink_at8(float8 x, float8 delta) {
  const float8 m = fmax(0.5f * delta - x, 0.0f);
  return select((float8)(0.0f), m * m / (2.0f * delta), delta > 0.0f);
}

/* The screening bound of lg_curvature_bound (its return value), lane by lane. */
LG_INLINE float8 lg_curvature_bound8(lg_lid L, __global const float* angles, float8 wx, float8 wy, float8 wz, float3 eu,
                                     float3 ev, float8 qu, float8 qv, float8 c, float8 gamma, int8 ic, float8 tc,
                                     float8 wc, int8 ig, float8 tg, float8 wg) {
  __global const float* t = angles + L.curv;
  const float8 sin2 = wx * wx + wy * wy;
  const float8 sin_g = fmax(sqrt(sin2), 1e-6f);
  const float8 gu = fmin(fabs(eu.z - wz * (wx * eu.x + wy * eu.y + wz * eu.z)) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG;
  const float8 gv = fmin(fabs(ev.z - wz * (wx * ev.x + wy * ev.y + wz * ev.z)) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
  const float8 span_g = gu + gv;
  const float8 lo = fmax(gamma - 0.5f * span_g, 0.0f), hi = fmin(gamma + 0.5f * span_g, 180.0f);
  const float8 kg = lg_gather8(t, LG_CURV_KINK_G + clamp(convert_int8(hi * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1) + 1) -
                    lg_gather8(t, LG_CURV_KINK_G + clamp(convert_int8(lo * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1));
  const float8 kn0 = lg_gather8(t, LG_CURV_NODES + ig), kn1 = lg_gather8(t, LG_CURV_NODES + ig + 1);
  const float8 eg = select(0.125f * kg * span_g, kn0 * lg_kink_at8(tg * wg, span_g) + kn1 * lg_kink_at8((1.0f - tg) * wg, span_g),
                           0.5f * span_g < t[LG_CURV_MIN_STEP]);
  const float8 map = lg_gather8(t, LG_CURV_SLOPE_G + clamp(convert_int8(gamma * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1)) *
                     (LG_RAD_TO_DEG / 12.0f);
  float8 ec = 0.0f;
  if (L.n_c > 2) {
    const float8 au = fmin(fabs(wx * eu.y - wy * eu.x) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG;
    const float8 av = fmin(fabs(wx * ev.y - wy * ev.x) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
    const float8 span_a = au + av;
    const float8 span_c = fmin(span_a / sin_g, 360.0f);
    const int8 band = select(min(convert_int8(gamma * 0.1f), LG_CURV_BANDS - 2), (int8)(LG_CURV_BANDS - 1), 0.5f * span_g > 10.0f);
    const int8 node = LG_CURV_NODES + L.n_gamma + band * L.n_c + ic;
    const float8 near_nodes = lg_gather8(t, node) * lg_kink_at8(tc * wc * sin_g, span_a) +
                              lg_gather8(t, node + 1) * lg_kink_at8((1.0f - tc) * wc * sin_g, span_a);
    float cl[8], sl[8], out[8];
    int bl[8];
    vstore8(c, 0, cl);
    vstore8(span_c, 0, sl);
    vstore8(band, 0, bl);
    for (int j = 0; j < 8; ++j) {
      out[j] = lg_curv_c_sum(t + LG_CURV_KINK_C + bl[j] * (LG_CURV_C_BINS + 1), cl[j] - 0.5f * sl[j], cl[j] + 0.5f * sl[j]);
    }
    ec = select(0.125f * vload8(0, out) * span_a, near_nodes, 0.5f * span_c < t[LG_CURV_MIN_STEP + 1]);
  }
  const float8 step_lo = select((float8)(0.0f), L.jump_lo * fmax(0.5f * span_g - fabs(L.g_lit_lo - gamma), 0.0f) / span_g,
                                (lo < L.g_lit_lo) & (hi > L.g_lit_lo));
  const float8 step_hi = select((float8)(0.0f), L.jump_hi * fmax(0.5f * span_g - fabs(L.g_lit_hi - gamma), 0.0f) / span_g,
                                (lo < L.g_lit_hi) & (hi > L.g_lit_hi));
  return eg + ec + map * (qu * qu + qv * qv) + step_lo + step_hi;
}

/* Eight slots per work item with explicit float8 arithmetic (CPU devices: one AVX lane per
 * texel; PoCL does not vectorise the scalar kernel across work items because of its luminaire
 * loop). Same operations as lg_direct_far, lane by lane. */
__kernel void lg_direct_far8(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                             const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                             __global const float* angles, __global const int* luts, const int slot_count,
                             __global float* direct_lux, __global float* bound_lux) {
  const int slot0 = (int)get_global_id(0) * 8;
  if (slot0 >= slot_count) return;
  const lg_face F = faces[lg_face_of(faces, slot0)];
  const int8 lane = (int8)(0, 1, 2, 3, 4, 5, 6, 7);
  const int8 local_index = (int8)(slot0 - F.first_texel) + lane;
  const int8 valid = local_index < (int8)(F.nu * F.nv);
  const int8 iv = local_index / (int8)(F.nu);
  const int8 iu = local_index - iv * (int8)(F.nu);
  const float8 su = (convert_float8(iu) + 0.5f) * F.du;
  const float8 sv = (convert_float8(iv) + 0.5f) * F.dv;
  const float8 cx = F.origin.x + su * F.u_axis.x + sv * F.v_axis.x;
  const float8 cy = F.origin.y + su * F.u_axis.y + sv * F.v_axis.y;
  const float8 cz = F.origin.z + su * F.u_axis.z + sv * F.v_axis.z;
  const float s = fmax(F.du, F.dv);
  const float near_r2 = s * s / (LG_NEAR_FIELD_RATIO * LG_NEAR_FIELD_RATIO);
  float8 e = 0.0f, err = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    LG_LUM_SPACE const lg_luminaire* lum = &lums[k];
    const lg_lid L = lids[lum->lid];
    const float8 dx = cx - lum->position.x, dy = cy - lum->position.y, dz = cz - lum->position.z;
    const float8 h = fmax(-(dx * F.normal.x + dy * F.normal.y + dz * F.normal.z), 0.0f);
    const float8 r2 = dx * dx + dy * dy + dz * dz;
    const float8 inv_r = rsqrt(r2);
    const float8 a = dx * F.u_axis.x + dy * F.u_axis.y + dz * F.u_axis.z;
    const float8 b = dx * F.v_axis.x + dy * F.v_axis.y + dz * F.v_axis.z;
    const float8 mean = 1.0f + (F.du * F.du * (5.0f * a * a - r2) + F.dv * F.dv * (5.0f * b * b - r2)) / (8.0f * r2 * r2);
    const float8 lx = lum->to_local0.x * dx + lum->to_local0.y * dy + lum->to_local0.z * dz;
    const float8 ly = lum->to_local1.x * dx + lum->to_local1.y * dy + lum->to_local1.z * dz;
    const float8 lz = lum->to_local2.x * dx + lum->to_local2.y * dy + lum->to_local2.z * dz;
    const float8 gamma = lg_atan2_8(sqrt(lx * lx + ly * ly), -lz) * LG_RAD_TO_DEG;
    float8 c = lg_atan2_8(ly, lx) * LG_RAD_TO_DEG;
    c = select(c, c + 360.0f, c < 0.0f);
    int8 ic, ig;
    float8 tc, tg;
    lg_locate8(angles + L.c_angles, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, &ic, &tc);
    lg_locate8(angles + L.g_angles, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, &ig, &tg);
    const float8 I = lg_fetch8(L, LG_LID_TABLE_ARGS, ic, tc, ig, tg, gamma);
    const float8 geometric = h * inv_r * inv_r * inv_r * mean;
    const float3 eu = (float3)(dot(lum->to_local0.xyz, F.u_axis.xyz), dot(lum->to_local1.xyz, F.u_axis.xyz),
                               dot(lum->to_local2.xyz, F.u_axis.xyz));
    const float3 ev = (float3)(dot(lum->to_local0.xyz, F.v_axis.xyz), dot(lum->to_local1.xyz, F.v_axis.xyz),
                               dot(lum->to_local2.xyz, F.v_axis.xyz));
    const float8 wc = L.c_inv_step > 0.0f ? (float8)(1.0f / L.c_inv_step)
                                          : lg_gather8(angles + L.c_angles + 1, ic) - lg_gather8(angles + L.c_angles, ic);
    const float8 wg = L.g_inv_step > 0.0f ? (float8)(1.0f / L.g_inv_step)
                                          : lg_gather8(angles + L.g_angles + 1, ig) - lg_gather8(angles + L.g_angles, ig);
    const float8 bound = lg_curvature_bound8(L, angles, lx * inv_r, ly * inv_r, lz * inv_r, eu, ev, F.du * inv_r,
                                             F.dv * inv_r, c, gamma, ic, tc, wc, ig, tg, wg);
    const int8 near = r2 <= near_r2;
    e += select(lum->position.w * I * geometric, (float8)(0.0f), near);
    err += select(lum->position.w * fabs(geometric) * bound, (float8)(INFINITY), near);
  }
  vstore8(select((float8)(0.0f), e, valid), 0, direct_lux + slot0);
  vstore8(select((float8)(0.0f), err, valid), 0, bound_lux + slot0);
}

/* The largest far-pass value of each face: one work item per face, in slot order. */
__kernel void lg_face_max(__constant const lg_face* faces, __global const float* direct_lux, __global float* face_max) {
  const int f = (int)get_global_id(0);
  if (f >= LG_FACE_COUNT) return;
  const lg_face F = faces[f];
  float m = 0.0f;
  for (int i = 0; i < F.nu * F.nv; ++i) m = fmax(m, direct_lux[F.first_texel + i]);
  face_max[f] = m;
}

/* The texel's tolerance: LG_CURV_TOL of its value, never of less than LG_CURV_RELEVANT of its
 * face's maximum (the contract's promise covers texels above 1 % of it). */
LG_INLINE float lg_texel_tolerance(float value, float face_max) {
  return LG_CURV_TOL * fmax(value, LG_CURV_RELEVANT * face_max);
}

/* Lists the texels that lg_direct_refine recomputes: a luminaire's near field holds the cell
 * (bound infinite), or the curvature bound exceeds the texel's tolerance. The list order
 * depends on the atomics; the values do not (each listed texel is computed by one work item). */
__kernel void lg_refine_select(__constant const lg_face* faces, __global const float* direct_lux,
                               __global const float* bound_lux, __global const float* face_max, const int slot_count,
                               __global int* list, __global int* count) {
  const int t = (int)get_global_id(0);
  if (t >= slot_count) return;
  const int f = lg_face_of(faces, t);
  if (bound_lux[t] > lg_texel_tolerance(direct_lux[t], face_max[f])) list[atomic_inc(count)] = t;
}

/* Recomputes the listed texels: for every luminaire, the sub-cell integral when its near field
 * holds the cell or its curvature bound asks for sub-cells, else the far value, and overwrites
 * the far pass's value. Nothing is subtracted: close to a face the far formula's mean factor
 * is far below zero (-624 at 1 mm for a 5 cm cell), and (near - far) would lose the near value
 * to float cancellation. The texel's tolerance is shared among the luminaires in proportion to
 * the square root of their bounds (the split that needs the fewest sub-cells). */
__kernel void lg_direct_refine(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                               const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                               __global const float* angles, __global const int* luts, __global const int* list,
                               __global const int* count, __global const float* face_max, __global float* direct_lux) {
  const int i = (int)get_global_id(0);
  if (i >= count[0]) return;
  const int t = list[i]; /* a slot index */
  const int f = lg_face_of(faces, t);
  const lg_face F = faces[f];
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz, n = F.normal.xyz;
  const float3 corner = lg_cell_corner(F, t);
  const float3 centre = corner + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  const float s = fmax(F.du, F.dv);
  const float tol = lg_texel_tolerance(direct_lux[t], face_max[f]);
  float root_sum = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    float screen;
    float4 split;
    lg_far_illuminance(&lums[k], lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, F.du, F.dv, &screen,
                       &split);
    root_sum += sqrt(lums[k].position.w * screen);
  }
  float e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    const lg_lid L = lids[lums[k].lid];
    const float w = lums[k].position.w;
    float screen;
    float4 split;
    const float far_value = lg_far_illuminance(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, F.du, F.dv,
                                               &screen, &split);
    const float share = root_sum > 0.0f ? tol * sqrt(w * screen) / root_sum : 0.0f;
    const float3 d = centre - lums[k].position.xyz;
    /* Only where this luminaire's own bound exceeds its share, or its near field holds the cell. */
    const bool refine = lg_is_near(s, dot(d, d)) || w * screen > share;
    const float value = refine ? lg_adaptive_illuminance(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n,
                                                         F.du, F.dv, w > 0.0f ? share / w : 0.0f)
                               : far_value;
    e += w * value;
  }
  direct_lux[t] = e;
}

/* Work-group partial fluxes of the 9 channels (7 faces, then the frieze and walls bands; a
 * wall texel gives its flux to the bands by the fraction of its area in each: the device copy
 * of WallBands::frieze_length / walls_length in host/scene/wall_bands.hpp). Each work item
 * first sums LG_FLUX_CHUNK consecutive slots in order (PoCL runs this far faster than a
 * local-memory tree over single texels, PLATFORM.md), then the work-group adds the items'
 * sums in local memory in index order. No atomics: bit-identical run to run. */
#define LG_FLUX_CHUNK 64
__kernel void lg_flux_partials(__constant const lg_face* faces, __global const float* direct_lux,
                               const int slot_count, __global float* partial_flux, __local float* scratch) {
  const int item = (int)get_global_id(0);
  const int lid = (int)get_local_id(0);
  const int lsize = (int)get_local_size(0);
  float flux[LG_FLUX_CHANNELS];
  for (int c = 0; c < LG_FLUX_CHANNELS; ++c) flux[c] = 0.0f;
  const int begin = item * LG_FLUX_CHUNK;
  const int end = min(begin + LG_FLUX_CHUNK, slot_count);
  for (int t = begin; t < end; ++t) {
    const int f = lg_face_of(faces, t);
    const lg_face F = faces[f];
    const float cell_flux = direct_lux[t] * F.du * F.dv; /* padding slots hold 0 */
    flux[f] += cell_flux;
    if (F.is_wall) {
      const float z0 = lg_cell_corner(F, t).z, z1 = z0 + F.dv;
      const float frieze = fmax(0.0f, z1 - fmax(z0, F.band_high_z));
      const float walls = fmax(0.0f, fmin(z1, F.band_high_z) - fmax(z0, F.band_low_z));
      flux[LG_CHANNEL_FRIEZE] += cell_flux * (frieze / F.dv);
      flux[LG_CHANNEL_WALLS] += cell_flux * (walls / F.dv);
    }
  }
  for (int c = 0; c < LG_FLUX_CHANNELS; ++c) scratch[c * lsize + lid] = flux[c];
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lid < LG_FLUX_CHANNELS) {
    float sum = 0.0f;
    for (int i = 0; i < lsize; ++i) sum += scratch[lid * lsize + i];
    partial_flux[get_group_id(0) * LG_FLUX_CHANNELS + lid] = sum;
  }
}
