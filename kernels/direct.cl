/* Direct illuminance of every texel of every face from every luminaire. One launch covers all
 * faces: the flat texel index is mapped to its face by the face table.
 *
 * A texel's value is the mean illuminance over its cell (contract). Far from a source
 * (s/r < LG_NEAR_FIELD_RATIO, s the larger cell side, r the distance to the cell centre) the
 * centre value I cos(theta) / r^2 times a second-order mean of the geometric term stands for
 * the mean, as long as the intensity does not vary too much across the cell: a bound of that
 * error comes from the distribution's curvature tables (lg_curvature_bound). Where it exceeds
 * the texel's tolerance, or nearer a source, the cell is cut into n_u x n_v sub-cells and
 * E = sum I(sub-cell centre) * Omega(sub-cell) / cell area, where Omega is the exact solid
 * angle of the sub-cell (two triangles, Van Oosterom and Strackee 1983); for an isotropic
 * source that sum is exact for any n.
 *
 * Four kernels, in order: lg_direct_far evaluates every texel with the centre formula in a
 * branch-free loop (so CPU devices can vectorise across work items) and writes each texel's
 * bound; lg_face_max takes each face's maximum; lg_refine_select lists the texels whose bound
 * exceeds their tolerance (or that are near a source); lg_direct_refine recomputes those with
 * the full rule and overwrites them (no subtraction, so no float cancellation), down to the
 * scene's minimum distance of a luminaire from a face. */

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

/* The same with the entry's own ratio (lg_near_ratio): the far and refine passes' choice. */
LG_INLINE bool lg_is_near_of(LG_LUM_SPACE const lg_luminaire* lum, float s, float r2) {
  const float ratio = lg_near_ratio(lum);
  return s * s >= (ratio * ratio) * r2;
}

/* Prefix-table sum over the bins of [lo, hi] (C, in degrees, may wrap around 360). */
LG_INLINE float lg_curv_c_sum(__global const float* pc, float lo, float hi) {
  if (hi - lo >= 360.0f) return pc[LG_CURV_C_BINS];
  float extra = 0.0f;
  if (lo < 0.0f) {
    extra = pc[LG_CURV_C_BINS] - pc[clamp((int)(lo + 360.0f), 0, LG_CURV_C_BINS - 1)];
    lo = 0.0f;
  }
  if (hi >= 360.0f) {
    extra = pc[clamp((int)(hi - 360.0f), 0, LG_CURV_C_BINS - 1) + 1];
    hi = 359.999f;
  }
  return extra + pc[clamp((int)hi, 0, LG_CURV_C_BINS - 1) + 1] - pc[clamp((int)lo, 0, LG_CURV_C_BINS - 1)];
}

/* Midpoint error of a kink of unit strength at distance x from the centre of a span delta
 * (1-D: the mean of max(y - x, 0) over the span minus its centre value). */
LG_INLINE float lg_kink_at(float x, float delta) {
  const float m = fmax(0.5f * delta - x, 0.0f);
  return delta > 0.0f ? m * m / (2.0f * delta) : 0.0f;
}

/* Bound of the error of a cell's centre intensity against its mean (in the file's candela;
 * docs/direct.md, "The intensity's variation across a cell"). w: unit direction to the cell
 * centre and eu, ev: the cell axes, all in the luminaire's frame; qu, qv: the cell sides over
 * the distance (radians); c, gamma at the centre (degrees) and where they lie on the table's
 * axes (interval, fraction, width). Returns the bound for the cell as it is, with each kink at
 * its place; *split gets the worst case per axis for sub-cells (kink_u, kink_v: kinks and the
 * map's curvature, falling as 1/n^2 with n sub-cells along the axis; step_u, step_v: the step
 * at an end of the measured range, falling as 1/n).
 * Device copy of curvature_bound in host/direct/cell_mean_rule.hpp. */
