/* Radiosity mode, geometry stage (docs/method.md, "Radiosity mode"): the patch-to-patch
 * exchange matrix G_ij = A_i F_ij of axis-aligned rectangular patches, and the gather operator
 * from patches to points. Both run once per room geometry; the host caches the results.
 *
 * Exchange G_ij (one triangle; the host relies on reciprocity A_i F_ij = A_j F_ji):
 *   - coplanar patches, or patches that do not face each other: 0;
 *   - near pairs (gap < LG_RAD_NEAR * size): the exact closed forms of parallel or perpendicular
 *     rectangles (host/form_factors.cpp, same primitives), in local coordinates so float keeps
 *     the accuracy. This covers the log singularity of perpendicular patches sharing an edge.
 *   - mid pairs (gap < LG_RAD_FAR * size): A_i F_ij = A_i * sum_k w_k F(x_k -> patch j), the
 *     analytic differential-area-to-polygon form factor (Lambert's formula, exact over patch j)
 *     at 4 x 4 Gauss-Legendre points x_k over patch i;
 *   - far pairs: the point-to-point kernel cos cos / (pi r^2) at 2 x 2 Gauss points on each
 *     patch (no transcendental functions; the kernel is smooth on the scale of the patches).
 * The host checks all of this against the double closed forms (tests/test_radiosity.cpp). */

#define LG_RAD_NEAR 1.0f
#define LG_RAD_FAR 3.0f
#define LG_RAD_PI 3.14159265358979323846f

/* lg_rad_patch and lg_rad_point: kernels/luxgrid_types.h (shared with the host). */

inline float lg_rad_comp(float4 v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

/* x ln(y) with the limit 0 at x == 0. */
inline float lg_rad_xlogy(float x, float y) { return x == 0.0f ? 0.0f : x * log(y); }
/* a atan(b / a) with the limit 0 at a == 0 (a >= 0). */
inline float lg_rad_aatan(float a, float b) { return a == 0.0f ? 0.0f : a * lg_atan2(b, a); }

/* A_1 F_12 of parallel rectangles [x0,x1]x[y0,y1] (plane 0) and [p0,p1]x[q0,q1] (plane c). */
inline float lg_rad_parallel(float x0, float x1, float y0, float y1, float p0, float p1, float q0, float q1, float c) {
  const float c2 = c * c;
  const float xs[2] = {x0, x1};
  const float ys[2] = {y0, y1};
  const float ps[2] = {p0, p1};
  const float qs[2] = {q0, q1};
  float sum = 0.0f;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) {
          const float u = xs[i] - ps[k], v = ys[j] - qs[l];
          const float su = sqrt(u * u + c2), sv = sqrt(v * v + c2);
          const float g = u * lg_rad_aatan(sv, u) + v * lg_rad_aatan(su, v) - 0.5f * c2 * log(u * u + v * v + c2);
          sum += ((i + j + k + l) & 1) ? -g : g;
        }
  return sum / (2.0f * LG_RAD_PI);
}

/* A_1 F_12 of perpendicular rectangles with common direction x: 1 in z = 0 over
 * [x0,x1] x [y0,y1] (y >= 0), 2 in y = 0 over [p0,p1] x [z0,z1] (z >= 0). */
inline float lg_rad_perpendicular(float x0, float x1, float y0, float y1, float p0, float p1, float z0, float z1) {
  const float xs[2] = {x0, x1};
  const float ys[2] = {y0, y1};
  const float ps[2] = {p0, p1};
  const float zs[2] = {z0, z1};
  float sum = 0.0f;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) {
          const float w = xs[i] - ps[k];
          const float d2 = ys[j] * ys[j] + zs[l] * zs[l];
          const float g = 0.25f * lg_rad_xlogy(w * w - d2, w * w + d2) + w * lg_rad_aatan(sqrt(d2), w);
          sum += ((i + j + k + l) & 1) ? -g : g;
        }
  return sum / (2.0f * LG_RAD_PI);
}

/* Lambert's formula for the differential area at p (unit normal n) to a convex quad given by its
 * corners relative to p, in order, clipped to the half-space in front of the element. */
