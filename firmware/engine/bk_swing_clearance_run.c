/* bk_swing_clearance_run.c - the whole-motion check's frames, stoppable at a phase's start
 * (bk_swing_clearance_run.h). */
#include "bk_swing_clearance_run.h"

#include <stddef.h>

void bk_swing_clearance_reset(bk_swing_clearance *out)
{
    int k;
    out->gap_m = out->floor_m = BK_R(1.0);
    out->gap_height_m = BK_R(0.0);
    out->gap_outline_m = BK_R(1.0);
    out->gap_phase = out->floor_phase = -1;
    out->frames = 0;
    out->ball_gap_m = BK_R(1.0);
    for (k = 0; k < BK_MAX_PHASES; ++k)
        out->phase_gap_m[k] = out->phase_floor_m[k] = BK_R(1.0);
    for (k = 0; k < BK_MAX_PHASES; ++k)
        out->phase_gap_at[k] = BK_R(1.0);
}

/* Distance from the point b (robot frame) to foot f's sole outline at pose w, in the sole's
 * plane, m (0 inside). */
static bk_real outline_distance(const bk_robot_model *rm, int f, const bk_pose *w, bk_vec3 b)
{
    const bk_real left = f == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    const bk_real right = f == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    const bk_vec3 l = bk_m3_tmul_v3(&w->rot, bk_v3_sub(b, w->pos));
    const bk_real ex = l.x > rm->sole_front ? l.x - rm->sole_front
                     : l.x < -rm->sole_back ? -rm->sole_back - l.x : BK_R(0.0);
    const bk_real ey = l.y > left ? l.y - left : l.y < -right ? -right - l.y : BK_R(0.0);
    return bk_sqrt(bk_mul(ex, ex) + bk_mul(ey, ey));
}

/* One frame of the engine's stages between the curves and the command, balancers off
 * (bk_engine_step): the feet rule's shift (bk_swing_clear.h) and the floor rule's fading lift
 * on the sole targets, the leg IK (standing foot the HipYawPitch master), the safety stage
 * (rule 2 slows the clock: *scale), then forward kinematics of the command. */
static void command_soles(const bk_robot_model *rm, bk_swing_clear *cl, bk_swing_floor *fl,
                          bk_output_safety *saf, int first, int stand, int hold, bk_real to_contact_s,
                          int support, bk_real dt_s, bk_pose soles[2], bk_real q[BK_NUM_JOINTS],
                          bk_real *scale)
{
    static const uint32_t all = (1u << BK_NUM_JOINTS) - 1u;
    bk_real meas[BK_NUM_JOINTS], stiff[BK_NUM_JOINTS], clearance = BK_R(0.0);
    bk_ik_report rep;
    int j;
    const int swing = stand == BK_STAND_LEFT ? BK_FOOT_RIGHT : stand == BK_STAND_RIGHT ? BK_FOOT_LEFT : -1;
#ifndef BK_SWING_CLEAR_OFF /* as the engine (bk_engine.c) */
    (void)bk_swing_clear_apply(cl, rm, stand, hold, to_contact_s, dt_s, soles);
#else
    (void)cl;
    (void)hold;
    (void)to_contact_s;
#endif
    (void)bk_swing_floor_apply(fl, stand, dt_s, soles, &clearance);
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        meas[j] = q[j]; /* servos that follow their command (the ideal robot) */
        stiff[j] = BK_R(1.0);
    }
    (void)bk_leg_ik(rm, &soles[BK_FOOT_LEFT], &soles[BK_FOOT_RIGHT], support, q, &rep);
    if (first) /* the robot stands in the start pose */
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            meas[j] = q[j];
    *scale = BK_R(1.0);
    (void)bk_output_safety_apply(saf, rm, dt_s, meas, all, swing, clearance, q, stiff, scale);
    (void)bk_fk_soles(rm, q, soles);
}

