/* test_one_leg_balancer.c - the one-leg balance stage (bk_one_leg_balancer.h): no action on an
 * unpushed robot (also one that leans: the bias is learned), the hip turns INTO a sideways or a
 * fore / aft fall with the documented signs and bounds and comes back as a pulse, nothing in
 * double support or with bad sensors; through the engine: the motion file selects it
 * (balance.one_leg), the paper's PIDs alone leave it at 0, and the capture step behind it
 * needs a push (an unpushed stand_left never steps). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_one_leg_balancer.h"
#include "bk_test_engine.h"

#define STAND_LEFT_PATH "motions/stand_left.json"

static bk_real g_q[BK_NUM_JOINTS];

static void stand_joints(void)
{
    bk_engine e;
    bk_engine_init(&e, NULL);
    memcpy(g_q, e.meas_joints, sizeof g_q);
}

/* n frames of the stage standing on the left foot with these IMU values. */
static void run(bk_one_leg_balancer *b, const bk_one_leg_params *p, int n, int on, int ok,
                int stand, bk_real roll, bk_real pitch, bk_vec3 gyro)
{
    int k;
    for (k = 0; k < n; ++k) {
        bk_pose soles[2];
        soles[0].pos = bk_v3(0.0f, 0.05f, -0.2f);
        soles[1].pos = bk_v3(0.0f, -0.05f, -0.18f);
        soles[0].rot = soles[1].rot = bk_m3_from_rpy(bk_v3(0.0f, 0.0f, 0.0f));
        bk_one_leg_balancer_stage(b, p, &bk_robot_nao_v5, on, ok, stand, g_q, roll, pitch, gyro,
                                  0.02f, soles);
    }
}

/* A fresh stage after 50 quiet frames on the left leg (no push): where each case starts. */
static void settle(bk_one_leg_balancer *b, const bk_one_leg_params *p)
{
    bk_one_leg_balancer_reset(b);
    run(b, p, 50, 1, 1, BK_STAND_LEFT, 0.0f, 0.0f, bk_v3(0.0f, 0.0f, 0.0f));
}

static void test_params(void **st)
{
    bk_one_leg_params p;
    (void)st;
    bk_one_leg_params_default(&p);
    assert_true(bk_one_leg_params_valid(&p));
    p.hip_max_rad = NAN;
    assert_false(bk_one_leg_params_valid(&p));
    bk_one_leg_params_default(&p);
    p.rate_rad_s = 0.0f;
    assert_false(bk_one_leg_params_valid(&p));
    assert_false(bk_one_leg_params_valid(NULL));
}

