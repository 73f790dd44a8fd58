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
 * exactly and blended here, because GPU linear filtering keeps only 8 bits of the fraction. */
#ifdef LG_LID_IMAGE
#define LG_LID_TABLE_PARAM __read_only image2d_t lid_table, const int lid_pitch
__constant sampler_t lg_lid_sampler = CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_NEAREST;
#define LG_LID_FETCH(px, py) read_imagef(lid_table, lg_lid_sampler, (int2)((px), (py))).x
#else
#define LG_LID_TABLE_PARAM __global const float* lid_table, const int lid_pitch
#define LG_LID_FETCH(px, py) lid_table[(py) * lid_pitch + (px)]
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
  const float i00 = LG_LID_FETCH(x, y);
  const float i10 = LG_LID_FETCH(x + 1, y);
  const float i01 = LG_LID_FETCH(x, y + 1);
  const float i11 = LG_LID_FETCH(x + 1, y + 1);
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

/* The bilinear blend of lg_intensity_at for located angles (ic, tc) and (ig, tg). */
LG_INLINE float8 lg_fetch8(lg_lid L, LG_LID_TABLE_PARAM, int8 ic, float8 tc, int8 ig, float8 tg, float8 gamma) {
  int xv[8], yv[8];
  vstore8(ic + L.atlas_x, 0, xv);
  vstore8(ig + L.atlas_y, 0, yv);
  float v00[8], v10[8], v01[8], v11[8];
  for (int j = 0; j < 8; ++j) {
    v00[j] = LG_LID_FETCH(xv[j], yv[j]);
    v10[j] = LG_LID_FETCH(xv[j] + 1, yv[j]);
    v01[j] = LG_LID_FETCH(xv[j], yv[j] + 1);
    v11[j] = LG_LID_FETCH(xv[j] + 1, yv[j] + 1);
  }
  const float8 i00 = vload8(0, v00), i10 = vload8(0, v10), i01 = vload8(0, v01), i11 = vload8(0, v11);
  const float8 low = i00 + (i10 - i00) * tc;
  const float8 high = i01 + (i11 - i01) * tc;
  const float8 value = low + (high - low) * tg;
  return select(value, (float8)(0.0f), (gamma < L.g_lit_lo) | (gamma > L.g_lit_hi));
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

#endif