LG_INLINE float lg_curvature_bound(lg_lid L, __global const float* angles, float3 w, float3 eu, float3 ev, float qu,
                                   float qv, float c, float gamma, int ic, float tc, float wc, int ig, float tg, float wg,
                                   float4* split) {
  __global const float* t = angles + L.curv;
  const float sin2 = w.x * w.x + w.y * w.y;
  const float sin_g = fmax(sqrt(sin2), 1e-6f);
  /* |d gamma / d e| <= 1 / r for any unit displacement e; the arc along C is the rest of it. */
  const float gu = fmin(fabs(eu.z - w.z * dot(w, eu)) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG;
  const float gv = fmin(fabs(ev.z - w.z * dot(w, ev)) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
  const float span_g = gu + gv;
  const float lo = fmax(gamma - 0.5f * span_g, 0.0f), hi = fmin(gamma + 0.5f * span_g, 180.0f);
  const float kg = t[LG_CURV_KINK_G + clamp((int)(hi * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1) + 1] -
                   t[LG_CURV_KINK_G + clamp((int)(lo * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1)];
  /* Where the span holds no more than the two nodes around the centre, each kink at its place. */
  const float eg = 0.5f * span_g < t[LG_CURV_MIN_STEP]
                       ? t[LG_CURV_NODES + ig] * lg_kink_at(tg * wg, span_g) +
                             t[LG_CURV_NODES + ig + 1] * lg_kink_at((1.0f - tg) * wg, span_g)
                       : 0.125f * kg * span_g;
  /* A linear I along a curved map: |d2 gamma / de2| <= 2 / r^2, so slope q^2 2 deg / 24. */
  const float map = t[LG_CURV_SLOPE_G + clamp((int)(gamma * LG_CURV_G_PER_DEG), 0, LG_CURV_G_BINS - 1)] *
                    (LG_RAD_TO_DEG / 12.0f);
  float kc = 0.0f, au = 0.0f, av = 0.0f, ec = 0.0f;
  if (L.n_c > 2) {
    au = fmin(fabs(w.x * eu.y - w.y * eu.x) / sin_g, 1.0f) * qu * LG_RAD_TO_DEG; /* degrees of arc */
    av = fmin(fabs(w.x * ev.y - w.y * ev.x) / sin_g, 1.0f) * qv * LG_RAD_TO_DEG;
    const float span_a = au + av;
    const float span_c = fmin(span_a / sin_g, 360.0f); /* degrees of C */
    const int band = 0.5f * span_g > 10.0f ? LG_CURV_BANDS - 1 : min((int)(gamma * 0.1f), LG_CURV_BANDS - 2);
    kc = lg_curv_c_sum(t + LG_CURV_KINK_C + band * (LG_CURV_C_BINS + 1), c - 0.5f * span_c, c + 0.5f * span_c);
    __global const float* kn = t + LG_CURV_NODES + L.n_gamma + band * L.n_c;
    ec = 0.5f * span_c < t[LG_CURV_MIN_STEP + 1]
             ? kn[ic] * lg_kink_at(tc * wc * sin_g, span_a) + kn[ic + 1] * lg_kink_at((1.0f - tc) * wc * sin_g, span_a)
             : 0.125f * kc * span_a;
  }
  float jump = 0.0f, step = 0.0f;
  if (lo < L.g_lit_lo && hi > L.g_lit_lo) {
    jump += L.jump_lo;
    step += L.jump_lo * fmax(0.5f * span_g - fabs(L.g_lit_lo - gamma), 0.0f) / span_g;
  }
  if (lo < L.g_lit_hi && hi > L.g_lit_hi) {
    jump += L.jump_hi;
    step += L.jump_hi * fmax(0.5f * span_g - fabs(L.g_lit_hi - gamma), 0.0f) / span_g;
  }
  const float share = span_g > 0.0f ? 0.5f * jump / span_g : 0.0f;
  *split = (float4)(0.125f * (kg * gu + kc * au) + map * qu * qu, 0.125f * (kg * gv + kc * av) + map * qv * qv, gu * share,
                    gv * share);
  return eg + ec + map * (qu * qu + qv * qv) + step;
}

/* Moments of Y = a X1 + b X2 with X1, X2 uniform on [-1/2, 1/2] (a trapezoidal density), at
 * z >= 0, where an angle varies linearly by a along one side of a cell and b along the other:
 * phi = E[(Y - z)+], the mean over the cell of a unit kink at distance z from the centre value;
 * surv = P(Y > z), the part of the cell beyond a step at distance z; psi = E[((Y - z)+)^2]
 * (twice the integral of phi beyond z). The vector kernel's copy is lg_trap8_moments. */
LG_INLINE void lg_trap_moments(float z, float a, float b, float* phi, float* surv, float* psi) {
  const float hi = fmax(a, b), lo = fmin(a, b);
  const float c1 = 0.5f * (hi - lo), c2 = 0.5f * (hi + lo);
  if (!(hi > 0.0f) || z >= c2) {
    *phi = *surv = *psi = 0.0f;
    return;
  }
  if (z > c1) {
    const float m = c2 - z, inv_hilo = 1.0f / (hi * lo);
    *phi = m * m * m * inv_hilo / 6.0f;
    *surv = 0.5f * m * m * inv_hilo;
    *psi = m * m * m * m * inv_hilo / 12.0f;
    return;
  }
  *phi = 0.5f * (c1 - z) - (c1 * c1 - z * z) / (2.0f * hi) + lo * lo / (6.0f * hi);
  *surv = 0.5f - z / hi;
  *psi = 0.5f * (c1 - z) * (c1 - z) - (2.0f * c1 * c1 * c1 / 3.0f - c1 * c1 * z + z * z * z / 3.0f) / hi +
         lo * lo * (c1 - z) / (3.0f * hi) + lo * lo * lo / (12.0f * hi);
}

/* The same for a signed distance (a node on the near side of the centre), one evaluation at
 * |z| each: phi, the survival, and the first moments E[(Y - z)+ Y] and E[1{Y > z} Y] that carry
 * a kink's and a step's covariance with anything linear across the cell. */
LG_INLINE float lg_phi_signed(float z, float a, float b) {
  float phi, surv, psi;
  lg_trap_moments(fabs(z), a, b, &phi, &surv, &psi);
  return phi + fmax(-z, 0.0f);
}
LG_INLINE float lg_survival_signed(float z, float a, float b) {
  float phi, surv, psi;
  lg_trap_moments(fabs(z), a, b, &phi, &surv, &psi);
  return z >= 0.0f ? surv : 1.0f - surv;
}
LG_INLINE float lg_ramp_moment(float z, float a, float b) {
  float phi, surv, psi;
  lg_trap_moments(fabs(z), a, b, &phi, &surv, &psi);
  const float psi_signed = z >= 0.0f ? psi : (a * a + b * b) / 12.0f + z * z - psi;
  return psi_signed + z * (phi + fmax(-z, 0.0f));
}
LG_INLINE float lg_step_moment(float z, float a, float b) {
  float phi, surv, psi;
  lg_trap_moments(fabs(z), a, b, &phi, &surv, &psi);
  return phi + fmax(-z, 0.0f) + z * (z >= 0.0f ? surv : 1.0f - surv);
}
/* Regression slope of m = ma X + mb Y on l = la X + lb Y (X, Y uniform on [-1/2, 1/2]). */
LG_INLINE float lg_regression(float ma, float mb, float la, float lb) {
  const float v = la * la + lb * lb;
  return v > 0.0f ? (ma * la + mb * lb) / v : 0.0f;
}

/* Mixed second derivative of gamma and C (radians per square metre) along the unit axes eu, ev
 * (orthogonal, luminaire frame) at the local offset ld. */
LG_INLINE void lg_angle_mixed(float3 ld, float3 w, float r, float sin_g, float3 eu, float3 ev, float* guv, float* cuv) {
  const float du = dot(ld, eu), dv = dot(ld, ev);
  const float inv_r3 = 1.0f / (r * r * r);
  const float fu = -eu.z / r + ld.z * du * inv_r3, fv = -ev.z / r + ld.z * dv * inv_r3;
  const float fuv = (eu.z * dv + ev.z * du - 3.0f * ld.z * du * dv / (r * r)) * inv_r3;
  *guv = -fuv / sin_g + fu * fv * w.z / (sin_g * sin_g * sin_g);
  const float rho2 = ld.x * ld.x + ld.y * ld.y;
  const float cru = ld.x * eu.y - ld.y * eu.x;
  *cuv = (ev.x * eu.y - ev.y * eu.x) / rho2 - 2.0f * cru * (ld.x * ev.x + ld.y * ev.y) / (rho2 * rho2);
}

/* First and second derivative of gamma and C (radians per metre) along the unit axis e (luminaire
 * frame) at the local offset ld (distance r, unit direction w). */
LG_INLINE void lg_angle_derivatives(float3 ld, float3 w, float r, float sin_g, float3 e, float* g1, float* g2, float* c1,
                                    float* c2) {
  const float de = dot(ld, e);
  const float inv_r3 = 1.0f / (r * r * r);
  /* cos(gamma) = -z / r along the line ld + t e. */
  const float f1 = -e.z / r + ld.z * de * inv_r3;
  const float f2 = (2.0f * e.z * de + ld.z - 3.0f * ld.z * de * de / (r * r)) * inv_r3;
  *g1 = (e.z - w.z * dot(w, e)) / (r * sin_g);
  *g2 = -f2 / sin_g + f1 * f1 * w.z / (sin_g * sin_g * sin_g); /* cos(gamma) = -w.z */
  const float rho2 = ld.x * ld.x + ld.y * ld.y;
  const float cr = ld.x * e.y - ld.y * e.x;
  *c1 = cr / rho2;
  *c2 = -2.0f * cr * (ld.x * e.x + ld.y * e.y) / (rho2 * rho2);
}

/* Far-field mean illuminance of a cell (without the luminaire's candela scale), from the
 * table's own structure (docs/direct.md, "The intensity's variation across a cell"): the centre
 * value, plus the mean shift of gamma and C over the cell times the slopes, the table's twist
 * times the covariance of C and gamma, each kink of the two nodes around the centre in gamma
 * and in C at its place (lg_trap_moments), and the covariance of I with the geometric factor; all with
 * the map from the cell to (C, gamma) taken to second order. That holds where the cell's span
 * of angles holds no other node, no pole and no step. There *screen gets the bound of what is
 * left (the map's higher orders against the kinks and slopes) and *modelled is true; elsewhere
 * the uncorrected centre value and the worst-case bound of lg_curvature_bound (lg_direct_far
 * then lists the texel for lg_direct_refine whatever that bound says, as lg_direct_far8 does).
 * With need_split, *split gets the worst case per axis for sub-cells (lg_direct_refine's
 * adaptive parts use it; 0 otherwise, where the worst-case bound is not needed). Both bounds
 * and *split are times the geometric factor: lux per candela scale. */
LG_INLINE float lg_far_table_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                         __global const float* angles, __global const int* luts, float3 centre, float3 u,
                                         float3 v, float3 n, float du, float dv, bool need_split, float* screen,
                                         float4* split, bool* modelled) {
  const float3 d = centre - lum->position.xyz;
  const float h = fmax(-dot(d, n), 0.0f); /* 0 when the source is behind the face */
  const float r2 = dot(d, d);
  const float inv_r = rsqrt(r2);
  const float r = r2 * inv_r;
  const float mean = lg_cell_mean_factor(dot(d, u), dot(d, v), r2, du, dv);
  const float geometric = h * inv_r * inv_r * inv_r;
  const float3 ld = lg_to_local(lum, centre);
  float c, gamma;
  lg_photometric_angles(ld, &c, &gamma);
  int ic, ig;
  float tc, tg;
  lg_locate(angles + L.c_angles, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, &ic, &tc);
  lg_locate(angles + L.g_angles, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, &ig, &tg);
  /* A direction exactly at the end of the measured range belongs to the last lit interval. */
  if (gamma == L.g_lit_hi && ig > 0 && tg <= 0.0f) ig -= 1, tg = 1.0f;
  const float wc = lg_interval_width(angles + L.c_angles, ic, L.c_inv_step);
  const float wg = lg_interval_width(angles + L.g_angles, ig, L.g_inv_step);
  const int x = L.atlas_x + ic, y = L.atlas_y + ig;
  const float4 t00 = LG_LID_FETCH(x, y), t10 = LG_LID_FETCH(x + 1, y);
  const float4 t01 = LG_LID_FETCH(x, y + 1), t11 = LG_LID_FETCH(x + 1, y + 1);
  const float low = t00.x + (t10.x - t00.x) * tc, high = t01.x + (t11.x - t01.x) * tc;
  const bool lit = !(gamma < L.g_lit_lo || gamma > L.g_lit_hi);
  const float centre_i = lit ? low + (high - low) * tg : 0.0f;
  const float3 eu = (float3)(dot(lum->to_local0.xyz, u), dot(lum->to_local1.xyz, u), dot(lum->to_local2.xyz, u));
  const float3 ev = (float3)(dot(lum->to_local0.xyz, v), dot(lum->to_local1.xyz, v), dot(lum->to_local2.xyz, v));
  const float3 w = ld * inv_r;
  const float qu = du * inv_r, qv = dv * inv_r;
  const float gm = fabs(geometric * mean);
  /* The worst-case bound reads the prefix tables: only where it is used. */
  float worst = 0.0f;
  *split = (float4)(0.0f);
  if (need_split) {
    worst = lg_curvature_bound(L, angles, w, eu, ev, qu, qv, c, gamma, ic, tc, wc, ig, tg, wg, split);
    *split *= gm;
  }

  __global const float* t = angles + L.curv;
  const float sin_raw = sqrt(w.x * w.x + w.y * w.y);
  const float sin_g = fmax(sin_raw, 1e-6f);
  float gu1, gu2, cu1, cu2, gv1, gv2, cv1, cv2, guv, cuv;
  lg_angle_derivatives(ld, w, r, sin_g, eu, &gu1, &gu2, &cu1, &cu2);
  lg_angle_derivatives(ld, w, r, sin_g, ev, &gv1, &gv2, &cv1, &cv2);
  lg_angle_mixed(ld, w, r, sin_g, eu, ev, &guv, &cuv);
  const float Gu = gu1 * du * LG_RAD_TO_DEG, Gv = gv1 * dv * LG_RAD_TO_DEG; /* degrees across the cell */
  const float Cu = cu1 * du * LG_RAD_TO_DEG, Cv = cv1 * dv * LG_RAD_TO_DEG;
  const float aGu = fabs(Gu), aGv = fabs(Gv), aCu = fabs(Cu), aCv = fabs(Cv);
  const float span_g = aGu + aGv, span_c = aCu + aCv;
  const float lo = gamma - 0.5f * span_g, hi = gamma + 0.5f * span_g;
  /* The map's departure from linear over the cell (degrees), from its second derivatives. */
  /* The map's second-order part minus its mean over the cell, at most (degrees). */
  const float eps_g = LG_RAD_TO_DEG * ((fabs(gu2) * du * du + fabs(gv2) * dv * dv) / 12.0f + 0.25f * fabs(guv) * du * dv);
  const float eps_c = LG_RAD_TO_DEG * ((fabs(cu2) * du * du + fabs(cv2) * dv * dv) / 12.0f + 0.25f * fabs(cuv) * du * dv);
  const float node0 = gamma - tg * wg, node1 = node0 + wg; /* the gamma nodes around the centre */
  /* A step (an end of the measured range with light at it) is modelled when it is one of them. */
  const float tie = 1e-4f * wg;
  const bool hi_at1 = L.jump_hi > 0.0f && fabs(node1 - L.g_lit_hi) < tie, hi_at0 = L.jump_hi > 0.0f && fabs(node0 - L.g_lit_hi) < tie;
  const bool lo_at0 = L.jump_lo > 0.0f && fabs(node0 - L.g_lit_lo) < tie, lo_at1 = L.jump_lo > 0.0f && fabs(node1 - L.g_lit_lo) < tie;
  const bool valid = sin_raw > 1e-6f && lo > 0.0f && hi < 180.0f && 0.5f * span_g + eps_g < t[LG_CURV_MIN_STEP] &&
                     (L.n_c <= 2 || 0.5f * span_c + eps_c < t[LG_CURV_MIN_STEP + 1]) &&
                     (lit || (gamma > L.g_lit_hi && hi_at0) || (gamma < L.g_lit_lo && lo_at1));
  /* A cell wholly outside the measured range is dark, exactly. */
  if (!lit && (hi < L.g_lit_lo || lo > L.g_lit_hi)) {
    *screen = 0.0f;
    *modelled = true;
    return 0.0f;
  }
  *modelled = valid;
  if (!valid) {
    if (!need_split) {
      float4 unused;
      worst = lg_curvature_bound(L, angles, w, eu, ev, qu, qv, c, gamma, ic, tc, wc, ig, tg, wg, &unused);
    }
    *screen = gm * worst;
    return centre_i * geometric * mean;
  }
  const float slope_g = (high - low) / wg;
  const float slope_c = ((t10.x - t00.x) * (1.0f - tg) + (t11.x - t01.x) * tg) / wc;
  const float twist = ((t11.x - t01.x) - (t10.x - t00.x)) / (wc * wg);
  const float kg0 = t00.y + (t10.y - t00.y) * tc, kg1 = t01.y + (t11.y - t01.y) * tc;
  const float kc0 = t00.z + (t01.z - t00.z) * tg, kc1 = t10.z + (t11.z - t10.z) * tg;
  const float z0 = tg * wg, z1 = (1.0f - tg) * wg;
  /* The mean shift of the angles over the cell (their second-order part) moves every node. */
  const float shift_g = LG_RAD_TO_DEG * (du * du * gu2 + dv * dv * gv2) / 24.0f;
  const float shift_c = LG_RAD_TO_DEG * (du * du * cu2 + dv * dv * cv2) / 24.0f;
  const float pg0 = lg_phi_signed(z0 + shift_g, aGu, aGv), pg1 = lg_phi_signed(z1 - shift_g, aGu, aGv);
  const float pc0 = lg_phi_signed(tc * wc + shift_c, aCu, aCv), pc1 = lg_phi_signed((1.0f - tc) * wc - shift_c, aCu, aCv);
  float mean_i, step = 0.0f, step_z = 0.0f;
  /* The part of the cell beyond the step, or, with the centre outside the range, inside it. A
   * range that ends at 90 degrees ends on the plane through the source normal to its axis,
   * whose trace on the face is a straight line: there the part is exact (local z is linear on
   * the face), elsewhere it comes from the angle's model. */
  const bool hi_step = lit ? hi_at1 : hi_at0;
  const bool planar = fabs((hi_step ? L.g_lit_hi : L.g_lit_lo) - 90.0f) < 1e-4f;
  const float az = fabs(eu.z) * du, bz = fabs(ev.z) * dv;
  const float beyond_plane = hi_step ? lg_survival_signed(-ld.z, az, bz) : lg_survival_signed(ld.z, az, bz);
  float part;
  if (lit) {
    mean_i = centre_i + slope_g * shift_g + slope_c * shift_c + twist * (Gu * Cu + Gv * Cv) / 12.0f + kg0 * pg0 + kg1 * pg1 +
             kc0 * pc0 + kc1 * pc1;
    /* The kink at a range end carries the table on as a constant; the step takes it away. */
    if (hi_at1) step = high, step_z = z1 - shift_g;
    if (lo_at0) step = low, step_z = z0 + shift_g;
    part = planar ? beyond_plane : lg_survival_signed(step_z, aGu, aGv);
    mean_i -= step * part;
  } else {
    /* Centre just outside the range: only the lit sliver counts, the last lit interval's line
     * (its slope is minus the kink at the end node). */
    step = hi_at0 ? low : high;
    step_z = hi_at0 ? z0 + shift_g : z1 - shift_g;
    part = planar ? 1.0f - beyond_plane : lg_survival_signed(step_z, aGu, aGv);
    mean_i = step * part + (hi_at0 ? kg0 * pg0 : kg1 * pg1);
  }
  /* Covariance of I with the geometric factor h / r^3, whose relative change across the cell is
   * m = mu X + mv Y with mu = -3 (d.u) du / r^2: the slopes' part exactly, each kink's and the
   * step's by regressing m on that angle's linear part. */
  const float mu = -3.0f * dot(d, u) * du * inv_r * inv_r, mv = -3.0f * dot(d, v) * dv * inv_r * inv_r;
  const float k_g = lg_regression(mu, mv, Gu, Gv), k_c = lg_regression(mu, mv, Cu, Cv);
  float cov = (1.0f / 12.0f) * ((slope_g * Gu + slope_c * Cu) * mu + (slope_g * Gv + slope_c * Cv) * mv);
  const float rg0 = lg_ramp_moment(z0 + shift_g, aGu, aGv), rg1 = lg_ramp_moment(z1 - shift_g, aGu, aGv);
  if (lit) {
    cov += k_g * (kg1 * rg1 - kg0 * rg0) +
           k_c * (kc1 * lg_ramp_moment((1.0f - tc) * wc - shift_c, aCu, aCv) - kc0 * lg_ramp_moment(tc * wc + shift_c, aCu, aCv));
  } else {
    cov = hi_at0 ? -k_g * kg0 * rg0 : k_g * kg1 * rg1;
  }
  /* The step's region (the part `part` measures) lies above the centre (+1) or below (-1). */
  float region;
  if (planar) {
    const float k_p = lg_regression(mu, mv, eu.z * du, ev.z * dv);
    const float beyond = hi_step ? k_p * lg_step_moment(-ld.z, az, bz) : -k_p * lg_step_moment(ld.z, az, bz);
    region = lit ? beyond : -beyond;
  } else {
    const float side = lit ? (hi_at1 ? 1.0f : -1.0f) : (hi_at0 ? -1.0f : 1.0f);
    region = side * k_g * lg_step_moment(step_z, aGu, aGv);
  }
  cov += (lit ? -step : step) * region;
  /* What is left: the map's departure from its second-order model moves each kink and step by
   * up to eps, the kinks' and the step's covariance with the geometric factor beyond its
   * regression, and the slopes against the map's higher orders. */
  const float q = qu + qv;
  const float half_g = 0.5f * span_g + eps_g + fabs(shift_g), half_c = 0.5f * span_c + eps_c + fabs(shift_c);
  const float kinks_g = (z0 < half_g ? fabs(kg0) : 0.0f) + (z1 < half_g ? fabs(kg1) : 0.0f);
  const float kinks_c = (tc * wc < half_c ? fabs(kc0) : 0.0f) + ((1.0f - tc) * wc < half_c ? fabs(kc1) : 0.0f);
  const float hi_g = fmax(aGu, aGv);
  const float step_left = !planar && fabs(step_z) < half_g ? fabs(step) * (hi_g > 0.0f ? fmin(eps_g / hi_g, 1.0f) : 1.0f)
                                                           : 0.0f;
  /* A kink moved by the map's zero-mean second-order part dev changes the mean by the
   * covariance of dev with the part beyond the kink: at most 0.008 gamma_uu du^2 for a pure
   * square term (largest at 0.29 of the cell from the centre), and nothing for a cross term
   * along an axis; 0.02 of the second derivatives keeps a margin. The slopes meet only the
   * map's fourth order (the odd orders cancel over the cell), a further factor q. */
  const float curv_g = LG_RAD_TO_DEG * (fabs(gu2) * du * du + fabs(gv2) * dv * dv + fabs(guv) * du * dv);
  const float curv_c = LG_RAD_TO_DEG * (fabs(cu2) * du * du + fabs(cv2) * dv * dv + fabs(cuv) * du * dv);
  const float left = 0.02f * (kinks_g * curv_g + kinks_c * curv_c) + step_left +
                     0.25f * q * (fabs(kg0) * pg0 + fabs(kg1) * pg1 + fabs(kc0) * pc0 + fabs(kc1) * pc1 + fabs(step) * part) +
                     q * q * (fabs(slope_g) * eps_g + fabs(slope_c) * eps_c);
  *screen = gm * left;
  return geometric * (mean * mean_i + cov);
}

/* The part's share over a cell whose centre is `ahead` in front of the part's plane (negative:
 * behind). Where the plane crosses the cell (a wall cell level with a box's face sees that face
 * edge on), the share turns on inside the cell like a ramp, A_k (n.d)+ / proj, which the centre
 * value misses (2.4 % at such a texel of tests/test_opening_reference.cpp). There the share is
 * taken as s1 max(0, distance in front of the plane), s1 its slope from the share at `reach` in
 * front, and averaged over the cell in closed form: the distance of a point of the cell is
 * ahead + Y, Y trapezoidal (lg_trap_moments). Host copy: far_value in direct_reference.cpp. */
LG_INLINE float lg_cell_share(LG_LUM_SPACE const lg_luminaire* lum, float3 centre, float3 u, float3 v, float du, float dv) {
  if (lum->share == LG_SHARE_ALL) return 1.0f;
  const float3 f = lum->facing.xyz;
  const float k = lg_part_share(lum, lg_to_local(lum, centre));
  const float ahead = dot(f, centre - lum->position.xyz);
  const float a = fabs(dot(f, u)) * du, b = fabs(dot(f, v)) * dv;
  const float reach = 0.5f * (a + b);
  if (!(fabs(ahead) < reach)) return k;
  const float s1 = lg_part_share(lum, lg_to_local(lum, centre + (reach - ahead) * f)) / reach;
  return s1 * lg_phi_signed(-ahead, a, b);
}

/* lg_far_table_illuminance times the part's share over the cell (1 for a point source and a
 * flat opening; lg_cell_share). */
LG_INLINE float lg_far_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                   __global const float* angles, __global const int* luts, float3 centre, float3 u,
                                   float3 v, float3 n, float du, float dv, bool need_split, float* screen, float4* split,
                                   bool* modelled) {
  const float k = lg_cell_share(lum, centre, u, v, du, dv);
  if (k <= 0.0f) {
    *screen = 0.0f;
    *split = (float4)(0.0f);
    *modelled = true;
    return 0.0f;
  }
  const float value = lg_far_table_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, du, dv, need_split,
                                               screen, split, modelled);
  *screen *= k;
  *split *= k;
  return k * value;
}

/* Mean illuminance of the cell with corner `corner` over n_u x n_v sub-cells weighted by their
 * exact solid angle (without the luminaire's candela scale). */
LG_INLINE float lg_subcell_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                       __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                       float3 v, float3 n, float du, float dv, int n_u, int n_v) {
  const float3 lp = lum->position.xyz;
  const float h = dot(lp - corner, n);
  if (h <= 0.0f) return 0.0f;
  const float3 foot = lp - h * n; /* foot of the perpendicular from the source */
  const float a = dot(foot - corner, u);
  const float b = dot(foot - corner, v);
  const float sx = du / (float)n_u, sy = dv / (float)n_v;
  float flux_per_cd = 0.0f; /* sum of I * Omega, in cd sr */
  for (int j = 0; j < n_v; ++j) {
    const float y0 = (float)j * sy - b;
    for (int i = 0; i < n_u; ++i) {
      const float x0 = (float)i * sx - a;
      const float omega = lg_rectangle_solid_angle(x0, x0 + sx, y0, y0 + sy, h);
      const float3 p = foot + (x0 + 0.5f * sx) * u + (y0 + 0.5f * sy) * v;
      const float3 ld = lg_to_local(lum, p);
      flux_per_cd += lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, ld) * lg_part_share(lum, ld) * omega;
    }
  }
  return flux_per_cd / (du * dv);
}