/* An unpushed robot - upright, or leaning 3 deg as stand_left does in nao_sim - gets nothing. */
static void test_no_push_no_action(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    bk_one_leg_balancer_reset(&b);
    run(&b, &p, 100, 1, 1, BK_STAND_LEFT, 0.0f, 0.0f, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    assert_float_equal(b.hip[1], 0.0f, 1e-6f);
    bk_one_leg_balancer_reset(&b);
    run(&b, &p, 100, 1, 1, BK_STAND_LEFT, 0.053f, 0.0f, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    assert_float_equal(b.err[1], 0.0f, 1e-4f); /* the lean is the bias */
    assert_int_equal(b.frames_active, 0);
}

/* Rolling to the left (gyro x < 0: left side down; the COM runs to +y, out of the left sole):
 * the standing hip roll turns the torso further left, i.e. a positive hip offset (a hip change
 * d turns the torso by -d), at most hip_max_rad, at most rate_rad_s per second; then back. */
static void test_hip_turns_into_a_sideways_fall(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real peak = 0.0f, prev = 0.0f;
    int k;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    settle(&b, &p);
    for (k = 0; k < 10; ++k) {
        run(&b, &p, 1, 1, 1, BK_STAND_LEFT, -0.02f * (bk_real)(k + 1), 0.0f,
            bk_v3(-1.0f, 0.0f, 0.0f));
        assert_true(b.err[1] > 0.0f);
        assert_true(b.hip[0] >= 0.0f);
        assert_true(fabsf(b.hip[0] - prev) <= p.rate_rad_s * 0.02f + 1e-5f);
        prev = b.hip[0];
        peak = fmaxf(peak, b.hip[0]);
    }
    assert_true(peak > 0.1f);
    assert_true(peak <= p.hip_max_rad + 1e-6f);
    assert_float_equal(b.hip[1], 0.0f, 1e-6f); /* no pitch gain by default */
    /* The fall goes on (the gyro still reads it): the pulse has passed its peak and returns. */
    run(&b, &p, 50, 1, 1, BK_STAND_LEFT, -0.2f, 0.0f, bk_v3(-1.0f, 0.0f, 0.0f));
    assert_true(b.hip[0] < 0.5f * peak);
    /* The mirrored fall (to the right, towards the lifted foot) turns the other way. */
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, 0.05f, 0.0f, bk_v3(1.0f, 0.0f, 0.0f));
    assert_true(b.err[1] < 0.0f);
    assert_true(b.hip[0] < -0.05f);
}

/* Falling forward (gyro y > 0): with a pitch gain the hip pitch turns the nose down, a
 * negative hip offset. */
static void test_hip_turns_into_a_forward_fall(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    p.hip_pitch_gain = 2.0f;
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, 0.0f, 0.05f, bk_v3(0.0f, 1.0f, 0.0f));
    assert_true(b.err[0] > 0.0f);
    assert_true(b.hip[1] < -0.05f);
}

/* With a swing gain the lifted (right) foot moves against a mostly fore / aft push: a fall
 * forward and to the left moves it back (-x) and right (-y); a fall to the right would move it
 * towards the standing leg, which it never does; a mostly sideways push leaves it where it is
 * (its reaction would roll the body: bk_one_leg_balancer.c). */
static void test_swing_leg_counterweight(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    p.swing_gain = 1.0f;
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, -0.03f, 0.05f, bk_v3(-0.6f, 1.0f, 0.0f));
    assert_true(fabsf(b.err[0]) >= fabsf(b.err[1]));
    assert_true(b.swing[0] < -0.005f);
    assert_true(b.swing[1] < -0.003f);
    assert_true(fabsf(b.swing[0]) <= p.swing_max_m + 1e-6f);
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, 0.0f, 0.05f, bk_v3(0.6f, 1.0f, 0.0f));
    assert_true(b.swing[0] < -0.005f);
    assert_float_equal(b.swing[1], 0.0f, 1e-7f);
    /* mostly sideways, either way: no move */
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, -0.05f, 0.01f, bk_v3(-1.0f, 0.3f, 0.0f));
    assert_true(b.err[1] > fabsf(b.err[0]) && b.active);
    assert_float_equal(b.swing[0], 0.0f, 1e-7f);
    assert_float_equal(b.swing[1], 0.0f, 1e-7f);
    settle(&b, &p);
    run(&b, &p, 5, 1, 1, BK_STAND_LEFT, 0.05f, 0.01f, bk_v3(1.0f, 0.3f, 0.0f));
    assert_true(-b.err[1] > fabsf(b.err[0]));
    assert_float_equal(b.swing[0], 0.0f, 1e-7f);
    assert_float_equal(b.swing[1], 0.0f, 1e-7f);
}

/* The swing foot's move is a pulse, as the hip's: out while the wanted move grows, then back
 * even though the push still reads (held out and re-driven every frame, its reaction through
 * the lagging servos fed the capture point and kept stand_left shaking at 6 Hz for 4 s after
 * a hit: docs/balance.md); a new pulse only after e fell back into the deadband. */
