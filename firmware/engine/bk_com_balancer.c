/* bk_com_balancer.c - centre-of-mass balancing, equations 7 to 9 (what and why: header). */
#include "bk_com_balancer.h"

#include <stddef.h>

#include "bk_bezier.h"

void bk_com_balancer_reset(bk_com_balancer *b)
{
    if (b == NULL)
        return;
    bk_pid_reset(&b->pid[0]);
    bk_pid_reset(&b->pid[1]);
    b->error = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    b->balance[0] = b->balance[1] = BK_R(0.0);
    b->tilt[0] = b->tilt[1] = BK_R(0.0);
    b->error_f[0] = b->error_f[1] = BK_R(0.0);
    b->has_error_f = 0;
    b->applied[0] = b->applied[1] = BK_R(0.0);
    b->fade = BK_R(0.0);
    b->com_k.rm = NULL;
    b->leg_share[0] = b->leg_share[1] = BK_R(1.0);
    b->preview.valid = 0;
    b->preview.head = b->preview.n = b->preview.ref = 0;
    b->preview.t_s = b->preview.dt_s = BK_R(0.0);
    b->measured = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    b->stance[0] = b->stance[1] = BK_R(0.0);
    b->measured_ref = 0;
    b->has_measured = 0;
}

bk_vec3 bk_com_foot_centre(const bk_pose *sole, int foot)
{
    bk_real out = foot == BK_FOOT_RIGHT ? -BK_FOOT_CENTRE_Y_OUT_M : BK_FOOT_CENTRE_Y_OUT_M;
    bk_vec3 off = bk_v3(BK_FOOT_CENTRE_X_M, out, BK_R(0.0));
    return bk_v3_add(sole->pos, bk_m3_mul_v3(&sole->rot, off));
}

bk_vec3 bk_com_support_centre(int stand, const bk_pose soles[2], int ref_foot)
{
    bk_vec3 c, rel;
    const bk_pose *ref = &soles[ref_foot == BK_FOOT_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT];
    if (stand == BK_STAND_LEFT)
        c = bk_com_foot_centre(&soles[BK_FOOT_LEFT], BK_FOOT_LEFT);
    else if (stand == BK_STAND_RIGHT)
        c = bk_com_foot_centre(&soles[BK_FOOT_RIGHT], BK_FOOT_RIGHT);
    else
        c = bk_v3_scale(bk_v3_add(bk_com_foot_centre(&soles[BK_FOOT_LEFT], BK_FOOT_LEFT),
                                  bk_com_foot_centre(&soles[BK_FOOT_RIGHT], BK_FOOT_RIGHT)),
                        BK_R(0.5));
    rel = bk_m3_tmul_v3(&ref->rot, bk_v3_sub(c, ref->pos));
    rel.z = BK_R(0.0); /* a ground-plane target */
    return rel;
}

/* Phase, curve parameter u in [0, 1] and stand case at motion time t_s; past the end the
 * last phase's end point with both feet standing. */
static int bk_com_locate(const bk_trajectory *tr, bk_real t_s, int *phase, bk_real *u)
{
    const bk_real t_tie = t_s + BK_PHASE_TIE_S; /* a time on a phase end is the next phase's */
    bk_real start = BK_R(0.0);
    int i;
    *phase = tr->num_phases - 1;
    *u = BK_R(1.0);
    for (i = 0; i < tr->num_phases && i < BK_MAX_PHASES; ++i) {
        bk_real d = tr->duration_s[i];
        if (t_tie < start + d) {
            *phase = i;
            *u = d > BK_EPS ? bk_clamp(bk_div(t_s - start, d), BK_R(0.0), BK_R(1.0)) : BK_R(1.0);
            return tr->stand[i];
        }
        start += d;
    }
    return BK_STAND_BOTH;
}

/* Both sole poses at (phase, u). Only the four foot curves are evaluated (the preview runs n
 * times a frame, the hands are not needed). */
