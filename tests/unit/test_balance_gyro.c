/* test_balance_gyro.c - gyro-feedback balancing (section 4.2, equations 10-13): the equations
 * one by one, bad input, and the closed loop with the standing-leg pendulum of
 * support/bk_test_plant.h: an impulse dies out faster with gyro feedback than without, and
 * with the opposite sign it dies out slower (the sign reasoning in bk_gyro_balancer.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_gyro_balancer.h"
#include "bk_test_plant.h"

static bk_pid_gains g_gains(float kp, float ki, float kd)
{
    bk_pid_gains g;
    g.kp = kp;
    g.ki = ki;
    g.kd = kd;
    g.integral_limit = 0.05f;
    g.output_limit = 0.2f;
    return g;
}

/* Test gains (the motion file carries the real ones): P with a little I, alpha 0.8. The
 * gain is kept low on purpose: the gyro also sees the hip servo's own motion, and with
 * kp above ~0.1 that inner loop (gain ~ kp * servo bandwidth, one frame delay) oscillates. */
static void test_params(bk_balance_params *p, float sign)
{
    memset(p, 0, sizeof *p);
    p->com_preview_frames = 1;
    p->gyro_alpha = 0.8f;
    p->gyro_roll = g_gains(sign * 0.05f, sign * 0.01f, 0.0f);
    p->gyro_pitch = g_gains(sign * 0.05f, sign * 0.01f, 0.0f);
}

static void test_eq10_eq11_eq12(void **st)
{
    (void)st;
    /* Hip angle rising by 0.01 rad in 20 ms: the torso turns the other way at 0.5 rad/s. */
    assert_float_equal(bk_gyro_balancer_eq10(0.10f, 0.11f, 0.02f), -0.5f, 1e-4);
    assert_float_equal(bk_gyro_balancer_eq10(0.10f, 0.11f, 0.0f), 0.0f, 0.0);
    assert_float_equal(bk_gyro_balancer_eq10(NAN, 0.11f, 0.02f), 0.0f, 0.0);
    assert_float_equal(bk_gyro_balancer_eq11(1.0f, 2.0f, 0.25f), 2.0f * 0.25f + 1.0f * 0.75f,
                       1e-6);
    assert_float_equal(bk_gyro_balancer_eq11(1.0f, 2.0f, 1.0f), 2.0f, 0.0);
    /* alpha outside (0, 1] is clamped, NaN alpha means no smoothing. */
    assert_float_equal(bk_gyro_balancer_eq11(1.0f, 2.0f, 3.0f), 2.0f, 0.0);
    assert_float_equal(bk_gyro_balancer_eq11(1.0f, 2.0f, NAN), 2.0f, 0.0);
    assert_float_equal(bk_gyro_balancer_eq12(0.3f, 0.1f), 0.2f, 1e-6);
}

static void test_update_reference_cancels_planned_motion(void **st)
{
    bk_gyro_balancer b;
    bk_balance_params p;
    bk_real hip[2], off[2];
    int i;
    (void)st;
    test_params(&p, 1.0f);
    p.gyro_alpha = 1.0f;
    bk_gyro_balancer_reset(&b);
    /* The hips move as planned and the gyro sees exactly the matching torso rate: no error,
     * no offset. */
    for (i = 0; i < 50; ++i) {
        hip[0] = 0.002f * (float)i;
        hip[1] = -0.003f * (float)i;
        assert_int_equal(bk_gyro_balancer_update(&b, &p, hip, bk_v3(-0.1f, 0.15f, 0.0f), 0.02f,
                                                 off),
                         0);
        if (i > 0) {
            assert_float_equal(off[0], 0.0f, 1e-5);
            assert_float_equal(off[1], 0.0f, 1e-5);
        }
    }
    /* A torso turning forward faster than planned gives a positive pitch offset. */
    bk_gyro_balancer_reset(&b);
    hip[0] = hip[1] = 0.0f;
    (void)bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.0f, 0.0f, 0.0f), 0.02f, off);
    assert_float_equal(off[1], 0.0f, 0.0); /* first frame only seeds the state */
    (void)bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.0f, 0.5f, 0.0f), 0.02f, off);
    assert_true(off[1] > 0.0f);
    assert_float_equal(off[0], 0.0f, 0.0);
}

static void test_update_bad_input(void **st)
{
    bk_gyro_balancer b, before;
    bk_balance_params p;
    bk_real hip[2] = {0.0f, 0.0f}, off[2];
    (void)st;
    test_params(&p, 1.0f);
    bk_gyro_balancer_reset(&b);
    (void)bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.1f, 0.2f, 0.0f), 0.02f, off);
    before = b;
    assert_int_equal(bk_gyro_balancer_update(&b, &p, hip, bk_v3(NAN, 0.2f, 0.0f), 0.02f, off), -1);
    assert_memory_equal(&b, &before, sizeof b);
    assert_float_equal(off[0], before.offset[0], 0.0);
    assert_float_equal(off[1], before.offset[1], 0.0);
    hip[1] = INFINITY;
    assert_int_equal(bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.1f, 0.2f, 0.0f), 0.02f, off), -1);
    hip[1] = 0.0f;
    assert_int_equal(bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.1f, 0.2f, 0.0f), -1.0f, off), -1);
    assert_int_equal(bk_gyro_balancer_update(&b, NULL, hip, bk_v3(0.1f, 0.2f, 0.0f), 0.02f, off), -1);
    assert_int_equal(bk_gyro_balancer_update(&b, &p, NULL, bk_v3(0.1f, 0.2f, 0.0f), 0.02f, off), -1);
    assert_int_equal(bk_gyro_balancer_update(NULL, &p, hip, bk_v3(0.1f, 0.2f, 0.0f), 0.02f, off), -1);
    assert_memory_equal(&b, &before, sizeof b);
}

