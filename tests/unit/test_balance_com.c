/* test_balance_com.c - centre-of-mass balancing (section 4.1, equations 7-9): the preview
 * (desired COM), eq. 9, the tilt's geometry, bad input, and the closed loop on the real
 * kinematics: a robot standing on its left foot with a servo lag and a COM model error (an
 * unmodelled mass) - the COM PID drives the measured COM error to zero; with the tilt's sign
 * flipped the error grows instead (the sign reasoning in bk_com_balancer.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_com_balancer.h"

static const bk_robot_model *rm = &bk_robot_nao_v5;

/* A one-phase trajectory holding a pose: left sole (0, 0, -0.215), right foot lifted. */
static void hold_trajectory(bk_trajectory *tr, int stand, bk_vec3 left, bk_vec3 right)
{
    int l;
    memset(tr, 0, sizeof *tr);
    tr->num_phases = 1;
    tr->duration_s[0] = 10.0f;
    tr->stand[0] = stand;
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        tr->start[l] = tr->p2[0][l] = tr->p3[0][l] = bk_v3(0.0f, 0.0f, 0.0f);
    tr->start[BK_LIMB_LEFT_FOOT_POS] = tr->p2[0][BK_LIMB_LEFT_FOOT_POS] =
        tr->p3[0][BK_LIMB_LEFT_FOOT_POS] = left;
    tr->start[BK_LIMB_RIGHT_FOOT_POS] = tr->p2[0][BK_LIMB_RIGHT_FOOT_POS] =
        tr->p3[0][BK_LIMB_RIGHT_FOOT_POS] = right;
    tr->start[BK_LIMB_LEFT_HAND_POS] = tr->p2[0][BK_LIMB_LEFT_HAND_POS] =
        tr->p3[0][BK_LIMB_LEFT_HAND_POS] = bk_v3(0.04f, 0.12f, -0.01f);
    tr->start[BK_LIMB_RIGHT_HAND_POS] = tr->p2[0][BK_LIMB_RIGHT_HAND_POS] =
        tr->p3[0][BK_LIMB_RIGHT_HAND_POS] = bk_v3(0.04f, -0.12f, -0.01f);
}

static void test_desired_and_preview(void **st)
{
    bk_trajectory tr;
    bk_vec3 d;
    (void)st;
    /* One-leg stand on the left foot: the FSR centre of the left foot. */
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.18f));
    d = bk_com_balancer_desired(&tr, 0.0f, 10, 0.02f, BK_FOOT_LEFT);
    assert_float_equal(d.x, BK_FOOT_CENTRE_X_M, 1e-6);
    assert_float_equal(d.y, BK_FOOT_CENTRE_Y_OUT_M, 1e-6);
    assert_float_equal(d.z, 0.0f, 0.0);
    /* Both feet, 10 cm apart: the midpoint, seen from the left sole. */
    hold_trajectory(&tr, BK_STAND_BOTH, bk_v3(0.0f, 0.05f, -0.225f), bk_v3(0.0f, -0.05f, -0.225f));
    d = bk_com_balancer_desired(&tr, 0.0f, 10, 0.02f, BK_FOOT_LEFT);
    assert_float_equal(d.x, BK_FOOT_CENTRE_X_M, 1e-6);
    assert_float_equal(d.y, -0.05f, 1e-6);
    /* Preview: 0.1 s before the end of a "both" phase followed by a left stand, with n = 10
     * frames (0.2 s), half of the samples fall in the next stand case: the mean is halfway
     * between the midpoint and the left foot's centre. */
    tr.num_phases = 2;
    tr.duration_s[0] = 1.0f;
    tr.duration_s[1] = 1.0f;
    tr.stand[1] = BK_STAND_LEFT;
    tr.p2[1][BK_LIMB_LEFT_FOOT_POS] = tr.p3[1][BK_LIMB_LEFT_FOOT_POS] = bk_v3(0.0f, 0.05f, -0.225f);
    tr.p2[1][BK_LIMB_RIGHT_FOOT_POS] = tr.p3[1][BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.0f, -0.05f, -0.225f);
    d = bk_com_balancer_desired(&tr, 0.9f - 0.001f, 10, 0.02f, BK_FOOT_LEFT);
    assert_float_equal(d.y, 0.5f * (-0.05f + BK_FOOT_CENTRE_Y_OUT_M), 1e-4);
    d = bk_com_balancer_desired(&tr, 0.5f, 10, 0.02f, BK_FOOT_LEFT); /* not yet */
    assert_float_equal(d.y, -0.05f, 1e-6);
    /* Bad input: NULL trajectory, NaN time or dt, n out of range - no crash, finite. */
    d = bk_com_balancer_desired(NULL, 0.0f, 10, 0.02f, BK_FOOT_LEFT);
    assert_float_equal(d.x, 0.0f, 0.0);
    d = bk_com_balancer_desired(&tr, NAN, 1000, NAN, BK_FOOT_LEFT);
    assert_true(isfinite(d.x) && isfinite(d.y));
    d = bk_com_balancer_desired(&tr, 0.0f, -5, 0.02f, BK_FOOT_RIGHT);
    assert_true(isfinite(d.x) && isfinite(d.y));
}