static void bk_com_sample_feet(const bk_trajectory *tr, int phase, bk_real u, bk_pose soles[2])
{
    static const int pos_limb[2] = {BK_LIMB_LEFT_FOOT_POS, BK_LIMB_RIGHT_FOOT_POS};
    static const int rot_limb[2] = {BK_LIMB_LEFT_FOOT_ROT, BK_LIMB_RIGHT_FOOT_ROT};
    bk_vec3 cp[4];
    int f;
    for (f = 0; f < 2; ++f) {
        (void)bk_trajectory_control_points(tr, phase, pos_limb[f], cp);
        soles[f].pos = bk_bezier_eq1_value(cp, u);
        (void)bk_trajectory_control_points(tr, phase, rot_limb[f], cp);
        soles[f].rot = bk_m3_from_rpy(bk_bezier_eq1_value(cp, u));
    }
}

/* One preview sample: the support centre at motion time t in the reference sole's frame. */
static bk_vec3 bk_com_preview_sample(const bk_trajectory *tr, bk_real t, int ref_foot, int ref_stand,
                                     bk_vec3 own)
{
    bk_pose soles[2];
    bk_real u;
    int phase, stand = bk_com_locate(tr, t, &phase, &u);
    if (stand == ref_stand)
        return own;
    bk_com_sample_feet(tr, phase, u, soles);
    return bk_com_support_centre(stand, soles, ref_foot);
}

bk_vec3 bk_com_balancer_desired(const bk_trajectory *tr, bk_real t_s, int n, bk_real dt_s,
                                int ref_foot)
{
    bk_vec3 sum = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0)), own;
    int k, ref_stand;

    if (tr == NULL || tr->num_phases < 1 || tr->num_phases > BK_MAX_PHASES)
        return sum;
    ref_foot = ref_foot == BK_FOOT_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    ref_stand = ref_foot == BK_FOOT_RIGHT ? BK_STAND_RIGHT : BK_STAND_LEFT;
    /* Standing on the reference foot itself, the centre in its own frame is the constant
     * offset: no curve needs to be evaluated for those samples. */
    own = bk_v3(BK_FOOT_CENTRE_X_M,
                ref_foot == BK_FOOT_RIGHT ? -BK_FOOT_CENTRE_Y_OUT_M : BK_FOOT_CENTRE_Y_OUT_M,
                BK_R(0.0));
    if (!bk_is_sane(t_s))
        t_s = BK_R(0.0);
    if (!(dt_s > BK_EPS) || !bk_is_sane(dt_s)) {
        n = 1;
        dt_s = BK_R(0.0);
    }
    if (n < 1)
        n = 1;
    if (n > BK_MAX_PREVIEW)
        n = BK_MAX_PREVIEW;
    for (k = 1; k <= n; ++k)
        sum = bk_v3_add(sum, bk_com_preview_sample(tr, t_s + bk_mul(dt_s, bk_from_int(k)), ref_foot,
                                                   ref_stand, own));
    return bk_v3_scale(sum, bk_div(BK_R(1.0), bk_from_int(n)));
}

bk_vec3 bk_com_balancer_desired_cached(bk_com_balancer *b, const bk_trajectory *tr, bk_real t_s,
                                       int n, bk_real dt_s, int ref_foot, int reuse)
{
    bk_com_preview *c = &b->preview;
    bk_vec3 sum = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0)), own;
    int k, ref_stand;
    if (tr == NULL || tr->num_phases < 1 || tr->num_phases > BK_MAX_PHASES || !bk_is_sane(t_s) ||
        !(dt_s > BK_EPS) || !bk_is_sane(dt_s) || n < 1 || n > BK_MAX_PREVIEW) {
        c->valid = 0;
        return bk_com_balancer_desired(tr, t_s, n, dt_s, ref_foot);
    }
    ref_foot = ref_foot == BK_FOOT_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    ref_stand = ref_foot == BK_FOOT_RIGHT ? BK_STAND_RIGHT : BK_STAND_LEFT;
    own = bk_v3(BK_FOOT_CENTRE_X_M,
                ref_foot == BK_FOOT_RIGHT ? -BK_FOOT_CENTRE_Y_OUT_M : BK_FOOT_CENTRE_Y_OUT_M,
                BK_R(0.0));
    if (reuse && c->valid && c->n == n && c->ref == ref_foot && c->dt_s == dt_s &&
        bk_fabs(t_s - (c->t_s + dt_s)) < BK_R(1e-5)) {
        /* The window slid by one frame: its oldest sample (t + dt, now t) leaves, one new at
         * t + n dt comes in; the n - 1 others are the same times of the same curves. */
        c->s[c->head] = bk_com_preview_sample(tr, t_s + bk_mul(dt_s, bk_from_int(n)), ref_foot,
                                              ref_stand, own);
        c->head = c->head + 1 >= n ? 0 : c->head + 1;
    } else {
        for (k = 0; k < n; ++k)
            c->s[k] = bk_com_preview_sample(tr, t_s + bk_mul(dt_s, bk_from_int(k + 1)), ref_foot,
                                            ref_stand, own);
        c->head = 0;
        c->n = n;
        c->ref = ref_foot;
        c->dt_s = dt_s;
        c->valid = 1;
    }
    c->t_s = t_s;
    /* Summed afresh from the stored samples in time order: the same rounding as the plain
     * preview, and no drift. */
    for (k = 0; k < n; ++k) {
        int i = c->head + k;
        sum = bk_v3_add(sum, c->s[i >= n ? i - n : i]);
    }
    return bk_v3_scale(sum, bk_div(BK_R(1.0), bk_from_int(n)));
}