inline float lg_rad_point_to_corners(float3 n, const float3 c[4]) {
  float3 poly[8];
  int m = 0;
  for (int k = 0; k < 4; ++k) {
    const float3 s = c[k], e = c[(k + 1) & 3];
    const float ds = dot(n, s), de = dot(n, e);
    if (ds >= 0.0f) poly[m++] = s;
    if ((ds > 0.0f && de < 0.0f) || (ds < 0.0f && de > 0.0f)) {
      const float t = ds / (ds - de);
      poly[m++] = s + t * (e - s);
    }
  }
  if (m < 3) return 0.0f;
  float sum = 0.0f;
  for (int k = 0; k < m; ++k) {
    const float3 s = poly[k], e = poly[(k + 1) % m];
    const float3 cr = cross(s, e);
    const float cl = length(cr);
    if (!(cl > 0.0f)) continue;
    sum += lg_atan2(cl, dot(s, e)) * dot(n, cr) / cl;
  }
  return fabs(sum) / (2.0f * LG_RAD_PI);
}

/* Differential area at p (unit normal n) to the rectangle of patch q (Lambert's formula, the
 * rectangle clipped to the half-space in front of the element). */
inline float lg_rad_point_to_patch(float3 p, float3 n, const lg_rad_patch q) {
  const int a = q.axis, iu = (a + 1) % 3, iv = (a + 2) % 3;
  float3 c[4];
  /* corners in order around the rectangle: (u_lo,v_lo) (u_hi,v_lo) (u_hi,v_hi) (u_lo,v_hi) */
  for (int k = 0; k < 4; ++k) {
    const int uh = (k == 1 || k == 2), vh = (k >= 2);
    float3 r = q.lo.xyz;
    const float uu = lg_rad_comp(uh ? q.hi : q.lo, iu);
    const float vv = lg_rad_comp(vh ? q.hi : q.lo, iv);
    if (iu == 0) r.x = uu; else if (iu == 1) r.y = uu; else r.z = uu;
    if (iv == 0) r.x = vv; else if (iv == 1) r.y = vv; else r.z = vv;
    c[k] = r - p;
  }
  return lg_rad_point_to_corners(n, c);
}

inline float3 lg_rad_normal(const lg_rad_patch p) {
  return (float3)(p.axis == 0 ? p.side : 0.0f, p.axis == 1 ? p.side : 0.0f, p.axis == 2 ? p.side : 0.0f);
}

