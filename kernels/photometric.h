/* Shared device functions: a float atan2 good to about 1e-7 relative, the luminaire frame and
 * the exact-bilinear lookup of an intensity distribution from the LID atlas.
 * See docs/lid-encoding.md. Included (embedded) after luxgrid_types.h. */
#ifndef LUXGRID_PHOTOMETRIC_H
#define LUXGRID_PHOTOMETRIC_H

#define LG_RAD_TO_DEG 57.295779513082320876f

/* atan on [0, 1]: reduce t > tan(pi/8) with atan(t) = pi/4 + atan((t-1)/(t+1)), then an odd
 * minimax polynomial on [0, tan(pi/8)] (peak relative error about 2e-7). The library atan2 is
 * the hot spot of this kernel on CPU devices (PLATFORM.md), hence our own. */
inline float lg_atan_unit(float t) {
  float base = 0.0f;
  if (t > 0.41421356237f) {
    t = (t - 1.0f) / (t + 1.0f);
    base = 0.78539816340f;
  }
  const float z = t * t;
  const float p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t;
  return base + p;
}

inline float lg_atan2(float y, float x) {
  const float ax = fabs(x), ay = fabs(y);
  const float mx = fmax(ax, ay), mn = fmin(ax, ay);
  const float t = mx > 0.0f ? mn / mx : 0.0f;
  float a = lg_atan_unit(t);
  if (ay > ax) a = 1.57079632679f - a;
  if (x < 0.0f) a = 3.14159265359f - a;
  return y < 0.0f ? -a : a;
}

/* First index i of the interval [ang[i], ang[i+1]] that holds `a` (n angles, n >= 2). The LUT
 * cell gives an interval at or below the right one; a few compares finish the search, so the
 * result is exact on any grid. */
inline int lg_find_interval(__global const float* ang, int n, __global const int* lut, int lut_size, float scale, float a) {
  int k = (int)(a * scale);
  k = clamp(k, 0, lut_size - 1);
  int i = lut[k];
  while (i < n - 2 && a >= ang[i + 1]) ++i;
  return i;
}

__constant sampler_t lg_lid_sampler = CLK_NORMALIZED_COORDS_FALSE | CLK_ADDRESS_CLAMP_TO_EDGE | CLK_FILTER_NEAREST;

/* I(C, gamma) in the file's candela (before the luminaire's scale) for a direction given in
 * the luminaire's photometric frame: gamma = 0 along -z, C = 0 along +x, C = 90 along +y.
 * The four atlas texels are fetched with a nearest sampler and blended here, because GPU
 * linear filtering keeps only 8 bits of the fraction. */
inline float lg_intensity(lg_lid L, __read_only image2d_t atlas, __global const float* angles,
                          __global const int* luts, float3 dir) {
  const float horizontal = sqrt(dir.x * dir.x + dir.y * dir.y);
  const float gamma = lg_atan2(horizontal, -dir.z) * LG_RAD_TO_DEG;
  float c = lg_atan2(dir.y, dir.x) * LG_RAD_TO_DEG;
  if (c < 0.0f) c += 360.0f;
  __global const float* ca = angles + L.c_angles;
  __global const float* ga = angles + L.g_angles;
  const int ic = lg_find_interval(ca, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, c);
  const int ig = lg_find_interval(ga, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, gamma);
  const float tc = clamp((c - ca[ic]) / (ca[ic + 1] - ca[ic]), 0.0f, 1.0f);
  const float tg = clamp((gamma - ga[ig]) / (ga[ig + 1] - ga[ig]), 0.0f, 1.0f);
  const int2 base = (int2)(L.atlas_x + ic, L.atlas_y + ig);
  const float i00 = read_imagef(atlas, lg_lid_sampler, base).x;
  const float i10 = read_imagef(atlas, lg_lid_sampler, base + (int2)(1, 0)).x;
  const float i01 = read_imagef(atlas, lg_lid_sampler, base + (int2)(0, 1)).x;
  const float i11 = read_imagef(atlas, lg_lid_sampler, base + (int2)(1, 1)).x;
  const float low = i00 + (i10 - i00) * tc;  /* gamma = ga[ig] */
  const float high = i01 + (i11 - i01) * tc; /* gamma = ga[ig + 1] */
  return low + (high - low) * tg;
}

/* Direction from the luminaire to point p, in the luminaire's photometric frame. */
inline float3 lg_to_local(LG_LUM_SPACE const lg_luminaire* lum, float3 p) {
  const float3 d = p - lum->position.xyz;
  return (float3)(dot(lum->to_local0.xyz, d), dot(lum->to_local1.xyz, d), dot(lum->to_local2.xyz, d));
}

#endif