static void test_swing_leg_is_a_pulse(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real peak = 0.0f;
    int k;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    p.swing_gain = 3.0f;
    settle(&b, &p);
    for (k = 0; k < 8; ++k) {
        run(&b, &p, 1, 1, 1, BK_STAND_LEFT, 0.0f, 0.01f * (bk_real)(k + 1), bk_v3(0.0f, 1.0f, 0.0f));
        peak = fminf(peak, b.swing[0]);
    }
    assert_true(peak < -0.01f);
    /* the push holds still: past the peak, the foot comes back */
    run(&b, &p, 40, 1, 1, BK_STAND_LEFT, 0.0f, 0.08f, bk_v3(0.0f, 1.0f, 0.0f));
    assert_true(b.active);
    assert_true(b.swing[0] > 0.5f * peak);
    assert_true(b.swing[0] <= 0.0f);
    /* after the push (e back in the deadband) a new push gets a new pulse */
    run(&b, &p, 200, 1, 1, BK_STAND_LEFT, 0.0f, 0.0f, bk_v3(0.0f, 0.0f, 0.0f));
    assert_true(fabsf(b.swing[0]) < 0.002f);
    run(&b, &p, 8, 1, 1, BK_STAND_LEFT, 0.0f, 0.06f, bk_v3(0.0f, 1.0f, 0.0f));
    assert_true(b.swing[0] < -0.01f);
}

/* The body turning forward about the standing ankle while the sole stays flat (the IMU's pitch
 * and the measured ankle cancel, so the sole's tilt and rate read 0): the COM's own velocity
 * over the sole makes the push (e.x > 0, the COM runs to the toe), and the same pose held
 * still is none. */
static void test_com_velocity_over_a_flat_sole(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real q0 = 0.0f;
    int k;
    (void)st;
    stand_joints();
    q0 = g_q[BK_J_L_ANKLE_PITCH];
    bk_one_leg_params_default(&p);
    settle(&b, &p);
    assert_float_equal(b.err[0], 0.0f, 1e-4f);
    /* 1 rad/s about the ankle for 4 frames: the ankle pitch closes (the shank leans forward
     * over the foot), the torso pitches forward with it, the gyro reads it; sole in the world
     * stays flat */
    for (k = 1; k <= 4; ++k) {
        bk_real a = 0.02f * (bk_real)k;
        g_q[BK_J_L_ANKLE_PITCH] = q0 - a;
        run(&b, &p, 1, 1, 1, BK_STAND_LEFT, 0.0f, a, bk_v3(0.0f, 1.0f, 0.0f));
    }
    assert_true(b.com_rate[0] > 0.1f);
    assert_true(b.err[0] > p.deadband_m);
    assert_true(b.active);
    /* held there: the rate dies out and the learned bias takes the new pose */
    run(&b, &p, 200, 1, 1, BK_STAND_LEFT, 0.0f, 0.08f, bk_v3(0.0f, 0.0f, 0.0f));
    assert_float_equal(b.com_rate[0], 0.0f, 1e-4f);
    assert_true(fabsf(b.err[0]) <= p.deadband_m);
    g_q[BK_J_L_ANKLE_PITCH] = q0;
}

/* A lean the motion makes itself (stand_left's stance going out before its foot comes down;
 * bk_one_leg_balancer_motion_com): the body turns about the standing ankle, the sole flat, its
 * rate ramping up to 0.5 rad/s (0.12 m/s of the COM). Given as the motion's own COM move it is
 * the undisturbed reference, not a push: no error beyond the deadband, no pulse of the swing
 * leg. Without the reference the same frames read a push and the swing leg pulses. */
