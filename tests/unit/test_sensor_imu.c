/* test_sensor_imu.c - the IMU plausibility rule of bk_sensor_health (impact vs fault): a hit's
 * one-frame spike of the accelerometer is not a fault; an accelerometer that reads zeros, reads
 * far too much for too long, or reads absurd values is, and the fault ends with it. Both on
 * bk_sensor_health_update directly and through bk_engine_step (FLAG_IMU_FAULT). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_sensor_health.h"
#include "bk_test_engine.h"

static bk_sensor_health g_h;
static bk_real g_q[BK_NUM_JOINTS];
static bk_real g_t;

static void start(void)
{
    bk_engine e;
    bk_engine_init(&e, NULL);
    memcpy(g_q, e.meas_joints, sizeof g_q);
    bk_sensor_health_init(&g_h, g_q);
    g_t = 0.0f;
}

/* One frame with this accelerometer reading (everything else plausible). */
static uint32_t feed(bk_real ax, bk_real ay, bk_real az)
{
    bk_sensors s;
    bk_sensor_frame f;
    int j;
    bk_test_sensors(&s, g_q, g_t);
    f.time_s = s.time_s;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        f.joints[j] = s.joints[j];
    f.gyro = s.gyro;
    f.accel = bk_v3(ax, ay, az);
    f.torso_roll = s.torso_roll;
    f.torso_pitch = s.torso_pitch;
    for (j = 0; j < 8; ++j)
        f.fsr[j] = s.fsr[j];
    g_t += 0.02f;
    return bk_sensor_health_update(&g_h, &bk_robot_nao_v5, &f, NULL, 0, 0.02f);
}

static void gravity(int n)
{
    int k;
    for (k = 0; k < n; ++k)
        assert_false(feed(0.1f, -0.2f, 9.81f) & (BK_SENSE_IMU_FAULT | BK_SENSE_IMPACT));
}

/* The pendulum's hit in nao_sim: one frame of 170 m/s^2 (0.5 kg bob), 800 (5 kg), and two
 * frames of 500: impacts, never IMU_FAULT. */
static void test_impact_is_not_a_fault(void **st)
{
    uint32_t f;
    (void)st;
    start();
    gravity(20);
    f = feed(-150.0f, 20.0f, 75.0f);
    assert_false(f & BK_SENSE_IMU_FAULT);
    assert_true(f & BK_SENSE_IMPACT);
    gravity(5);
    f = feed(790.0f, -40.0f, 60.0f);
    assert_false(f & BK_SENSE_IMU_FAULT);
    assert_true(f & BK_SENSE_IMPACT);
    assert_false(feed(500.0f, 0.0f, 9.8f) & BK_SENSE_IMU_FAULT);
    assert_false(feed(-480.0f, 0.0f, 9.8f) & BK_SENSE_IMU_FAULT);
    /* The robot shakes after the hit: 13 m/s^2 for a few frames is a robot's motion. */
    assert_false(feed(8.0f, 0.0f, 10.0f) & BK_SENSE_IMU_FAULT);
    gravity(20);
    assert_int_equal(g_h.imu_fault_frames, 0);
    assert_int_equal(g_h.impact_frames, 4);
}

/* An accelerometer that reads zeros (nao_sim's accel:zero): flagged from its 10th frame (0.2
 * s), every frame it lasts, and no longer the frame gravity is back. */
static void test_zeros_are_a_fault(void **st)
{
    int k;
    (void)st;
    start();
    gravity(20);
    for (k = 0; k < BK_SENSE_ACCEL_ODD_FRAMES - 1; ++k)
        assert_false(feed(0.0f, 0.0f, 0.0f) & BK_SENSE_IMU_FAULT);
    for (k = 0; k < 40; ++k)
        assert_true(feed(0.0f, 0.0f, 0.0f) & BK_SENSE_IMU_FAULT);
    assert_int_equal(g_h.imu_fault_frames, 40);
    gravity(5);
    /* Near-zero noise (a dead sensor's offset) is the same fault. */
    for (k = 0; k < BK_SENSE_ACCEL_ODD_FRAMES - 1; ++k)
        (void)feed(0.01f, -0.02f, 0.3f);
    assert_true(feed(0.01f, -0.02f, 0.3f) & BK_SENSE_IMU_FAULT);
}

/* Finite but implausible for too long: over the impact range for more than
 * BK_SENSE_IMPACT_FRAMES frames, 3 g for 0.2 s, or beyond 200 g once. */
static void test_implausible_finite_values(void **st)
{
    int k;
    (void)st;
    start();
    gravity(5);
    for (k = 0; k < BK_SENSE_IMPACT_FRAMES; ++k)
        assert_false(feed(150.0f, 0.0f, 0.0f) & BK_SENSE_IMU_FAULT);
    assert_true(feed(150.0f, 0.0f, 0.0f) & BK_SENSE_IMU_FAULT);
    gravity(5);
    for (k = 0; k < BK_SENSE_ACCEL_ODD_FRAMES - 1; ++k)
        assert_false(feed(0.0f, 0.0f, 30.0f) & BK_SENSE_IMU_FAULT);
    assert_true(feed(0.0f, 0.0f, 30.0f) & BK_SENSE_IMU_FAULT);
    gravity(5);
    assert_true(feed(5000.0f, 0.0f, 9.8f) & BK_SENSE_IMU_FAULT);
    assert_true(feed(0.0f, NAN, 9.8f) & BK_SENSE_IMU_FAULT);
    assert_true(feed(0.0f, 0.0f, INFINITY) & BK_SENSE_IMU_FAULT);
    gravity(5);
}

/* Through the engine while the one-leg stand runs: zeros raise FLAG_IMU_FAULT and
 * BAD_SENSORS; a one-frame hit raises neither. */
static void test_engine_flags(void **st)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status s;
    bk_sensors in;
    bk_real t = 0.0f;
    int k, seen_spike = 0, seen_zero = 0;
    (void)st;
    bk_engine_init(&e, NULL);
    bk_test_run_ideal(&e, 60, &t, &cmd, &s);
    for (k = 0; k < 60; ++k) {
        bk_test_sensors(&in, cmd.position, t);
        if (k == 20)
            in.accel = bk_v3(-170.0f, 10.0f, 40.0f);
        if (k >= 40)
            in.accel = bk_v3(0.0f, 0.0f, 0.0f);
        bk_engine_step(&e, &in, 0.02f, &cmd, &s);
        t += 0.02f;
        if (k < 40 && (s.flags & (BK_STATUS_IMU_FAULT | BK_STATUS_BAD_SENSORS)))
            seen_spike++;
        if (k >= 40 + BK_SENSE_ACCEL_ODD_FRAMES - 1 && (s.flags & BK_STATUS_IMU_FAULT) &&
            (s.flags & BK_STATUS_BAD_SENSORS))
            seen_zero++;
    }
    assert_int_equal(seen_spike, 0);
    assert_int_equal(seen_zero, 60 - 40 - BK_SENSE_ACCEL_ODD_FRAMES + 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_impact_is_not_a_fault),
        cmocka_unit_test(test_zeros_are_a_fault),
        cmocka_unit_test(test_implausible_finite_values),
        cmocka_unit_test(test_engine_flags),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
