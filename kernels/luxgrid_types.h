/* Structs and constants shared by the host (C++) and the OpenCL C 1.2 kernels.
 * This is the only definition of each device struct; the host checks every size and offset
 * with static_assert (host/device_types.hpp). Vectors are explicit 16-byte float4 so both
 * sides agree on alignment. */
#ifndef LUXGRID_TYPES_H
#define LUXGRID_TYPES_H

#ifdef __OPENCL_VERSION__
typedef float lg_float;
typedef float4 lg_float4;
typedef int lg_int;
#else
#include <CL/cl_platform.h>
typedef cl_float lg_float;
typedef cl_float4 lg_float4;
typedef cl_int lg_int;
#endif

/* Face indices: equal to luxgrid::Face. */
#define LG_FACE_FLOOR 0
#define LG_FACE_CEILING 1
#define LG_FACE_WALL_X0 2
#define LG_FACE_WALL_X1 3
#define LG_FACE_WALL_Y0 4
#define LG_FACE_WALL_Y1 5
#define LG_FACE_WORKPLANE 6
#define LG_FACE_COUNT 7

/* Each face's texels start at a multiple of LG_TEXEL_ALIGN in the flat "slot" index space, so
 * the vector kernel's 8 lanes always share one face; the slots after a face's last texel are
 * padding (value 0, no flux). */
#define LG_TEXEL_ALIGN 8

/* Flux channels of the reduction: one per face, then the two wall bands of the Basic Method
 * (a wall texel gives its flux to the bands by the fraction of its area in each). */
#define LG_CHANNEL_FRIEZE 7
#define LG_CHANNEL_WALLS 8
#define LG_FLUX_CHANNELS 9

/* Near-field rule (docs/direct.md). Let s be the larger side of a cell and r the distance from
 * the source to the cell centre. Far (s/r < LG_NEAR_FIELD_RATIO) the cell mean is the centre
 * value I h / r^3 times the second-order correction of the geometric factor over the cell,
 * 1 + (du^2 (5a^2 - r^2) + dv^2 (5b^2 - r^2)) / (8 r^4), with (a, b) the in-plane offsets of
 * the centre from the source's foot point: at s/r = 0.1 that is within 2e-5 of the exact mean
 * for an isotropic source (the plain centre value is 0.5 % off). Near, the cell is cut into
 * n x n sub-cells with n = min(ceil(LG_SUBCELLS_PER_RATIO * s / r), LG_MAX_SUBCELLS), each
 * weighted by its exact solid angle. */
#define LG_NEAR_FIELD_RATIO 0.1f
/* A quadrature point of a luminous opening carries only a share of a smooth area integral whose
 * own error budget is 2e-3 (host/direct/opening.cpp): its cell mean takes the far rule up to
 * s/r = 0.25, where the rule's fourth-order remainder is below 1e-3 of its share. */
#define LG_OPENING_NEAR_RATIO 0.25f
#define LG_SUBCELLS_PER_RATIO 12.0f
#define LG_MAX_SUBCELLS 16

/* Curvature refinement (docs/direct.md, "The intensity's variation across a cell"). The
 * bilinear table is linear in gamma and in C between nodes, so a cell's centre value misses
 * its mean only where the cell spans kinks of the table (slope changes at nodes), a step (the
 * end of the measured range), or where a slope meets the curvature of the map from the face to
 * (C, gamma). Per distribution, tables of kink strengths bound each of these. A texel whose
 * bound exceeds LG_CURV_TOL of max(its value, LG_CURV_RELEVANT x its face's maximum) is
 * recomputed with n_u x n_v sub-cells, n per axis from that axis's part of the bound (kink and
 * curvature errors fall as 1/n^2, a step's as 1/n), at most LG_MAX_REFINE. The contract
 * promises 0.1 % for texels above 1 % of their face's maximum; LG_CURV_TOL keeps a fifth of
 * that in reserve for float arithmetic and the estimate of the texel's value. */
#define LG_CURV_TOL 8.0e-4f
#define LG_CURV_RELEVANT 0.01f
#define LG_MAX_REFINE 64
/* Adaptive refinement: at most LG_REFINE_DEPTH halvings of a cell, on a stack of at most
 * LG_REFINE_STACK parts (each level adds at most 3), and at most LG_REFINE_BUDGET parts
 * evaluated per luminaire and texel. */
#define LG_REFINE_DEPTH 10
#define LG_REFINE_STACK 32
#define LG_REFINE_BUDGET 4096
#define LG_REFINE_CACHE 16 /* luminaires whose far values lg_direct_refine keeps */
/* The share of a cell's tolerance that lg_adaptive_illuminance spends by its bounds: the parts
 * share it, what one leaves unspent goes to its siblings, and the rest is a reserve for float
 * arithmetic and for the bounds' own approximations (a tilted 4-degree beam at 5 cm texels,
 * tests/test_cell_mean_reference.cpp, reaches 1.16e-3 spending all of it, 8.9e-4 at 0.75). */