static void lean_frames(bk_one_leg_balancer *b, const bk_one_leg_params *p, int with_ref,
                        int *was_active)
{
    bk_fk_result fk;
    bk_vec3 c0, c;
    bk_real q0 = g_q[BK_J_L_ANKLE_PITCH], a = 0.0f, rate, off[2];
    int k;
    assert_int_equal(bk_fk(&bk_robot_nao_v5, g_q, &fk), 0);
    c0 = bk_point_in_sole(&fk.sole[BK_FOOT_LEFT], fk.com);
    *was_active = 0;
    for (k = 1; k <= 10; ++k) {
        rate = 0.1f * (bk_real)(k < 5 ? k : 5); /* rad/s */
        a += rate * 0.02f;
        g_q[BK_J_L_ANKLE_PITCH] = q0 - a;
        assert_int_equal(bk_fk(&bk_robot_nao_v5, g_q, &fk), 0);
        c = bk_point_in_sole(&fk.sole[BK_FOOT_LEFT], fk.com);
        off[0] = c.x - c0.x;
        off[1] = c.y - c0.y;
        bk_one_leg_balancer_motion_com(b, with_ref ? off : NULL);
        run(b, p, 1, 1, 1, BK_STAND_LEFT, 0.0f, a, bk_v3(0.0f, rate, 0.0f));
        *was_active |= b->active;
    }
    assert_true(off[0] > 0.015f); /* the COM did move (2 cm in 10 frames) */
    g_q[BK_J_L_ANKLE_PITCH] = q0;
}

static void test_motion_own_lean_is_no_push(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real bad[2] = {NAN, 0.01f}, zero[2] = {0.0f, 0.0f};
    int was_active;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    p.swing_gain = 3.0f;
    settle(&b, &p);
    lean_frames(&b, &p, 1, &was_active);
    assert_false(was_active);
    assert_true(fabsf(b.com_rate[0]) < 0.01f);
    assert_true(fabsf(b.err[0]) <= p.deadband_m);
    assert_float_equal(b.swing[0], 0.0f, 1e-7f);
    /* the same lean without the reference: a push, the swing leg moves against it */
    settle(&b, &p);
    lean_frames(&b, &p, 0, &was_active);
    assert_true(was_active);
    assert_true(b.com_rate[0] > 0.05f);
    assert_true(b.swing[0] < -0.002f);
    /* bad input is no reference (0), and NULL too */
    bk_one_leg_balancer_motion_com(&b, bad);
    assert_float_equal(b.motion_com[0], 0.0f, 0.0f);
    assert_float_equal(b.motion_com[1], 0.01f, 1e-7f);
    bk_one_leg_balancer_motion_com(&b, NULL);
    assert_float_equal(b.motion_com[1], 0.0f, 0.0f);
    bk_one_leg_balancer_motion_com(NULL, zero);
}

/* While the motion moves the COM itself (stand_left's stance ramp; a frame whose
 * bk_one_leg_balancer_motion_com differs from the last one's) the swing leg starts no pulse,
 * even on a push; the same push with the motion's reference still moves it. */
static void test_no_swing_pulse_while_the_motion_moves(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real off[2] = {0.0f, 0.0f};
    int k;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    p.swing_gain = 3.0f;
    settle(&b, &p);
    for (k = 0; k < 5; ++k) {
        off[0] -= 0.0003f; /* 15 mm/s backwards, the stance going out */
        bk_one_leg_balancer_motion_com(&b, off);
        assert_true(b.motion_moving);
        run(&b, &p, 1, 1, 1, BK_STAND_LEFT, 0.0f, 0.05f, bk_v3(0.6f, 1.0f, 0.0f));
        assert_true(b.active);
        assert_float_equal(b.swing[0], 0.0f, 1e-7f);
    }
    /* the motion holds still (the same offset twice): the push moves the swing leg */
    bk_one_leg_balancer_motion_com(&b, off);
    assert_false(b.motion_moving);
    run(&b, &p, 3, 1, 1, BK_STAND_LEFT, 0.0f, 0.05f, bk_v3(0.6f, 1.0f, 0.0f));
    assert_true(b.swing[0] < -0.005f);
}