bk_vec3 bk_com_balancer_measured(const bk_fk_result *fk_measured, int ref_foot)
{
    const bk_pose *sole;
    if (fk_measured == NULL)
        return bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    sole = &fk_measured->sole[ref_foot == BK_FOOT_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT];
    return bk_point_in_sole(sole, fk_measured->com);
}

void bk_com_balancer_eq8(bk_com_balancer *b, const bk_balance_params *p, bk_vec3 error,
                         bk_real dt_s, bk_real balance[2])
{
    b->balance[0] = bk_pid_update(&b->pid[0], &p->com_x, error.x, dt_s);
    b->balance[1] = bk_pid_update(&b->pid[1], &p->com_y, error.y, dt_s);
    balance[0] = b->balance[0];
    balance[1] = b->balance[1];
}

void bk_com_balancer_eq9(const bk_real balance[2], bk_real com_z_m, bk_real tilt[2])
{
    bk_real h = bk_is_sane(com_z_m) ? bk_max(com_z_m, BK_COM_MIN_HEIGHT_M) : BK_COM_MIN_HEIGHT_M;
    tilt[0] = bk_atan2(balance[0], h);
    tilt[1] = bk_atan2(balance[1], h);
}

void bk_com_balancer_apply_tilt(const bk_real tilt[2], bk_real hip_offset_y_m, bk_pose soles[2])
{
    bk_mat3 ry = bk_m3_rot_y(tilt[0]), rx = bk_m3_rot_x(-tilt[1]);
    bk_mat3 r = bk_m3_mul(&ry, &rx);
    int f;
    for (f = 0; f < 2; ++f) {
        bk_vec3 hip = bk_v3(BK_R(0.0), f == BK_FOOT_LEFT ? hip_offset_y_m : -hip_offset_y_m,
                            BK_R(0.0));
        soles[f].pos = bk_v3_add(hip, bk_m3_mul_v3(&r, bk_v3_sub(soles[f].pos, hip)));
    }
}

int bk_com_balancer_update(bk_com_balancer *b, const bk_balance_params *p, bk_vec3 desired,
                           bk_vec3 measured, bk_real dt_s, bk_real tilt[2])
{
    bk_vec3 err;
    bk_real balance[2];
    if (b == NULL || tilt == NULL)
        return -1;
    if (p == NULL || !bk_v3_is_sane(desired) || !bk_v3_is_sane(measured) || !(dt_s > BK_EPS) ||
        !bk_is_sane(dt_s)) {
        tilt[0] = b->tilt[0];
        tilt[1] = b->tilt[1];
        return -1;
    }
    err = bk_v3(desired.x - measured.x, desired.y - measured.y, BK_R(0.0));
    b->error = err;
    /* The low-pass of the continuity rules (header): first-order, time constant tau. */
    if (!b->has_error_f) {
        b->error_f[0] = err.x;
        b->error_f[1] = err.y;
        b->has_error_f = 1;
    } else {
        bk_real a = bk_div(dt_s, dt_s + BK_COM_ERROR_TAU_S);
        b->error_f[0] += bk_mul(a, err.x - b->error_f[0]);
        b->error_f[1] += bk_mul(a, err.y - b->error_f[1]);
    }
    err.x = b->error_f[0];
    err.y = b->error_f[1];
    bk_com_balancer_eq8(b, p, err, dt_s, balance);
    bk_com_balancer_eq9(balance, measured.z, b->tilt);
    tilt[0] = b->tilt[0];
    tilt[1] = b->tilt[1];
    return 0;
}

