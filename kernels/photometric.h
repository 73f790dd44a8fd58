/* Shared device functions of the direct program: the luminaire frame and the exact-bilinear
 * lookup of an intensity distribution from the LID atlas.
 * See docs/lid-encoding.md. Included (embedded) after luxgrid_types.h. */
#ifndef LUXGRID_PHOTOMETRIC_H
#define LUXGRID_PHOTOMETRIC_H

/* Interval i and fraction t of angle `a` on one axis of a distribution. Uniform grids use
 * the fractional index a / step directly. Irregular ones use the LUT: its cells are no wider
 * than the smallest interval, so the interval holding the cell start is at most one away from
 * the right one (or two, when float rounding puts `a` in the neighbouring cell); three fixed
 * compares finish the search, exact on any grid and without a data-dependent loop (which
 * would stop CPU drivers from vectorising across work items). */
LG_INLINE void lg_locate(__global const float* ang, int n, __global const int* lut, int lut_size, float scale,
                      float inv_step, float a, int* i_out, float* t_out) {
  if (inv_step > 0.0f) {
    const float f = a * inv_step;
    const int i = min((int)f, n - 2);
    *i_out = i;
    *t_out = clamp(f - (float)i, 0.0f, 1.0f);
    return;
  }
  int i = lut[clamp((int)(a * scale), 0, lut_size - 1)];
  i -= (i > 0 && a < ang[i]) ? 1 : 0;
  i += (i < n - 2 && a >= ang[i + 1]) ? 1 : 0;
  i += (i < n - 2 && a >= ang[i + 1]) ? 1 : 0;
  *i_out = i;
  *t_out = clamp((a - ang[i]) / (ang[i + 1] - ang[i]), 0.0f, 1.0f);
}

/* The LID atlas is an image (LG_LID_IMAGE defined, the default on GPUs) or, on devices whose
 * image reads are slow software paths (PoCL on CPUs, see host/device_quirks.hpp), the same
 * texels in a plain buffer with row pitch lid_pitch. Either way the four texels are fetched
 * exactly and blended here, because GPU linear filtering keeps only 8 bits of the fraction.
 * Each texel is a float4 (docs/lid-encoding.md): x the candela value, y the signed slope change
 * in gamma at that node (cd/deg), z the signed slope change in C (cd per degree of C), w 0. */
#ifdef LG_LID_IMAGE
#define LG_LID_TABLE_PARAM __read_only image2d_t lid_table, const int lid_pitch
__constant sampler_t lg_lid_sampler = CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_NEAREST;
#define LG_LID_FETCH(px, py) read_imagef(lid_table, lg_lid_sampler, (int2)((px), (py)))
#else
#define LG_LID_TABLE_PARAM __global const float* lid_table, const int lid_pitch
#define LG_LID_FETCH(px, py) vload4((py) * lid_pitch + (px), lid_table)
#endif
#define LG_LID_TABLE_ARGS lid_table, lid_pitch

/* C and gamma (degrees) of a direction given in the luminaire's photometric frame: gamma = 0
 * along -z, C = 0 along +x, C = 90 along +y. */
LG_INLINE void lg_photometric_angles(float3 dir, float* c_out, float* gamma_out) {
  const float horizontal = sqrt(dir.x * dir.x + dir.y * dir.y);
  *gamma_out = lg_atan2(horizontal, -dir.z) * LG_RAD_TO_DEG;
  float c = lg_atan2(dir.y, dir.x) * LG_RAD_TO_DEG;
  if (c < 0.0f) c += 360.0f;
  *c_out = c;
}