/* Sub-cells along one axis for a share `tol` of the tolerance: kink errors fall as 1/n^2 and
 * a step's as 1/n (half the share each). Device copy of refine_count in
 * host/direct/cell_mean_rule.hpp. */
LG_INLINE int lg_refine_count(float kink, float step, float tol) {
  if (!(tol > 0.0f)) return 1;
  const float n = fmax(sqrt(4.0f * kink / tol), 4.0f * step / tol);
  return (int)clamp(ceil(n), 1.0f, (float)LG_MAX_REFINE);
}

/* A table read per lane (lg_gather8). */
LG_INLINE float8 lg_gather8(__global const float* t, int8 index) {
  int iv[8];
  float out[8];
  vstore8(index, 0, iv);
  for (int j = 0; j < 8; ++j) out[j] = t[iv[j]];
  return vload8(0, out);
}

/* The vector kernel evaluates many moments of the same trapezoidal Y: its constants and
 * reciprocals are taken once per lane and luminaire (the formulas are lg_trap_moments'). */
typedef struct {
  float8 hi, lo, c1, c2, inv_hi, inv_hilo, var, empty;
} lg_trap8;

LG_INLINE lg_trap8 lg_trap8_of(float8 a, float8 b) {
  lg_trap8 T;
  T.hi = fmax(a, b);
  T.lo = fmin(a, b);
  T.c1 = 0.5f * (T.hi - T.lo);
  T.c2 = 0.5f * (T.hi + T.lo);
  T.inv_hi = 1.0f / T.hi;
  T.inv_hilo = T.inv_hi / T.lo; /* infinite when lo = 0: then only used where z >= c2 */
  T.var = (a * a + b * b) * (1.0f / 12.0f);
  T.empty = select((float8)(0.0f), (float8)(1.0f), T.hi <= 0.0f);
  return T;
}

/* phi, survival and psi at z >= 0. */
LG_INLINE void lg_trap8_moments(lg_trap8 T, float8 z, float8* phi, float8* surv, float8* psi) {
  const float8 m = T.c2 - z, m2 = m * m;
  const float8 c1z = T.c1 - z;
  const int8 none = (T.empty > 0.0f) | (z >= T.c2), tail = z > T.c1;
  const float8 lo2 = T.lo * T.lo;
  *phi = select(select(0.5f * c1z - 0.5f * (T.c1 * T.c1 - z * z) * T.inv_hi + (1.0f / 6.0f) * lo2 * T.inv_hi,
                       (1.0f / 6.0f) * m2 * m * T.inv_hilo, tail),
                (float8)(0.0f), none);
  *surv = select(select(0.5f - z * T.inv_hi, 0.5f * m2 * T.inv_hilo, tail), (float8)(0.0f), none);
  *psi = select(select(0.5f * c1z * c1z - ((2.0f / 3.0f) * T.c1 * T.c1 * T.c1 - T.c1 * T.c1 * z + (1.0f / 3.0f) * z * z * z) * T.inv_hi +
                           (1.0f / 3.0f) * lo2 * c1z * T.inv_hi + (1.0f / 12.0f) * lo2 * T.lo * T.inv_hi,
                       (1.0f / 12.0f) * m2 * m2 * T.inv_hilo, tail),
                (float8)(0.0f), none);
}

/* Signed moments: lg_phi_signed, lg_survival_signed, lg_ramp_moment, lg_step_moment. */
LG_INLINE float8 lg_trap8_phi(lg_trap8 T, float8 z) {
  float8 phi, surv, psi;
  lg_trap8_moments(T, fabs(z), &phi, &surv, &psi);
  return phi + fmax(-z, 0.0f);
}
LG_INLINE float8 lg_trap8_survival(lg_trap8 T, float8 z) {
  float8 phi, surv, psi;
  lg_trap8_moments(T, fabs(z), &phi, &surv, &psi);
  return select(1.0f - surv, surv, z >= 0.0f);
}
LG_INLINE float8 lg_trap8_ramp(lg_trap8 T, float8 z) {
  float8 phi, surv, psi;
  lg_trap8_moments(T, fabs(z), &phi, &surv, &psi);
  const float8 psi_s = select(T.var + z * z - psi, psi, z >= 0.0f);
  return psi_s + z * (phi + fmax(-z, 0.0f));
}
LG_INLINE float8 lg_trap8_step(lg_trap8 T, float8 z) {
  float8 phi, surv, psi;
  lg_trap8_moments(T, fabs(z), &phi, &surv, &psi);
  return phi + fmax(-z, 0.0f) + z * select(1.0f - surv, surv, z >= 0.0f);
}
LG_INLINE float8 lg_regression8(float8 ma, float8 mb, float8 la, float8 lb) {
  const float8 v = la * la + lb * lb;
  return select((float8)(0.0f), (ma * la + mb * lb) / v, v > 0.0f);
}

/* lg_angle_derivatives for both axes and lg_angle_mixed, lane by lane (ld = (lx, ly, lz); eu, ev
 * uniform), with the reciprocals taken once. */
LG_INLINE void lg_angle_derivatives8(float8 lx, float8 ly, float8 lz, float8 inv_r, float8 sin_g, float3 eu, float3 ev,
                                     float8* gu1, float8* gu2, float8* cu1, float8* cu2, float8* gv1, float8* gv2,
                                     float8* cv1, float8* cv2, float8* guv, float8* cuv) {
  const float8 inv_r2 = inv_r * inv_r, inv_r3 = inv_r2 * inv_r;
  const float8 inv_s = 1.0f / sin_g, wz = lz * inv_r;
  const float8 inv_s3 = inv_s * inv_s * inv_s;
  const float8 inv_rho2 = 1.0f / (lx * lx + ly * ly);
  const float8 du = lx * eu.x + ly * eu.y + lz * eu.z, dv = lx * ev.x + ly * ev.y + lz * ev.z;
  const float8 fu = -eu.z * inv_r + lz * du * inv_r3, fv = -ev.z * inv_r + lz * dv * inv_r3;
  const float8 fuu = (2.0f * eu.z * du + lz - 3.0f * lz * du * du * inv_r2) * inv_r3;
  const float8 fvv = (2.0f * ev.z * dv + lz - 3.0f * lz * dv * dv * inv_r2) * inv_r3;
  const float8 fuv = (eu.z * dv + ev.z * du - 3.0f * lz * du * dv * inv_r2) * inv_r3;
  *gu1 = (eu.z - wz * du * inv_r) * inv_r * inv_s;
  *gv1 = (ev.z - wz * dv * inv_r) * inv_r * inv_s;
  *gu2 = -fuu * inv_s + fu * fu * wz * inv_s3;
  *gv2 = -fvv * inv_s + fv * fv * wz * inv_s3;
  *guv = -fuv * inv_s + fu * fv * wz * inv_s3;
  const float8 cru = lx * eu.y - ly * eu.x, crv = lx * ev.y - ly * ev.x;
  const float8 inv_rho4 = inv_rho2 * inv_rho2;
  *cu1 = cru * inv_rho2;
  *cv1 = crv * inv_rho2;
  *cu2 = -2.0f * cru * (lx * eu.x + ly * eu.y) * inv_rho4;
  *cv2 = -2.0f * crv * (lx * ev.x + ly * ev.y) * inv_rho4;
  *cuv = (ev.x * eu.y - ev.y * eu.x) * inv_rho2 - 2.0f * cru * (lx * ev.x + ly * ev.y) * inv_rho4;
}

/* The far rule (lg_far_table_illuminance times lg_cell_share) for eight cells at once, lane by
 * lane: centres (cx, cy, cz) on a face with axes U, V and normal N, sides du, dv. Returns the
 * values; *bound_out gets their bounds.
 * Where it does not hold the bound is infinite, or, when `split` is given (four float8: kink_u,
 * kink_v, step_u, step_v of lg_curvature_bound), the worst-case bound, as the scalar rule gives.
 * The split is computed only in lanes where it may be used: where the rule does not hold, the
 * bound exceeds `split_above` or the squared distance is at most `near_r2` (elsewhere 0).
 * `active`: the lanes whose results are used (the others only compute). lg_direct_far8 runs it
 * for every texel, lg_adaptive_part for the children of a halved part. */
