/* bk_trajectory.c - the running copy of a motion (paper sections 3.1 and 3.2).
 *
 * Only P2 and P3 are stored per curve; P0 and P1 are derived whenever they are needed, so a
 * dynamic point on phase k automatically re-derives phase k+1's P1 (equation 6) and the
 * velocity in time stays continuous. */
#include "bk_trajectory.h"

#include <stddef.h>

#include "bk_bezier.h"

static bk_vec3 bk_traj_zero(void) { return bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0)); }

static int bk_traj_ok(const bk_trajectory *tr)
{
    return tr != NULL && tr->num_phases >= 1 && tr->num_phases <= BK_MAX_PHASES;
}

int bk_trajectory_init(bk_trajectory *tr, const bk_motion *m, const bk_vec3 start[BK_NUM_LIMBS])
{
    int i, l;
    if (tr == NULL || start == NULL || !bk_motion_valid(m))
        return -1;
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        if (!bk_v3_is_sane(start[l]))
            return -1;
    tr->num_phases = m->num_phases;
    for (i = 0; i < BK_MAX_PHASES; ++i) {
        /* Unused slots are zeroed so a trajectory compares and copies deterministically. */
        const int used = i < m->num_phases;
        tr->duration_s[i] = used ? m->phases[i].duration_s : BK_R(0.0);
        tr->stand[i] = used ? m->phases[i].stand : BK_STAND_BOTH;
        tr->dynamic_limbs[i] = used ? m->phases[i].dynamic_limbs : 0;
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            tr->p2[i][l] = used ? m->phases[i].p2[l] : bk_traj_zero();
            tr->p3[i][l] = used ? m->phases[i].p3[l] : bk_traj_zero();
        }
    }
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        tr->start[l] = start[l];
    return 0;
}

/* Equation 6's ratio for the curves of phase (0: phase 0, or a bad duration: Q1 = P3). */
static inline int bk_traj_eq6_ratio(const bk_trajectory *tr, int phase, bk_real *ratio)
{
    *ratio = BK_R(1.0);
    return phase > 0 && bk_bezier_eq6_ratio(tr->duration_s[phase - 1], tr->duration_s[phase], ratio);
}

/* The four control points of (phase, limb), both valid; eq6/ratio from bk_traj_eq6_ratio. */
static inline void bk_traj_points(const bk_trajectory *tr, int phase, int limb, int eq6, bk_real ratio,
                           bk_vec3 p[4])
{
    if (phase == 0) {
        /* The kick starts at rest from wherever the robot stands. */
        p[0] = tr->start[limb];
        p[1] = tr->start[limb];
    } else {
        p[0] = tr->p3[phase - 1][limb];
        p[1] = eq6 ? bk_bezier_eq6_p1_of_ratio(tr->p2[phase - 1][limb], p[0], ratio) : p[0];
    }
    p[2] = tr->p2[phase][limb];
    p[3] = tr->p3[phase][limb];
}

int bk_trajectory_control_points(const bk_trajectory *tr, int phase, int limb, bk_vec3 p[4])
{
    bk_real ratio;
    int eq6;
    if (p == NULL)
        return -1;
    if (!bk_traj_ok(tr) || phase < 0 || phase >= tr->num_phases || limb < 0 ||
        limb >= BK_NUM_LIMBS) {
        p[0] = p[1] = p[2] = p[3] = bk_traj_zero();
        return -1;
    }
    eq6 = bk_traj_eq6_ratio(tr, phase, &ratio);
    bk_traj_points(tr, phase, limb, eq6, ratio, p);
    return 0;
}

