/* Direct illuminance of every texel of every face from every luminaire. One launch covers all
 * faces: the flat texel index is mapped to its face by the face table.
 *
 * A texel's value is the mean illuminance over its cell (contract). Far from a source
 * (s/r < LG_NEAR_FIELD_RATIO, s the larger cell side, r the distance to the cell centre) the
 * centre value I cos(theta) / r^2 is within 0.1 % of the mean. Nearer, the cell is cut into
 * n x n sub-cells and E = sum I(sub-cell centre) * Omega(sub-cell) / cell area, where Omega is
 * the exact solid angle of the sub-cell (two triangles, Van Oosterom and Strackee 1983). For an
 * isotropic source this is exact for any n, so face fluxes stay right even for a source a few
 * millimetres from a wall (docs/direct.md).
 *
 * Two kernels share that rule: lg_direct_far evaluates every texel with the centre formula in
 * a branch-free loop (so CPU devices can vectorise across work items), then lg_direct_near
 * recomputes, with the full rule, the few texels the host listed as near some luminaire. */

/* Exact solid angle of the axis-aligned rectangle [x0,x1] x [y0,y1] on a plane at distance h
 * from the observer, coordinates relative to the observer's foot point. */
inline float lg_rectangle_solid_angle(float x0, float x1, float y0, float y1, float h) {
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

/* Mean direct illuminance over one cell from one luminaire (without its candela scale). */
inline float lg_cell_illuminance(LG_LUM_SPACE const lg_luminaire* lum, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                                 __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                 float3 v, float3 n, float du, float dv) {
  const float3 lp = lum->position.xyz;
  const float h = dot(lp - corner, n); /* distance of the source in front of the face plane */
  if (h <= 0.0f) return 0.0f;
  const lg_lid L = lids[lum->lid];
  const float3 centre = corner + (0.5f * du) * u + (0.5f * dv) * v;
  const float3 d = centre - lp;
  const float r2 = dot(d, d);
  const float s = fmax(du, dv);
  if (s * s < (LG_NEAR_FIELD_RATIO * LG_NEAR_FIELD_RATIO) * r2) {
    const float inv_r = rsqrt(r2);
    return lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, lg_to_local(lum, centre)) * h * inv_r * inv_r * inv_r;
  }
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

/* Face of a flat texel index, without a data-dependent loop. */
inline int lg_face_of(__constant const lg_face* faces, int texel) {
  int f = 0;
  for (int k = 1; k < LG_FACE_COUNT; ++k) f += texel >= faces[k].first_texel ? 1 : 0;
  return f;
}

inline float3 lg_cell_corner(lg_face F, int texel) {
  const int local_index = texel - F.first_texel;
  const int iv = local_index / F.nu;
  const int iu = local_index - iv * F.nu;
  return F.origin.xyz + ((float)iu * F.du) * F.u_axis.xyz + ((float)iv * F.dv) * F.v_axis.xyz;
}

__kernel void lg_direct_far(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                            const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                            __global const float* angles, __global const int* luts, const int texel_count,
                            __global float* direct_lux) {
  const int t = (int)get_global_id(0);
  if (t >= texel_count) return;
  const lg_face F = faces[lg_face_of(faces, t)];
  const float3 n = F.normal.xyz;
  const float3 centre = lg_cell_corner(F, t) + (0.5f * F.du) * F.u_axis.xyz + (0.5f * F.dv) * F.v_axis.xyz;
  float e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    const float3 d = centre - lums[k].position.xyz;
    const float h = fmax(-dot(d, n), 0.0f); /* 0 when the source is behind the face */
    const float inv_r = rsqrt(dot(d, d));
    const float I = lg_intensity(lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, lg_to_local(&lums[k], centre));
    e += lums[k].position.w * I * h * inv_r * inv_r * inv_r;
  }
  direct_lux[t] = e;
}

/* Recomputes the listed texels with the full near/far rule for every luminaire. Each texel
 * is written by one work item, so the result does not depend on the list order. */
__kernel void lg_direct_near(__constant const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                             const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                             __global const float* angles, __global const int* luts,
                             __global const int* near_texels, const int near_count, __global float* direct_lux) {
  const int i = (int)get_global_id(0);
  if (i >= near_count) return;
  const int t = near_texels[i];
  const lg_face F = faces[lg_face_of(faces, t)];
  const float3 corner = lg_cell_corner(F, t);
  float e = 0.0f;
  for (int k = 0; k < luminaire_count; ++k) {
    e += lums[k].position.w * lg_cell_illuminance(&lums[k], lids, LG_LID_TABLE_ARGS, angles, luts, corner, F.u_axis.xyz,
                                                  F.v_axis.xyz, F.normal.xyz, F.du, F.dv);
  }
  direct_lux[t] = e;
}

/* Work-group partial fluxes of the 9 channels (7 faces, then the frieze and walls bands; a
 * wall texel gives its flux to the bands by the fraction of its area in each). Fixed order:
 * bit-identical run to run, no atomics. 8 slices per channel are summed sequentially, then the
 * 8 slice sums. */
__kernel void lg_flux_partials(__constant const lg_face* faces, __global const float* direct_lux,
                               const int texel_count, __global float* partial_flux, __local float* scratch) {
  const int t = (int)get_global_id(0);
  const int lid = (int)get_local_id(0);
  const int lsize = (int)get_local_size(0);
  float flux[LG_FLUX_CHANNELS];
  for (int c = 0; c < LG_FLUX_CHANNELS; ++c) flux[c] = 0.0f;
  if (t < texel_count) {
    const int f = lg_face_of(faces, t);
    const lg_face F = faces[f];
    const float cell_flux = direct_lux[t] * F.du * F.dv;
    flux[f] = cell_flux;
    if (F.is_wall) {
      const float z0 = lg_cell_corner(F, t).z, z1 = z0 + F.dv;
      const float frieze = fmax(0.0f, z1 - fmax(z0, F.band_high_z));
      const float walls = fmax(0.0f, fmin(z1, F.band_high_z) - fmax(z0, F.band_low_z));
      flux[LG_CHANNEL_FRIEZE] = cell_flux * (frieze / F.dv);
      flux[LG_CHANNEL_WALLS] = cell_flux * (walls / F.dv);
    }
  }
  for (int c = 0; c < LG_FLUX_CHANNELS; ++c) scratch[c * lsize + lid] = flux[c];
  barrier(CLK_LOCAL_MEM_FENCE);
  const int slices = 8;
  const int slice_len = (lsize + slices - 1) / slices;
  __local float* slice_sums = scratch + LG_FLUX_CHANNELS * lsize;
  if (lid < LG_FLUX_CHANNELS * slices) {
    const int c = lid / slices, s = lid - c * slices;
    const int begin = s * slice_len, end = min(begin + slice_len, lsize);
    float sum = 0.0f;
    for (int i = begin; i < end; ++i) sum += scratch[c * lsize + i];
    slice_sums[lid] = sum;
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  if (lid < LG_FLUX_CHANNELS) {
    float sum = 0.0f;
    for (int s = 0; s < slices; ++s) sum += slice_sums[lid * slices + s];
    partial_flux[get_group_id(0) * LG_FLUX_CHANNELS + lid] = sum;
  }
}
