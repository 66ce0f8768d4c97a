/* test_engine_sensors.c - bad sensor frames (NaN, inf, out of range, NULL, joints far from
 * the last command) while standing and while kicking: the output stays finite and inside the
 * limits, BK_STATUS_BAD_SENSORS is set, the frame is counted and its values are not used; a
 * deviation that lasts is accepted; bad dt values. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_test_engine.h"

static bk_motion g_kick;

static int setup(void **st)
{
    (void)st;
    bk_test_load_kick(&g_kick);
    return 0;
}

enum { BAD_NAN_JOINT, BAD_INF_GYRO, BAD_JOINT_RANGE, BAD_ACCEL, BAD_FSR, BAD_TILT, BAD_TIME,
       BAD_FAR, BAD_NULL, BAD_KINDS };

static void corrupt(bk_sensors *s, int kind, int frame)
{
    switch (kind) {
    case BAD_NAN_JOINT: s->joints[frame % BK_NUM_JOINTS] = NAN; break;
    case BAD_INF_GYRO: s->gyro.y = (frame & 1) ? INFINITY : -INFINITY; break;
    case BAD_JOINT_RANGE: s->joints[BK_J_L_KNEE_PITCH] = 3.0f; break;
    case BAD_ACCEL: s->accel.z = NAN; break;
    case BAD_FSR: s->fsr[3] = 1e9f; break;
    case BAD_TILT: s->torso_pitch = 7.0f; break;
    case BAD_TIME: s->time_s = INFINITY; break;
    case BAD_FAR: s->joints[BK_J_R_HIP_PITCH] += 1.0f; s->joints[BK_J_R_HIP_PITCH] =
                  fminf(s->joints[BK_J_R_HIP_PITCH], bk_robot_nao_v5.joint_max[BK_J_R_HIP_PITCH]);
                  s->joints[BK_J_R_KNEE_PITCH] += 1.0f; break;
    default: break;
    }
}

/* Kick with every kind of bad frame interleaved (every third frame). */
static void test_bad_frames_during_kick(void **state)
{
    int kind;
    (void)state;
    for (kind = 0; kind < BAD_KINDS; ++kind) {
        bk_engine e;
        bk_joint_command cmd;
        bk_engine_status st;
        bk_kick_request req;
        bk_real good[BK_NUM_JOINTS];
        uint32_t bad = 0;
        int frame;
        bk_engine_init(&e, &bk_robot_nao_v5);
        memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
        bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
        req.com_balance = req.gyro_balance = 1;
        for (frame = 0; frame < 220; ++frame) {
            bk_sensors s;
            int corrupt_now = frame % 3 == 1;
            if (frame == 20)
                assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
            bk_test_sensors(&s, cmd.position, 0.02f * (float)frame);
            if (corrupt_now) {
                memcpy(good, e.meas_joints, sizeof good);
                corrupt(&s, kind, frame);
            }
            bk_engine_step(&e, kind == BAD_NULL && corrupt_now ? NULL : &s, BK_FRAME_DT_S, &cmd, &st);
            bk_test_assert_command_safe(&cmd);
            if (corrupt_now) {
                bad++;
                assert_true(st.flags & BK_STATUS_BAD_SENSORS);
                /* The last good estimate is kept. */
                assert_memory_equal(e.meas_joints, good, sizeof good);
            } else {
                assert_false(st.flags & BK_STATUS_BAD_SENSORS);
            }
            assert_int_equal(st.bad_sensor_frames, bad);
        }
        assert_int_equal(e.state, BK_ENGINE_STAND); /* the kick ran to its end */
    }
}

/* A frame of garbage before any good frame: the stand pose, safe. */
static void test_bad_first_frames(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_sensors s;
    int i;
    (void)state;
    bk_engine_init(&e, &bk_robot_nao_v5);
    memset(&s, 0xff, sizeof s); /* all NaN */
    for (i = 0; i < 5; ++i) {
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        assert_true(st.flags & BK_STATUS_BAD_SENSORS);
        assert_int_equal(st.bad_sensor_frames, (uint32_t)(i + 1));
    }
    assert_false(e.have_meas);
}

/* Joints far from the command for a few frames are rejected; a deviation that lasts (the
 * robot is held or pushed) is accepted after BK_SENSOR_RESYNC_FRAMES frames. */
static void test_far_joints_resync(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_real t = 0.0f, held;
    int i, accepted_at = -1;
    (void)state;
    bk_engine_init(&e, &bk_robot_nao_v5);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
    bk_test_run_ideal(&e, 30, &t, &cmd, &st);
    held = cmd.position[BK_J_L_SHOULDER_PITCH] - 1.2f;
    for (i = 0; i < 10; ++i) {
        bk_sensors s;
        bk_test_sensors(&s, cmd.position, t);
        s.joints[BK_J_L_SHOULDER_PITCH] = held;
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        if (!(st.flags & BK_STATUS_BAD_SENSORS) && accepted_at < 0)
            accepted_at = i;
    }
    printf("  a lasting 1.2 rad deviation was accepted at its frame %d\n", accepted_at + 1);
    assert_int_equal(accepted_at, 4); /* frames 1-4 rejected, the 5th accepted */
    assert_float_equal(e.meas_joints[BK_J_L_SHOULDER_PITCH], held, 1e-6);
}

static void test_bad_dt(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_kick_request req;
    bk_sensors s;
    const float dts[] = {NAN, INFINITY, -0.02f, 0.0f, 1e-9f, 5.0f, 1e30f};
    size_t i;
    (void)state;
    bk_engine_init(&e, &bk_robot_nao_v5);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
    bk_test_request(&req, &g_kick, BK_FOOT_LEFT);
    req.com_balance = req.gyro_balance = 1;
    assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
    for (i = 0; i < sizeof dts / sizeof dts[0]; ++i) {
        bk_test_sensors(&s, cmd.position, 0.0f);
        bk_engine_step(&e, &s, dts[i], &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        assert_true(isfinite(st.phase_time_s) && isfinite(st.motion_time_s));
        /* At most 0.1 s per frame, whatever dt said. */
        assert_true(st.motion_time_s <= 0.1f * (float)(i + 1) + 1e-5f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bad_frames_during_kick),
        cmocka_unit_test(test_bad_first_frames),
        cmocka_unit_test(test_far_joints_resync),
        cmocka_unit_test(test_bad_dt),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
