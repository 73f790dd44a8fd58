/* Point illuminance at sensors with arbitrary normals: E = sum I cos(theta) / r^2, with
 * cos(theta) clamped at 0 for a sensor facing away; at cylindrical sensors sin(theta) / pi in
 * its place. Same lookup path and visibility as the texels. */
__kernel void lg_sensors(LG_LUM_SPACE const lg_luminaire* lums, const int luminaire_count,
                         __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                         __global const float* angles, __global const int* luts,
                         __global const lg_sensor* sensors, const int sensor_count,
                         __global float* sensor_lux LG_OCC_PARAMS) {
  const int i = (int)get_global_id(0);
  if (i >= sensor_count) return;
  const float3 p = sensors[i].position.xyz;
  const float3 n = sensors[i].normal.xyz;
  const bool cylinder = sensors[i].normal.w == (float)LG_SENSOR_CYLINDRICAL;
  float e = 0.0f;
  for (int b = 0; b < luminaire_count; b += lums[b].block) {
    if (!lg_in_band(&lums[b], p)) continue;
    for (int k = b; k < b + lums[b].block; ++k) {
      const float3 to_lum = lums[k].position.xyz - p;
      const float r2 = dot(to_lum, to_lum);
      if (r2 <= 0.0f) continue;
      const float inv_r = rsqrt(r2);
      /* The plane's cosine, or the cylinder's sin(theta) / pi. */
      const float dz = to_lum.z * inv_r;
      const float cos_theta = cylinder ? sqrt(fmax(0.0f, 1.0f - dz * dz)) * M_1_PI_F : dot(n, to_lum) * inv_r;
      if (cos_theta <= 0.0f) continue;
#ifdef LG_OCCLUSION
      if (lg_segment_blocked(p, lums[k].position.xyz, LG_OCC_ARGS)) continue;
#endif
      const float3 ld = lg_to_local(&lums[k], p);
      const float I = lg_intensity(lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, ld) * lg_part_share(&lums[k], ld);
      e += lums[k].position.w * I * cos_theta * inv_r * inv_r;
    }
  }
  sensor_lux[i] = e;
}
