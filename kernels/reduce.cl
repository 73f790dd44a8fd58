/* Second pass of the flux reduction: one work item per channel sums the work-group partials in
 * index order (deterministic). The partial count is small (texels / work-group size). */
__kernel void lg_reduce_partials(__global const float* partial_flux, const int group_count,
                                 __global float* channel_flux) {
  const int c = (int)get_global_id(0);
  if (c >= LG_FLUX_CHANNELS) return;
  /* Pairwise in blocks of 64 keeps the rounding error at float level for large grids. */
  float total = 0.0f;
  for (int b = 0; b < group_count; b += 64) {
    float block = 0.0f;
    const int end = min(b + 64, group_count);
    for (int g = b; g < end; ++g) block += partial_flux[g * LG_FLUX_CHANNELS + c];
    total += block;
  }
  channel_flux[c] = total;
}
