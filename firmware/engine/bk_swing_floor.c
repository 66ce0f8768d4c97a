/* bk_swing_floor.c - the floor rule's lift, fading out (bk_swing_floor.h). */
#include "bk_swing_floor.h"

#include <stddef.h>

#include "bk_output_safety.h" /* the sole outline, BK_SOLE_* */

void bk_swing_floor_reset(bk_swing_floor *f)
{
    if (f == NULL)
        return;
    f->normal = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(1.0));
    f->lift_m = BK_R(0.0);
    f->foot = -1;
}

/* The lowest corner of the swing sole (outline of bk_output_safety.h) above the standing
 * sole's plane, m, and that plane's normal. */
static bk_real lowest_corner(int st, const bk_pose soles[2], bk_vec3 *normal)
{
    const int sw = 1 - st;
    const bk_pose *sp = &soles[st], *wp = &soles[sw];
    const bk_real out = sw == BK_FOOT_LEFT ? BK_SOLE_OUTER_M : -BK_SOLE_OUTER_M;
    const bk_real in = sw == BK_FOOT_LEFT ? -BK_SOLE_INNER_M : BK_SOLE_INNER_M;
    bk_real lowest = BK_R(1.0);
    int k;
    for (k = 0; k < 4; ++k) {
        const bk_vec3 c = bk_v3(k < 2 ? BK_SOLE_FRONT_M : -BK_SOLE_BACK_M, (k & 1) ? out : in, BK_R(0.0));
        const bk_vec3 p = bk_v3_add(wp->pos, bk_m3_mul_v3(&wp->rot, c));
        lowest = bk_min(lowest, bk_m3_tmul_v3(&sp->rot, bk_v3_sub(p, sp->pos)).z);
    }
    *normal = bk_v3(sp->rot.m[0][2], sp->rot.m[1][2], sp->rot.m[2][2]);
    return lowest;
}

/* The soft lift for clearance c (bk_swing_floor.h), m: B x^2 / 4 with x = (B - c) / B, so that
 * Q16.16 keeps its precision (a square of millimetres is below its resolution). */
static bk_real soft_lift(bk_real c)
{
    const bk_real b = BK_SWING_FLOOR_BAND_M;
    bk_real x;
    if (c >= b)
        return BK_R(0.0);
    if (c <= -b)
        return -c;
    x = bk_div(b - c, b);
    return bk_mul(bk_mul(x, x), bk_mul(BK_R(0.25), b));
}

int bk_swing_floor_apply(bk_swing_floor *f, int stand, bk_real dt_s, bk_pose soles[2],
                         bk_real *clearance_m)
{
    const int sw = stand == BK_STAND_LEFT ? BK_FOOT_RIGHT : stand == BK_STAND_RIGHT ? BK_FOOT_LEFT : -1;
    bk_vec3 normal = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(1.0));
    bk_real need_m = BK_R(0.0), keep_m, lowest = BK_R(0.0);
    int acted = 0;
    if (clearance_m != NULL)
        *clearance_m = BK_R(0.0);
    if (sw >= 0) {
        lowest = lowest_corner(1 - sw, soles, &normal);
        acted = lowest < -BK_SOLE_FLOOR_TOL_M;
        need_m = soft_lift(lowest);
    }
    if (sw >= 0 && sw != f->foot && need_m > BK_R(0.0)) {
        /* A lift for the other foot takes over (the old one is dropped: both feet lifted at
         * once cannot happen, one of them stands). */
        f->foot = sw;
        f->lift_m = BK_R(0.0);
    }
    keep_m = f->foot >= 0 ? bk_max(BK_R(0.0), f->lift_m - bk_mul(BK_SWING_FLOOR_FADE_M_S, dt_s))
                          : BK_R(0.0);
    if (need_m >= keep_m && need_m > BK_R(0.0)) {
        f->lift_m = need_m;
        f->normal = normal;
        f->foot = sw;
    } else if (keep_m > BK_R(0.0)) {
        f->lift_m = keep_m;
    } else {
        f->lift_m = BK_R(0.0);
        f->foot = -1;
    }
    if (f->foot >= 0)
        soles[f->foot].pos = bk_v3_add(soles[f->foot].pos, bk_v3_scale(f->normal, f->lift_m));
    if (sw >= 0 && clearance_m != NULL)
        *clearance_m = bk_max(BK_R(0.0), lowest + (f->foot == sw ? f->lift_m : BK_R(0.0)));
    return acted;
}