/* The stage keeps equation 7's model constants (bk_com_consts) for the model it was last
 * called with: its measured COM is bk_com_eq7_in_sole's of the model of each call, bit for bit,
 * also when the model changes between calls (V5 -> V6 -> V5: the masses differ). */
static void test_stage_measured_com_follows_the_model(void **st)
{
    const bk_robot_model *models[4] = {&bk_robot_nao_v5, &bk_robot_nao_v6, &bk_robot_nao_v5, &bk_robot_nao_v33};
    bk_com_balancer b;
    bk_trajectory tr;
    bk_balance_params p;
    bk_real q[BK_NUM_JOINTS];
    int i, j;
    (void)st;
    bk_balance_params_default(&p);
    bk_com_balancer_reset(&b);
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.18f));
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        q[j] = 0.05f * (bk_real)(j % 7) - 0.1f;
    for (i = 0; i < 4; ++i) {
        bk_pose soles[2];
        bk_real tilt[2];
        bk_vec3 want = bk_com_eq7_in_sole(models[i], q, BK_FOOT_LEFT);
        soles[0].pos = bk_v3(0.0f, 0.05f, -0.215f);
        soles[1].pos = bk_v3(0.0f, -0.05f, -0.215f);
        soles[0].rot = soles[1].rot = bk_m3_identity();
        bk_com_balancer_stage(&b, &p, models[i], &tr, 0.02f * (bk_real)i, BK_STAND_LEFT, BK_FOOT_LEFT, 1, 0,
                              q, 0.02f, soles, tilt);
        assert_ptr_equal(b.com_k.rm, models[i]);
        assert_memory_equal(&b.measured, &want, sizeof want);
    }
    /* the two models' COMs differ (the test would not see stale constants otherwise) */
    {
        bk_vec3 c5 = bk_com_eq7_in_sole(&bk_robot_nao_v5, q, BK_FOOT_LEFT);
        bk_vec3 c6 = bk_com_eq7_in_sole(&bk_robot_nao_v6, q, BK_FOOT_LEFT);
        bk_vec3 c33 = bk_com_eq7_in_sole(&bk_robot_nao_v33, q, BK_FOOT_LEFT);
        assert_true(memcmp(&c5, &c6, sizeof c5) != 0 || memcmp(&c5, &c33, sizeof c5) != 0);
    }
    bk_com_balancer_reset(&b);
    assert_null(b.com_k.rm);
}

/* The capture-point mode's stance (bk_com_balancer.h, "Stance"): the one-leg target is the
 * foot centre plus the motion's stance_x / stance_y (outwards mirrored with the foot), reached
 * at BK_COM_STANCE_RATE_M_S without a step; 0 in the paper's mode and in double support. */