/* A_P F_PQ of two patches. */
inline float lg_rad_exchange_pair(const lg_rad_patch P, const lg_rad_patch Q) {
  const int pa = P.axis, qa = Q.axis;
  const float pc = lg_rad_comp(P.lo, pa), qc = lg_rad_comp(Q.lo, qa);
  /* Facing: each patch lies on the front side of the other's plane. */
  const float4 pm = 0.5f * (P.lo + P.hi), qm = 0.5f * (Q.lo + Q.hi);
  const float p_front = Q.side * (lg_rad_comp(pm, qa) - qc);
  const float q_front = P.side * (lg_rad_comp(qm, pa) - pc);
  if (!(p_front > 0.0f) || !(q_front > 0.0f)) return 0.0f; /* coplanar or back to back */

  /* Gap between the two rectangles and the larger patch size. */
  const float3 g3 = fmax(fmax(P.lo.xyz - Q.hi.xyz, Q.lo.xyz - P.hi.xyz), (float3)(0.0f));
  const float gap = length(g3);
  const float3 ep = P.hi.xyz - P.lo.xyz, eq = Q.hi.xyz - Q.lo.xyz;
  const float size = fmax(fmax(fmax(ep.x, ep.y), ep.z), fmax(fmax(eq.x, eq.y), eq.z));

  if (gap < LG_RAD_NEAR * size) {
    if (pa == qa) {
      const int iu = (pa + 1) % 3, iv = (pa + 2) % 3;
      const float u0 = lg_rad_comp(P.lo, iu), v0 = lg_rad_comp(P.lo, iv);
      return lg_rad_parallel(0.0f, lg_rad_comp(P.hi, iu) - u0, 0.0f, lg_rad_comp(P.hi, iv) - v0,
                             lg_rad_comp(Q.lo, iu) - u0, lg_rad_comp(Q.hi, iu) - u0, lg_rad_comp(Q.lo, iv) - v0,
                             lg_rad_comp(Q.hi, iv) - v0, fabs(qc - pc));
    }
    /* Perpendicular: common direction ca; P's distances from Q's plane, Q's from P's. */
    const int ca = 3 - pa - qa;
    const float a0 = fabs(lg_rad_comp(P.lo, qa) - qc), a1 = fabs(lg_rad_comp(P.hi, qa) - qc);
    const float b0 = fabs(lg_rad_comp(Q.lo, pa) - pc), b1 = fabs(lg_rad_comp(Q.hi, pa) - pc);
    const int one_side = (lg_rad_comp(P.lo, qa) - qc) * (lg_rad_comp(P.hi, qa) - qc) >= 0.0f &&
                         (lg_rad_comp(Q.lo, pa) - pc) * (lg_rad_comp(Q.hi, pa) - pc) >= 0.0f;
    if (one_side) {
      const float x0 = lg_rad_comp(P.lo, ca);
      return lg_rad_perpendicular(0.0f, lg_rad_comp(P.hi, ca) - x0, fmin(a0, a1), fmax(a0, a1),
                                  lg_rad_comp(Q.lo, ca) - x0, lg_rad_comp(Q.hi, ca) - x0, fmin(b0, b1), fmax(b0, b1));
    }
  }

  const float3 n = lg_rad_normal(P);
  if (gap >= LG_RAD_FAR * size) {
    /* Far: 2x2 Gauss points on each patch, point-to-point kernel cos cos / (pi r^2). */
    const float3 nq = lg_rad_normal(Q);
    const int pu = (pa + 1) % 3, pv = (pa + 2) % 3, qu = (qa + 1) % 3, qv = (qa + 2) % 3;
    float3 xp[4], xq[4];
    for (int k = 0; k < 4; ++k) {
      const float tu = (k & 1) ? 0.78867513459481287f : 0.21132486540518713f;
      const float tv = (k & 2) ? 0.78867513459481287f : 0.21132486540518713f;
      float3 x = P.lo.xyz, y = Q.lo.xyz;
      const float xu = lg_rad_comp(P.lo, pu) + tu * (lg_rad_comp(P.hi, pu) - lg_rad_comp(P.lo, pu));
      const float xv = lg_rad_comp(P.lo, pv) + tv * (lg_rad_comp(P.hi, pv) - lg_rad_comp(P.lo, pv));
      const float yu = lg_rad_comp(Q.lo, qu) + tu * (lg_rad_comp(Q.hi, qu) - lg_rad_comp(Q.lo, qu));
      const float yv = lg_rad_comp(Q.lo, qv) + tv * (lg_rad_comp(Q.hi, qv) - lg_rad_comp(Q.lo, qv));
      if (pu == 0) x.x = xu; else if (pu == 1) x.y = xu; else x.z = xu;
      if (pv == 0) x.x = xv; else if (pv == 1) x.y = xv; else x.z = xv;
      if (qu == 0) y.x = yu; else if (qu == 1) y.y = yu; else y.z = yu;
      if (qv == 0) y.x = yv; else if (qv == 1) y.y = yv; else y.z = yv;
      xp[k] = x;
      xq[k] = y;
    }
    float sum = 0.0f;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        const float3 d = xq[b] - xp[a];
        const float r2 = dot(d, d);
        sum += fmax(dot(n, d), 0.0f) * fmax(-dot(nq, d), 0.0f) / (r2 * r2);
      }
    return P.area * Q.area * sum / (16.0f * LG_RAD_PI);
  }

  /* Gauss-Legendre over P, Lambert's formula over Q. */
  const int iu = (pa + 1) % 3, iv = (pa + 2) % 3;
  const float u0 = lg_rad_comp(P.lo, iu), u1 = lg_rad_comp(P.hi, iu);
  const float v0 = lg_rad_comp(P.lo, iv), v1 = lg_rad_comp(P.hi, iv);
  const int order = 4;
  const float x2[2] = {-0.57735026918962576f, 0.57735026918962576f};
  const float w2[2] = {0.5f, 0.5f};
  const float x4[4] = {-0.86113631159405258f, -0.33998104358485626f, 0.33998104358485626f, 0.86113631159405258f};
  const float w4[4] = {0.5f * 0.34785484513745386f, 0.5f * 0.65214515486254614f, 0.5f * 0.65214515486254614f,
                       0.5f * 0.34785484513745386f};
  float sum = 0.0f;
  for (int a = 0; a < order; ++a) {
    const float ta = order == 2 ? x2[a] : x4[a];
    const float wa = order == 2 ? w2[a] : w4[a];
    const float uu = 0.5f * (u0 + u1) + 0.5f * (u1 - u0) * ta;
    for (int b = 0; b < order; ++b) {
      const float tb = order == 2 ? x2[b] : x4[b];
      const float wb = order == 2 ? w2[b] : w4[b];
      const float vv = 0.5f * (v0 + v1) + 0.5f * (v1 - v0) * tb;
      float3 x = P.lo.xyz;
      if (iu == 0) x.x = uu; else if (iu == 1) x.y = uu; else x.z = uu;
      if (iv == 0) x.x = vv; else if (iv == 1) x.y = vv; else x.z = vv;
      sum += wa * wb * lg_rad_point_to_patch(x, n, Q);
    }
  }
  return P.area * sum;
}