static void soles_at(const bk_trajectory *tr, int k, bk_real t, bk_pose soles[2])
{
    bk_vec3 limbs[BK_NUM_LIMBS];
    (void)bk_trajectory_sample_phase(tr, k, t, limbs, NULL);
    soles[BK_FOOT_LEFT].pos = limbs[BK_LIMB_LEFT_FOOT_POS];
    soles[BK_FOOT_LEFT].rot = bk_m3_from_rpy(limbs[BK_LIMB_LEFT_FOOT_ROT]);
    soles[BK_FOOT_RIGHT].pos = limbs[BK_LIMB_RIGHT_FOOT_POS];
    soles[BK_FOOT_RIGHT].rot = bk_m3_from_rpy(limbs[BK_LIMB_RIGHT_FOOT_ROT]);
}

/* The points of phase k; 0, or -1 (r->out reset) when one does not apply. */
static int apply_phase(bk_swing_clearance_run *r, const bk_dynamic_point *pts, int n, int k)
{
    int i;
    for (i = 0; i < n; ++i)
        if (pts[i].phase == k && bk_trajectory_apply_dynamic_point(&r->run, &pts[i]) != 0) {
            bk_swing_clearance_reset(&r->out);
            return -1;
        }
    return 0;
}

int bk_swing_clearance_run_start(bk_swing_clearance_run *r, const bk_robot_model *rm,
                                 const bk_trajectory *tr, const bk_dynamic_point *pts, int n,
                                 int kicking_foot, bk_real dt_s, bk_real tilt_rad,
                                 const bk_vec3 *ball_s, int ball_until)
{
    bk_pose soles[2];
    int i, j;
    if (r == NULL)
        return -1;
    bk_swing_clearance_reset(&r->out);
    if (rm == NULL || tr == NULL || (pts == NULL && n > 0) || n < 0 ||
        (kicking_foot != BK_FOOT_LEFT && kicking_foot != BK_FOOT_RIGHT) || !(dt_s > BK_R(1e-3)) ||
        !(dt_s < BK_R(1.0)) || !(tilt_rad >= BK_R(0.0) && tilt_rad < BK_R(1.0)) ||
        tr->num_phases < 1 || tr->num_phases > BK_MAX_PHASES)
        return -1;
    r->rm = rm;
    r->kicking_foot = kicking_foot;
    r->sf = kicking_foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    r->dt_s = dt_s;
    r->tilt_rad = tilt_rad;
    r->has_ball = ball_s != NULL;
    r->ball_s = ball_s != NULL ? *ball_s : bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    r->ball_until = ball_until;
    r->run = *tr;
    for (i = 0; i < n; ++i)
        if (pts[i].phase < 0 || pts[i].phase >= r->run.num_phases)
            return -1;
    if (apply_phase(r, pts, n, 0) != 0)
        return -1;
    /* The start: the joints of the pose the motion starts from, held (the safety stage's
     * "previous command"). */
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        r->q[j] = BK_R(0.0);
    bk_swing_floor_reset(&r->fl);
    bk_swing_clear_reset(&r->cl);
    bk_output_safety_init(&r->saf);
    r->t = BK_R(0.0);
    r->scale = BK_R(1.0);
    r->k = 0;
    r->frames = 0;
    r->done = 0;
    r->pending = 0;
    soles_at(&r->run, 0, BK_R(0.0), soles);
    command_soles(rm, &r->cl, &r->fl, &r->saf, 1, BK_STAND_BOTH, 2, BK_R(0.0), r->sf, dt_s, soles, r->q,
                  &r->scale);
    return 0;
}

int bk_swing_clearance_run_motion(bk_swing_clearance_run *r, const bk_robot_model *rm, const bk_motion *m,
                                  const bk_dynamic_point *pts, int n)
{
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS];
    int k;
    if (r == NULL)
        return -1;
    bk_swing_clearance_reset(&r->out);
    if (rm == NULL || m == NULL || !bk_motion_valid(m))
        return -1;
    for (k = 0; k < BK_NUM_LIMBS; ++k)
        start[k] = m->phases[m->num_phases - 1].p3[k];
    if (bk_trajectory_init(&tr, m, start) != 0)
        return -1;
    return bk_swing_clearance_run_start(r, rm, &tr, pts, n, m->kicking_foot, BK_SWING_CLEARANCE_DT_S,
                                        BK_R(0.0), NULL, 0);
}

