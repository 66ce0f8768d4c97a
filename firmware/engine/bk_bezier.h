/* bk_bezier.h - cubic Bezier curves: equation 1 of the paper, its derivative, and the
 * continuity rule of equation 6. */
#ifndef BK_BEZIER_H
#define BK_BEZIER_H

#include "bk_vec3.h"

/* Equation 1: b(t) = sum_i C(3,i) t^i (1-t)^(3-i) P_i, t in [0, 1] (clamped). */
bk_vec3 bk_bezier_eq1_value(const bk_vec3 p[4], bk_real t);
/* db/dt in units per unit parameter: 3[(1-t)^2 (P1-P0) + 2t(1-t)(P2-P1) + t^2 (P3-P2)].
 * Divide by the phase duration for a velocity in units per second. */
bk_vec3 bk_bezier_eq1_derivative(const bk_vec3 p[4], bk_real t);

/* Equation 6: (P3 - P2) / dt_prev = (Q1 - P3) / dt_next, solved for the next curve's Q1:
 * Q1 = P3 + (P3 - P2) * dt_next / dt_prev. (The reference implementation has the ratio upside
 * down.) dt_prev and dt_next in s, > 0. */
bk_vec3 bk_bezier_eq6_p1(bk_vec3 p2_prev, bk_vec3 p3_prev, bk_real dt_prev_s, bk_real dt_next_s);

#endif /* BK_BEZIER_H */