/* G[i * n + j] = G[j * n + i] = A_i F_ij for i < j (the pair is evaluated once, from the side
 * of the lower index), G[i * n + i] = 0. Global size (>= n, >= n); dimension 0 is j. */
__kernel void lg_rad_exchange(__global const lg_rad_patch* patches, const int n, __global float* G) {
  const int j = (int)get_global_id(0);
  const int i = (int)get_global_id(1);
  if (i >= n || j >= n || j < i) return;
  if (j == i) {
    G[(size_t)i * (size_t)n + (size_t)i] = 0.0f;
    return;
  }
  const float g = lg_rad_exchange_pair(patches[i], patches[j]);
  G[(size_t)i * (size_t)n + (size_t)j] = g;
  G[(size_t)j * (size_t)n + (size_t)i] = g;
}

/* KT[j * n_points + p] = F(point p -> patch j): the gather operator, stored patch-major so that
 * the per-update product H_p = sum_j KT[j][p] B_j reads contiguously across points. Patches in
 * the plane of the point's face are skipped (a point sees its own plane edge-on).
 * Global size (>= n_points, >= n_patches); dimension 0 is the point. */
__kernel void lg_rad_gather_operator(__global const lg_rad_point* points, const int n_points,
                                     __global const lg_rad_patch* patches, const int n_patches, __global float* KT) {
  const int p = (int)get_global_id(0);
  const int j = (int)get_global_id(1);
  if (p >= n_points || j >= n_patches) return;
  const lg_rad_point pt = points[p];
  const lg_rad_patch q = patches[j];
  float f = 0.0f;
  const int coplanar = pt.axis == q.axis && fabs(pt.position.w - lg_rad_comp(q.lo, q.axis)) < 1e-6f;
  if (!coplanar) {
    const float3 x = pt.position.xyz, n = pt.normal.xyz;
    const float3 g3 = fmax(fmax(q.lo.xyz - x, x - q.hi.xyz), (float3)(0.0f));
    const float3 e = q.hi.xyz - q.lo.xyz;
    const float size = fmax(fmax(e.x, e.y), e.z);
    if (dot(g3, g3) >= (LG_RAD_FAR * LG_RAD_FAR) * size * size) {
      /* Far: 2x2 Gauss points on the patch, cos cos / (pi r^2), clipped to the front. */
      const float3 nq = lg_rad_normal(q);
      const int qu = (q.axis + 1) % 3, qv = (q.axis + 2) % 3;
      float sum = 0.0f;
      for (int k = 0; k < 4; ++k) {
        const float tu = (k & 1) ? 0.78867513459481287f : 0.21132486540518713f;
        const float tv = (k & 2) ? 0.78867513459481287f : 0.21132486540518713f;
        float3 y = q.lo.xyz;
        const float yu = lg_rad_comp(q.lo, qu) + tu * (lg_rad_comp(q.hi, qu) - lg_rad_comp(q.lo, qu));
        const float yv = lg_rad_comp(q.lo, qv) + tv * (lg_rad_comp(q.hi, qv) - lg_rad_comp(q.lo, qv));
        if (qu == 0) y.x = yu; else if (qu == 1) y.y = yu; else y.z = yu;
        if (qv == 0) y.x = yv; else if (qv == 1) y.y = yv; else y.z = yv;
        const float3 d = y - x;
        const float r2 = dot(d, d);
        sum += fmax(dot(n, d), 0.0f) * fmax(-dot(nq, d), 0.0f) / (r2 * r2);
      }
      f = q.area * sum / (4.0f * LG_RAD_PI);
    } else {
      f = lg_rad_point_to_patch(x, n, q);
    }
  }
  KT[(size_t)j * (size_t)n_points + (size_t)p] = f;
}