static void stance_run(bk_com_balancer *b, const bk_balance_params *p, const bk_trajectory *tr,
                       int stand, int ref, int frames, bk_real *max_step)
{
    bk_real q[BK_NUM_JOINTS];
    int i, j;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        q[j] = 0.0f;
    for (i = 0; i < frames; ++i) {
        bk_pose soles[2];
        bk_real tilt[2], prev[2] = {b->stance[0], b->stance[1]};
        soles[0].pos = bk_v3(0.0f, 0.05f, -0.215f);
        soles[1].pos = bk_v3(0.0f, -0.05f, -0.215f);
        soles[0].rot = soles[1].rot = bk_m3_identity();
        bk_com_balancer_stage(b, p, rm, tr, 0.02f * (bk_real)i, stand, ref, 1, 0, q, 0.02f, soles,
                              tilt);
        *max_step = fmaxf(*max_step, fmaxf(fabsf(b->stance[0] - prev[0]), fabsf(b->stance[1] - prev[1])));
    }
}

static void test_stance_offset(void **st)
{
    bk_com_balancer b;
    bk_trajectory tr;
    bk_balance_params p;
    bk_real max_step = 0.0f, q0[BK_NUM_JOINTS] = {0};
    bk_vec3 plain, meas;
    (void)st;
    bk_balance_params_default(&p);
    p.one_leg = 1;
    p.one_leg_gains.stance_x_m = 0.012f;
    p.one_leg_gains.stance_y_m = -0.009f;
    assert_true(bk_balance_params_valid(&p));
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.195f));
    bk_com_balancer_reset(&b);
    stance_run(&b, &p, &tr, BK_STAND_LEFT, BK_FOOT_LEFT, 50, &max_step);
    assert_float_equal(b.stance[0], 0.012f, 1e-6);
    assert_float_equal(b.stance[1], -0.009f, 1e-6);
    /* the error is (foot centre + stance) - measured COM */
    plain = bk_com_balancer_desired(&tr, 0.02f * 49.0f, p.com_preview_frames, 0.02f, BK_FOOT_LEFT);
    meas = bk_com_eq7_in_sole(rm, q0, BK_FOOT_LEFT);
    assert_float_equal(b.error.x, plain.x + 0.012f - meas.x, 1e-5);
    assert_float_equal(b.error.y, plain.y - 0.009f - meas.y, 1e-5);
    /* no step: at most BK_COM_STANCE_RATE_M_S per frame */
    assert_true(max_step <= BK_COM_STANCE_RATE_M_S * 0.02f + 1e-6f);
    assert_true(max_step > 0.0f);
    /* double support: back to 0 */
    stance_run(&b, &p, &tr, BK_STAND_BOTH, BK_FOOT_LEFT, 50, &max_step);
    assert_float_equal(b.stance[0], 0.0f, 1e-7);
    assert_float_equal(b.stance[1], 0.0f, 1e-7);
    /* standing on the right foot: outwards is -y */
    bk_com_balancer_reset(&b);
    hold_trajectory(&tr, BK_STAND_RIGHT, bk_v3(0.0f, 0.1f, -0.195f), bk_v3(0.0f, 0.0f, -0.215f));
    stance_run(&b, &p, &tr, BK_STAND_RIGHT, BK_FOOT_RIGHT, 50, &max_step);
    assert_float_equal(b.stance[0], 0.012f, 1e-6);
    assert_float_equal(b.stance[1], 0.009f, 1e-6);
    /* the paper's mode keeps the foot centre */
    p.one_leg = 0;
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.195f));
    bk_com_balancer_reset(&b);
    stance_run(&b, &p, &tr, BK_STAND_LEFT, BK_FOOT_LEFT, 30, &max_step);
    assert_float_equal(b.stance[0], 0.0f, 0.0f);
    assert_float_equal(b.stance[1], 0.0f, 0.0f);
    /* out of range: invalid */
    p.one_leg_gains.stance_x_m = 0.05f;
    assert_false(bk_balance_params_valid(&p));
    p.one_leg_gains.stance_x_m = 0.0f;
    p.one_leg_gains.stance_y_m = NAN;
    assert_false(bk_balance_params_valid(&p));
}

/* The stance goes out before the one-leg case ends (its ramp time plus BK_COM_STANCE_LEAD_S
 * before it, so it is 0 when the other foot lands), still without a step, and it leans the leg as a feedforward: the
 * applied tilt is the PID's eq. 9 output plus eq. 9 of the offset. */
