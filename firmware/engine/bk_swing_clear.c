/* bk_swing_clear.c - the swing sole's target kept out of the standing foot (bk_swing_clear.h). */
#include "bk_swing_clear.h"

#include <stddef.h>

#include "bk_limb.h"
#include "bk_swing_clearance.h"

void bk_swing_clear_reset(bk_swing_clear *c)
{
    if (c == NULL)
        return;
    c->shift_m = BK_R(0.0);
    c->dir = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    c->foot = -1;
}

bk_real bk_swing_clear_target(bk_real gap_m)
{
    const bk_real b = BK_SWING_CLEAR_BAND_M;
    bk_real x;
    if (!(gap_m < b))
        return gap_m;
    if (!(gap_m > -b))
        return BK_R(0.0);
    /* g + B x^2 / 4 with x = (B - g) / B (C1 at g = B; Q16.16 keeps its precision) */
    x = bk_div(b - gap_m, b);
    return gap_m + bk_mul(bk_mul(x, x), bk_mul(BK_R(0.25), b));
}

static bk_real gap_of(const bk_robot_model *rm, int sw, const bk_pose *swp, const bk_pose *stp)
{
    bk_swing_clearance_sample s;
    bk_swing_clearance_pose(rm, sw, swp, stp, BK_R(0.0), &s);
    return s.gap_m;
}

/* The direction away from the standing outline's centre (robot frame, horizontal in the
 * standing sole's plane) for swing foot sw; 0 when the centres coincide. */
static int away(const bk_robot_model *rm, int sw, const bk_pose soles[2], bk_vec3 *d)
{
    const int st = 1 - sw;
    bk_vec3 cw[4], cs[4];
    bk_real dx, dy, len;
    bk_fk_sole_corners(rm, sw, &soles[sw], &soles[st], cw);
    bk_fk_sole_corners(rm, st, &soles[st], &soles[st], cs);
    dx = (cw[0].x + cw[1].x + cw[2].x + cw[3].x) - (cs[0].x + cs[1].x + cs[2].x + cs[3].x);
    dy = (cw[0].y + cw[1].y + cw[2].y + cw[3].y) - (cs[0].y + cs[1].y + cs[2].y + cs[3].y);
    len = bk_sqrt(bk_mul(dx, dx) + bk_mul(dy, dy));
    if (!(len > BK_R(1e-3)))
        return 0;
    *d = bk_m3_mul_v3(&soles[st].rot, bk_v3(bk_div(dx, len), bk_div(dy, len), BK_R(0.0)));
    return 1;
}

/* The shift along d (m) the swing sole target wants this frame: 0 when the feet are B or more
 * apart. */
static bk_real wanted(const bk_robot_model *rm, int sw, const bk_pose soles[2], bk_vec3 d, int hold)
{
    const int st = 1 - sw;
    bk_swing_clearance_sample s0; /* the unshifted soles: their gap and the swing sole's height */
    bk_pose moved = soles[sw];
    bk_real g0, target, gmax, lo = BK_R(0.0), hi = BK_SWING_CLEAR_MAX_M;
    int k;
    bk_swing_clearance_pose(rm, sw, &soles[sw], &soles[st], BK_R(0.0), &s0);
    g0 = s0.gap_m;
    if (!(g0 < BK_SWING_CLEAR_BAND_M) || hold <= 0)
        return BK_R(0.0);
    target = bk_swing_clear_target(g0);
    moved.pos = bk_v3_add(soles[sw].pos, bk_v3_scale(d, hi));
    gmax = gap_of(rm, sw, &moved, &soles[st]);
    if (gmax < target) {
        /* out of reach: most of what the largest shift gains, nothing where it gains nothing
         * (a sole above the pass-over height over the standing foot: moving it sideways
         * leaves the gap as it is, and kick_cross's foot, pushed 30 mm for nothing, came
         * down 9 mm into the standing foot) */
        target = g0 + bk_mul(BK_R(0.9), gmax - g0);
        if (!(target > g0 + BK_R(0.0001)))
            return BK_R(0.0);
    }
    for (k = 0; k < BK_SWING_CLEAR_STEPS; ++k) {
        /* the least distance that reaches the target: hi always does */
        const bk_real mid = bk_mul(lo + hi, BK_R(0.5));
        moved.pos = bk_v3_add(soles[sw].pos, bk_v3_scale(d, mid));
        if (gap_of(rm, sw, &moved, &soles[st]) < target)
            lo = mid;
        else
            hi = mid;
    }
    /* near the floor the shift fades out (a landing foot sets down where the motion puts it;
     * test_engine_continuity.c, -90 deg: the standing hip's balancer-made step 0.0102 rad with
     * the shifted landing) */
    {
        const bk_real floor_m = hold > 1 ? BK_SWING_CLEAR_FLOOR_M : BK_SWING_CLEAR_LANDING_M;
        return bk_mul(hi, bk_clamp(bk_div(s0.low_m - floor_m, BK_SWING_CLEAR_FLOOR_BAND_M),
                                   BK_R(0.0), BK_R(1.0)));
    }
}

