/* Small maths shared by every program: forced inlining and a float atan2 good to about 2e-7
 * relative (kernels/photometric.h and kernels/radiosity.cl use it). */
#ifndef LUXGRID_LG_MATH_H
#define LUXGRID_LG_MATH_H

#define LG_RAD_TO_DEG 57.295779513082320876f

/* Force inlining where the compiler is clang-based (PoCL, most vendors): a call left in the
 * texel loop stops PoCL from vectorising across work items (measured: lg_intensity missed the
 * inliner's threshold by 3). */
#if defined(__clang__)
#define LG_INLINE inline __attribute__((always_inline))
#else
#define LG_INLINE inline
#endif

/* atan on [0, 1]: reduce t > tan(pi/8) with atan(t) = pi/4 + atan((t-1)/(t+1)), then an odd
 * minimax polynomial on [0, tan(pi/8)] (peak relative error about 2e-7). The library atan2 is
 * the hot spot of this kernel on CPU devices (PLATFORM.md), hence our own. */
LG_INLINE float lg_atan_unit(float t) {
  float base = 0.0f;
  if (t > 0.41421356237f) {
    t = (t - 1.0f) / (t + 1.0f);
    base = 0.78539816340f;
  }
  const float z = t * t;
  const float p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t;
  return base + p;
}

LG_INLINE float lg_atan2(float y, float x) {
  const float ax = fabs(x), ay = fabs(y);
  const float mx = fmax(ax, ay), mn = fmin(ax, ay);
  const float t = mx > 0.0f ? mn / mx : 0.0f;
  float a = lg_atan_unit(t);
  if (ay > ax) a = 1.57079632679f - a;
  if (x < 0.0f) a = 3.14159265359f - a;
  return y < 0.0f ? -a : a;
}

/* float8 version of lg_atan2 (select() in place of the branches, the same operations). */
LG_INLINE float8 lg_atan2_8(float8 y, float8 x) {
  const float8 ax = fabs(x), ay = fabs(y);
  const float8 mx = fmax(ax, ay), mn = fmin(ax, ay);
  const float8 t0 = select((float8)(0.0f), mn / mx, mx > 0.0f);
  const int8 big = t0 > 0.41421356237f;
  const float8 t = select(t0, (t0 - 1.0f) / (t0 + 1.0f), big);
  const float8 base = select((float8)(0.0f), (float8)(0.78539816340f), big);
  const float8 z = t * t;
  const float8 p = (((8.05374449538e-2f * z - 1.38776856032e-1f) * z + 1.99777106478e-1f) * z - 3.33329491539e-1f) * z * t + t;
  float8 a = base + p;
  a = select(a, 1.57079632679f - a, ay > ax);
  a = select(a, 3.14159265359f - a, x < 0.0f);
  return select(a, -a, y < 0.0f);
}

#endif