void bk_com_balancer_apply_tilt_shares(const bk_real tilt[2], const bk_real share[2],
                                       bk_real hip_offset_y_m, bk_pose soles[2])
{
    int f;
    for (f = 0; f < 2; ++f) {
        bk_real t[2];
        bk_mat3 ry, rx, r;
        bk_vec3 hip;
        if (!(share[f] > BK_R(0.0)))
            continue;
        t[0] = bk_mul(tilt[0], share[f]);
        t[1] = bk_mul(tilt[1], share[f]);
        ry = bk_m3_rot_y(t[0]);
        rx = bk_m3_rot_x(-t[1]);
        r = bk_m3_mul(&ry, &rx);
        hip = bk_v3(BK_R(0.0), f == BK_FOOT_LEFT ? hip_offset_y_m : -hip_offset_y_m, BK_R(0.0));
        soles[f].pos = bk_v3_add(hip, bk_m3_mul_v3(&r, bk_v3_sub(soles[f].pos, hip)));
    }
}

/* 1 when the trajectory's stand case is still stand (the one-leg case the stance belongs to)
 * after the time the stance st needs to go out (its larger component at
 * BK_COM_STANCE_RATE_M_S) plus BK_COM_STANCE_LEAD_S: a constant of the motion, so the
 * decision does not dither as the applied offset shrinks. */
static int bk_com_stance_lasts(const bk_trajectory *tr, bk_real t_s, int stand, const bk_real st[2])
{
    bk_real u, lead = bk_div(bk_max(bk_fabs(st[0]), bk_fabs(st[1])), BK_COM_STANCE_RATE_M_S) +
                      BK_COM_STANCE_LEAD_S;
    int phase;
    if (tr->num_phases < 1 || tr->num_phases > BK_MAX_PHASES || !bk_is_sane(lead))
        return 0;
    return bk_com_locate(tr, t_s + lead, &phase, &u) == stand;
}

/* Motion time at which the trajectory's last one-leg stand case ends, s (the motion's end
 * when it has none). */
static bk_real bk_com_last_one_leg_end_s(const bk_trajectory *tr)
{
    bk_real start = BK_R(0.0), end = BK_R(0.0);
    int i, found = 0;
    for (i = 0; i < tr->num_phases && i < BK_MAX_PHASES; ++i) {
        start += tr->duration_s[i];
        if (tr->stand[i] != BK_STAND_BOTH) {
            end = start;
            found = 1;
        }
    }
    return found ? end : start;
}

/* v moved towards target by at most step. */
static bk_real bk_com_towards(bk_real v, bk_real target, bk_real step)
{
    return bk_clamp(target, v - step, v + step);
}