static void test_integral_bounded(void **st)
{
    bk_gyro_balancer b;
    bk_balance_params p;
    bk_real hip[2] = {0.0f, 0.0f}, off[2];
    int i;
    (void)st;
    test_params(&p, 1.0f);
    p.gyro_pitch.kp = 0.0f;
    bk_gyro_balancer_reset(&b);
    for (i = 0; i < 5000; ++i)
        (void)bk_gyro_balancer_update(&b, &p, hip, bk_v3(0.0f, 1.0f, 0.0f), 0.02f, off);
    assert_float_equal(off[1], p.gyro_pitch.integral_limit, 1e-6);
}

/* Settling time (s) of one plant axis after an impulse: the first time after which |phi|
 * stays below 5 % of its peak. Writes the peak. use: 0 off, 1 on. axis picks the gyro
 * component and the offset used (roll or pitch). */
static double settle_time(const bk_balance_params *p, int use, int axis, double *peak_out,
                          int *fell)
{
    bk_plant_params pp;
    bk_plant s;
    bk_gyro_balancer b;
    const double dt = 0.02;
    const int frames = 600, hit = 10;
    double peak = 0.0, last_big = 0.0, cmd = 0.0;
    double phi_log[600];
    int i;
    bk_plant_default_params(&pp);
    pp.gyro_delay_frames = 1;
    bk_plant_init(&s);
    bk_gyro_balancer_reset(&b);
    *fell = 0;
    for (i = 0; i < frames; ++i) {
        /* Sensors of this frame, then the command, then the plant runs one frame. */
        double gy = bk_plant_gyro(&s, &pp);
        bk_real hip[2] = {0.0f, 0.0f}, off[2] = {0.0f, 0.0f};
        bk_vec3 gyro = axis == BK_GYRO_ROLL ? bk_v3((float)gy, 0.0f, 0.0f)
                                            : bk_v3(0.0f, (float)gy, 0.0f);
        if (use)
            assert_int_equal(bk_gyro_balancer_update(&b, p, hip, gyro, (float)dt, off), 0);
        cmd = off[axis];
        /* An impulse of 0.1 N m s about the ankle (a push from behind for pitch). */
        bk_plant_step(&s, &pp, cmd, i == hit ? 0.1 / dt : 0.0, dt);
        phi_log[i] = s.phi;
        if (fabs(s.phi) > peak)
            peak = fabs(s.phi);
        if (fabs(s.phi) > 0.5)
            *fell = 1;
    }
    for (i = 0; i < frames; ++i)
        if (fabs(phi_log[i]) > 0.05 * peak)
            last_big = (i - hit) * dt;
    *peak_out = peak;
    return last_big;
}

static void closed_loop_axis(int axis)
{
    bk_balance_params on, wrong;
    double t_off, t_on, t_wrong, pk_off, pk_on, pk_wrong;
    int fell_off, fell_on, fell_wrong;
    test_params(&on, 1.0f);
    test_params(&wrong, -1.0f);
    t_off = settle_time(&on, 0, axis, &pk_off, &fell_off);
    t_on = settle_time(&on, 1, axis, &pk_on, &fell_on);
    t_wrong = settle_time(&wrong, 1, axis, &pk_wrong, &fell_wrong);
    printf("  gyro %s: settle time without feedback %.2f s (peak %.4f rad), with %.2f s "
           "(peak %.4f rad), opposite sign %.2f s (peak %.4f rad)%s\n",
           axis == BK_GYRO_ROLL ? "roll" : "pitch", t_off, pk_off, t_on, pk_on, t_wrong, pk_wrong,
           fell_wrong ? " fell" : "");
    assert_false(fell_on);
    assert_false(fell_off);
    assert_true(pk_off > 0.005);           /* the impulse did disturb the robot */
    assert_true(t_on < 0.8 * t_off);       /* with feedback it dies out clearly faster */
    assert_true(t_wrong > t_off || fell_wrong); /* the other sign makes it worse */
}

static void test_closed_loop_pitch(void **st)
{
    (void)st;
    closed_loop_axis(BK_GYRO_PITCH);
}

static void test_closed_loop_roll(void **st)
{
    (void)st;
    closed_loop_axis(BK_GYRO_ROLL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eq10_eq11_eq12),
        cmocka_unit_test(test_update_reference_cancels_planned_motion),
        cmocka_unit_test(test_update_bad_input),
        cmocka_unit_test(test_integral_bounded),
        cmocka_unit_test(test_closed_loop_pitch),
        cmocka_unit_test(test_closed_loop_roll),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