static void test_stance_leads_the_landing(void **st)
{
    bk_com_balancer b;
    bk_trajectory tr;
    bk_balance_params p;
    bk_real q[BK_NUM_JOINTS] = {0}, max_step = 0.0f, peak = 0.0f;
    const bk_real dt = 0.02f, t_end = 3.0f;
    int i, frames = (int)(t_end / dt + 0.5f);
    (void)st;
    bk_balance_params_default(&p);
    p.one_leg = 1;
    p.one_leg_gains.stance_x_m = 0.01f;
    p.one_leg_gains.stance_y_m = -0.012f;
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.195f));
    tr.num_phases = 2;
    tr.duration_s[0] = t_end;
    tr.duration_s[1] = 1.0f;
    tr.stand[1] = BK_STAND_BOTH;
    for (i = 0; i < BK_NUM_LIMBS; ++i) {
        tr.p2[1][i] = tr.p2[0][i];
        tr.p3[1][i] = tr.p3[0][i];
    }
    bk_com_balancer_reset(&b);
    for (i = 0; i < frames; ++i) {
        bk_pose soles[2];
        bk_real tilt[2], prev[2] = {b.stance[0], b.stance[1]}, t = dt * (bk_real)i;
        soles[0].pos = bk_v3(0.0f, 0.0f, -0.215f);
        soles[1].pos = bk_v3(0.0f, -0.1f, -0.195f);
        soles[0].rot = soles[1].rot = bk_m3_identity();
        bk_com_balancer_stage(&b, &p, rm, &tr, t, BK_STAND_LEFT, BK_FOOT_LEFT, 1, 0, q, dt, soles,
                              tilt);
        max_step = fmaxf(max_step, fmaxf(fabsf(b.stance[0] - prev[0]), fabsf(b.stance[1] - prev[1])));
        peak = fmaxf(peak, fabsf(b.stance[1]));
        if (i == (int)(1.5f / dt)) {
            /* held: the applied tilt (fade and slew done: the measured COM is constant, so the
             * PID's output is too once its integral is at its limit) is the PID's plus the
             * stance's own lean */
            bk_real ff[2];
            bk_com_balancer_eq9(b.stance, b.measured.z, ff);
            assert_float_equal(b.stance[0], 0.01f, 1e-6);
            assert_float_equal(b.applied[0], b.tilt[0] + ff[0], 1e-5);
            assert_float_equal(b.applied[1], b.tilt[1] + ff[1], 1e-5);
            assert_true(fabsf(ff[0]) > 0.02f);
        }
        if (t + 0.012f / BK_COM_STANCE_RATE_M_S + BK_COM_STANCE_LEAD_S < t_end - 1e-4f)
            continue;
        /* within the lead: only going out */
        assert_true(fabsf(b.stance[1]) <= fabsf(prev[1]) + 1e-7f);
    }
    /* the last one-leg frame: out */
    assert_float_equal(b.stance[0], 0.0f, 1e-7);
    assert_float_equal(b.stance[1], 0.0f, 1e-7);
    assert_float_equal(peak, 0.012f, 1e-6);
    assert_true(max_step <= BK_COM_STANCE_RATE_M_S * dt + 1e-6f);
}

/* The capture-point mode's end (bk_com_balancer.h, "End"): the applied tilt winds out over the
 * BK_COM_END_S before the last one-leg case ends, never growing on the way, within the slew,
 * and is 0 from that case's last frame on (the stand move after the motion starts from the
 * motion's own pose); the paper's mode keeps its tilt to the end. */