LG_INLINE float8 lg_far_rule8(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM, __global const float* angles,
                              __global const int* luts, float3 U, float3 V, float3 N, float du, float dv, float8 cx, float8 cy,
                              float8 cz, int8 active, float8* split, float split_above, float near_r2, float8* bound_out) {
  const float8 dx = cx - lum->position.x, dy = cy - lum->position.y, dz = cz - lum->position.z;
  const float8 h = fmax(-(dx * N.x + dy * N.y + dz * N.z), 0.0f);
  const float8 r2 = dx * dx + dy * dy + dz * dz;
  const float8 inv_r = rsqrt(r2);
  const float8 a = dx * U.x + dy * U.y + dz * U.z;
  const float8 b = dx * V.x + dy * V.y + dz * V.z;
  const float8 mean = 1.0f + (du * du * (5.0f * a * a - r2) + dv * dv * (5.0f * b * b - r2)) / (8.0f * r2 * r2);
  const float8 lx = lum->to_local0.x * dx + lum->to_local0.y * dy + lum->to_local0.z * dz;
  const float8 ly = lum->to_local1.x * dx + lum->to_local1.y * dy + lum->to_local1.z * dz;
  const float8 lz = lum->to_local2.x * dx + lum->to_local2.y * dy + lum->to_local2.z * dz;
  const float8 gamma = lg_atan2_8(sqrt(lx * lx + ly * ly), -lz) * LG_RAD_TO_DEG;
  float8 c = lg_atan2_8(ly, lx) * LG_RAD_TO_DEG;
  c = select(c, c + 360.0f, c < 0.0f);
  int8 ic, ig;
  float8 tc, tg;
  lg_locate8(angles + L.c_angles, L.n_c, luts + L.c_lut, L.c_lut_size, L.c_lut_scale, L.c_inv_step, c, &ic, &tc);
  lg_locate8(angles + L.g_angles, L.n_gamma, luts + L.g_lut, L.g_lut_size, L.g_lut_scale, L.g_inv_step, gamma, &ig, &tg);
  {
    const int8 at_end = (gamma == L.g_lit_hi) & (ig > 0) & (tg <= 0.0f);
    ig = select(ig, ig - 1, at_end);
    tg = select(tg, (float8)(1.0f), at_end);
  }
  float8 i00, i10, i01, i11, kg0, kg1, kc0, kc1;
  lg_fetch8(L, LG_LID_TABLE_ARGS, ic, tc, ig, tg, &i00, &i10, &i01, &i11, &kg0, &kg1, &kc0, &kc1);
  const float8 low = i00 + (i10 - i00) * tc, high = i01 + (i11 - i01) * tc;
  const int8 lit = (gamma >= L.g_lit_lo) & (gamma <= L.g_lit_hi);
  const float8 centre_i = select((float8)(0.0f), low + (high - low) * tg, lit);
  const float8 geometric = h * inv_r * inv_r * inv_r;
  const float3 eu = (float3)(dot(lum->to_local0.xyz, U), dot(lum->to_local1.xyz, U),
                             dot(lum->to_local2.xyz, U));
  const float3 ev = (float3)(dot(lum->to_local0.xyz, V), dot(lum->to_local1.xyz, V),
                             dot(lum->to_local2.xyz, V));
  const float8 wc = L.c_inv_step > 0.0f ? (float8)(1.0f / L.c_inv_step)
                                        : lg_gather8(angles + L.c_angles + 1, ic) - lg_gather8(angles + L.c_angles, ic);
  const float8 wg = L.g_inv_step > 0.0f ? (float8)(1.0f / L.g_inv_step)
                                        : lg_gather8(angles + L.g_angles + 1, ig) - lg_gather8(angles + L.g_angles, ig);
  /* lg_far_illuminance's corrections (same operations, lane by lane); where they do not hold
   * the bound is infinite, so that lg_direct_refine takes the texel. */
  __global const float* t = angles + L.curv;
  const float8 sin_raw = sqrt(lx * lx + ly * ly) * inv_r;
  const float8 sin_g = fmax(sin_raw, 1e-6f);
  float8 gu1, gu2, cu1, cu2, gv1, gv2, cv1, cv2, guv, cuv;
  lg_angle_derivatives8(lx, ly, lz, inv_r, sin_g, eu, ev, &gu1, &gu2, &cu1, &cu2, &gv1, &gv2, &cv1, &cv2, &guv, &cuv);
  const float8 Gu = gu1 * (du * LG_RAD_TO_DEG), Gv = gv1 * (dv * LG_RAD_TO_DEG);
  const float8 Cu = cu1 * (du * LG_RAD_TO_DEG), Cv = cv1 * (dv * LG_RAD_TO_DEG);
  const float8 aGu = fabs(Gu), aGv = fabs(Gv), aCu = fabs(Cu), aCv = fabs(Cv);
  const float8 span_g = aGu + aGv, span_c = aCu + aCv;
  const float8 lo = gamma - 0.5f * span_g, hi = gamma + 0.5f * span_g;
  const float dudu = du * du, dudv = du * dv, dvdv = dv * dv;
  const float8 eps_g = LG_RAD_TO_DEG * ((fabs(gu2) * dudu + fabs(gv2) * dvdv) * (1.0f / 12.0f) + 0.25f * fabs(guv) * dudv);
  const float8 eps_c = LG_RAD_TO_DEG * ((fabs(cu2) * dudu + fabs(cv2) * dvdv) * (1.0f / 12.0f) + 0.25f * fabs(cuv) * dudv);
  const float8 node0 = gamma - tg * wg, node1 = node0 + wg;
  const float8 tie = 1e-4f * wg;
  const int8 hi_at1 = L.jump_hi > 0.0f ? fabs(node1 - L.g_lit_hi) < tie : (int8)(0);
  const int8 hi_at0 = L.jump_hi > 0.0f ? fabs(node0 - L.g_lit_hi) < tie : (int8)(0);
  const int8 lo_at0 = L.jump_lo > 0.0f ? fabs(node0 - L.g_lit_lo) < tie : (int8)(0);
  const int8 lo_at1 = L.jump_lo > 0.0f ? fabs(node1 - L.g_lit_lo) < tie : (int8)(0);
  const int8 holds = (sin_raw > 1e-6f) & (lo > 0.0f) & (hi < 180.0f) & (0.5f * span_g + eps_g < t[LG_CURV_MIN_STEP]) &
                     (L.n_c <= 2 ? (int8)(-1) : (0.5f * span_c + eps_c < t[LG_CURV_MIN_STEP + 1])) &
                     (lit | ((gamma > L.g_lit_hi) & hi_at0) | ((gamma < L.g_lit_lo) & lo_at1));
  const int8 dark = ~lit & ((hi < L.g_lit_lo) | (lo > L.g_lit_hi));
  const float8 slope_g = (high - low) / wg;
  const float8 slope_c = ((i10 - i00) * (1.0f - tg) + (i11 - i01) * tg) / wc;
  const float8 twist = ((i11 - i01) - (i10 - i00)) / (wc * wg);
  const float8 z0 = tg * wg, z1 = (1.0f - tg) * wg;
  const float8 shift_g = (LG_RAD_TO_DEG / 24.0f) * (dudu * gu2 + dvdv * gv2);
  const float8 shift_c = (LG_RAD_TO_DEG / 24.0f) * (dudu * cu2 + dvdv * cv2);
  const float8 mu = -3.0f * a * du * inv_r * inv_r, mv = -3.0f * b * dv * inv_r * inv_r;
  const float8 q = (du + dv) * inv_r;
  const float8 half_g = 0.5f * span_g + eps_g + fabs(shift_g), half_c = 0.5f * span_c + eps_c + fabs(shift_c);
  /* The corrections that hold everywhere: the slopes times the mean shifts, the twist times
   * the covariance of the angles, the slopes' covariance with the geometric factor. */
  const float8 smooth_mean = centre_i + slope_g * shift_g + slope_c * shift_c + twist * (Gu * Cu + Gv * Cv) * (1.0f / 12.0f);
  const float8 smooth_cov = (1.0f / 12.0f) * ((slope_g * Gu + slope_c * Cu) * mu + (slope_g * Gv + slope_c * Cv) * mv);
  const float8 smooth_left = q * q * (fabs(slope_g) * eps_g + fabs(slope_c) * eps_c);
  /* A lane is quiet when no node of the table and no end of the measured range lies within
   * the cell's span of angles: then every trapezoid moment below is exactly 0 (each kink is
   * at least half the span away, lg_trap8_moments' "none"), and the terms above are the
   * whole rule. A work item whose modelled lanes are all quiet skips the moments. */
  const int8 quiet = lit & ~(lo_at0 | lo_at1 | hi_at0 | hi_at1) & (z0 >= half_g) & (z1 >= half_g) &
                     (L.n_c <= 2 ? (int8)(-1) : (tc * wc >= half_c) & ((1.0f - tc) * wc >= half_c));
  float8 mean_i = smooth_mean, cov = smooth_cov, left = smooth_left;
  const int8 modelled = holds & ~dark & active;
  if (any(~quiet & modelled)) {
    /* Each group of moments only where some modelled lane needs it: the gamma kinks, the C
     * kinks, the step at an end of the measured range (a table without one has none). A
     * moment left at 0 is exactly what it would be (a node at least half the span away). */
    const bool steps = L.jump_lo > 0.0f || L.jump_hi > 0.0f;
    const bool g_on = steps || any(modelled & ((z0 < half_g) | (z1 < half_g)));
    const bool c_on = L.n_c > 2 && any(modelled & ((tc * wc < half_c) | ((1.0f - tc) * wc < half_c)));
    const lg_trap8 Tg = lg_trap8_of(aGu, aGv);
    float8 pg0 = 0.0f, pg1 = 0.0f, pc0 = 0.0f, pc1 = 0.0f, rg0 = 0.0f, rg1 = 0.0f, k_g = 0.0f;
    float8 lit_cov = smooth_cov, kinks_g = 0.0f, kinks_c = 0.0f;
    if (g_on) {
      pg0 = lg_trap8_phi(Tg, z0 + shift_g), pg1 = lg_trap8_phi(Tg, z1 - shift_g);
      rg0 = lg_trap8_ramp(Tg, z0 + shift_g), rg1 = lg_trap8_ramp(Tg, z1 - shift_g);
      k_g = lg_regression8(mu, mv, Gu, Gv);
      lit_cov += k_g * (kg1 * rg1 - kg0 * rg0);
      kinks_g = select((float8)(0.0f), fabs(kg0), z0 < half_g) + select((float8)(0.0f), fabs(kg1), z1 < half_g);
    }
    if (c_on) {
      const lg_trap8 Tc = lg_trap8_of(aCu, aCv);
      pc0 = lg_trap8_phi(Tc, tc * wc + shift_c), pc1 = lg_trap8_phi(Tc, (1.0f - tc) * wc - shift_c);
      const float8 k_c = lg_regression8(mu, mv, Cu, Cv);
      lit_cov += k_c * (kc1 * lg_trap8_ramp(Tc, (1.0f - tc) * wc - shift_c) - kc0 * lg_trap8_ramp(Tc, tc * wc + shift_c));
      kinks_c = select((float8)(0.0f), fabs(kc0), tc * wc < half_c) + select((float8)(0.0f), fabs(kc1), (1.0f - tc) * wc < half_c);
    }
    const float8 lit_mean = smooth_mean + kg0 * pg0 + kg1 * pg1 + kc0 * pc0 + kc1 * pc1;
    float8 step_terms = 0.0f, step_left = 0.0f;
    if (!steps) {
      /* Without a step every modelled lane is lit. */
      mean_i = lit_mean;
      cov = lit_cov;
    } else {
      /* The step: taken away inside the range, the lit sliver alone outside it. */
      const float8 step_in = select(select((float8)(0.0f), low, lo_at0), high, hi_at1);
      const float8 z_in = select(select((float8)(0.0f), z0 + shift_g, lo_at0), z1 - shift_g, hi_at1);
      const float8 step_out = select(high, low, hi_at0);
      const float8 z_out = select(z1 - shift_g, z0 + shift_g, hi_at0);
      const float8 step = select(step_out, step_in, lit);
      const float8 step_z = select(z_out, z_in, lit);
      const int8 hi_step = select(hi_at0, hi_at1, lit);
      const int planar_hi = fabs(L.g_lit_hi - 90.0f) < 1e-4f, planar_lo = fabs(L.g_lit_lo - 90.0f) < 1e-4f;
      const int8 planar = select((int8)(planar_lo ? -1 : 0), (int8)(planar_hi ? -1 : 0), hi_step);
      const float8 az = fabs(eu.z) * du, bz = fabs(ev.z) * dv;
      const lg_trap8 Tp = lg_trap8_of(az, bz);
      const float8 beyond_plane = lg_trap8_survival(Tp, select(lz, -lz, hi_step));
      const float8 surv = select(lg_trap8_survival(Tg, step_z), select(1.0f - beyond_plane, beyond_plane, lit), planar);
      mean_i = select(step_out * surv + select(kg1 * pg1, kg0 * pg0, hi_at0), lit_mean - step_in * surv, lit);
      const float8 k_p = lg_regression8(mu, mv, (float8)(eu.z * du), (float8)(ev.z * dv));
      const float8 beyond_m = select(-k_p, k_p, hi_step) * lg_trap8_step(Tp, select(lz, -lz, hi_step));
      const float8 side =
          select(select((float8)(1.0f), (float8)(-1.0f), hi_at0), select((float8)(-1.0f), (float8)(1.0f), hi_at1), lit);
      const float8 region = select(side * k_g * lg_trap8_step(Tg, step_z), select(-beyond_m, beyond_m, lit), planar);
      cov = select(select(k_g * kg1 * rg1, -k_g * kg0 * rg0, hi_at0), lit_cov, lit) + select(step, -step, lit) * region;
      const float8 hi_g = fmax(aGu, aGv);
      step_left = select((float8)(0.0f), fabs(step) * select((float8)(1.0f), fmin(eps_g / hi_g, 1.0f), hi_g > 0.0f),
                         (fabs(step_z) < half_g) & ~planar);
      step_terms = fabs(step) * surv;
    }
    const float8 curv_g = LG_RAD_TO_DEG * (fabs(gu2) * dudu + fabs(gv2) * dvdv + fabs(guv) * dudv);
    const float8 curv_c = LG_RAD_TO_DEG * (fabs(cu2) * dudu + fabs(cv2) * dvdv + fabs(cuv) * dudv);
    left = 0.02f * (kinks_g * curv_g + kinks_c * curv_c) + step_left +
           0.25f * q * (fabs(kg0) * pg0 + fabs(kg1) * pg1 + fabs(kc0) * pc0 + fabs(kc1) * pc1 + step_terms) + smooth_left;
  }
  float8 value = select(select(centre_i * geometric * mean, geometric * (mean * mean_i + cov), holds), (float8)(0.0f), dark);
  float8 bound = select(select((float8)(INFINITY), fabs(geometric * mean) * left, holds), (float8)(0.0f), dark);
  if (split != 0) {
    /* Each active lane's worst-case bound per axis (lg_curvature_bound, lane by lane), which
     * also stands for the bound of a lane where the rule does not hold (lg_far_table_illuminance). */
    float gmv[8], wx[8], wy[8], wz[8], qv8[8], cv8[8], gv8[8], tcv[8], wcv[8], tgv[8], wgv[8], bv[8], sx[8], sy[8], sz[8], sw[8];
    int icv[8], igv[8], on[8], hv[8];
    vstore8(fabs(geometric * mean), 0, gmv);
    vstore8(lx * inv_r, 0, wx), vstore8(ly * inv_r, 0, wy), vstore8(lz * inv_r, 0, wz), vstore8(inv_r, 0, qv8);
    vstore8(c, 0, cv8), vstore8(gamma, 0, gv8), vstore8(tc, 0, tcv), vstore8(wc, 0, wcv), vstore8(tg, 0, tgv), vstore8(wg, 0, wgv);
    const int8 wanted = ~holds | (bound > split_above) | (r2 <= near_r2);
    vstore8(ic, 0, icv), vstore8(ig, 0, igv), vstore8(active & ~dark & wanted, 0, on), vstore8(holds, 0, hv), vstore8(bound, 0, bv);
    for (int j = 0; j < 8; ++j) {
      float4 sp = (float4)(0.0f);
      if (on[j]) {
        const float worst = lg_curvature_bound(L, angles, (float3)(wx[j], wy[j], wz[j]), eu, ev, du * qv8[j], dv * qv8[j], cv8[j],
                                               gv8[j], icv[j], tcv[j], wcv[j], igv[j], tgv[j], wgv[j], &sp);
        sp *= gmv[j];
        if (!hv[j]) bv[j] = gmv[j] * worst;
      }
      sx[j] = sp.x, sy[j] = sp.y, sz[j] = sp.z, sw[j] = sp.w;
    }
    bound = vload8(0, bv);
    split[0] = vload8(0, sx), split[1] = vload8(0, sy), split[2] = vload8(0, sz), split[3] = vload8(0, sw);
  }
  if (lum->share != LG_SHARE_ALL) {
    float k[8], px[8], py[8], pz[8];
    vstore8(cx, 0, px);
    vstore8(cy, 0, py);
    vstore8(cz, 0, pz);
    for (int j = 0; j < 8; ++j) k[j] = lg_cell_share(lum, (float3)(px[j], py[j], pz[j]), U, V, du, dv);
    const float8 share = vload8(0, k);
    value *= share;
    bound = select(bound * share, (float8)(0.0f), share <= 0.0f);
    if (split != 0)
      for (int k = 0; k < 4; ++k) split[k] = select(split[k] * share, (float8)(0.0f), share <= 0.0f);
  }
  *bound_out = bound;
  return value;
}