void bk_com_balancer_stage(bk_com_balancer *b, const bk_balance_params *p,
                           const bk_robot_model *rm, const bk_trajectory *tr, bk_real t_s,
                           int stand, int ref, int on, int reuse,
                           const bk_real q_com[BK_NUM_JOINTS], bk_real dt_s, bk_pose soles[2],
                           bk_real tilt_out[2])
{
    bk_real fade_step = bk_div(dt_s, BK_COM_FADE_S), slew = bk_mul(BK_COM_SLEW_RAD_S, dt_s);
    bk_real want[2] = {BK_R(0.0), BK_R(0.0)}, st[2] = {BK_R(0.0), BK_R(0.0)};
    int i;
    /* The motion's stance (header, "Stance"): on the standing foot of a one-leg stand case
     * that lasts long enough for the offset to go out before the other foot lands (.h). */
    if (on && p->one_leg == 1 &&
        ((stand == BK_STAND_LEFT && ref == BK_FOOT_LEFT) || (stand == BK_STAND_RIGHT && ref == BK_FOOT_RIGHT))) {
        st[0] = p->one_leg_gains.stance_x_m;
        st[1] = ref == BK_FOOT_RIGHT ? -p->one_leg_gains.stance_y_m : p->one_leg_gains.stance_y_m;
        if (tr == NULL || !bk_is_sane(t_s) || !bk_com_stance_lasts(tr, t_s, stand, st))
            st[0] = st[1] = BK_R(0.0);
    }
    for (i = 0; i < 2; ++i)
        b->stance[i] = bk_com_towards(b->stance[i], st[i], bk_mul(BK_COM_STANCE_RATE_M_S, dt_s));
    if (on) {
        bk_vec3 desired, measured;
        desired = bk_com_balancer_desired_cached(b, tr, t_s, p->com_preview_frames, dt_s, ref,
                                                 reuse);
        desired.x += b->stance[0];
        desired.y += b->stance[1];
        /* bk_com_balancer_measured's value without bk_fk's body frames (bk_com.c). */
        if (b->com_k.rm != rm)
            bk_com_consts_init(&b->com_k, rm);
        measured = bk_com_eq7_in_sole_k(&b->com_k, q_com, ref);
        (void)bk_com_balancer_update(b, p, desired, measured, dt_s, want);
        /* The stance as a feedforward lean (eq. 9 of the offset itself): the PID's integral
         * does not have to build it up, nor to unwind it (at ki 0.2 that took longer than the
         * motion had left, and the stand move after it turned the whole body back at once:
         * docs/balance.md, stance). */
        if (b->stance[0] != BK_R(0.0) || b->stance[1] != BK_R(0.0)) {
            bk_real ff[2], h = bk_is_sane(measured.z) ? measured.z : BK_COM_MIN_HEIGHT_M;
            bk_com_balancer_eq9(b->stance, h, ff);
            want[0] += ff[0];
            want[1] += ff[1];
        }
        b->measured = measured;
        b->measured_ref = ref;
        b->has_measured = bk_v3_is_sane(measured);
    } else {
        b->has_measured = 0;
    }
    b->fade = bk_com_towards(b->fade, on ? BK_R(1.0) : BK_R(0.0), fade_step);
    b->leg_share[BK_FOOT_LEFT] = bk_com_towards(b->leg_share[BK_FOOT_LEFT],
                                                stand == BK_STAND_RIGHT ? BK_R(0.0) : BK_R(1.0),
                                                fade_step);
    b->leg_share[BK_FOOT_RIGHT] = bk_com_towards(b->leg_share[BK_FOOT_RIGHT],
                                                 stand == BK_STAND_LEFT ? BK_R(0.0) : BK_R(1.0),
                                                 fade_step);
    for (i = 0; i < 2; ++i)
        b->applied[i] = bk_com_towards(b->applied[i], bk_mul(want[i], b->fade), slew);
    tilt_out[0] = b->applied[0];
    tilt_out[1] = b->applied[1];
    /* The capture-point mode winds its tilt out over the BK_COM_END_S before its last one-leg
     * case ends (.h, "End"): the output is the applied tilt times an ease s(u) = 3u^2 - 2u^3
     * of the time left until then, u = left / BK_COM_END_S, so it leaves 1 and reaches 0 at
     * rest whatever the PID does. */
    if (p->one_leg == 1 && tr != NULL && bk_is_sane(t_s)) {
        bk_real u = bk_clamp(bk_div(bk_com_last_one_leg_end_s(tr) - t_s - dt_s, BK_COM_END_S),
                             BK_R(0.0), BK_R(1.0));
        bk_real k = bk_mul(bk_mul(u, u), BK_R(3.0) - bk_mul(BK_R(2.0), u));
        tilt_out[0] = bk_mul(tilt_out[0], k);
        tilt_out[1] = bk_mul(tilt_out[1], k);
    }
    if (tilt_out[0] != BK_R(0.0) || tilt_out[1] != BK_R(0.0))
        bk_com_balancer_apply_tilt_shares(tilt_out, b->leg_share, rm->hip_offset_y, soles);
}