static void end_run(const bk_balance_params *p, const bk_trajectory *tr, bk_real t_one_leg_end,
                    bk_real t_end, bk_real *before_s, bk_real *after, bk_real *max_step,
                    int *grew)
{
    bk_com_balancer b;
    bk_real q[BK_NUM_JOINTS] = {0};
    const bk_real dt = 0.02f;
    int i, frames = (int)(t_end / dt + 0.5f);
    bk_real prev = 0.0f;
    *before_s = *after = *max_step = 0.0f;
    *grew = 0;
    bk_com_balancer_reset(&b);
    for (i = 0; i < frames; ++i) {
        bk_pose soles[2];
        bk_real tilt[2], t = dt * (bk_real)i, now;
        int stand = t + 1e-4f < t_one_leg_end ? BK_STAND_LEFT : BK_STAND_BOTH;
        soles[0].pos = bk_v3(0.0f, 0.05f, -0.215f);
        soles[1].pos = bk_v3(0.0f, -0.05f, stand == BK_STAND_LEFT ? -0.195f : -0.215f);
        soles[0].rot = soles[1].rot = bk_m3_identity();
        bk_com_balancer_stage(&b, p, rm, tr, t, stand, BK_FOOT_LEFT, 1, 0, q, dt, soles, tilt);
        now = fabsf(tilt[0]) + fabsf(tilt[1]);
        if (i > 0)
            *max_step = fmaxf(*max_step, fabsf(now - prev));
        if (t + 1e-4f < t_one_leg_end - BK_COM_END_S)
            *before_s = now; /* the last frame before the wind-out */
        else if (t + 1e-4f < t_one_leg_end - dt)
            *grew |= now > prev + 1e-7f;
        else
            *after = fmaxf(*after, now);
        prev = now;
    }
}

static void test_end_winds_the_tilt_out(void **st)
{
    bk_trajectory tr;
    bk_balance_params p;
    bk_real before, after, max_step;
    int grew, i;
    (void)st;
    bk_balance_params_default(&p);
    p.one_leg = 1;
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.05f, -0.215f), bk_v3(0.0f, -0.05f, -0.195f));
    tr.num_phases = 2;
    tr.duration_s[0] = 2.5f;
    tr.duration_s[1] = 0.6f;
    tr.stand[1] = BK_STAND_BOTH;
    for (i = 0; i < BK_NUM_LIMBS; ++i) {
        tr.p2[1][i] = tr.p2[0][i];
        tr.p3[1][i] = tr.p3[0][i];
    }
    tr.p2[1][BK_LIMB_RIGHT_FOOT_POS] = tr.p3[1][BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.0f, -0.05f, -0.215f);
    end_run(&p, &tr, 2.5f, 3.1f, &before, &after, &max_step, &grew);
    assert_true(before > 0.01f); /* the PID leans the leg before the wind-out */
    assert_false(grew);
    assert_float_equal(after, 0.0f, 0.0f);
    /* the slew's step plus the ease's steepest (1.5 / BK_COM_END_S per s) of the tilt */
    assert_true(max_step <= 2.0f * BK_COM_SLEW_RAD_S * 0.02f + 1.5f / BK_COM_END_S * 0.02f * 1.1f * before);
    /* the paper's mode: the tilt stays to the motion's end */
    p.one_leg = 0;
    end_run(&p, &tr, 2.5f, 3.1f, &before, &after, &max_step, &grew);
    assert_true(before > 0.01f);
    assert_true(after > 0.01f);
}

