/* Direct illuminance of every texel of every face from every luminaire. One launch covers all
 * faces: the flat texel index is mapped to its face by the face table.
 *
 * A texel's value is the mean illuminance over its cell (contract). Far from a source
 * (s/r < LG_NEAR_FIELD_RATIO, s the larger cell side, r the distance to the cell centre) the
 * centre value I cos(theta) / r^2 times a second-order mean of the geometric term stands for
 * the mean. The curvature of the intensity itself across the cell is not corrected, so a
 * narrow beam on coarse cells errs by more than 0.1 % (docs/direct.md has measured figures).
 * Nearer, the cell is cut into n x n sub-cells and E = sum I(sub-cell centre) * Omega(sub-cell)
 * / cell area, where Omega is the exact solid angle of the sub-cell (two triangles, Van
 * Oosterom and Strackee 1983); for an isotropic source that sum is exact for any n. The near
 * pass recomputes the listed texels with the full rule and overwrites them (no subtraction,
 * so no float cancellation), down to the scene's minimum distance of a luminaire from a face.
 *
 * Two kernels share that rule: lg_direct_far evaluates every texel with the centre formula in
 * a branch-free loop (so CPU devices can vectorise across work items), then lg_direct_near
 * recomputes, with the full rule, the few texels the host listed as near some luminaire. */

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

/* Far-field mean illuminance of a cell (without the luminaire's candela scale). */
LG_INLINE float lg_far_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                   __global const float* angles, __global const int* luts, float3 centre, float3 u,
                                   float3 v, float3 n, float du, float dv) {
  const float3 d = centre - lum->position.xyz;
  const float h = fmax(-dot(d, n), 0.0f); /* 0 when the source is behind the face */
  const float r2 = dot(d, d);
  const float inv_r = rsqrt(r2);
  const float mean = lg_cell_mean_factor(dot(d, u), dot(d, v), r2, du, dv);
  return lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, lg_to_local(lum, centre)) * h * inv_r * inv_r * inv_r * mean;
}

/* Near-field mean illuminance of the cell with corner `corner`: sub-cells weighted by their
 * exact solid angle (without the luminaire's candela scale). */
LG_INLINE float lg_near_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                    __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                    float3 v, float3 n, float du, float dv, float r2) {
  const float3 lp = lum->position.xyz;
  const float h = dot(lp - corner, n);
  if (h <= 0.0f) return 0.0f;
  const float s = fmax(du, dv);
  const int n_sub = min((int)ceil(LG_SUBCELLS_PER_RATIO * s * rsqrt(r2)), LG_MAX_SUBCELLS);
  const float3 foot = lp - h * n; /* foot of the perpendicular from the source */
  const float a = dot(foot - corner, u);
  const float b = dot(foot - corner, v);
  const float sx = du / (float)n_sub, sy = dv / (float)n_sub;
  float flux_per_cd = 0.0f; /* sum of I * Omega, in cd sr */
  for (int j = 0; j < n_sub; ++j) {
    const float y0 = (float)j * sy - b;
    for (int i = 0; i < n_sub; ++i) {
      const float x0 = (float)i * sx - a;
      const float omega = lg_rectangle_solid_angle(x0, x0 + sx, y0, y0 + sy, h);
      const float3 p = foot + (x0 + 0.5f * sx) * u + (y0 + 0.5f * sy) * v;
      flux_per_cd += lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, lg_to_local(lum, p)) * omega;
    }
  }
  return flux_per_cd / (du * dv);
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

/* One work item per slot: the centre formula for every luminaire (GPUs). */
__kernel void lg_direct_far(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                            const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                            __global const float* angles, __global const int* luts, const int slot_count,
                            __global float* direct_lux) {
  const int t = (int)get_global_id(0);
  if (t >= slot_count) return;
  const lg_face F = faces[lg_face_of(faces, t)];
  if (t - F.first_texel >= F.nu * F.nv) {
    direct_lux[t] = 0.0f; /* padding slot */
    return;
  }
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz;
  const float3 centre = lg_cell_corner(F, t) + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  float e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    e += lums[k].position.w * lg_far_illuminance(&lums[k], lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, centre, u, v,
                                                 F.normal.xyz, F.du, F.dv);
  }
  direct_lux[t] = e;
}

/* Eight slots per work item with explicit float8 arithmetic (CPU devices: one AVX lane per
 * texel; PoCL does not vectorise the scalar kernel across work items because of its luminaire
 * loop). Same operations as lg_direct_far and lg_intensity, lane by lane. */
__kernel void lg_direct_far8(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                             const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                             __global const float* angles, __global const int* luts, const int slot_count,
                             __global float* direct_lux) {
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
  float8 e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    LG_LUM_SPACE const lg_luminaire* lum = &lums[k];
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
    const float8 I = lg_intensity8(lids[lum->lid], LG_LID_TABLE_ARGS, angles, luts, lx, ly, lz);
    e += lum->position.w * I * h * inv_r * inv_r * inv_r * mean;
  }
  vstore8(select((float8)(0.0f), e, valid), 0, direct_lux + slot0);
}

/* Recomputes the listed texels with the full rule: for every luminaire, the sub-cell integral
 * when its near field holds the cell, else the far value, and overwrites the far pass's
 * value. Nothing is subtracted: close to a face the far formula's mean factor is far below
 * zero (-624 at 1 mm for a 5 cm cell), and (near - far) would lose the near value to float
 * cancellation. Each texel is handled by one work item, in luminaire order, so the result does
 * not depend on the list order. */
__kernel void lg_direct_near(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                             const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                             __global const float* angles, __global const int* luts,
                             __global const int* near_texels, const int near_count, __global float* direct_lux) {
  const int i = (int)get_global_id(0);
  if (i >= near_count) return;
  const int t = near_texels[i]; /* a slot index */
  const lg_face F = faces[lg_face_of(faces, t)];
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz, n = F.normal.xyz;
  const float3 corner = lg_cell_corner(F, t);
  const float3 centre = corner + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  const float s = fmax(F.du, F.dv);
  float e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    const float3 d = centre - lums[k].position.xyz;
    const float r2 = dot(d, d);
    const lg_lid L = lids[lums[k].lid];
    const float value = lg_is_near(s, r2)
                            ? lg_near_illuminance(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, F.du, F.dv, r2)
                            : lg_far_illuminance(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, F.du, F.dv);
    e += lums[k].position.w * value;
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