/* One part of a cell in lg_adaptive_illuminance: its place (x0, y0 from the cell's corner,
 * width, height), its far value and bounds, and what it may still spend. */
typedef struct {
  float4 rect;
  float4 split;
  float value, screen, allow;
  int level, budget;
} lg_part;

LG_INLINE lg_part lg_part_of(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM, __global const float* angles,
                             __global const int* luts, float3 corner, float3 u, float3 v, float3 n, float4 rect, int level,
                             int budget) {
  lg_part P;
  P.rect = rect;
  P.level = level;
  P.budget = budget;
  P.allow = 0.0f;
  const float3 centre = corner + (rect.x + 0.5f * rect.z) * u + (rect.y + 0.5f * rect.w) * v;
  bool modelled;
  P.value = lg_far_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, rect.z, rect.w, true, &P.screen,
                               &P.split, &modelled);
  return P;
}

/* The children of part P (returns how many): halved along the axes that carry its bound (both
 * when neither dominates, and always both in a source's near field, whose children are smaller
 * than it), each with an equal share of P's budget of parts. 0 when P may not be halved (at
 * LG_REFINE_DEPTH halvings, or its budget spent). */
LG_INLINE int lg_part_children(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                               __global const float* angles, __global const int* luts, float3 corner, float3 u, float3 v,
                               float3 n, const lg_part* P, bool near, lg_part* child) {
  const float along_u = P->split.x + P->split.z, along_v = P->split.y + P->split.w;
  const int cut_u = near || along_u >= 0.3f * along_v ? 2 : 1;
  const int cut_v = near || along_v >= 0.3f * along_u ? 2 : 1;
  const int m = cut_u * cut_v, parts = P->budget - 1;
  if (P->level >= LG_REFINE_DEPTH || parts < m) return 0;
  const float4 p = P->rect;
  const float w = p.z / (float)cut_u, h = p.w / (float)cut_v;
#ifdef LG_VECTOR_PARTS
  /* All children in one call of the vector far rule (lanes past the children repeat the first). */
  float px[8], py[8], pz[8];
  for (int k = 0; k < 8; ++k) {
    const int i = k < m ? k % cut_u : 0, j = k < m ? k / cut_u : 0;
    const float3 c = corner + (p.x + ((float)i + 0.5f) * w) * u + (p.y + ((float)j + 0.5f) * h) * v;
    px[k] = c.x, py[k] = c.y, pz[k] = c.z;
  }
  float8 split[4], bound;
  /* A child within an equal share of P's allowance stops without its split (unless near). */
  const float s_child = fmax(w, h);
  const float8 value = lg_far_rule8(lum, L, LG_LID_TABLE_ARGS, angles, luts, u, v, n, w, h, vload8(0, px), vload8(0, py),
                                    vload8(0, pz), (int8)(0, 1, 2, 3, 4, 5, 6, 7) < (int8)(m), split, P->allow / ((float)m * w * h),
                                    s_child * s_child / (LG_NEAR_FIELD_RATIO * LG_NEAR_FIELD_RATIO), &bound);
  float vv[8], bv[8], s0[8], s1[8], s2[8], s3[8];
  vstore8(value, 0, vv), vstore8(bound, 0, bv);
  vstore8(split[0], 0, s0), vstore8(split[1], 0, s1), vstore8(split[2], 0, s2), vstore8(split[3], 0, s3);
  for (int k = 0; k < m; ++k) {
    lg_part C;
    C.rect = (float4)(p.x + (float)(k % cut_u) * w, p.y + (float)(k / cut_u) * h, w, h);
    C.split = (float4)(s0[k], s1[k], s2[k], s3[k]);
    C.value = vv[k], C.screen = bv[k], C.allow = 0.0f;
    C.level = P->level + 1, C.budget = parts / m;
    child[k] = C;
  }
#else
  for (int j = 0; j < cut_v; ++j)
    for (int i = 0; i < cut_u; ++i)
      child[j * cut_u + i] = lg_part_of(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n,
                                        (float4)(p.x + (float)i * w, p.y + (float)j * h, w, h), P->level + 1, parts / m);
#endif
  return m;
}

/* The near rule over part P with tolerance tol per unit area: n x n sub-parts by exact solid
 * angle (n from its s / r), more along an axis when its worst-case bound asks for them
 * (lg_refine_count, at most LG_MAX_REFINE per axis). Returns value times area. */
LG_INLINE float lg_part_near_rule(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                  __global const float* angles, __global const int* luts, float3 corner, float3 u, float3 v,
                                  float3 n, const lg_part* P, float r2, float tol) {
  const float4 p = P->rect;
  const float s = fmax(p.z, p.w);
  const int n_geo = min((int)ceil(LG_SUBCELLS_PER_RATIO * s * rsqrt(r2)), LG_MAX_SUBCELLS);
  const int n_u = max(lg_refine_count(P->split.x, P->split.z, tol), n_geo);
  const int n_v = max(lg_refine_count(P->split.y, P->split.w, tol), n_geo);
  return lg_subcell_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner + p.x * u + p.y * v, u, v, n, p.z, p.w, n_u,
                                n_v) *
         (p.z * p.w);
}

/* Where part P stands against a source's near field: 0 far, 1 near (to be halved), 2 very near
 * (s / r >= 4 LG_NEAR_FIELD_RATIO: halving would take many levels to leave the near field, so it
 * takes the near rule). *r2 gets its squared distance. */
LG_INLINE int lg_part_nearness(LG_LUM_SPACE const lg_luminaire* lum, float3 corner, float3 u, float3 v, const lg_part* P,
                               float* r2) {
  const float4 p = P->rect;
  const float3 d = corner + (p.x + 0.5f * p.z) * u + (p.y + 0.5f * p.w) * v - lum->position.xyz;
  *r2 = dot(d, d);
  const float s = fmax(p.z, p.w), ratio2 = LG_NEAR_FIELD_RATIO * LG_NEAR_FIELD_RATIO;
  return s * s >= 16.0f * ratio2 * *r2 ? 2 : s * s >= ratio2 * *r2 ? 1 : 0;
}

/* Mean illuminance of one luminaire over the cell (without its candela scale), to within `tol`
 * (same unit) by adaptive quadrature; `cell` is the whole cell's far value and bounds. The
 * error of the mean is the area-weighted mean of the parts' errors, so the cell has an
 * allowance, LG_REFINE_SPEND x tol x its area (error times area), for its parts' bounds times
 * their areas. A part whose bound times its area exceeds what it may spend is halved
 * (lg_part_children); its children's far values and bounds are computed together, those within
 * an equal share of its allowance stop there, and what they leave unspent goes to their
 * siblings (twice over), so that the children a kink crosses get what their quiet siblings do
 * not need. A part in a source's near field is halved; one very near, or whose budget is spent,
 * takes the near rule (lg_part_near_rule) with half its allowance per unit area. At most
 * LG_REFINE_DEPTH halvings and LG_REFINE_BUDGET parts. Device copy of adaptive_value in
 * host/direct/direct_reference.cpp. */
LG_INLINE float lg_adaptive_part(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                 __global const float* angles, __global const int* luts, float3 corner, float3 u, float3 v,
                                 float3 n, lg_part cell, float tol) {
  lg_part stack[LG_REFINE_STACK];
  stack[0] = cell;
  stack[0].allow = LG_REFINE_SPEND * tol * (cell.rect.z * cell.rect.w);
  int top = 1;
  float sum = 0.0f;
  while (top > 0) {
    const lg_part P = stack[--top];
    const float area = P.rect.z * P.rect.w;
    float r2;
    const int nearness = lg_part_nearness(lum, corner, u, v, &P, &r2);
    if (nearness == 0 && !(P.screen * area > P.allow)) {
      sum += P.value * area;
      continue;
    }
    lg_part child[4];
    const int m =
        nearness == 2 ? 0 : lg_part_children(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, &P, nearness == 1, child);
    if (m == 0) { /* very near, or its budget spent */
      sum += nearness > 0 ? lg_part_near_rule(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, &P, r2, 0.5f * P.allow / area)
                          : P.value * area;
      continue;
    }
    bool open[4];
    float left = P.allow;
    int open_count = m;
    for (int k = 0; k < m; ++k) open[k] = true;
    for (int round = 0; round < 2 && open_count > 0; ++round) {
      const float share = left / (float)open_count;
      for (int k = 0; k < m; ++k) {
        float r2c;
        if (!open[k] || lg_part_nearness(lum, corner, u, v, &child[k], &r2c) > 0) continue;
        const float cost = child[k].screen * (child[k].rect.z * child[k].rect.w);
        if (cost <= share) {
          sum += child[k].value * (child[k].rect.z * child[k].rect.w);
          left -= cost;
          open[k] = false;
          --open_count;
        }
      }
    }
    const float share = open_count > 0 ? left / (float)open_count : 0.0f;
    for (int k = 0; k < m; ++k) {
      if (!open[k]) continue;
      child[k].allow = share;
      stack[top++] = child[k];
    }
  }
  return sum / (cell.rect.z * cell.rect.w);
}

/* The same for a cell whose far value is not yet known: `corner` and sides du, dv. */
LG_INLINE float lg_adaptive_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                        __global const float* angles, __global const int* luts, float3 corner, float3 u,
                                        float3 v, float3 n, float du, float dv, float tol) {
  const lg_part cell = lg_part_of(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, (float4)(0.0f, 0.0f, du, dv), 0,
                                  LG_REFINE_BUDGET);
  return lg_adaptive_part(lum, L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, cell, tol);
}

#ifdef LG_OCCLUSION
/* Occlusion and partial cells (docs/geometry.md, "Occlusion in the direct stage"). */
#define LG_OCC_TESTS occ, boxes, walls, cell_start, cell_items, outline, outline_count
#define LG_OCC_TEST_PARAMS                                                                                          \
  const lg_occlusion occ, __global const lg_box *boxes, __global const lg_wall *walls, __global const int *cell_start, \
      __global const int *cell_items, __global const float2 *outline, const int outline_count
#define LG_LIT_DEPTH 3     /* halvings of a cell cut by a shadow edge or by its face's outline */
/* Every such cell is cut at least into 2 x 2 parts on the quadratic path (which ends a part cut
 * by one straight edge there), and into 4 x 4 where each part takes its own adaptive mean. */
#define LG_LIT_MIN_DEPTH 1
#define LG_LIT_MIN_DEPTH_ADAPTIVE 2
#define LG_LIT_STACK 24

/* Whether p belongs to the face: inside the outline for the floor, ceiling and working plane of
 * an outline room (flag 1 in normal.w), outside every box the working plane crosses (flag 2). */
LG_INLINE bool lg_on_face(const lg_face F, float3 p, LG_OCC_TEST_PARAMS) {
  const int flags = (int)F.normal.w;
  if ((flags & 1) && !lg_in_polygon(p.x, p.y, outline, outline_count)) return false;
  if ((flags & 2) && lg_in_a_box(p, occ, boxes, cell_start, cell_items)) return false;
  return true;
}

/* Five points of the part a x b at `corner` (its centre and its four corners): how many lie on
 * the face and see the source (x), and how many lie on the face (y). A straight edge (of a
 * shadow, or of the outline) that cuts the part separates at least one corner from the others,
 * so a part whose points all agree holds no such edge; only a vertex of the shadow or of the
 * outline can hide inside one, and only at the few cells that hold such a vertex. */
LG_INLINE int2 lg_classify(const lg_face F, float3 corner, float a, float b, float3 source, bool region, ulong mask,
                           int* lit_bits, LG_OCC_TEST_PARAMS) {
  const float fu[5] = {0.5f, 0.0f, 1.0f, 1.0f, 0.0f};
  const float fv[5] = {0.5f, 0.0f, 0.0f, 1.0f, 1.0f};
  int lit = 0, on = 0, bits = 0;
  for (int j = 0; j < 5; ++j) {
    const float3 p = corner + (fu[j] * a) * F.u_axis.xyz + (fv[j] * b) * F.v_axis.xyz;
    if (region && !lg_on_face(F, p, LG_OCC_TESTS)) continue;
    ++on;
    if (!lg_blocked_by(p, source, mask, occ, boxes, walls, cell_start, cell_items)) {
      ++lit;
      bits |= 1 << j;
    }
  }
  *lit_bits = bits; /* bit 0: the centre; bits 1 to 4: the corners (0, 0), (1, 0), (1, 1), (0, 1) */
  return (int2)(lit, on);
}

/* Whether the point at (fu, fv) of the part a x b at `corner` lies on the face (and, with
 * `need_light`, also sees the source). */