int bk_swing_clear_apply(bk_swing_clear *c, const bk_robot_model *rm, int stand, int hold,
                         bk_real to_contact_s, bk_real dt_s, bk_pose soles[2])
{
    const int sw = stand == BK_STAND_LEFT ? BK_FOOT_RIGHT : stand == BK_STAND_RIGHT ? BK_FOOT_LEFT : -1;
    const bk_real up = bk_mul(BK_SWING_CLEAR_RATE_M_S, dt_s);
    const bk_real down = bk_mul(BK_SWING_CLEAR_RELEASE_M_S, dt_s);
    bk_real want = BK_R(0.0);
    bk_vec3 d;
    int wants;
    if (c == NULL || rm == NULL || soles == NULL || !(dt_s > BK_R(0.0)))
        return 0;
#if BK_SWING_CLEAR_BEFORE_CONTACT
    wants = sw >= 0;
#else
    wants = sw >= 0 && !(to_contact_s < BK_SWING_CLEAR_NO_CONTACT_S);
#endif
    if (!wants && !(c->shift_m > BK_R(0.0)))
        return 0; /* nothing wanted, nothing held: no geometry this frame (most frames) */
    if (sw >= 0 && sw != c->foot && c->shift_m == BK_R(0.0))
        c->foot = sw; /* nothing held for the other foot: this one's */
    if (c->foot < 0)
        return 0;
    /* the direction of this frame (the shift turns with the feet: a held shift along a fixed
     * direction pushed kick_cross's foot back into the standing foot after it crossed) */
    if (!away(rm, c->foot, soles, &d)) {
        c->shift_m = BK_R(0.0);
        c->foot = -1;
        return 0;
    }
    if (wants && sw == c->foot)
        want = wanted(rm, sw, soles, d, hold);
#if BK_SWING_CLEAR_BEFORE_CONTACT
    /* never more than the release rate takes away before the contact phase starts: the strike
     * meets the ball where the planner aimed it */
    want = bk_min(want, bk_mul(BK_SWING_CLEAR_RELEASE_M_S, bk_max(BK_R(0.0), to_contact_s)));
#endif
    /* towards the wanted shift by at most the rate (a held shift of a foot that now stands, or
     * of a double-support frame, fades out the same way) */
    c->shift_m += bk_clamp(want - c->shift_m, -down, up);
    if (!(c->shift_m > BK_R(0.0))) {
        c->shift_m = BK_R(0.0);
        c->foot = -1;
        return 0;
    }
    c->dir = d;
    bk_swing_clear_shift(c, soles);
    return 1;
}

void bk_swing_clear_shift(const bk_swing_clear *c, bk_pose soles[2])
{
    if (c == NULL || soles == NULL || c->foot < 0 || !(c->shift_m > BK_R(0.0)))
        return;
    soles[c->foot].pos = bk_v3_add(soles[c->foot].pos, bk_v3_scale(c->dir, c->shift_m));
}

int bk_swing_clear_holds(const bk_trajectory *tr, int kicking_foot, int phase)
{
    int k, last = -1;
    (void)kicking_foot;
    if (tr == NULL || tr->num_phases > BK_MAX_PHASES || phase < 0 || phase >= tr->num_phases)
        return 0;
    for (k = 0; k < tr->num_phases; ++k)
        if (tr->stand[k] != BK_STAND_BOTH)
            last = k;
    return phase >= last ? 1 : 2;
}

bk_real bk_swing_clear_to_contact(const bk_trajectory *tr, int kicking_foot, int phase, bk_real t_s)
{
    const int limb = kicking_foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    bk_real left;
    int k, contact = -1;
    if (tr == NULL || tr->num_phases > BK_MAX_PHASES || phase < 0 || phase >= tr->num_phases)
        return BK_R(0.0);
    for (k = 0; k < tr->num_phases; ++k)
        if ((tr->dynamic_limbs[k] >> limb) & 1u)
            contact = k; /* the motion's last bent phase of the kicking foot */
    if (contact < 0 || phase > contact)
        return BK_SWING_CLEAR_NO_CONTACT_S;
    if (phase == contact)
        return BK_R(0.0);
    left = bk_max(BK_R(0.0), tr->duration_s[phase] - t_s);
    for (k = phase + 1; k < contact; ++k)
        left += tr->duration_s[k];
    return left;
}
