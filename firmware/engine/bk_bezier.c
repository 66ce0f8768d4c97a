/* bk_bezier.c - cubic Bezier value and derivative (equation 1) and the C1 rule (equation 6). */
#include "bk_bezier.h"

/* Parameter into [0, 1]; NaN maps to 0 so a bad time can never poison the output. */
static bk_real bk_bezier_param(bk_real t)
{
    if (!(t >= BK_R(0.0)))
        return BK_R(0.0);
    if (t > BK_R(1.0))
        return BK_R(1.0);
    return t;
}

bk_vec3 bk_bezier_eq1_value(const bk_vec3 p[4], bk_real t)
{
    bk_real w[4];
    bk_bezier_eq1_weights(t, w);
    return bk_bezier_eq1_sum(p, w);
}

bk_vec3 bk_bezier_eq1_derivative(const bk_vec3 p[4], bk_real t)
{
    const bk_real s = bk_bezier_param(t);
    const bk_real u = BK_R(1.0) - s;
    const bk_real w0 = bk_mul(bk_mul(BK_R(3.0), u), u);
    const bk_real w1 = bk_mul(bk_mul(BK_R(6.0), s), u);
    const bk_real w2 = bk_mul(bk_mul(BK_R(3.0), s), s);
    const bk_vec3 d0 = bk_v3_sub(p[1], p[0]);
    const bk_vec3 d1 = bk_v3_sub(p[2], p[1]);
    const bk_vec3 d2 = bk_v3_sub(p[3], p[2]);
    return bk_v3_add(bk_v3_add(bk_v3_scale(d0, w0), bk_v3_scale(d1, w1)), bk_v3_scale(d2, w2));
}

bk_vec3 bk_bezier_eq6_p1(bk_vec3 p2_prev, bk_vec3 p3_prev, bk_real dt_prev_s, bk_real dt_next_s)
{
    /* Durations come validated from the motion; a non-positive one here would divide by zero,
     * so fall back to "start at rest" (Q1 = P3), which is still continuous in position. */
    bk_real ratio;
    if (!bk_bezier_eq6_ratio(dt_prev_s, dt_next_s, &ratio))
        return p3_prev;
    return bk_bezier_eq6_p1_of_ratio(p2_prev, p3_prev, ratio);
}