LG_INLINE bool lg_point_status(const lg_face F, float3 corner, float a, float b, float fu, float fv, float3 source,
                               bool region, bool need_light, ulong mask, LG_OCC_TEST_PARAMS) {
  const float3 p = corner + (fu * a) * F.u_axis.xyz + (fv * b) * F.v_axis.xyz;
  if (region && !lg_on_face(F, p, LG_OCC_TESTS)) return false;
  return !need_light || !lg_blocked_by(p, source, mask, occ, boxes, walls, cell_start, cell_items);
}

/* The area of the part a x b at `corner` where the status holds (on the face, and with
 * `need_light` lit), from its corners' status and, on each side whose ends differ, the point
 * where the status changes, found by LG_LIT_BISECT halvings: exact for a straight edge (of a
 * shadow or of the outline) across the part, up to a / 2^LG_LIT_BISECT. */
#define LG_LIT_BISECT 10
/* `bits`: the lit bits of lg_classify when they are the status wanted (the light, off any
 * region), else -1 to test the corners here. With `straight`, it also tells whether the part
 * looks cut by one straight edge: two changes of status around its corners, and its centre on
 * the side of the edge its status says (bit 0 of `bits`). */
LG_INLINE float lg_status_area(const lg_face F, float3 corner, float a, float b, float3 source, bool region,
                               bool need_light, ulong mask, float* mom, int bits, bool* straight, LG_OCC_TEST_PARAMS) {
  const float cu[4] = {0.0f, 1.0f, 1.0f, 0.0f};
  const float cv[4] = {0.0f, 0.0f, 1.0f, 1.0f};
  bool on[4];
  for (int k = 0; k < 4; ++k)
    on[k] = bits >= 0 ? ((bits >> (k + 1)) & 1) != 0
                      : lg_point_status(F, corner, a, b, cu[k], cv[k], source, region, need_light, mask, LG_OCC_TESTS);
  float2 poly[8];
  int n = 0, cut = 0; /* cut: bit i when poly[i] is where the status changes on a side */
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) & 3;
    if (on[k]) poly[n++] = (float2)(cu[k] * a, cv[k] * b);
    if (on[k] != on[j]) {
      cut |= 1 << n;
      float lo = 0.0f, hi = 1.0f; /* status of k at lo, of j at hi */
      for (int it = 0; it < LG_LIT_BISECT; ++it) {
        const float mid = 0.5f * (lo + hi);
        const bool m = lg_point_status(F, corner, a, b, cu[k] + mid * (cu[j] - cu[k]), cv[k] + mid * (cv[j] - cv[k]), source,
                                       region, need_light, mask, LG_OCC_TESTS);
        if (m == on[k]) lo = mid;
        else hi = mid;
      }
      const float t = 0.5f * (lo + hi);
      poly[n++] = (float2)((cu[k] + t * (cu[j] - cu[k])) * a, (cv[k] + t * (cv[j] - cv[k])) * b);
    }
  }
  if (straight) {
    int changes = 0;
    for (int k = 0; k < 4; ++k) changes += on[k] != on[(k + 1) & 3] ? 1 : 0;
    bool inside = changes == 2 && n >= 3;
    /* The polygon is convex and counter-clockwise: the centre is inside when it lies left of
     * every side. */
    for (int k = 0; inside && k < n; ++k) {
      const float2 p = poly[k], q = poly[(k + 1) % n];
      inside = (q.x - p.x) * (0.5f * b - p.y) - (q.y - p.y) * (0.5f * a - p.x) >= 0.0f;
    }
    bool ok = changes == 2 && inside == ((bits & 1) != 0);
    /* A vertex of the shadow inside the part also changes the status twice around it; a
     * straight edge runs along the chord between the two changes. So the points just either
     * side of the chord's middle must be lit on the lit side (left of the counter-clockwise
     * polygon) and dark on the other. */
    for (int k = 0; ok && k < n; ++k) {
      const int j = (k + 1) % n;
      if (!((cut >> k) & 1) || !((cut >> j) & 1)) continue;
      const float2 p = poly[k], q = poly[j], mid = 0.5f * (p + q);
      const float2 e = q - p;
      const float len = length(e);
      if (!(len > 0.0f)) break;
      const float2 left = (float2)(-e.y, e.x) * (0.125f * fmin(a, b) / len);
      const float2 in = mid + left, out = mid - left;
      ok = lg_point_status(F, corner, a, b, in.x / a, in.y / b, source, region, need_light, mask, LG_OCC_TESTS) &&
           !lg_point_status(F, corner, a, b, out.x / a, out.y / b, source, region, need_light, mask, LG_OCC_TESTS);
      break;
    }
    *straight = ok;
  }
  float area = 0.0f;
  float m[5] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  for (int k = 0; k < n; ++k) {
    const float2 p = poly[k], q = poly[(k + 1) % n];
    const float c = p.x * q.y - q.x * p.y;
    area += c;
    if (mom) {
      /* Moments of the polygon (counter-clockwise in (u, v)), from its corner: the integrals of
       * x, y, x^2, y^2 and x y by the shoelace formulas. */
      m[0] += (p.x + q.x) * c;
      m[1] += (p.y + q.y) * c;
      m[2] += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
      m[3] += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
      m[4] += (p.x * q.y + 2.0f * p.x * p.y + 2.0f * q.x * q.y + q.x * p.y) * c;
    }
  }
  if (mom) {
    mom[0] = 0.5f * area;
    mom[1] = m[0] / 6.0f;
    mom[2] = m[1] / 6.0f;
    mom[3] = m[2] / 12.0f;
    mom[4] = m[3] / 12.0f;
    mom[5] = m[4] / 24.0f;
  }
  return 0.5f * fabs(area);
}

/* Point illuminance of one source on the face at p (without the candela scale): I cos / r^2. */
LG_INLINE float lg_point_illuminance(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                     __global const float* angles, __global const int* luts, float3 p, float3 n) {
  const float3 to_lum = lum->position.xyz - p;
  const float r2 = dot(to_lum, to_lum);
  const float c = dot(n, to_lum);
  if (!(r2 > 0.0f) || c <= 0.0f) return 0.0f;
  const float3 ld = lg_to_local(lum, p);
  return lg_intensity(L, LG_LID_TABLE_ARGS, angles, luts, ld) * lg_part_share(lum, ld) * c * rsqrt(r2) / r2;
}

/* Adds the moments (area, x, y, x^2, y^2, x y) of a region given from its own origin, moved to
 * coordinates centred at `o` (the region's origin minus the cell centre). */
LG_INLINE void lg_add_moments(float* acc, const float* m, float2 o) {
  acc[0] += m[0];
  acc[1] += m[1] + o.x * m[0];
  acc[2] += m[2] + o.y * m[0];
  acc[3] += m[3] + 2.0f * o.x * m[1] + o.x * o.x * m[0];
  acc[4] += m[4] + 2.0f * o.y * m[2] + o.y * o.y * m[0];
  acc[5] += m[5] + o.x * m[2] + o.y * m[1] + o.x * o.y * m[0];
}

/* One source's illuminance integrated over the lit part of the cell that lies on the face (lux
 * times m^2, without the candela scale), and in `on_area` the area of the cell's part on the
 * face as the same subdivision sees it. The cell is halved into quarters where the five points
 * of a part (centre and corners) disagree, at least LG_LIT_MIN_DEPTH and at most LG_LIT_DEPTH
 * times. A part whose points all agree is wholly lit (its adaptive mean to `tol`, times its
 * area), or wholly dark or off the face; a part still mixed at the deepest level takes its
 * adaptive mean times the area of its lit part (lg_status_area). */
LG_INLINE float lg_lit_part_integral(LG_LUM_SPACE const lg_luminaire* lum, lg_lid L, LG_LID_TABLE_PARAM,
                                     __global const float* angles, __global const int* luts, const lg_face F,
                                     float3 corner, bool region, float tol, float* on_area, ulong mask, bool quadratic,
                                     float cell_mean, LG_OCC_TEST_PARAMS) {
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz, n = F.normal.xyz;
  float4 stack[LG_LIT_STACK];
  int depth[LG_LIT_STACK];
  stack[0] = (float4)(0.0f, 0.0f, F.du, F.dv);
  depth[0] = 0;
  int top = 1;
  float sum = 0.0f, on_sum = 0.0f;
  /* The quadratic path: the lit region's moments about the cell centre, integrated against a
   * quadratic model of E at the end (below). */
  float lit_m[6] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
  const float2 half_cell = (float2)(0.5f * F.du, 0.5f * F.dv);
  while (top > 0) {
    --top;
    const float4 p = stack[top];
    const int level = depth[top];
    const float3 pc = corner + p.x * u + p.y * v;
    int bits;
    const int2 c = lg_classify(F, pc, p.z, p.w, lum->position.xyz, region, mask, &bits, LG_OCC_TESTS);
    const bool uniform = c.x == 5 || (c.x == 0 && (c.y == 0 || c.y == 5));
    if (!uniform && quadratic && !region && level >= LG_LIT_MIN_DEPTH && level < LG_LIT_DEPTH) {
      /* The quadratic path, off any region: a part cut by one straight shadow edge is done here
       * (its lit polygon is exact); one that holds a vertex of the shadow is halved further. */
      float m[6];
      bool straight;
      const float lit =
          lg_status_area(F, pc, p.z, p.w, lum->position.xyz, false, true, mask, m, bits, &straight, LG_OCC_TESTS);
      if (straight) {
        on_sum += p.z * p.w;
        if (lit > 0.0f) lg_add_moments(lit_m, m, (float2)(p.x, p.y) - half_cell);
        continue;
      }
    }
    if (uniform && level >= (quadratic && !region ? LG_LIT_MIN_DEPTH : LG_LIT_MIN_DEPTH_ADAPTIVE)) {
      if (c.y == 5) on_sum += p.z * p.w;
      if (c.x == 5) {
        if (quadratic) {
          /* A rectangle's moments from its corner. */
          const float a = p.z, b = p.w;
          const float rect[6] = {a * b, 0.5f * a * a * b, 0.5f * a * b * b, a * a * a * b / 3.0f, a * b * b * b / 3.0f,
                                 0.25f * a * a * b * b};
          lg_add_moments(lit_m, rect, (float2)(p.x, p.y) - half_cell);
        } else {
          sum += lg_adaptive_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, pc, u, v, n, p.z, p.w, tol) * (p.z * p.w);
        }
      }
      continue;
    }
    if (level >= LG_LIT_DEPTH) {
      on_sum += c.y == 5 ? p.z * p.w
                         : (c.y == 0 && !region ? 0.0f
                                                : lg_status_area(F, pc, p.z, p.w, lum->position.xyz, region, false, mask,
                                                                 0, -1, 0, LG_OCC_TESTS));
      if (c.x > 0 || c.y > 0) {
        float m[6];
        const float lit = lg_status_area(F, pc, p.z, p.w, lum->position.xyz, region, true, mask, quadratic ? m : 0,
                                         region ? -1 : bits, 0, LG_OCC_TESTS);
        if (lit > 0.0f) {
          if (quadratic) lg_add_moments(lit_m, m, (float2)(p.x, p.y) - half_cell);
          else sum += lg_adaptive_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, pc, u, v, n, p.z, p.w, tol) * lit;
        }
      }
      continue;
    }
    const float w = 0.5f * p.z, h = 0.5f * p.w;
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        stack[top] = (float4)(p.x + (float)i * w, p.y + (float)j * h, w, h);
        depth[top] = level + 1;
        ++top;
      }
  }
  *on_area = on_sum;
  if (quadratic && lit_m[0] > 0.0f) {
    /* E(x, y) = a + b x + c y + d x^2 + e y^2 + f x y about the cell centre, from point values at
     * the centre, the side midpoints and the corners; the constant is set so that the model's
     * mean over the cell is the cell's own mean (the far rule, which models the table's kinks
     * and the geometric factor exactly). The remaining error is of third order in the cell's
     * size over the distance (docs/geometry.md). */
    const float hx = 0.5f * F.du, hy = 0.5f * F.dv;
    const float3 mid = corner + hx * u + hy * v;
#define LG_E_AT(x, y) lg_point_illuminance(lum, L, LG_LID_TABLE_ARGS, angles, luts, mid + (x) * u + (y) * v, n)
    const float e0 = LG_E_AT(0.0f, 0.0f);
    const float exp_ = LG_E_AT(hx, 0.0f), exm = LG_E_AT(-hx, 0.0f), eyp = LG_E_AT(0.0f, hy), eym = LG_E_AT(0.0f, -hy);
    const float epp = LG_E_AT(hx, hy), epm = LG_E_AT(hx, -hy), emp = LG_E_AT(-hx, hy), emm = LG_E_AT(-hx, -hy);
#undef LG_E_AT
    const float b = (exp_ - exm) / (2.0f * hx), c = (eyp - eym) / (2.0f * hy);
    const float d = (exp_ - 2.0f * e0 + exm) / (2.0f * hx * hx), e = (eyp - 2.0f * e0 + eym) / (2.0f * hy * hy);
    const float f = (epp - epm - emp + emm) / (4.0f * hx * hy);
    const float a = cell_mean - d * hx * hx / 3.0f - e * hy * hy / 3.0f;
    sum = a * lit_m[0] + b * lit_m[1] + c * lit_m[2] + d * lit_m[3] + e * lit_m[4] + f * lit_m[5];
  }
  return sum;
}

/* A box is convex: a segment from a point on one of its faces toward the side the face looks
 * at cannot enter it. So a cell on an obstacle's face (u_axis.w: its box, -1 for room faces)
 * drops its own box from the candidates of a source in front of the face's plane. */
LG_INLINE ulong lg_own_box(const lg_face F, float3 corner, float3 source) {
  const int k = (int)F.u_axis.w;
  if (k < 0 || k >= 64 || dot(F.normal.xyz, source - corner) <= 0.0f) return 0;
  return (ulong)1 << k;
}