#define LG_REFINE_SPEND 0.75f
/* Layout of one distribution's tables in the angle buffer, from lg_lid.curv. Kink strengths
 * in gamma are in cd per degree; in C, in cd per degree of arc (the slope change per degree of
 * C divided by sin(gamma)), so that they stay finite at the poles. */
#define LG_CURV_G_PER_DEG 4.0f /* gamma bins per degree */
#define LG_CURV_G_BINS 720
#define LG_CURV_C_BINS 360 /* C bins of 1 degree */
#define LG_CURV_BANDS 19   /* gamma bands of 10 degrees (each also covering its neighbours), then all */
#define LG_CURV_MIN_STEP 0 /* [0] smallest gamma step, [1] smallest C step (degrees) */
#define LG_CURV_KINK_G 2   /* prefix sums of gamma-kink strength over bins, LG_CURV_G_BINS + 1 */
#define LG_CURV_SLOPE_G (LG_CURV_KINK_G + LG_CURV_G_BINS + 1) /* largest |dI/dgamma| per bin, LG_CURV_G_BINS */
#define LG_CURV_KINK_C (LG_CURV_SLOPE_G + LG_CURV_G_BINS) /* per band: prefix sums of C-kink strength, LG_CURV_C_BINS + 1 */
#define LG_CURV_NODES (LG_CURV_KINK_C + LG_CURV_BANDS * (LG_CURV_C_BINS + 1))
/* From LG_CURV_NODES: the kink strength at each gamma node (n_gamma), then per band at each C
 * node (LG_CURV_BANDS x n_c). */
#define LG_CURV_SIZE(n_c, n_gamma) (LG_CURV_NODES + (n_gamma) + LG_CURV_BANDS * (n_c))

/* One face's texel grid in the flat texel index space. */
typedef struct {
  lg_float4 origin; /* room coordinates of the corner (u, v) = (0, 0) */
  lg_float4 u_axis; /* unit vector along u */
  lg_float4 v_axis; /* unit vector along v */
  lg_float4 normal; /* unit normal into the room */
  lg_float du;      /* cell size along u (m) */
  lg_float dv;      /* cell size along v (m) */
  lg_int nu;
  lg_int nv;
  lg_int first_texel; /* index of texel (0, 0) in the flat arrays */
  lg_int is_wall;     /* 1 for the four walls: their flux also goes to the bands */
  lg_float band_low_z;  /* working-plane height: bottom of the "walls" band */
  lg_float band_high_z; /* luminaire-plane height: bottom of the "frieze" band */
} lg_face;

/* One emitting point of a luminaire. A point source is one entry. A luminous opening
 * (host/direct/opening.hpp, docs/direct.md "Luminous openings") is a list of distance bands,
 * each a block of quadrature points; a kernel takes, for each texel, only the block of the
 * band that holds the distance e from the cell centre to the opening's bounding box. */
typedef struct {
  lg_float4 position;  /* the emitting point (xyz); w = candela scale times the point's weight */
  lg_float4 to_local0; /* rows of R^T (R = Rz*Ry*Rx): local = R^T (p - position); */
  lg_float4 to_local1; /* the w components: the luminaire's photometric centre (x, y, z) */
  lg_float4 to_local2;
  lg_float4 extent;    /* half sizes of the opening's bounding box (luminaire frame); w: band start e_lo */
  lg_float4 facing;    /* the part's outward normal (room frame), 0 when it emits both ways; w: band end e_hi */
  lg_float4 sides;     /* a box's luminous side heights facing its +x, +y, -x, -y (LG_SHARE_BOX) */
  lg_int lid;          /* index into the lg_lid table (the part's own table for boxes and cylinders) */
  lg_int block;        /* the number of entries in this entry's band */
  lg_int pad0;
  lg_int share;        /* LG_SHARE_*: how the part's share of the intensity is found */
} lg_luminaire;

/* The share of an opening's part in the luminaire's intensity toward d (contract: its area
 * projected onto a plane normal to d over the whole opening's, among the parts that face d;
 * kernels/photometric.h, lg_part_share). A flat opening emits both ways with all of it. */
#define LG_SHARE_ALL 0
#define LG_SHARE_BOX 1      /* a face of the box with half sizes extent.xyz and luminous side heights `sides` */
#define LG_SHARE_CYLINDER 2 /* a cap or a facet of a ring of LG_CYLINDER_FACETS (radius extent.x, half height extent.z) */
#define LG_CYLINDER_FACETS 12

/* Where one intensity distribution lives on the device (docs/lid-encoding.md).
 * The candela table is a block of the LID atlas image: texel (atlas_x + ic, atlas_y + ig) holds
 * I(c[ic], gamma[ig]). The exact angles are in the angle buffer; a uniform lookup table per
 * axis maps an angle to the interval that holds it (or one below), so the kernel finds the
 * exact interval with at most a few compares and interpolates with the same fractions as the
 * host. */