/* I(C, gamma) in the file's candela (before the luminaire's scale). */
LG_INLINE float lg_intensity_at(lg_lid L, LG_LID_TABLE_PARAM, __global const float* angles, __global const int* luts,
                                float c, float gamma) {
  int ic, ig;
  float tc, tg;
  lg_locate(angles + L.c_angles, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, &ic, &tc);
  lg_locate(angles + L.g_angles, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, &ig, &tg);
  const int x = L.atlas_x + ic, y = L.atlas_y + ig;
  const float i00 = LG_LID_FETCH(x, y).x;
  const float i10 = LG_LID_FETCH(x + 1, y).x;
  const float i01 = LG_LID_FETCH(x, y + 1).x;
  const float i11 = LG_LID_FETCH(x + 1, y + 1).x;
  const float low = i00 + (i10 - i00) * tc;  /* gamma = ga[ig] */
  const float high = i01 + (i11 - i01) * tc; /* gamma = ga[ig + 1] */
  /* Outside the measured gamma range there is no light, with no ramp (the cell beyond the last
   * measured row would otherwise blend towards the row of 0 at 180). A select, not an early
   * return, so the lookup stays branch-free across work items. */
  const float value = low + (high - low) * tg;
  return (gamma < L.g_lit_lo || gamma > L.g_lit_hi) ? 0.0f : value;
}

/* I for a direction given in the luminaire's photometric frame. */
LG_INLINE float lg_intensity(lg_lid L, LG_LID_TABLE_PARAM, __global const float* angles, __global const int* luts,
                             float3 dir) {
  float c, gamma;
  lg_photometric_angles(dir, &c, &gamma);
  return lg_intensity_at(L, LG_LID_TABLE_ARGS, angles, luts, c, gamma);
}

/* float8 version of lg_locate and lg_intensity for lg_direct_far8: the same operations, with
 * select() in place of the branches. */
LG_INLINE void lg_locate8(__global const float* ang, int n, __global const int* lut, int lut_size, float scale,
                          float inv_step, float8 a, int8* i_out, float8* t_out) {
  if (inv_step > 0.0f) { /* the same for every lane: one distribution per luminaire */
    const float8 f = a * inv_step;
    const int8 i = min(convert_int8(f), (int8)(n - 2));
    *i_out = i;
    *t_out = clamp(f - convert_float8(i), 0.0f, 1.0f);
    return;
  }
  float av[8], tv[8];
  int iv[8];
  vstore8(a, 0, av);
  for (int j = 0; j < 8; ++j) {
    int i = lut[clamp((int)(av[j] * scale), 0, lut_size - 1)];
    i -= (i > 0 && av[j] < ang[i]) ? 1 : 0;
    i += (i < n - 2 && av[j] >= ang[i + 1]) ? 1 : 0;
    i += (i < n - 2 && av[j] >= ang[i + 1]) ? 1 : 0;
    iv[j] = i;
    tv[j] = clamp((av[j] - ang[i]) / (ang[i + 1] - ang[i]), 0.0f, 1.0f);
  }
  *i_out = vload8(0, iv);
  *t_out = vload8(0, tv);
}

/* The four atlas texels around located angles, lane by lane: candela values i00..i11 (C, gamma
 * corners) and the kinks at the two gamma nodes (interpolated in C) and at the two C nodes
 * (interpolated in gamma). */
