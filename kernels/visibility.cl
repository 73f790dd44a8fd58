/* Batch segment visibility: out[i] = 1 when the segment from a[i] to b[i] is blocked
 * (kernels/occlusion.h). The radiosity mode's visibility between patches and the tests use it. */
__kernel void lg_segments_blocked(__global const float4* a, __global const float4* b, const int count,
                                  const lg_occlusion grid, __global const lg_box* boxes,
                                  __global const lg_wall* walls, __global const int* cell_start,
                                  __global const int* cell_items, __global int* out) {
  const int i = get_global_id(0);
  if (i >= count) return;
  out[i] = lg_segment_blocked(a[i].xyz, b[i].xyz, grid, boxes, walls, cell_start, cell_items) ? 1 : 0;
}
