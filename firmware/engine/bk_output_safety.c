/* bk_output_safety.c - the safety stage (rules and reasons: bk_output_safety.h). */
#include "bk_output_safety.h"

#include <stddef.h>

#include "bk_limb.h"
#include "bk_swing_step_floor.h"

void bk_output_safety_init(bk_output_safety *o)
{
    int j;
    if (o == NULL)
        return;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        o->prev[j] = o->vel[j] = o->ramp[j] = o->target[j] = BK_R(0.0);
    o->started = 0;
    o->ramped = 0;
    o->have_target = 0;
    o->clamped_joints = o->speed_limited_joints = o->accel_limited_joints = 0;
    o->swing_scaled_frames = 0;
    o->consts[0].rm = o->consts[1].rm = NULL;
    o->consts_next = 0;
}

/* The per-joint constants of rules 3-5 for this model and dt, computed once for each (issue 25:
 * they were recomputed for every joint of every frame, 3 divisions and 4 products a joint). The
 * same expressions as before, so the results are bit-identical. A dt that changes every frame
 * (a robot's jittering frame times) recomputes them every frame: the cost of before. */
static const struct bk_safety_consts *bk_safety_constants(bk_output_safety *o,
                                                          const bk_robot_model *rm, bk_real dt_s)
{
    struct bk_safety_consts *k;
    int j;
    for (j = 0; j < 2; ++j)
        if (o->consts[j].rm == rm && o->consts[j].dt_s == dt_s)
            return &o->consts[j];
    k = &o->consts[o->consts_next];
    o->consts_next = 1 - o->consts_next;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        bk_real vmax = rm->joint_max_speed[j], a = bk_output_safety_max_accel(rm, j);
        bk_real vmax2 = bk_mul(BK_R(2.0), vmax);
        k->amax[j] = a;
        k->vmax2[j] = vmax2;
        k->vmax_tol[j] = vmax + BK_R(1e-4);
        k->amax_dt[j] = bk_mul(a, dt_s);
        k->brake_full[j] = bk_mul(vmax, dt_s + bk_div(bk_mul(BK_R(0.5), vmax), a));
        k->brake_full2[j] = bk_mul(vmax2, dt_s + bk_div(bk_mul(BK_R(0.5), vmax2), a));
    }
    k->ramp_step = bk_div(dt_s, BK_SAFETY_STIFFNESS_RAMP_S);
    k->rm = rm;
    k->dt_s = dt_s;
    return k;
}

bk_real bk_output_safety_max_accel(const bk_robot_model *rm, int j)
{
    return bk_div(rm->joint_max_speed[j], BK_SAFETY_ACCEL_TIME_S);
}

/* Rule 2: one factor for all of the swing leg's steps (HipYawPitch belongs to both legs and
 * is left to the per-joint rules). */
static bk_real bk_swing_factor(const bk_output_safety *o, const bk_robot_model *rm, bk_real dt_s,
                               int swing_leg, const bk_real q[BK_NUM_JOINTS])
{
    int first = swing_leg == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL, j;
    bk_real s = BK_R(1.0);
    for (j = first; j < first + 5; ++j) {
        bk_real d = bk_fabs(q[j] - o->prev[j]), lim = bk_mul(rm->joint_max_speed[j], dt_s);
        if ((o->started >> j & 1u) && d > lim)
            s = bk_min(s, bk_div(lim, d));
    }
    return s;
}

/* The speed (or cap, when it is at least that) from which braking at a (in steps of a dt per frame) stops within dist, this
 * frame's step included: v dt + v^2 / (2 a) <= dist (the frames' braking steps sum to at most
 * the continuous v^2 / 2a). full: the distance cap needs, cap (dt + cap / 2a)
 * (bk_safety_constants). */
static bk_real bk_brake_speed(bk_real a, bk_real dt_s, bk_real dist, bk_real cap, bk_real full)
{
    if (!(dist > BK_R(0.0)))
        return BK_R(0.0);
    if (dist >= full)
        return cap; /* at least cap: no square root needed (the fast path of most joints) */
    /* a (sqrt(dt^2 + 2 d / a) - dt), written without the cancellation: 2 d / (sqrt(..) + dt),
     * which also keeps a short distance's speed (d / dt) where 2 d / a is below Q16.16's
     * resolution. */
    return bk_div(bk_mul(BK_R(2.0), dist),
                  bk_sqrt(bk_mul(dt_s, dt_s) + bk_div(bk_mul(BK_R(2.0), dist), a)) + dt_s);
}