/* Rooms of any shape and obstacles (docs/geometry.md, "Radiosity with occlusion"): patches are
 * rectangles of any orientation (lg_any_patch); a point sees a patch through the occluders when
 * the segment to the patch's centre is not blocked (kernels/occlusion.h). */
#ifdef LG_VISIBILITY
#define LG_ANY_OCC_PARAMS                                                                                              \
  const lg_occlusion occ, __global const lg_box *boxes, __global const lg_wall *walls, __global const int *cell_start, \
      __global const int *cell_items

/* The Gauss-Legendre rule on [0, 1] that the exchange with occlusion integrates a receiver with:
 * 2 x 2 points, or 4 x 4 when the two rectangles lie within 1.5 sizes of each other. */
__constant float lg_gl01_x2[2] = {0.2113248654f, 0.7886751346f};
__constant float lg_gl01_w2[2] = {0.5f, 0.5f};
__constant float lg_gl01_x4[4] = {0.0694318442f, 0.3300094782f, 0.6699905218f, 0.9305681558f};
__constant float lg_gl01_w4[4] = {0.1739274226f, 0.3260725774f, 0.3260725774f, 0.1739274226f};
inline float lg_gl01_x(int m, int i) { return m == 4 ? lg_gl01_x4[i] : lg_gl01_x2[i]; }
inline float lg_gl01_w(int m, int i) { return m == 4 ? lg_gl01_w4[i] : lg_gl01_w2[i]; }
inline int lg_gl01_points(const lg_any_patch r, const lg_any_patch s) {
  const float3 d = (s.corner.xyz + 0.5f * (s.u.xyz + s.v.xyz)) - (r.corner.xyz + 0.5f * (r.u.xyz + r.v.xyz));
  const float size = fmax(fmax(length(r.u.xyz), length(r.v.xyz)), fmax(length(s.u.xyz), length(s.v.xyz)));
  return dot(d, d) < 2.25f * size * size ? 4 : 2;
}

/* F from the point p (normal n) to the rectangle of q, unoccluded (Lambert's formula, clipped to
 * the half-space in front of p); 0 for a point in the patch's own plane (the working plane level
 * with a desk top sees none of it: Lambert's formula would count the whole hemisphere for a
 * point inside the rectangle). */
inline float lg_any_lambert(float3 p, float3 n, const lg_any_patch q) {
  const float3 c0 = q.corner.xyz - p;
  if (fabs(dot(q.normal.xyz, c0)) < 1e-5f) return 0.0f;
  const float3 c[4] = {c0, c0 + q.u.xyz, c0 + q.u.xyz + q.v.xyz, c0 + q.v.xyz};
  return lg_rad_point_to_corners(n, c);
}

/* F from the point p (normal n) to patch q, times the part of q's rectangle on its face, and
 * 0 when q's centre is hidden from p. */