LG_INLINE void lg_fetch8(lg_lid L, LG_LID_TABLE_PARAM, int8 ic, float8 tc, int8 ig, float8 tg, float8* i00, float8* i10,
                         float8* i01, float8* i11, float8* kg0, float8* kg1, float8* kc0, float8* kc1) {
  int xv[8], yv[8];
  vstore8(ic + L.atlas_x, 0, xv);
  vstore8(ig + L.atlas_y, 0, yv);
  float a00[8], a10[8], a01[8], a11[8], g00[8], g10[8], g01[8], g11[8], c00[8], c10[8], c01[8], c11[8];
  for (int j = 0; j < 8; ++j) {
    const float4 t00 = LG_LID_FETCH(xv[j], yv[j]);
    const float4 t10 = LG_LID_FETCH(xv[j] + 1, yv[j]);
    const float4 t01 = LG_LID_FETCH(xv[j], yv[j] + 1);
    const float4 t11 = LG_LID_FETCH(xv[j] + 1, yv[j] + 1);
    a00[j] = t00.x, a10[j] = t10.x, a01[j] = t01.x, a11[j] = t11.x;
    g00[j] = t00.y, g10[j] = t10.y, g01[j] = t01.y, g11[j] = t11.y;
    c00[j] = t00.z, c10[j] = t10.z, c01[j] = t01.z, c11[j] = t11.z;
  }
  *i00 = vload8(0, a00), *i10 = vload8(0, a10), *i01 = vload8(0, a01), *i11 = vload8(0, a11);
  const float8 G00 = vload8(0, g00), G10 = vload8(0, g10), G01 = vload8(0, g01), G11 = vload8(0, g11);
  const float8 C00 = vload8(0, c00), C10 = vload8(0, c10), C01 = vload8(0, c01), C11 = vload8(0, c11);
  *kg0 = G00 + (G10 - G00) * tc;
  *kg1 = G01 + (G11 - G01) * tc;
  *kc0 = C00 + (C01 - C00) * tg;
  *kc1 = C10 + (C11 - C10) * tg;
}

/* Width of interval i of an axis (lg_locate's grid). */
LG_INLINE float lg_interval_width(__global const float* ang, int i, float inv_step) {
  return inv_step > 0.0f ? 1.0f / inv_step : ang[i + 1] - ang[i];
}

/* Direction from the luminaire to point p, in the luminaire's photometric frame. */
LG_INLINE float3 lg_to_local(LG_LUM_SPACE const lg_luminaire* lum, float3 p) {
  const float3 d = p - lum->position.xyz;
  return (float3)(dot(lum->to_local0.xyz, d), dot(lum->to_local1.xyz, d), dot(lum->to_local2.xyz, d));
}

/* Distance from p to the bounding box of the luminaire's opening (0 inside it). */
LG_INLINE float lg_opening_distance(LG_LUM_SPACE const lg_luminaire* lum, float3 p) {
  const float3 d = p - (float3)(lum->to_local0.w, lum->to_local1.w, lum->to_local2.w);
  const float3 q = (float3)(dot(lum->to_local0.xyz, d), dot(lum->to_local1.xyz, d), dot(lum->to_local2.xyz, d));
  return length(fmax(fabs(q) - lum->extent.xyz, (float3)(0.0f)));
}

/* The part's share of the intensity toward the local direction ld (any length): LG_SHARE_*.
 * Host copy: part_share in host/direct/opening.cpp. */
LG_INLINE float lg_part_share(LG_LUM_SPACE const lg_luminaire* lum, float3 ld) {
  if (lum->share == LG_SHARE_ALL) return 1.0f;
  const float3 f = lum->facing.xyz;
  const float3 n = (float3)(dot(lum->to_local0.xyz, f), dot(lum->to_local1.xyz, f), dot(lum->to_local2.xyz, f));
  const float c = dot(n, ld);
  if (c <= 0.0f) return 0.0f;
  const float3 h = lum->extent.xyz, a = fabs(ld);
  if (lum->share == LG_SHARE_BOX) {
    /* Half of each face's area: top and bottom 2 h.x h.y, a side its half length times its
     * luminous height. */
    const float4 sh = lum->sides;
    const float top = 2.0f * h.x * h.y;
    const float proj = top * a.z + h.y * (sh.x * fmax(ld.x, 0.0f) + sh.z * fmax(-ld.x, 0.0f)) +
                       h.x * (sh.y * fmax(ld.y, 0.0f) + sh.w * fmax(-ld.y, 0.0f));
    const float mine = fabs(n.z) > 0.5f ? top : n.x > 0.5f ? h.y * sh.x : n.x < -0.5f ? h.y * sh.z : n.y > 0.5f ? h.x * sh.y : h.x * sh.w;
    return mine * c / proj;
  }
  /* The cylinder's ring: facets of width 2 pi r / N and height 2 h.z, facing multiples of 2 pi / N. */
  const float cap = M_PI_F * h.x * h.x, facet = (2.0f * M_PI_F / LG_CYLINDER_FACETS) * h.x * 2.0f * h.z;
  float ring = 0.0f;
  for (int k = 0; k < LG_CYLINDER_FACETS; ++k) {
    const float phi = (2.0f * M_PI_F / LG_CYLINDER_FACETS) * (float)k;
    ring += fmax(cos(phi) * ld.x + sin(phi) * ld.y, 0.0f);
  }
  return (fabs(n.z) > 0.5f ? cap : facet) * c / (cap * a.z + facet * ring);
}