/* Rules 4 and 5 for one joint: the command for target q_j (bits into *flags). */
static bk_real bk_limit_joint(bk_output_safety *o, const struct bk_safety_consts *k,
                              const bk_robot_model *rm, int j, bk_real dt_s, bk_real q_j,
                              uint32_t *flags)
{
    uint32_t bit = (uint32_t)1 << j;
    bk_real vmax = rm->joint_max_speed[j], amax = k->amax[j], amax_dt = k->amax_dt[j];
    bk_real dist = q_j - o->prev[j], v_want = bk_div(dist, dt_s), v_tgt, v_stop, v, out;
    /* (a swing-scaled step sits on the limit up to rounding: not a second limit) */
    if (v_want > k->vmax_tol[j] || v_want < -k->vmax_tol[j]) {
        v_want = bk_clamp(v_want, -vmax, vmax);
        *flags |= BK_SAFETY_SPEED_LIMITED;
        o->speed_limited_joints++;
    }
    /* Stop on the target: relative to the target's own motion, at most the speed from which
     * a_max brakes within the distance; and always able to stop at the joint limits. (The
     * cap passed makes the shortcut exact: v_tgt + the cap already reaches v_max, the clamp
     * below, whenever the true braking speed is larger.) */
    v_tgt = o->have_target & bit ? bk_clamp(bk_div(q_j - o->target[j], dt_s), -vmax, vmax) : BK_R(0.0);
    v_stop = (dist >= BK_R(0.0)) == (v_tgt >= BK_R(0.0))
                 ? bk_brake_speed(amax, dt_s, bk_fabs(dist), vmax, k->brake_full[j])
                 : bk_brake_speed(amax, dt_s, bk_fabs(dist), k->vmax2[j], k->brake_full2[j]);
    v = dist >= BK_R(0.0) ? bk_min(v_want, v_tgt + v_stop) : bk_max(v_want, v_tgt - v_stop);
    v = bk_clamp(v, -bk_brake_speed(amax, dt_s, o->prev[j] - rm->joint_min[j], vmax, k->brake_full[j]),
                 bk_brake_speed(amax, dt_s, rm->joint_max[j] - o->prev[j], vmax, k->brake_full[j]));
    v = bk_clamp(v, o->vel[j] - amax_dt, o->vel[j] + amax_dt);
    v = bk_clamp(v, -vmax, vmax);
    if (bk_fabs(v - bk_clamp(v_want, -vmax, vmax)) > BK_R(1e-4)) {
        *flags |= BK_SAFETY_ACCEL_LIMITED;
        o->accel_limited_joints++;
    }
    out = bk_clamp(o->prev[j] + bk_mul(v, dt_s), rm->joint_min[j], rm->joint_max[j]);
    o->vel[j] = bk_div(out - o->prev[j], dt_s);
    o->prev[j] = out;
    o->target[j] = q_j;
    o->have_target |= bit;
    return out;
}

#ifndef BK_SWING_STEP_FLOOR_OFF
/* The command's swing sole on or above the standing sole's plane (bk_swing_step_floor.h), on
 * the command as the rules above made it: each swing joint within what rules 3 and 4 allow
 * from the last command (prev0, vel0) and its joint limits; a lifted joint's state follows. */
static uint32_t bk_swing_floor_command(bk_output_safety *o, const struct bk_safety_consts *k,
                                       const bk_robot_model *rm, bk_real dt_s, int swing_leg,
                                       const bk_real prev0[BK_NUM_JOINTS], const bk_real vel0[BK_NUM_JOINTS],
                                       bk_real q[BK_NUM_JOINTS])
{
    const int first = swing_leg == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
    bk_real lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        lo[j] = hi[j] = q[j];
    for (j = first; j < first + 5; ++j) {
        const bk_real vmax = rm->joint_max_speed[j];
        if (!(o->started >> j & 1u))
            continue; /* never measured: not driven, not moved */
        lo[j] = bk_min(q[j], bk_max(rm->joint_min[j], prev0[j] + bk_mul(bk_max(-vmax, vel0[j] - k->amax_dt[j]), dt_s)));
        hi[j] = bk_max(q[j], bk_min(rm->joint_max[j], prev0[j] + bk_mul(bk_min(vmax, vel0[j] + k->amax_dt[j]), dt_s)));
    }
    if (!bk_swing_step_floor_apply(rm, swing_leg, lo, hi, q))
        return 0;
    for (j = first; j < first + 5; ++j)
        if (q[j] != o->prev[j]) {
            o->vel[j] = bk_div(q[j] - prev0[j], dt_s);
            o->prev[j] = q[j];
        }
    return BK_SAFETY_SWING_FLOOR;
}
#endif