inline float lg_any_point_to_patch(float3 p, float3 n, const lg_any_patch q, LG_ANY_OCC_PARAMS) {
  const float f = lg_any_lambert(p, n, q);
  if (f <= 0.0f) return 0.0f;
  const float3 centre = q.corner.xyz + 0.5f * (q.u.xyz + q.v.xyz);
  if (lg_segment_blocked(p, centre, occ, boxes, walls, cell_start, cell_items)) return 0.0f;
  return f * q.v.w; /* v.w: the part's share of the rectangle */
}

/* G_ij = A_i F_ij for i < j, mirrored: Gauss-Legendre points on patch i (2 x 2, or 4 x 4 when
 * the patches are within 1.5 sizes of each other), each with Lambert's exact F to patch j and
 * the visibility of j's centre; times the part of i's rectangle on its face. */
__kernel void lg_rad_exchange_any(__global const lg_any_patch* P, const int n, LG_ANY_OCC_PARAMS, __global float* G) {
  const int i = (int)get_global_id(0), j = (int)get_global_id(1);
  if (i >= n || j >= n || j <= i) return;
  const lg_any_patch a = P[i], b = P[j];
  const float3 ca = a.corner.xyz + 0.5f * (a.u.xyz + a.v.xyz), cb = b.corner.xyz + 0.5f * (b.u.xyz + b.v.xyz);
  const float3 d = cb - ca;
  float value = 0.0f;
  if (dot(d, a.normal.xyz) > 1e-6f && -dot(d, b.normal.xyz) > 1e-6f) {
    const int m = lg_gl01_points(a, b);
    float sum = 0.0f;
    for (int s = 0; s < m; ++s)
      for (int t = 0; t < m; ++t) {
        const float w = lg_gl01_w(m, s) * lg_gl01_w(m, t);
        const float3 x = a.corner.xyz + lg_gl01_x(m, s) * a.u.xyz + lg_gl01_x(m, t) * a.v.xyz;
        sum += w * lg_any_point_to_patch(x, a.normal.xyz, b, occ, boxes, walls, cell_start, cell_items);
      }
    value = sum * a.corner.w; /* corner.w: the area of i's part on its face */
  }
  G[(size_t)i * (size_t)n + (size_t)j] = value;
  G[(size_t)j * (size_t)n + (size_t)i] = value;
}

/* The cylindrical twin of lg_any_point_to_patch: the mean irradiance of a very small vertical
 * cylinder at p per unit exitance of q, (1 / pi) int sin(theta) / pi cos(theta_q) / r^2 dA
 * (theta from the vertical), by a Gauss-Legendre rule over the rectangle that is finer the
 * nearer the patch (2 x 2 beyond 3 sizes, up to 8 x 8); the same visibility and share. */
inline float lg_any_cylinder(float3 p, const lg_any_patch q) {
  const float3 c0 = q.corner.xyz - p;
  if (fabs(dot(q.normal.xyz, c0)) < 1e-5f) return 0.0f;
  const float3 centre = q.corner.xyz + 0.5f * (q.u.xyz + q.v.xyz);
  if (dot(q.normal.xyz, p - centre) <= 0.0f) return 0.0f; /* behind the patch */
  const float size = fmax(length(q.u.xyz), length(q.v.xyz));
  const float dist = length(centre - p);
  const int m = clamp((int)ceil(6.0f * size / fmax(dist, 1e-6f)), 2, 8);
  const float area = length(cross(q.u.xyz, q.v.xyz));
  float sum = 0.0f;
  for (int s = 0; s < m; ++s)
    for (int t = 0; t < m; ++t) {
      /* Midpoint rule on m x m sub-rectangles: simple, and m grows as the patch nears. */
      const float3 x = c0 + ((s + 0.5f) / m) * q.u.xyz + ((t + 0.5f) / m) * q.v.xyz;
      const float r2 = dot(x, x);
      if (r2 <= 0.0f) continue;
      const float inv_r = rsqrt(r2);
      const float cos_q = -dot(q.normal.xyz, x) * inv_r;
      if (cos_q <= 0.0f) continue;
      const float dz = x.z * inv_r;
      sum += sqrt(fmax(0.0f, 1.0f - dz * dz)) * cos_q / r2;
    }
  return sum <= 0.0f ? 0.0f : sum * area / (float)(m * m) * M_1_PI_F * M_1_PI_F;
}

