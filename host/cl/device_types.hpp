#pragma once
// Host view of kernels/luxgrid_types.h: the one definition of each device struct, checked here
// for size and layout so that a change on either side fails to compile instead of corrupting
// buffers.
#include <luxgrid/surfaces.hpp>

#include <cstddef>

#include "host/cl/opencl.hpp"
#include "luxgrid_types.h"

namespace luxgrid::detail {

static_assert(sizeof(lg_float4) == 16, "float4 must be 16 bytes");
static_assert(sizeof(lg_face) == 96, "lg_face layout changed");
static_assert(offsetof(lg_face, u_axis) == 16 && offsetof(lg_face, normal) == 48 && offsetof(lg_face, du) == 64 &&
                  offsetof(lg_face, first_texel) == 80 && offsetof(lg_face, band_high_z) == 92,
              "lg_face offsets changed");
static_assert(sizeof(lg_luminaire) == 128 && offsetof(lg_luminaire, extent) == 64 && offsetof(lg_luminaire, sides) == 96 &&
                  offsetof(lg_luminaire, lid) == 112 && offsetof(lg_luminaire, block) == 116,
              "lg_luminaire layout changed");
static_assert(sizeof(lg_lid) == 80 && offsetof(lg_lid, c_lut_scale) == 40 && offsetof(lg_lid, g_inv_step) == 52 &&
                  offsetof(lg_lid, g_lit_hi) == 60 && offsetof(lg_lid, curv) == 64 && offsetof(lg_lid, jump_hi) == 72,
              "lg_lid layout changed");
static_assert(sizeof(lg_sensor) == 32, "lg_sensor layout changed");
static_assert(sizeof(lg_rad_patch) == 48 && offsetof(lg_rad_patch, hi) == 16 && offsetof(lg_rad_patch, axis) == 32 &&
                  offsetof(lg_rad_patch, side) == 36 && offsetof(lg_rad_patch, area) == 40,
              "lg_rad_patch layout changed");
static_assert(sizeof(lg_rad_point) == 48 && offsetof(lg_rad_point, normal) == 16 && offsetof(lg_rad_point, axis) == 32,
              "lg_rad_point layout changed");

static_assert(sizeof(lg_box) == 32 && offsetof(lg_box, halves) == 16, "lg_box layout changed");
static_assert(sizeof(lg_wall) == 16, "lg_wall layout changed");
static_assert(sizeof(lg_occlusion) == 32 && offsetof(lg_occlusion, nx) == 16 && offsetof(lg_occlusion, walls) == 28,
              "lg_occlusion layout changed");

static_assert(LG_FACE_FLOOR == static_cast<int>(Face::floor) && LG_FACE_CEILING == static_cast<int>(Face::ceiling) &&
                  LG_FACE_WALL_X0 == static_cast<int>(Face::wall_x0) && LG_FACE_WALL_X1 == static_cast<int>(Face::wall_x1) &&
                  LG_FACE_WALL_Y0 == static_cast<int>(Face::wall_y0) && LG_FACE_WALL_Y1 == static_cast<int>(Face::wall_y1) &&
                  LG_FACE_WORKPLANE == static_cast<int>(Face::workplane) && LG_FACE_COUNT == static_cast<int>(k_face_count),
              "kernel face indices must equal luxgrid::Face");

inline lg_float4 to_float4(double x, double y, double z, double w = 0.0) {
  lg_float4 v;
  v.s[0] = static_cast<float>(x);
  v.s[1] = static_cast<float>(y);
  v.s[2] = static_cast<float>(z);
  v.s[3] = static_cast<float>(w);
  return v;
}

}  // namespace luxgrid::detail