/* The boxes that can shade some part of the cell at `corner` from `source` (lg_candidates). */
LG_INLINE ulong lg_cell_mask(const lg_face F, float3 corner, float3 source, const lg_occlusion occ,
                             __global const lg_box* boxes, __global const lg_wall* walls) {
  if (!lg_mask_mode(occ)) return 0;
  const float3 centre = corner + (0.5f * F.du) * F.u_axis.xyz + (0.5f * F.dv) * F.v_axis.xyz;
  return lg_candidates(centre, source, 0.5f * hypot(F.du, F.dv), occ, boxes, walls) & ~lg_own_box(F, corner, source);
}


/* A whole cell as one source sees it: 1 lit, 0 dark, 2 cut by a shadow edge. */
LG_INLINE int lg_cell_visibility(const lg_face F, float3 corner, float3 source, ulong mask, LG_OCC_TEST_PARAMS) {
  if (occ.boxes + occ.walls == 0) return 1;
  if (lg_mask_mode(occ) && mask == 0) return 1;
  int bits;
  const int lit = lg_classify(F, corner, F.du, F.dv, source, false, mask, &bits, LG_OCC_TESTS).x;
  return lit == 5 ? 1 : (lit == 0 ? 0 : 2);
}

/* A cell of the face's bounding grid: absent (its area 0), partial (less than its rectangle), or whole. */
LG_INLINE bool lg_is_partial(const lg_face F, float area) { return area < 0.99999f * F.du * F.dv; }
#endif

#ifdef LG_OCCLUSION
/* Face of a slot index: a binary search over the faces' first slots (a scene of any shape has
 * as many faces as its walls and obstacles give it). */
LG_INLINE int lg_face_of_n(LG_FACE_SPACE const lg_face* faces, int face_total, int slot) {
  int lo = 0, hi = face_total - 1;
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (slot >= faces[mid].first_texel) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}
#define lg_face_of(faces, slot) lg_face_of_n(faces, face_total, slot)
#else
/* Face of a slot index, without a data-dependent loop. */
LG_INLINE int lg_face_of(LG_FACE_SPACE const lg_face* faces, int slot) {
  int f = 0;
  for (int k = 1; k < LG_FACE_COUNT; ++k) f += slot >= faces[k].first_texel ? 1 : 0;
  return f;
}
#endif

LG_INLINE float3 lg_cell_corner(lg_face F, int slot) {
  const int local_index = slot - F.first_texel;
  const int iv = local_index / F.nu;
  const int iu = local_index - iv * F.nu;
  return F.origin.xyz + ((float)iu * F.du) * F.u_axis.xyz + ((float)iv * F.dv) * F.v_axis.xyz;
}

/* One work item per slot: the centre formula for every luminaire (GPUs). A luminaire whose near
 * field holds the cell adds nothing here (its far value is meaningless that close) and marks
 * the texel for lg_direct_refine with an infinite bound. */
__kernel void lg_direct_far(LG_FACE_SPACE const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                            const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                            __global const float* angles, __global const int* luts, const int slot_count,
                            __global float* direct_lux, __global float* bound_lux LG_OCC_PARAMS) {
  const int t = (int)get_global_id(0);
  if (t >= slot_count) return;
  const lg_face F = faces[lg_face_of(faces, t)];
  if (t - F.first_texel >= F.nu * F.nv) {
    direct_lux[t] = 0.0f; /* padding slot */
    bound_lux[t] = 0.0f;
    return;
  }
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz;
  const float3 centre = lg_cell_corner(F, t) + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  const float s = fmax(F.du, F.dv);
  const float reach = 0.5f * (F.du + F.dv);
  float e = 0.0f, err = 0.0f;
#ifdef LG_OCCLUSION
  /* Absent cells hold 0; partial cells and cells cut by a shadow go to lg_direct_refine. */
  const float area = cell_area[t];
  if (!(area > 0.0f) || lg_is_partial(F, area)) {
    direct_lux[t] = 0.0f;
    bound_lux[t] = area > 0.0f ? INFINITY : 0.0f;
    return;
  }
  const float3 corner = lg_cell_corner(F, t);
  bool cut = false;
  float e_all = 0.0f; /* as in lg_direct_far8 */
#endif
  for (int b = 0; b < luminaire_count; b += lums[b].block) {
    if (!lg_in_band(&lums[b], centre)) continue;
    for (int k = b; k < b + lums[b].block; ++k) {
      if (lg_faces_away(&lums[k], centre, reach)) continue;
      float screen;
      float4 split;
      bool modelled;
      const float value = lg_far_illuminance(&lums[k], lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, centre, u, v,
                                             F.normal.xyz, F.du, F.dv, false, &screen, &split, &modelled);
#ifdef LG_OCCLUSION
      {
        const float3 dk = centre - lums[k].position.xyz;
        if (!lg_is_near_of(&lums[k], s, dot(dk, dk))) e_all += lums[k].position.w * value;
        const int seen = lg_cell_visibility(F, corner, lums[k].position.xyz,
                                            lg_cell_mask(F, corner, lums[k].position.xyz, occ, boxes, walls), LG_OCC_TESTS);
        if (seen == 0) continue;
        if (seen == 2) {
          cut = true; /* left to the refine pass; the bound sums the other luminaires' */
          continue;
        }
      }
#endif
      const float3 d = centre - lums[k].position.xyz;
      const bool near = lg_is_near_of(&lums[k], s, dot(d, d));
      e += near ? 0.0f : lums[k].position.w * value;
      err += (near || !modelled) ? INFINITY : lums[k].position.w * screen;
    }
  }
#ifdef LG_OCCLUSION
  direct_lux[t] = cut ? e_all : e;
  /* A cell a shadow edge cuts: -1 - (the bound of the luminaires that light it whole), which
   * lg_refine_select reads. */
  bound_lux[t] = cut ? -1.0f - err : err;
#else
  direct_lux[t] = e;
  bound_lux[t] = err;
#endif
}

#ifdef LG_OCCLUSION
/* lg_box_touches for the eight segments from (ax, ay, az) to b: -1 in the lanes that meet the
 * box grown by `grow`. */
LG_INLINE int8 lg_box_touches8(const lg_box o, float8 ax, float8 ay, float8 az, float3 b, float grow) {
  const float c = o.centre.w, s = o.halves.w;
  const float8 rx = ax - o.centre.x, ry = ay - o.centre.y;
  const float8 dx = b.x - ax, dy = b.y - ay, dz = b.z - az;
  const float8 p[3] = {c * rx + s * ry, -s * rx + c * ry, az - o.centre.z};
  const float8 q[3] = {c * dx + s * dy, -s * dx + c * dy, dz};
  const float h[3] = {o.halves.x + grow, o.halves.y + grow, o.halves.z + grow};
  float8 t0 = 0.0f, t1 = 1.0f;
  int8 out = (int8)(0);
  for (int i = 0; i < 3; ++i) {
    const int8 flat = fabs(q[i]) < 1e-30f;
    out |= flat & (fabs(p[i]) >= h[i]);
    const float8 inv = 1.0f / select(q[i], (float8)(1.0f), flat);
    const float8 ta = (-h[i] - p[i]) * inv, tb = (h[i] - p[i]) * inv;
    t0 = select(fmax(t0, fmin(ta, tb)), t0, flat);
    t1 = select(fmin(t1, fmax(ta, tb)), t1, flat);
  }
  return ~out & (t0 <= t1);
}
#endif

/* Eight slots per work item with explicit float8 arithmetic (CPU devices: one AVX lane per
 * texel; PoCL does not vectorise the scalar kernel across work items because of its luminaire
 * loop). Same operations as lg_direct_far, lane by lane. */
/* The lanes that entry `lum` sends nothing to: outside its band, or behind a part that emits to
 * its own side only (the float8 twin of lg_faces_away). */
inline int8 lg_skipped8(LG_LUM_SPACE const lg_luminaire* lum, int8 in_band, float8 dx, float8 dy, float8 dz, float reach) {
  return ~in_band | (dx * lum->facing.x + dy * lum->facing.y + dz * lum->facing.z < -reach);
}

__kernel void lg_direct_far8(LG_FACE_SPACE const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                             const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                             __global const float* angles, __global const int* luts, const int slot_count,
                             __global float* direct_lux, __global float* bound_lux LG_OCC_PARAMS) {
  const int slot0 = (int)get_global_id(0) * 8;
  if (slot0 >= slot_count) return;
  const lg_face F = faces[lg_face_of(faces, slot0)];
  const int8 lane = (int8)(0, 1, 2, 3, 4, 5, 6, 7);
  const int8 local_index = (int8)(slot0 - F.first_texel) + lane;
#ifdef LG_OCCLUSION
  /* Absent lanes hold 0; partial lanes and lanes cut by a shadow go to lg_direct_refine. */
  const float8 area = vload8(0, cell_area + slot0);
  const int8 partial = (area > 0.0f) & (area < 0.99999f * F.du * F.dv);
  const int8 valid = (local_index < (int8)(F.nu * F.nv)) & (area > 0.0f) & ~partial;
  const bool occluded = occ.boxes + occ.walls > 0;
  /* The sphere around the work item's cells: a source no box comes near as seen from it skips
   * the lanes' own tests (lg_candidates; the lanes' cells lie within grho of gc). */
  float3 gc = (float3)(0.0f);
  float grho = 0.0f;
  if (occluded && lg_mask_mode(occ)) {
    float px[8], py[8], pz[8];
    int ok[8];
    const int8 iv0 = local_index / (int8)(F.nu);
    const int8 iu0 = local_index - iv0 * (int8)(F.nu);
    const float8 u0 = (convert_float8(iu0) + 0.5f) * F.du, v0 = (convert_float8(iv0) + 0.5f) * F.dv;
    vstore8(F.origin.x + u0 * F.u_axis.x + v0 * F.v_axis.x, 0, px);
    vstore8(F.origin.y + u0 * F.u_axis.y + v0 * F.v_axis.y, 0, py);
    vstore8(F.origin.z + u0 * F.u_axis.z + v0 * F.v_axis.z, 0, pz);
    vstore8(valid, 0, ok);
    float3 lo = (float3)(INFINITY), hi = (float3)(-INFINITY);
    for (int j = 0; j < 8; ++j)
      if (ok[j]) {
        lo = fmin(lo, (float3)(px[j], py[j], pz[j]));
        hi = fmax(hi, (float3)(px[j], py[j], pz[j]));
      }
    gc = 0.5f * (lo + hi);
    grho = length(0.5f * (hi - lo)) + 0.5f * hypot(F.du, F.dv);
  }
#else
  const int8 valid = local_index < (int8)(F.nu * F.nv);
#endif
  const int8 iv = local_index / (int8)(F.nu);
  const int8 iu = local_index - iv * (int8)(F.nu);
  const float8 su = (convert_float8(iu) + 0.5f) * F.du;
  const float8 sv = (convert_float8(iv) + 0.5f) * F.dv;
  const float8 cx = F.origin.x + su * F.u_axis.x + sv * F.v_axis.x;
  const float8 cy = F.origin.y + su * F.u_axis.y + sv * F.v_axis.y;
  const float8 cz = F.origin.z + su * F.u_axis.z + sv * F.v_axis.z;
  const float s = fmax(F.du, F.dv);
  const float reach = 0.5f * (F.du + F.dv);
  float8 e = 0.0f, err = 0.0f;
#ifdef LG_OCCLUSION
  /* e_all: every luminaire's far value whatever it sees, the value a cut cell stores for the
   * refine pass to correct (lg_direct_refine, cut_only). */
  int8 cut = (int8)(0);
  float8 e_all = 0.0f;
#endif
  for (int b = 0; b < luminaire_count; b += lums[b].block) {
    /* The band of each lane's centre; the block runs when any lane uses it. */
    int8 in_band = (int8)(-1);
    if (lg_is_opening_point(&lums[b])) {
      float cxs[8], cys[8], czs[8];
      int bands[8];
      vstore8(cx, 0, cxs);
      vstore8(cy, 0, cys);
      vstore8(cz, 0, czs);
      for (int j = 0; j < 8; ++j) bands[j] = lg_in_band(&lums[b], (float3)(cxs[j], cys[j], czs[j])) ? -1 : 0;
      in_band = vload8(0, bands);
    }
    if (!any(in_band & valid)) continue;
    const float ratio = lg_near_ratio(&lums[b]);
    const float near_r2 = s * s / (ratio * ratio);
    for (int k = b; k < b + lums[b].block; ++k) {
      LG_LUM_SPACE const lg_luminaire* lum = &lums[k];
      const lg_lid L = lids[lum->lid];
      const float8 dx = cx - lum->position.x, dy = cy - lum->position.y, dz = cz - lum->position.z;
      {
        const float8 ahead = dx * lum->facing.x + dy * lum->facing.y + dz * lum->facing.z;
        if (!any((ahead >= -reach) & in_band & valid)) continue;
      }
      float8 bound;
      float8 value = lg_far_rule8(lum, L, LG_LID_TABLE_ARGS, angles, luts, F.u_axis.xyz, F.v_axis.xyz, F.normal.xyz, F.du, F.dv, cx,
                                  cy, cz, in_band & valid, 0, 0.0f, 0.0f, &bound);
      const float8 r2 = dx * dx + dy * dy + dz * dz;
      const int8 skip = lg_skipped8(lum, in_band, dx, dy, dz, reach);
#ifdef LG_OCCLUSION
      e_all += select(select(lum->position.w * value, (float8)(0.0f), r2 <= near_r2), (float8)(0.0f), skip);
      const ulong group_mask = occluded && lg_mask_mode(occ)
                                   ? lg_candidates(gc, lum->position.xyz, grho, occ, boxes, walls) &
                                         ~lg_own_box(F, F.origin.xyz, lum->position.xyz)
                                   : 0;
      if (occluded && (!lg_mask_mode(occ) || group_mask != 0)) {
        float vals[8], px[8], py[8], pz[8], seen[8];
        int ok[8];
        vstore8(value, 0, vals);
        vstore8(cx, 0, px);
        vstore8(cy, 0, py);
        vstore8(cz, 0, pz);
        vstore8(valid & in_band, 0, ok);
        /* Each lane's candidate boxes, eight lanes at a time per box of the group's. */
        ulong lane_mask[8] = {0, 0, 0, 0, 0, 0, 0, 0};
        if (lg_mask_mode(occ)) {
          const float grow = 0.5f * hypot(F.du, F.dv) + 1e-3f;
          ulong gm = group_mask;
          for (int k = 0; gm != 0; ++k, gm >>= 1) {
            if (!(gm & 1)) continue;
            if (k < occ.boxes) {
              int hits[8];
              vstore8(lg_box_touches8(boxes[k], cx, cy, cz, lum->position.xyz, grow), 0, hits);
              for (int j = 0; j < 8; ++j)
                if (hits[j]) lane_mask[j] |= (ulong)1 << k;
            } else {
              for (int j = 0; j < 8; ++j)
                if (lg_wall_near(walls[k - occ.boxes], (float3)(px[j], py[j], pz[j]), lum->position.xyz, grow))
                  lane_mask[j] |= (ulong)1 << k;
            }
          }
        }
        for (int j = 0; j < 8; ++j) {
          seen[j] = 1.0f;
          if (!ok[j] || vals[j] == 0.0f) continue;
          if (lg_mask_mode(occ) && lane_mask[j] == 0) continue;
          const float3 corner = (float3)(px[j], py[j], pz[j]) - (0.5f * F.du) * F.u_axis.xyz - (0.5f * F.dv) * F.v_axis.xyz;
          seen[j] = (float)lg_cell_visibility(F, corner, lum->position.xyz, lane_mask[j], LG_OCC_TESTS);
        }
        const float8 sv = vload8(0, seen);
        value = select(value, (float8)(0.0f), sv != 1.0f);
        bound = select(bound, (float8)(0.0f), sv != 1.0f);
        cut |= (sv == 2.0f) & ~skip;
      }
#endif
      const int8 near = r2 <= near_r2;
      e += select(select(lum->position.w * value, (float8)(0.0f), near), (float8)(0.0f), skip);
      err += select(select(lum->position.w * bound, (float8)(INFINITY), near), (float8)(0.0f), skip);
    }
  }
#ifdef LG_OCCLUSION
  vstore8(select((float8)(0.0f), select(e, e_all, cut), valid), 0, direct_lux + slot0);
#else
  vstore8(select((float8)(0.0f), e, valid), 0, direct_lux + slot0);
#endif
#ifdef LG_OCCLUSION
  const float8 lanes_bound = select(err, -1.0f - err, cut); /* as lg_direct_far: cut cells negative */
  vstore8(select(select((float8)(0.0f), lanes_bound, valid), (float8)(INFINITY), partial), 0, bound_lux + slot0);
#else
  vstore8(select((float8)(0.0f), err, valid), 0, bound_lux + slot0);
#endif
}