/* The rest of a frame once its phase k and time t are known: the command and its gaps. */
static void frame(bk_swing_clearance_run *r)
{
    bk_swing_clearance *out = &r->out;
    const int k = r->k, kf = r->kicking_foot, sf = r->sf;
    const int one_leg = r->run.stand[k] != BK_STAND_BOTH;
    bk_swing_clearance_sample g;
    bk_pose soles[2];
    soles_at(&r->run, k, r->t, soles);
    command_soles(r->rm, &r->cl, &r->fl, &r->saf, 0, r->run.stand[k], bk_swing_clear_holds(&r->run, kf, k),
                  bk_swing_clear_to_contact(&r->run, kf, k, r->t), sf, r->dt_s, soles, r->q, &r->scale);
    if (r->scale < BK_R(1.0))
        r->t = bk_max(BK_R(0.0), r->t - bk_mul(r->dt_s, BK_R(1.0) - r->scale));
    bk_swing_clearance_pose(r->rm, kf, &soles[kf], &soles[sf], one_leg ? r->tilt_rad : BK_R(0.0), &g);
    out->frames++;
    if (r->has_ball && one_leg && k < r->ball_until) {
        const bk_vec3 b = bk_v3_add(soles[sf].pos, bk_m3_mul_v3(&soles[sf].rot, r->ball_s));
        const bk_real bg = outline_distance(r->rm, kf, &soles[kf], b);
        out->ball_gap_m = bk_min(out->ball_gap_m, bg);
    }
    if (one_leg && g.low_m < out->phase_floor_m[k])
        out->phase_floor_m[k] = g.low_m;
    if (one_leg && g.low_m < out->floor_m) {
        out->floor_m = g.low_m;
        out->floor_phase = k;
    }
    if (g.gap_m < out->phase_gap_m[k]) {
        const bk_real d = r->run.duration_s[k];
        out->phase_gap_m[k] = g.gap_m;
        out->phase_gap_at[k] = d > BK_R(0.0) ? bk_clamp(bk_div(r->t, d), BK_R(0.0), BK_R(1.0)) : BK_R(1.0);
    }
    if (g.gap_m < out->gap_m) {
        out->gap_m = g.gap_m;
        out->gap_height_m = g.low_m;
        out->gap_outline_m = g.outline_m;
        out->gap_phase = k;
    }
}

/* The frames are the engine's: the clock advances dt_s a frame (slowed by the safety stage's
 * factor), a phase's overshoot carries into the next, whose points apply when it starts
 * (bk_engine_advance); the first frame is dt_s into phase 0, the last the motion's end;
 * bounded: a clock slowed to a crawl (the safety factor is > 0) still ends. */
int bk_swing_clearance_run_until(bk_swing_clearance_run *r, const bk_dynamic_point *pts, int n,
                                 int stop_phase)
{
    if (r == NULL || (pts == NULL && n > 0) || n < 0)
        return -1;
    for (;;) {
        if (r->pending) {
            /* going on from a stop: the frame that started phase k, its points now */
            r->pending = 0;
            if (apply_phase(r, pts, n, r->k) != 0)
                return -1;
        } else {
            if (r->done || r->frames >= BK_SWING_CLEARANCE_MAX_FRAMES)
                return 0;
            r->t += r->dt_s; /* bk_engine_advance */
        }
        while (r->t >= r->run.duration_s[r->k] - BK_PHASE_TIE_S) {
            if (r->k + 1 >= r->run.num_phases) {
                r->t = r->run.duration_s[r->k];
                r->done = 1;
                break;
            }
            r->t = bk_max(r->t - r->run.duration_s[r->k], BK_R(0.0));
            ++r->k;
            if (r->k == stop_phase) {
                r->pending = 1;
                return 1;
            }
            if (apply_phase(r, pts, n, r->k) != 0)
                return -1;
        }
        frame(r);
        r->frames++;
    }
}