static void test_eq9_and_tilt_geometry(void **st)
{
    bk_real bal[2] = {0.01f, -0.02f}, tilt[2];
    bk_pose soles[2];
    (void)st;
    bk_com_balancer_eq9(bal, 0.25f, tilt);
    assert_float_equal(tilt[0], atan2f(0.01f, 0.25f), 1e-7);
    assert_float_equal(tilt[1], atan2f(-0.02f, 0.25f), 1e-7);
    bk_com_balancer_eq9(bal, 0.0f, tilt); /* height clamped */
    assert_float_equal(tilt[0], atan2f(0.01f, BK_COM_MIN_HEIGHT_M), 1e-7);
    bk_com_balancer_eq9(bal, NAN, tilt);
    assert_true(isfinite(tilt[0]));
    /* +theta_x (COM forward): feet go back under the hips; +theta_y (COM left): feet go
     * right. Orientation kept, each foot about its own hip. */
    soles[0].pos = bk_v3(0.0f, 0.05f, -0.2f);
    soles[1].pos = bk_v3(0.0f, -0.05f, -0.2f);
    soles[0].rot = soles[1].rot = bk_m3_identity();
    tilt[0] = 0.1f;
    tilt[1] = 0.0f;
    bk_com_balancer_apply_tilt(tilt, 0.05f, soles);
    assert_float_equal(soles[0].pos.x, -0.2f * sinf(0.1f), 1e-6);
    assert_float_equal(soles[1].pos.x, -0.2f * sinf(0.1f), 1e-6);
    assert_float_equal(soles[0].pos.y, 0.05f, 1e-6);
    assert_float_equal(soles[0].rot.m[0][0], 1.0f, 0.0);
    soles[0].pos = bk_v3(0.0f, 0.05f, -0.2f);
    soles[1].pos = bk_v3(0.0f, -0.05f, -0.2f);
    tilt[0] = 0.0f;
    tilt[1] = 0.1f;
    bk_com_balancer_apply_tilt(tilt, 0.05f, soles);
    assert_float_equal(soles[0].pos.y, 0.05f - 0.2f * sinf(0.1f), 1e-6);
    assert_float_equal(soles[1].pos.y, -0.05f - 0.2f * sinf(0.1f), 1e-6);
    assert_float_equal(soles[0].pos.z, soles[1].pos.z, 1e-7); /* coplanar */
}

static void test_update_bad_input(void **st)
{
    bk_com_balancer b, before;
    bk_balance_params p;
    bk_real tilt[2];
    (void)st;
    bk_balance_params_default(&p);
    bk_com_balancer_reset(&b);
    assert_int_equal(bk_com_balancer_update(&b, &p, bk_v3(0.02f, 0.0f, 0.0f),
                                            bk_v3(0.0f, 0.0f, 0.25f), 0.02f, tilt), 0);
    assert_true(tilt[0] > 0.0f);
    before = b;
    assert_int_equal(bk_com_balancer_update(&b, &p, bk_v3(NAN, 0.0f, 0.0f),
                                            bk_v3(0.0f, 0.0f, 0.25f), 0.02f, tilt), -1);
    assert_int_equal(bk_com_balancer_update(&b, &p, bk_v3(0.0f, 0.0f, 0.0f),
                                            bk_v3(0.0f, INFINITY, 0.25f), 0.02f, tilt), -1);
    assert_int_equal(bk_com_balancer_update(&b, &p, bk_v3(0.0f, 0.0f, 0.0f),
                                            bk_v3(0.0f, 0.0f, 0.25f), 0.0f, tilt), -1);
    assert_int_equal(bk_com_balancer_update(&b, NULL, bk_v3(0.0f, 0.0f, 0.0f),
                                            bk_v3(0.0f, 0.0f, 0.25f), 0.02f, tilt), -1);
    assert_memory_equal(&b, &before, sizeof b);
    assert_float_equal(tilt[0], before.tilt[0], 0.0);
}

/* Closed loop: returns |error| (m) at the start and at the end; sign = +1 applies the tilt as
 * designed, -1 flipped. */