uint32_t bk_output_safety_apply(bk_output_safety *o, const bk_robot_model *rm, bk_real dt_s,
                                const bk_real meas[BK_NUM_JOINTS], uint32_t known, int swing_leg,
                                bk_real swing_clearance_m, bk_real q[BK_NUM_JOINTS], bk_real stiffness[BK_NUM_JOINTS],
                                bk_real *time_scale)
{
    uint32_t flags = 0;
    bk_real s = BK_R(1.0), prev0[BK_NUM_JOINTS], vel0[BK_NUM_JOINTS];
    int j, clamped = bk_robot_clamp_joints(rm, q);
    const struct bk_safety_consts *k = bk_safety_constants(o, rm, dt_s);
    if (clamped > 0) {
        flags |= BK_SAFETY_JOINT_LIMIT;
        o->clamped_joints += (uint32_t)clamped;
    }
    /* Rule 5: a joint starts from where the servo is, once that is known (after the first
     * frames no joint is new: the loop is skipped). */
    for (j = 0; (known & ~o->started) != 0 && j < BK_NUM_JOINTS; ++j) {
        uint32_t bit = (uint32_t)1 << j;
        if (!(o->started & bit) && (known & bit)) {
            o->prev[j] = bk_clamp(meas[j], rm->joint_min[j], rm->joint_max[j]);
            o->vel[j] = BK_R(0.0);
            o->ramp[j] = BK_R(0.0);
            o->ramped &= ~bit;
            o->started |= bit;
        }
    }
    if (swing_leg == BK_FOOT_LEFT || swing_leg == BK_FOOT_RIGHT) {
        int first = swing_leg == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
        s = bk_swing_factor(o, rm, dt_s, swing_leg, q);
        if (s < BK_R(1.0)) {
            /* w 1 on the floor .. 0 at BK_SWING_SCALE_HEIGHT_M: the share of the uniform
             * scaling against per-joint clipping (each keeps every joint inside its limit,
             * so does the blend; continuous in the height, so no step where it changes). */
            bk_real w = bk_clamp(BK_R(1.0) - bk_div(swing_clearance_m, BK_SWING_SCALE_HEIGHT_M),
                                 BK_R(0.0), BK_R(1.0));
            for (j = first; j < first + 5; ++j) {
                bk_real d = q[j] - o->prev[j], lim = bk_mul(rm->joint_max_speed[j], dt_s);
                q[j] = o->prev[j] + bk_mul(bk_mul(w, d), s) + bk_mul(BK_R(1.0) - w, bk_clamp(d, -lim, lim));
            }
            s = BK_R(1.0) - bk_mul(w, BK_R(1.0) - s);
            flags |= BK_SAFETY_SWING_SCALED;
            o->swing_scaled_frames++;
        }
    }
    if (time_scale != NULL)
        *time_scale = s;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        prev0[j] = o->prev[j];
        vel0[j] = o->vel[j];
    }
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        uint32_t bit = (uint32_t)1 << j;
        if (!(o->started & bit)) {
            stiffness[j] = BK_R(0.0); /* never measured: not driven */
            flags |= BK_SAFETY_SAFE_START;
            continue;
        }
        /* A joint at rest on its target (head, hands, ...) meets every rule as it is. */
        if (!(q[j] == o->prev[j] && o->vel[j] == BK_R(0.0) && (o->have_target & bit)))
            q[j] = bk_limit_joint(o, k, rm, j, dt_s, q[j], &flags);
        else
            o->target[j] = q[j];
        if (o->ramped & bit)
            continue; /* ramp at 1: the stiffness stays as it is (x * 1 is x) */
        if (o->ramp[j] < BK_R(1.0)) {
            o->ramp[j] = bk_min(BK_R(1.0), o->ramp[j] + k->ramp_step);
            flags |= BK_SAFETY_SAFE_START;
        }
        stiffness[j] = bk_mul(stiffness[j], o->ramp[j]);
        if (!(o->ramp[j] < BK_R(1.0)))
            o->ramped |= bit;
    }
#ifndef BK_SWING_STEP_FLOOR_OFF /* (a build without it, for comparing in SIL) */
    if (swing_leg == BK_FOOT_LEFT || swing_leg == BK_FOOT_RIGHT)
        flags |= bk_swing_floor_command(o, k, rm, dt_s, swing_leg, prev0, vel0, q);
#endif
    return flags;
}

int bk_output_safety_swing_floor(int stand, bk_pose soles[2], bk_real *clearance_m)
{
    int st = stand == BK_STAND_LEFT ? BK_FOOT_LEFT : BK_FOOT_RIGHT, sw = 1 - st, k;
    const bk_pose *sp = &soles[st];
    bk_pose *wp = &soles[sw];
    bk_real out = sw == BK_FOOT_LEFT ? BK_SOLE_OUTER_M : -BK_SOLE_OUTER_M;
    bk_real in = sw == BK_FOOT_LEFT ? -BK_SOLE_INNER_M : BK_SOLE_INNER_M;
    bk_real lowest = BK_R(1.0);
    bk_vec3 normal;
    if (clearance_m != NULL)
        *clearance_m = BK_R(0.0);
    if (stand != BK_STAND_LEFT && stand != BK_STAND_RIGHT)
        return 0;
    for (k = 0; k < 4; ++k) {
        bk_vec3 c = bk_v3(k < 2 ? BK_SOLE_FRONT_M : -BK_SOLE_BACK_M, (k & 1) ? out : in, BK_R(0.0));
        bk_vec3 p = bk_v3_add(wp->pos, bk_m3_mul_v3(&wp->rot, c));
        bk_vec3 rel = bk_m3_tmul_v3(&sp->rot, bk_v3_sub(p, sp->pos));
        lowest = bk_min(lowest, rel.z);
    }
    if (clearance_m != NULL)
        *clearance_m = bk_max(lowest, BK_R(0.0));
    if (!(lowest < -BK_SOLE_FLOOR_TOL_M))
        return 0;
    normal = bk_v3(sp->rot.m[0][2], sp->rot.m[1][2], sp->rot.m[2][2]);
    wp->pos = bk_v3_sub(wp->pos, bk_v3_scale(normal, lowest));
    return 1;
}