/* Whether the entry is a quadrature point of an opening (not a point source). */
LG_INLINE bool lg_is_opening_point(LG_LUM_SPACE const lg_luminaire* lum) {
  return !(lum->extent.w <= 0.0f && lum->facing.w == INFINITY);
}

/* The near-field ratio of the entry (LG_NEAR_FIELD_RATIO, LG_OPENING_NEAR_RATIO). */
LG_INLINE float lg_near_ratio(LG_LUM_SPACE const lg_luminaire* lum) {
  return lg_is_opening_point(lum) ? LG_OPENING_NEAR_RATIO : LG_NEAR_FIELD_RATIO;
}

/* Whether the band that starts at `lum` is the one used at p (a point source: always). */
LG_INLINE bool lg_in_band(LG_LUM_SPACE const lg_luminaire* lum, float3 p) {
  if (!lg_is_opening_point(lum)) return true;
  const float e = lg_opening_distance(lum, p);
  return e >= lum->extent.w && e < lum->facing.w;
}

/* Whether the whole cell (corner c, edges eu and ev) lies outside the entry's measured gamma
 * range, where its table gives 0 (a downlight's ceiling; contract: no light past the last
 * measured angle). Two tests, each exact: the cone of half-angle asin(r / |d|) around the
 * centre's direction (r the half diagonal) misses the lit range; or, where the unlit side is a
 * convex cone (gamma > g_lit_hi >= 90, or gamma < g_lit_lo <= 90), all four corners lie in it,
 * and so does their hull. 0.01 degree to spare for float rounding. */
LG_INLINE bool lg_outside_lit_range(LG_LUM_SPACE const lg_luminaire* lum, const lg_lid L, float3 c, float3 eu, float3 ev) {
  const float3 centre = c + 0.5f * (eu + ev);
  const float r = 0.5f * length(eu + ev); /* a cell's edges are orthogonal: both diagonals alike */
  const float3 d = lg_to_local(lum, centre);
  const float dist = length(d);
  float az, gamma;
  if (dist > r) {
    lg_photometric_angles(d, &az, &gamma);
    const float spread = asin(r / dist) * LG_RAD_TO_DEG + 0.01f;
    if (gamma - spread > L.g_lit_hi || gamma + spread < L.g_lit_lo) return true;
  }
  const bool above = L.g_lit_hi >= 90.0f && L.g_lit_hi < 180.0f, below = L.g_lit_lo <= 90.0f && L.g_lit_lo > 0.0f;
  if (!above && !below) return false;
  bool all_above = above, all_below = below;
  const float3 corners[4] = {c, c + eu, c + ev, c + eu + ev};
  for (int k = 0; k < 4; ++k) {
    lg_photometric_angles(lg_to_local(lum, corners[k]), &az, &gamma);
    all_above = all_above && gamma > L.g_lit_hi + 0.01f;
    all_below = all_below && gamma < L.g_lit_lo - 0.01f;
  }
  return all_above || all_below;
}

/* Whether a part that emits only to its own side sends nothing to any point within `reach`
 * of p (its table is 0 behind its plane). */
LG_INLINE bool lg_faces_away(LG_LUM_SPACE const lg_luminaire* lum, float3 p, float reach) {
  return dot(lum->facing.xyz, p - lum->position.xyz) < -reach;
}

#endif