int bk_trajectory_apply_dynamic_point(bk_trajectory *tr, const bk_dynamic_point *dp)
{
    bk_vec3 offset, arm, p2, p3;
    bk_real c, s;
    if (!bk_traj_ok(tr) || dp == NULL || dp->phase < 0 || dp->phase >= tr->num_phases ||
        dp->limb < 0 || dp->limb >= BK_NUM_LIMBS || !bk_v3_is_sane(dp->target) ||
        !bk_is_sane(dp->direction_rad))
        return -1;
    if (bk_limb_is_rotation(dp->limb) && bk_fabs(dp->direction_rad) > BK_EPS)
        return -1;
    p3 = tr->p3[dp->phase][dp->limb];
    p2 = tr->p2[dp->phase][dp->limb];
    /* Move P3 to the target and P2 by the same offset (keeps the end tangent), ... */
    offset = bk_v3_sub(dp->target, p3);
    p2 = bk_v3_add(p2, offset);
    p3 = dp->target;
    /* ... then turn P2 about P3 in the ground plane; z of the arm is kept. */
    arm = bk_v3_sub(p2, p3);
    c = bk_cos(dp->direction_rad);
    s = bk_sin(dp->direction_rad);
    arm = bk_v3(bk_mul(c, arm.x) - bk_mul(s, arm.y), bk_mul(s, arm.x) + bk_mul(c, arm.y), arm.z);
    tr->p2[dp->phase][dp->limb] = bk_v3_add(p3, arm);
    tr->p3[dp->phase][dp->limb] = p3;
    return 0;
}

int bk_trajectory_sample_phase(const bk_trajectory *tr, int phase, bk_real t_s,
                               bk_vec3 pos[BK_NUM_LIMBS], bk_vec3 vel[BK_NUM_LIMBS])
{
    int l, eq6;
    bk_real dur, u, w[4], ratio;
    if (!bk_traj_ok(tr) || phase < 0 || phase >= tr->num_phases) {
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            if (pos != NULL)
                pos[l] = bk_traj_zero();
            if (vel != NULL)
                vel[l] = bk_traj_zero();
        }
        return -1;
    }
    dur = tr->duration_s[phase];
    if (!(t_s >= BK_R(0.0)))
        t_s = BK_R(0.0);
    if (t_s > dur)
        t_s = dur;
    /* Durations are >= BK_MIN_PHASE_DURATION_S (checked in init), so the division is safe. */
    u = bk_div(t_s, dur);
    bk_bezier_eq1_weights(u, w); /* the same for all six curves, and so is eq. 6's ratio */
    eq6 = bk_traj_eq6_ratio(tr, phase, &ratio);
    for (l = 0; l < BK_NUM_LIMBS; ++l) {
        bk_vec3 p[4];
        bk_traj_points(tr, phase, l, eq6, ratio, p);
        if (pos != NULL)
            pos[l] = bk_bezier_eq1_sum(p, w);
        if (vel != NULL) /* d/dt = d/du / duration */
            vel[l] = bk_v3_scale(bk_bezier_eq1_derivative(p, u), bk_div(BK_R(1.0), dur));
    }
    return 0;
}

int bk_trajectory_sample(const bk_trajectory *tr, bk_real t_s, bk_vec3 pos[BK_NUM_LIMBS],
                         bk_vec3 vel[BK_NUM_LIMBS])
{
    int k;
    bk_real t0 = BK_R(0.0);
    if (!bk_traj_ok(tr)) {
        (void)bk_trajectory_sample_phase(NULL, 0, BK_R(0.0), pos, vel);
        return -1;
    }
    if (!(t_s >= BK_R(0.0)))
        t_s = BK_R(0.0);
    for (k = 0; k < tr->num_phases - 1; ++k) {
        if (t_s < t0 + tr->duration_s[k] - BK_PHASE_TIE_S)
            break;
        t0 += tr->duration_s[k];
    }
    (void)bk_trajectory_sample_phase(tr, k, t_s - t0, pos, vel);
    return k;
}

bk_real bk_trajectory_duration(const bk_trajectory *tr)
{
    int k;
    bk_real d = BK_R(0.0);
    if (!bk_traj_ok(tr))
        return BK_R(0.0);
    for (k = 0; k < tr->num_phases; ++k)
        d += tr->duration_s[k];
    return d;
}