static void closed_loop(float sign, double *e_start, double *e_end, double *e_max)
{
    bk_trajectory tr;
    bk_balance_params p;
    bk_com_balancer b;
    bk_real q_cmd[BK_NUM_JOINTS] = {0}, q_meas[BK_NUM_JOINTS] = {0}, q_prev[BK_NUM_JOINTS];
    /* An unmodelled 0.2 kg mass on the back of the torso, 8 cm behind and 4 cm to the left
     * of the hip midpoint: the true COM is off the model's. */
    const double extra_m = 0.2, extra[3] = {-0.08, 0.04, 0.10};
    int frame, j;
    hold_trajectory(&tr, BK_STAND_LEFT, bk_v3(0.0f, 0.0f, -0.215f), bk_v3(0.0f, -0.1f, -0.18f));
    /* Test gains: the motion file's defaults limit the integral to 1 cm, which cannot cancel
     * the ~2 cm static offset of this pose plus the extra mass. */
    bk_balance_params_default(&p);
    p.com_x.kp = p.com_y.kp = 0.5f;
    p.com_x.ki = p.com_y.ki = 2.0f;
    p.com_x.kd = p.com_y.kd = 0.0f;
    p.com_x.integral_limit = p.com_y.integral_limit = 0.06f;
    p.com_x.output_limit = p.com_y.output_limit = 0.06f;
    bk_com_balancer_reset(&b);
    *e_max = 0.0;
    for (frame = 0; frame < 250; ++frame) {
        bk_fk_result fk;
        bk_vec3 desired, measured, com;
        bk_pose soles[2];
        bk_real tilt[2];
        double err;
        /* Sensors: the measured joints; the true COM includes the extra mass. */
        (void)bk_fk(rm, q_meas, &fk);
        com = bk_v3((float)((fk.com.x * rm->total_mass + extra[0] * extra_m) / (rm->total_mass + extra_m)),
                    (float)((fk.com.y * rm->total_mass + extra[1] * extra_m) / (rm->total_mass + extra_m)),
                    (float)((fk.com.z * rm->total_mass + extra[2] * extra_m) / (rm->total_mass + extra_m)));
        fk.com = com;
        desired = bk_com_balancer_desired(&tr, 0.02f * (float)frame, p.com_preview_frames, 0.02f,
                                          BK_FOOT_LEFT);
        measured = bk_com_balancer_measured(&fk, BK_FOOT_LEFT);
        assert_int_equal(bk_com_balancer_update(&b, &p, desired, measured, 0.02f, tilt), 0);
        err = hypot(b.error.x, b.error.y);
        if (frame == 0)
            *e_start = err;
        if (err > *e_max)
            *e_max = err;
        *e_end = err;
        /* Command: the pose, tilted, through the IK. */
        soles[0].pos = tr.p3[0][BK_LIMB_LEFT_FOOT_POS];
        soles[1].pos = tr.p3[0][BK_LIMB_RIGHT_FOOT_POS];
        soles[0].rot = soles[1].rot = bk_m3_identity();
        tilt[0] *= sign;
        tilt[1] *= sign;
        bk_com_balancer_apply_tilt(tilt, rm->hip_offset_y, soles);
        (void)bk_leg_ik(rm, &soles[0], &soles[1], BK_FOOT_LEFT, q_cmd, NULL);
        (void)bk_arm_ik(rm, BK_FOOT_LEFT, tr.p3[0][BK_LIMB_LEFT_HAND_POS], q_cmd, NULL);
        (void)bk_arm_ik(rm, BK_FOOT_RIGHT, tr.p3[0][BK_LIMB_RIGHT_HAND_POS], q_cmd, NULL);
        /* Servo: one frame late, then a first-order lag (half the way per frame). */
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            q_meas[j] = frame == 0 ? q_cmd[j] : q_meas[j] + 0.5f * (q_prev[j] - q_meas[j]);
            q_prev[j] = q_cmd[j];
        }
    }
}

static void test_closed_loop_drives_error_to_zero(void **st)
{
    double s0, s1, smax, w0, w1, wmax;
    (void)st;
    closed_loop(1.0f, &s0, &s1, &smax);
    closed_loop(-1.0f, &w0, &w1, &wmax);
    printf("  COM error: start %.1f mm, after 5 s %.3f mm; with the tilt flipped %.1f mm -> "
           "%.1f mm\n", s0 * 1e3, s1 * 1e3, w0 * 1e3, w1 * 1e3);
    assert_true(s0 > 0.01);   /* a real disturbance to begin with */
    assert_true(s1 < 2e-4);   /* driven to zero (0.2 mm) */
    assert_true(smax < s0 * 1.5); /* no large overshoot on the way */
    assert_true(w1 > w0);     /* the other sign makes it worse */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_desired_and_preview),
        cmocka_unit_test(test_stage_measured_com_follows_the_model),
        cmocka_unit_test(test_stance_offset),
        cmocka_unit_test(test_stance_leads_the_landing),
        cmocka_unit_test(test_end_winds_the_tilt_out),
        cmocka_unit_test(test_eq9_and_tilt_geometry),
        cmocka_unit_test(test_update_bad_input),
        cmocka_unit_test(test_closed_loop_drives_error_to_zero),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