/* The largest far-pass value of each face: one work item per face, in slot order. */
__kernel void lg_face_max(LG_FACE_SPACE const lg_face* faces, __global const float* direct_lux,
                          __global float* face_max LG_OCC_PARAMS) {
  const int f = (int)get_global_id(0);
  if (f >= LG_FACE_TOTAL) return;
  const lg_face F = faces[f];
  float m = 0.0f;
  for (int i = 0; i < F.nu * F.nv; ++i) m = fmax(m, direct_lux[F.first_texel + i]);
  face_max[f] = m;
}

/* The texel's tolerance: LG_CURV_TOL of its value, never of less than LG_CURV_RELEVANT of its
 * face's maximum (the contract's promise covers texels above 1 % of it). */
LG_INLINE float lg_texel_tolerance(float value, float face_max) {
  return LG_CURV_TOL * fmax(value, LG_CURV_RELEVANT * face_max);
}

/* Lists the texels that lg_direct_refine recomputes: a luminaire's near field holds the cell
 * (bound infinite), or the curvature bound exceeds the texel's tolerance. The list order
 * depends on the atomics; the values do not (each listed texel is computed by one work item). */
__kernel void lg_refine_select(LG_FACE_SPACE const lg_face* faces, __global const float* direct_lux,
                               __global const float* bound_lux, __global const float* face_max, const int slot_count,
                               __global int* list, __global int* count LG_OCC_PARAMS) {
  const int t = (int)get_global_id(0);
  if (t >= slot_count) return;
  const int f = lg_face_of(faces, t);
  const float tol = lg_texel_tolerance(direct_lux[t], face_max[f]);
#ifdef LG_OCCLUSION
  /* A cell a shadow edge cuts is always recomputed: only its cut luminaires (listed as -1 - t)
   * when the others' far values already meet the tolerance, else every luminaire. */
  const float bound = bound_lux[t];
  if (bound < 0.0f) {
    list[atomic_inc(count)] = -1.0f - bound > tol ? t : -1 - t;
    return;
  }
#endif
  if (bound_lux[t] > tol) list[atomic_inc(count)] = t;
}

/* Whether entry `lum` sends nothing to the cell (corner c, edges eu and ev): a part that faces
 * away from all of it, or a table whose measured gamma range misses all of it. */
inline bool lg_sends_nothing(LG_LUM_SPACE const lg_luminaire* lum, const lg_lid L, float3 c, float3 eu, float3 ev) {
  const float3 centre = c + 0.5f * (eu + ev);
  return lg_faces_away(lum, centre, 0.5f * (length(eu) + length(ev))) || lg_outside_lit_range(lum, L, c, eu, ev);
}

/* Where a cut cell would need no refinement in full light (no near field holds it, the far
 * rule's bound `bound` within its share `budget`) and the source emits the same way to every
 * side (a point or a flat opening: the share of a box's or a cylinder's part turns where any
 * part's plane passes), the light on its lit part comes from a quadratic model of E
 * (lg_lit_part_integral's smooth path); elsewhere from the adaptive mean of every lit part. */
inline bool lg_smooth_lit_part(LG_LUM_SPACE const lg_luminaire* lum, float3 centre, float s, float bound, float budget) {
  const float3 dc = centre - lum->position.xyz;
  return lum->share == LG_SHARE_ALL && !lg_is_near_of(lum, s, dot(dc, dc)) && !(bound > budget);
}

/* Recomputes the listed texels: for every luminaire, the sub-cell integral when its near field
 * holds the cell or its curvature bound asks for sub-cells, else the far value, and overwrites
 * the far pass's value. Nothing is subtracted: close to a face the far formula's mean factor
 * is far below zero (-624 at 1 mm for a 5 cm cell), and (near - far) would lose the near value
 * to float cancellation. The texel's tolerance is shared among the luminaires in proportion to
 * the square root of their bounds (the split that needs the fewest sub-cells). */
__kernel void lg_direct_refine(LG_FACE_SPACE const lg_face* faces, LG_LUM_SPACE const lg_luminaire* lums,
                               const int luminaire_count, __constant const lg_lid* lids, LG_LID_TABLE_PARAM,
                               __global const float* angles, __global const int* luts, __global const int* list,
                               __global const int* count, __global const float* face_max,
                               __global float* direct_lux LG_OCC_PARAMS) {
  const int i = (int)get_global_id(0);
  if (i >= count[0]) return;
#ifdef LG_OCCLUSION
  bool cut_only = list[i] < 0;
  const int t = cut_only ? -1 - list[i] : list[i]; /* a slot index */
#else
  const int t = list[i]; /* a slot index */
#endif
  const int f = lg_face_of(faces, t);
  const lg_face F = faces[f];
  const float3 u = F.u_axis.xyz, v = F.v_axis.xyz, n = F.normal.xyz;
  const float3 corner = lg_cell_corner(F, t);
  const float3 centre = corner + (0.5f * F.du) * u + (0.5f * F.dv) * v;
  const float s = fmax(F.du, F.dv);
  const float tol = lg_texel_tolerance(direct_lux[t], face_max[f]);
#ifdef LG_OCCLUSION
  if (cut_only) {
    /* A part of a box or cylinder opening whose plane crosses the cell has a share that turns on
     * inside it, which the far value's bound does not cover: such a cell recomputes every
     * luminaire, as it would without shadows. */
    const float ramp_reach = 0.5f * (F.du + F.dv);
    for (int b = 0; cut_only && b < luminaire_count; b += lums[b].block) {
      if (!lg_in_band(&lums[b], centre)) continue;
      for (int k = b; k < b + lums[b].block; ++k)
        if (lums[k].share != LG_SHARE_ALL && fabs(dot(lums[k].facing.xyz, centre - lums[k].position.xyz)) < ramp_reach) {
          cut_only = false;
          break;
        }
    }
  }
  if (cut_only) {
    /* The far pass stored every luminaire's far value, and the far values of those that light
     * the cell whole meet the tolerance. So take off the far value of each luminaire that does
     * not light the cell whole here and add the light of those a shadow edge cuts, over their
     * lit parts. Which ones those are is decided here alone, so a segment that grazes an edge,
     * seen one way by the far pass and the other here, is still counted once. None of them holds
     * the cell in its near field (the far pass then asks for every luminaire). */
    float e = direct_lux[t];
    const float reach = 0.5f * (F.du + F.dv);
    for (int b = 0; b < luminaire_count; b += lums[b].block) {
      if (!lg_in_band(&lums[b], centre)) continue;
      for (int k = b; k < b + lums[b].block; ++k) {
        if (lg_faces_away(&lums[k], centre, reach)) continue;
        const ulong mask = lg_cell_mask(F, corner, lums[k].position.xyz, occ, boxes, walls);
        const int seen = lg_cell_visibility(F, corner, lums[k].position.xyz, mask, LG_OCC_TESTS);
        if (seen == 1) continue;
        const lg_lid L = lids[lums[k].lid];
        const float w = lums[k].position.w;
        float screen;
        float4 split;
        bool modelled;
        const float far_value = lg_far_illuminance(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, centre, u, v, n, F.du,
                                                   F.dv, false, &screen, &split, &modelled);
        e -= w * far_value;
        if (seen == 0) continue;
        const bool smooth = modelled && lg_smooth_lit_part(&lums[k], centre, s, w * screen, tol);
        float on_area;
        const float lit = lg_lit_part_integral(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, F, corner, false,
                                               LG_CURV_TOL * fabs(far_value), &on_area, mask, smooth, far_value,
                                               LG_OCC_TESTS);
        e += w * lit / (F.du * F.dv);
      }
    }
    direct_lux[t] = e;
    return;
  }
#endif
  /* The far values and bounds of the first LG_REFINE_CACHE luminaires are kept for the second
   * pass; beyond that they are computed again. */
  lg_part cached[LG_REFINE_CACHE];
  const float3 eu = F.du * u, ev = F.dv * v;
  const float4 whole = (float4)(0.0f, 0.0f, F.du, F.dv);
  float root_sum = 0.0f;
  for (int b = 0; b < luminaire_count; b += lums[b].block) {
    if (!lg_in_band(&lums[b], centre)) continue;
    for (int k = b; k < b + lums[b].block; ++k) {
      if (lg_sends_nothing(&lums[k], lids[lums[k].lid], corner, eu, ev)) continue;
      const lg_part cell = lg_part_of(&lums[k], lids[lums[k].lid], LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, whole, 0,
                                      LG_REFINE_BUDGET);
      if (k < LG_REFINE_CACHE) cached[k] = cell;
      root_sum += sqrt(lums[k].position.w * cell.screen);
    }
  }
  float e = 0.0f;
  for (int b = 0; b < luminaire_count; b += lums[b].block) {
    if (!lg_in_band(&lums[b], centre)) continue;
    for (int k = b; k < b + lums[b].block; ++k) {
      if (lg_sends_nothing(&lums[k], lids[lums[k].lid], corner, eu, ev)) continue;
      const lg_lid L = lids[lums[k].lid];
      const float w = lums[k].position.w;
      const lg_part cell = k < LG_REFINE_CACHE ? cached[k]
                                               : lg_part_of(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, whole,
                                                            0, LG_REFINE_BUDGET);
      const float far_value = cell.value, screen = cell.screen;
      const float share = root_sum > 0.0f ? tol * sqrt(w * screen) / root_sum : 0.0f;
#ifdef LG_OCCLUSION
      {
        const float area = cell_area[t];
        const bool part = lg_is_partial(F, area);
        const ulong mask = lg_cell_mask(F, corner, lums[k].position.xyz, occ, boxes, walls);
        const int seen = part ? 2 : lg_cell_visibility(F, corner, lums[k].position.xyz, mask, LG_OCC_TESTS);
        if (seen == 0) continue;
        if (seen == 2) {
          /* The mean over the cell's part on the face of the light that reaches it. */
          const float part_tol = w > 0.0f ? fmax(share, LG_CURV_TOL * fabs(far_value) * w) / w : 0.0f;
          float on_area;
          const bool smooth = lg_smooth_lit_part(&lums[k], centre, s, w * screen, share);
          const float lit = lg_lit_part_integral(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, F, corner, part, part_tol,
                                                 &on_area, mask, smooth, far_value, LG_OCC_TESTS);
          /* A partial cell's part as the subdivision saw it: the mean of a smooth E over it
           * differs from the mean over the exact part only to second order. */
          const float norm = part ? (on_area > 0.0f ? on_area : area) : F.du * F.dv;
          e += w * lit / norm;
          continue;
        }
      }
#endif
      const float3 d = centre - lums[k].position.xyz;
      /* Only where this luminaire's own bound exceeds its share, or its near field holds the cell. */
      const bool refine = lg_is_near_of(&lums[k], s, dot(d, d)) || w * screen > share;
      const float value =
          refine ? lg_adaptive_part(&lums[k], L, LG_LID_TABLE_ARGS, angles, luts, corner, u, v, n, cell, w > 0.0f ? share / w : 0.0f)
                 : far_value;
      e += w * value;
    }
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
__kernel void lg_flux_partials(LG_FACE_SPACE const lg_face* faces, __global const float* direct_lux,
                               const int slot_count, __global float* partial_flux,
                               __local float* scratch LG_OCC_PARAMS) {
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