/* Off, double support, a bad sensor, or NaN: no new action (what was applied fades out). */
static void test_off_cases(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_real q[BK_NUM_JOINTS];
    int j;
    (void)st;
    stand_joints();
    bk_one_leg_params_default(&p);
    bk_one_leg_balancer_reset(&b);
    run(&b, &p, 20, 0, 1, BK_STAND_LEFT, 0.1f, 0.0f, bk_v3(-2.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    run(&b, &p, 20, 1, 0, BK_STAND_LEFT, 0.1f, 0.0f, bk_v3(-2.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    run(&b, &p, 20, 1, 1, BK_STAND_BOTH, 0.1f, 0.0f, bk_v3(-2.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    run(&b, &p, 20, 1, 1, BK_STAND_LEFT, NAN, 0.0f, bk_v3(-2.0f, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    run(&b, &p, 20, 1, 1, BK_STAND_LEFT, 0.0f, 0.0f, bk_v3(NAN, 0.0f, 0.0f));
    assert_float_equal(b.hip[0], 0.0f, 1e-6f);
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        q[j] = 0.1f;
    bk_one_leg_balancer_apply_joints(&b, q);
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        assert_float_equal(q[j], 0.1f, 1e-7f);
    bk_one_leg_balancer_stage(NULL, &p, &bk_robot_nao_v5, 1, 1, BK_STAND_LEFT, g_q, 0.0f, 0.0f,
                              bk_v3(0.0f, 0.0f, 0.0f), 0.02f, NULL); /* no crash */
    bk_one_leg_balancer_apply_joints(NULL, q);
}

/* Through the engine: stand_left selects the stage; a sideways push on the left foot turns the
 * left hip roll; with balance.one_leg "pid" the stage stays at 0. An unpushed stand_left
 * never steps (the capture step is the last resort behind the stage). */
static void run_stand(int mode, int push, bk_real *max_hip, int *steps)
{
    static bk_motion m;
    char err[256];
    bk_engine e;
    bk_kick_request r;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_sensors s;
    bk_real t = 0.0f, roll = 0.0f;
    int k;
    if (bk_motion_load_file(STAND_LEFT_PATH, &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(m.balance.one_leg, BK_ONE_LEG_CAPTURE_POINT);
    m.balance.one_leg = mode;
    bk_engine_init(&e, NULL);
    memset(&cmd, 0, sizeof cmd);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position); /* the first sensor frame */
    bk_test_run_ideal(&e, 60, &t, &cmd, &st);
    bk_test_request(&r, &m, BK_FOOT_RIGHT);
    r.com_balance = r.gyro_balance = 1;
    assert_int_equal(bk_engine_start(&e, &r), BK_START_OK);
    *max_hip = 0.0f;
    *steps = 0;
    for (k = 0; k < 300; ++k) {
        bk_test_sensors(&s, cmd.position, t);
        if (push && k >= 100 && k < 104) {
            s.gyro = bk_v3(-0.8f, 0.0f, 0.0f);
            roll -= 0.8f * 0.02f;
        }
        s.torso_roll = roll;
        bk_engine_step(&e, &s, 0.02f, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        t += 0.02f;
        *max_hip = fmaxf(*max_hip, fabsf(e.one_leg.hip[0]));
        if (st.flags & BK_STATUS_CAPTURE_STEP)
            (*steps)++;
    }
}

static void test_engine_selects_the_stage(void **st)
{
    bk_real hip;
    int steps;
    (void)st;
    run_stand(BK_ONE_LEG_CAPTURE_POINT, 1, &hip, &steps);
    assert_true(hip > 0.02f);
    run_stand(BK_ONE_LEG_PID, 1, &hip, &steps);
    assert_float_equal(hip, 0.0f, 1e-7f);
    run_stand(BK_ONE_LEG_CAPTURE_POINT, 0, &hip, &steps);
    assert_float_equal(hip, 0.0f, 1e-7f);
    assert_int_equal(steps, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_no_push_no_action),
        cmocka_unit_test(test_hip_turns_into_a_sideways_fall),
        cmocka_unit_test(test_hip_turns_into_a_forward_fall),
        cmocka_unit_test(test_swing_leg_counterweight),
        cmocka_unit_test(test_swing_leg_is_a_pulse),
        cmocka_unit_test(test_com_velocity_over_a_flat_sole),
        cmocka_unit_test(test_motion_own_lean_is_no_push),
        cmocka_unit_test(test_no_swing_pulse_while_the_motion_moves),
        cmocka_unit_test(test_off_cases),
        cmocka_unit_test(test_engine_selects_the_stage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