inline float lg_any_point_to_patch_cylinder(float3 p, const lg_any_patch q, LG_ANY_OCC_PARAMS) {
  const float f = lg_any_cylinder(p, q);
  if (f <= 0.0f) return 0.0f;
  const float3 centre = q.corner.xyz + 0.5f * (q.u.xyz + q.v.xyz);
  if (lg_segment_blocked(p, centre, occ, boxes, walls, cell_start, cell_items)) return 0.0f;
  return f * q.v.w;
}

/* K (column-major, m points x n patches): F from each point to each patch, with visibility;
 * a point whose normal.w is LG_SENSOR_CYLINDRICAL gathers as a cylinder. */
__kernel void lg_rad_gather_any(__global const float4* position, __global const float4* normal, const int m,
                                __global const lg_any_patch* P, const int n, LG_ANY_OCC_PARAMS, __global float* K) {
  const int p = (int)get_global_id(0), j = (int)get_global_id(1);
  if (p >= m || j >= n) return;
  K[(size_t)j * (size_t)m + (size_t)p] =
      normal[p].w == (float)LG_SENSOR_CYLINDRICAL
          ? lg_any_point_to_patch_cylinder(position[p].xyz, P[j], occ, boxes, walls, cell_start, cell_items)
          : lg_any_point_to_patch(position[p].xyz, normal[p].xyz, P[j], occ, boxes, walls, cell_start, cell_items);
}

/* The hierarchical exchange (host/indirect/hierarchical.cpp, docs/method.md): for each link
 * (receiver r, source s) of two nodes, the mean over r of F from r's points to s's rectangle,
 * times s's share of its rectangle and the visible fraction. A node with zero edges is a point
 * (a working-plane node or a sensor; normal.w LG_SENSOR_CYLINDRICAL: a cylinder). r's points
 * are Gauss-Legendre 2 x 2, or 4 x 4 within 1.5 sizes; each tests the segment to its own
 * point of a 2 x 2 grid on s (a point receiver tests all four), so a large source partly
 * hidden gets its visible fraction, not its centre's all-or-nothing. */
inline float lg_hr_visible(float3 x, const lg_any_patch s, int first, int count, LG_ANY_OCC_PARAMS) {
  if (occ.boxes + occ.walls == 0) return 1.0f;
  const float g[2] = {0.25f, 0.75f};
  int seen = 0;
  for (int k = first; k < first + count; ++k) {
    const float3 y = s.corner.xyz + g[k & 1] * s.u.xyz + g[(k >> 1) & 1] * s.v.xyz;
    if (!lg_segment_blocked(x, y, occ, boxes, walls, cell_start, cell_items)) ++seen;
  }
  return (float)seen / (float)count;
}

__kernel void lg_hr_links(__global const lg_any_patch* N, __global const int2* link, const int count, LG_ANY_OCC_PARAMS,
                          __global float* F) {
  const int k = (int)get_global_id(0);
  if (k >= count) return;
  const lg_any_patch r = N[link[k].x], s = N[link[k].y];
  const float3 n = r.normal.xyz;
  float value = 0.0f;
  if (dot(r.u.xyz, r.u.xyz) == 0.0f) {
    const float f = r.normal.w == (float)LG_SENSOR_CYLINDRICAL ? lg_any_cylinder(r.corner.xyz, s) : lg_any_lambert(r.corner.xyz, n, s);
    if (f > 0.0f) value = f * lg_hr_visible(r.corner.xyz, s, 0, 4, occ, boxes, walls, cell_start, cell_items);
  } else {
    const int m = lg_gl01_points(r, s);
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const float3 x = r.corner.xyz + lg_gl01_x(m, a) * r.u.xyz + lg_gl01_x(m, b) * r.v.xyz;
        const float f = lg_any_lambert(x, n, s);
        if (f <= 0.0f) continue;
        value += lg_gl01_w(m, a) * lg_gl01_w(m, b) * f * lg_hr_visible(x, s, a * m + b, 1, occ, boxes, walls, cell_start, cell_items);
      }
  }
  F[k] = value * s.v.w;
}
#endif
