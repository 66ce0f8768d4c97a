/* bk_bezier.h - cubic Bezier curves: equation 1 of the paper, its derivative, and the
 * continuity rule of equation 6. */
#ifndef BK_BEZIER_H
#define BK_BEZIER_H

#include "bk_vec3.h"

/* Equation 1: b(t) = sum_i C(3,i) t^i (1-t)^(3-i) P_i, t in [0, 1] (clamped). */
bk_vec3 bk_bezier_eq1_value(const bk_vec3 p[4], bk_real t);

/* Equation 1 in two steps, for several curves at one t (the six limbs of a frame): the
 * Bernstein weights w_i = C(3,i) t^i (1-t)^(3-i) once (t clamped into [0, 1], NaN -> 0), then
 * sum_i w_i P_i per curve. bk_bezier_eq1_value(p, t) is exactly bk_bezier_eq1_sum(p, w). */
static inline void bk_bezier_eq1_weights(bk_real t, bk_real w[4])
{
    const bk_real u = BK_R(1.0) - (!(t >= BK_R(0.0)) ? BK_R(0.0) : (t > BK_R(1.0) ? BK_R(1.0) : t));
    const bk_real s = BK_R(1.0) - u; /* (1 - (1 - t): the numbers eq. 1 always had) */
    w[0] = bk_mul(bk_mul(u, u), u);
    w[1] = bk_mul(bk_mul(bk_mul(BK_R(3.0), s), u), u);
    w[2] = bk_mul(bk_mul(bk_mul(BK_R(3.0), s), s), u);
    w[3] = bk_mul(bk_mul(s, s), s);
}
static inline bk_vec3 bk_bezier_eq1_sum(const bk_vec3 p[4], const bk_real w[4])
{
    return bk_v3_add(bk_v3_add(bk_v3_add(bk_v3_scale(p[0], w[0]), bk_v3_scale(p[1], w[1])),
                               bk_v3_scale(p[2], w[2])),
                     bk_v3_scale(p[3], w[3]));
}
/* db/dt in units per unit parameter: 3[(1-t)^2 (P1-P0) + 2t(1-t)(P2-P1) + t^2 (P3-P2)].
 * Divide by the phase duration for a velocity in units per second. */
bk_vec3 bk_bezier_eq1_derivative(const bk_vec3 p[4], bk_real t);

/* Equation 6: (P3 - P2) / dt_prev = (Q1 - P3) / dt_next, solved for the next curve's Q1:
 * Q1 = P3 + (P3 - P2) * dt_next / dt_prev. (The reference implementation has the ratio upside
 * down.) dt_prev and dt_next in s, > 0. */
bk_vec3 bk_bezier_eq6_p1(bk_vec3 p2_prev, bk_vec3 p3_prev, bk_real dt_prev_s, bk_real dt_next_s);
/* The same in two steps, for all curves of one phase change: the ratio dt_next / dt_prev
 * (returns 0 for a non-positive or insane duration: then Q1 = P3, start at rest), then Q1. */
static inline int bk_bezier_eq6_ratio(bk_real dt_prev_s, bk_real dt_next_s, bk_real *ratio)
{
    if (!(dt_prev_s > BK_EPS) || !(dt_next_s > BK_EPS) || !bk_is_sane(dt_prev_s) || !bk_is_sane(dt_next_s))
        return 0;
    *ratio = bk_div(dt_next_s, dt_prev_s);
    return 1;
}
static inline bk_vec3 bk_bezier_eq6_p1_of_ratio(bk_vec3 p2_prev, bk_vec3 p3_prev, bk_real ratio)
{
    return bk_v3_add(p3_prev, bk_v3_scale(bk_v3_sub(p3_prev, p2_prev), ratio));
}

#endif /* BK_BEZIER_H */