typedef struct {
  lg_int atlas_x;
  lg_int atlas_y;
  lg_int n_c;       /* C angles, including 360 */
  lg_int n_gamma;   /* gamma angles, 0 .. 180 */
  lg_int c_angles;  /* offset of the C angles (degrees) in the angle buffer */
  lg_int g_angles;  /* offset of the gamma angles */
  lg_int c_lut;     /* offset of the C lookup table in the LUT buffer */
  lg_int g_lut;
  lg_int c_lut_size;
  lg_int g_lut_size;
  lg_float c_lut_scale; /* LUT cells per degree */
  lg_float g_lut_scale;
  /* Uniform grids (most files) skip the LUT: fractional index = angle * inv_step. 0 when the
   * axis is irregular. */
  lg_float c_inv_step;
  lg_float g_inv_step;
  /* The measured gamma range (two nodes of the gamma axis): the intensity is 0 outside it,
   * with no ramp, as in the host model's measured_gamma_deg. -1 and 181 when the range reaches
   * 0 and 180, so that float rounding past the poles never cuts. */
  lg_float g_lit_lo;
  lg_float g_lit_hi;
  /* Curvature tables (LG_CURV_SIZE floats) in the angle buffer, and the largest intensity at
   * each end of the measured range (the step there; 0 when the end is a pole). */
  lg_int curv;
  lg_float jump_lo;
  lg_float jump_hi;
  lg_int pad0;
} lg_lid;

/* One sensor: a point with its own normal, or (normal.w = LG_SENSOR_CYLINDRICAL, normal.xyz
 * zero) a very small vertical cylinder: its mean illuminance over the curved surface, where
 * light of normal illuminance E_n arriving at an angle theta from the vertical counts
 * E_n sin(theta) / pi (CIE e-ILV 17-21-055). */
#define LG_SENSOR_CYLINDRICAL 1
typedef struct {
  lg_float4 position;
  lg_float4 normal;
} lg_sensor;

/* Radiosity mode (kernels/radiosity.cl). */
/* One axis-aligned patch: the box [lo, hi] with lo[axis] == hi[axis] == the plane coordinate;
 * `side` is the sign of the normal along `axis` (+1 or -1). The host builds them from RadPatch (host/indirect/patches.hpp). */
typedef struct {
  lg_float4 lo;
  lg_float4 hi;
  lg_int axis;
  lg_float side;
  lg_float area;
  lg_int pad;
} lg_rad_patch;

/* One gather point: position and unit normal (w of position: the plane coordinate along
 * `axis` of the face it lies on, to skip coplanar patches; axis < 0: none). */
typedef struct {
  lg_float4 position;
  lg_float4 normal;
  lg_int axis;
  lg_int pad0;
  lg_int pad1;
  lg_int pad2;
} lg_rad_point;

/* Occlusion (kernels/occlusion.h, host/scene/occluders.hpp): the obstacle boxes and, in a room
 * whose outline is not convex, its walls, binned on a uniform grid over the floor plan. */
typedef struct {
  lg_float4 centre; /* xyz: centre of the box; w: cos of its rotation about z */
  lg_float4 halves;  /* xyz: half sizes along its own axes; w: sin of its rotation */
} lg_box;

/* One wall of a non-convex outline: the segment from (x0, y0) to (x1, y1) in the floor plan. */
typedef struct {
  lg_float4 ends; /* x0, y0, x1, y1 */
} lg_wall;

/* The grid: cell (ix, iy) lists items cell_items[cell_start[c] .. cell_start[c + 1]) with
 * c = iy * nx + ix; an item k >= 0 is box k, an item k < 0 is wall -1 - k. */
typedef struct {
  lg_float4 origin; /* x, y of the grid's corner; z: cell size (m); w: its reciprocal */
  lg_int nx;
  lg_int ny;
  lg_int boxes;
  lg_int walls;
} lg_occlusion;

/* A segment is blocked only where it runs at least this far (m) inside a box, or crosses a wall
 * further than this from its ends: a point on a face sees out of it, and grazing contact with an
 * edge (a set of measure zero) does not cast a shadow. */
#define LG_OCCLUSION_EPS 1.0e-4f

/* A patch of the radiosity mode in a room of any shape (kernels/radiosity.cl): the rectangle
 * corner + s u + t v, s, t in [0, 1]. */
typedef struct {
  lg_float4 corner; /* xyz; w: the area of the patch's part on its face (m^2) */
  lg_float4 u;      /* edge along the face's u; w: 0 */
  lg_float4 v;      /* edge along v; w: the part's share of the rectangle (1 for a whole patch) */
  lg_float4 normal; /* unit normal: into the room, out of a box */
} lg_any_patch;

#endif
