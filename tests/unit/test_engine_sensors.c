/* test_engine_sensors.c - bad sensor values (NaN, inf, out of range, NULL, joints far from
 * the last command) while standing and while kicking, judged per sensor: the output stays
 * finite and inside the limits, the fault kind's flag and BK_STATUS_BAD_SENSORS are set, the
 * frame is counted, the bad value is not used and the good ones are; a held deviation is
 * flagged every frame (no resync pattern); bad dt values. */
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

/* The flag each corruption must raise (per sensor: bk_sensor_health.h). */
static uint32_t expected_flag(int kind)
{
    switch (kind) {
    case BAD_NAN_JOINT: case BAD_JOINT_RANGE: case BAD_FAR: return BK_STATUS_JOINT_FAULT;
    case BAD_INF_GYRO: return BK_STATUS_GYRO_FAULT;
    case BAD_ACCEL: case BAD_TILT: return BK_STATUS_IMU_FAULT;
    case BAD_FSR: return BK_STATUS_FSR_FAULT;
    default: return BK_STATUS_BAD_SENSORS;
    }
}

/* Kick with every kind of bad frame interleaved (every third frame): the bad value is not
 * used, its kind is flagged, every other sensor of the frame still is used. */
static void test_bad_frames_during_kick(void **state)
{
    int kind;
    (void)state;
    for (kind = 0; kind < BAD_KINDS; ++kind) {
        bk_engine e;
        bk_joint_command cmd;
        bk_engine_status st;
        bk_kick_request req;
        uint32_t bad = 0;
        int frame;
        bk_engine_init(&e, &bk_robot_nao_v5);
        memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
        bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
        req.com_balance = req.gyro_balance = 1;
        for (frame = 0; frame < 220; ++frame) {
            bk_sensors s;
            bk_vec3 gyro_before = e.meas_gyro;
            int corrupt_now = frame % 3 == 1, j;
            if (frame == 20)
                assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
            bk_test_sensors(&s, cmd.position, 0.02f * (float)frame);
            s.gyro = bk_v3(0.01f * (float)(frame % 7), -0.005f * (float)(frame % 5), 0.0f);
            /* A marker on a good joint: it must arrive even when another sensor is bad. */
            s.joints[BK_J_HEAD_YAW] = cmd.position[BK_J_HEAD_YAW] + 0.001f * (float)(frame % 3);
            if (corrupt_now)
                corrupt(&s, kind, frame);
            bk_engine_step(&e, kind == BAD_NULL && corrupt_now ? NULL : &s, BK_FRAME_DT_S, &cmd, &st);
            bk_test_assert_command_safe(&cmd);
            for (j = 0; j < BK_NUM_JOINTS; ++j)
                assert_true(isfinite(e.meas_joints[j]) &&
                            fabsf(e.meas_joints[j] - e.last_cmd.position[j]) < 0.5f);
            if (corrupt_now) {
                bad++;
                if (!(st.flags & expected_flag(kind)))
                    printf("  kind %d frame %d flags 0x%x\n", kind, frame, (unsigned)st.flags);
                assert_true(st.flags & BK_STATUS_BAD_SENSORS);
                assert_true(st.flags & expected_flag(kind));
                if (kind == BAD_INF_GYRO)
                    assert_memory_equal(&e.meas_gyro, &gyro_before, sizeof gyro_before);
                if (kind != BAD_NULL && kind != BAD_TIME && kind != BAD_NAN_JOINT)
                    assert_float_equal(e.meas_joints[BK_J_HEAD_YAW], s.joints[BK_J_HEAD_YAW], 1e-7);
            } else if (kind != BAD_FAR) {
                /* (a joint knocked 1 rad off jumps back the next frame: a fault too; a gyro
                 * stays distrusted for a few frames, GYRO_FAULT without a bad value) */
                if (st.flags & BK_STATUS_BAD_SENSORS)
                    printf("  good frame: kind %d frame %d flags 0x%x\n", kind, frame, (unsigned)st.flags);
                assert_false(st.flags & BK_STATUS_BAD_SENSORS);
            }
            if (kind == BAD_INF_GYRO && corrupt_now)
                assert_float_equal(st.gyro_offset[0], 0.0f, 0.05f);
            if (kind == BAD_INF_GYRO && frame >= 1)
                assert_true(st.flags & BK_STATUS_GYRO_FAULT); /* never trusted again in between */
            if (kind == BAD_FAR)
                assert_true(st.bad_sensor_frames >= bad);
            else
                assert_int_equal(st.bad_sensor_frames, bad);
        }
        assert_int_equal(e.state, BK_ENGINE_STAND); /* the kick ran to its end */
    }
}

/* A frame of garbage before any good frame: the stand pose, safe, nothing driven. */
static void test_bad_first_frames(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_sensors s;
    int i, j;
    (void)state;
    bk_engine_init(&e, &bk_robot_nao_v5);
    memset(&s, 0xff, sizeof s); /* all NaN */
    for (i = 0; i < 5; ++i) {
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        assert_true(st.flags & BK_STATUS_BAD_SENSORS);
        assert_true(st.flags & BK_STATUS_SAFE_START);
        assert_int_equal(st.bad_sensor_frames, (uint32_t)(i + 1));
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            assert_float_equal(cmd.stiffness[j], 0.0f, 0.0f); /* position unknown: limp */
    }
    assert_false(e.have_meas);
}

/* A joint held far from its command (the robot is held, or its encoder is off): flagged
 * every frame it lasts - no every-5th-frame resync - its reading kept as the measurement,
 * the command standing in for it in the COM estimate; it ends the frame it ends. */
static void test_held_joint_deviation(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_real t = 0.0f, held;
    int i;
    (void)state;
    bk_engine_init(&e, &bk_robot_nao_v5);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
    bk_test_run_ideal(&e, 30, &t, &cmd, &st);
    held = cmd.position[BK_J_L_SHOULDER_PITCH] - 1.2f;
    for (i = 0; i < 20; ++i) {
        bk_sensors s;
        bk_test_sensors(&s, cmd.position, t);
        s.joints[BK_J_L_SHOULDER_PITCH] = held;
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
        bk_test_assert_command_safe(&cmd);
        if (i == 0) {
            assert_true(st.flags & BK_STATUS_JOINT_FAULT); /* a 1.2 rad jump in 20 ms */
        } else {
            assert_true(st.flags & BK_STATUS_JOINT_DEVIATION);
            assert_false(st.flags & BK_STATUS_BAD_SENSORS);
            assert_float_equal(e.meas_joints[BK_J_L_SHOULDER_PITCH], held, 1e-6);
            assert_float_equal(e.sense.com_joints[BK_J_L_SHOULDER_PITCH],
                               e.cmd_hist[1][BK_J_L_SHOULDER_PITCH], 1e-6);
        }
    }
    assert_int_equal(st.joint_deviation_frames, 19);
    bk_test_run_ideal(&e, 1, &t, &cmd, &st); /* back by 1.2 rad: one more jump */
    assert_true(st.flags & BK_STATUS_JOINT_FAULT);
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_false(st.flags & (BK_STATUS_JOINT_DEVIATION | BK_STATUS_JOINT_FAULT));
}

/* Issue 22: a joint that moves fast across lost frames (the robot clock says 60 ms passed,
 * the step's dt is one 20 ms cycle) is not an encoder fault; a 1.2 rad jump across the same
 * gap still is. Before, the bound used only dt x frames received: 20 % packet loss raised
 * JOINT_FAULT with no encoder fault (2 of 10 SIL kicks here, 5 of 10 in the issue). */
static void test_fast_joint_across_lost_frames(void **state)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    const int j = BK_J_R_KNEE_PITCH;
    const bk_real v = rm->joint_max_speed[j];
    bk_sensor_health h;
    bk_sensor_frame f;
    bk_real q0[BK_NUM_JOINTS];
    uint32_t faults;
    int k;
    (void)state;
    for (k = 0; k < BK_NUM_JOINTS; ++k)
        q0[k] = 0.5f * (rm->joint_min[k] + rm->joint_max[k]);
    bk_sensor_health_init(&h, q0);
    memset(&f, 0, sizeof f);
    memcpy(f.joints, q0, sizeof f.joints);
    f.accel.z = 9.81f;
    for (k = 0; k < 8; ++k)
        f.fsr[k] = 0.6f;
    f.time_s = 1.0f;
    faults = bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    assert_false(faults & BK_SENSE_JOINT_FAULT);
    f.time_s = 1.02f;
    faults = bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    assert_false(faults & BK_SENSE_JOINT_FAULT);
    /* two frames lost: 60 ms at 1.5 x the no-load speed (0.09 v rad; the old bound was
     * 2 v x 20 ms = 0.04 v) */
    assert_true(0.09f * v > BK_SENSE_JUMP_MIN_RAD);
    f.time_s = 1.08f;
    f.joints[j] = q0[j] + 0.09f * v;
    faults = bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    assert_false(faults & BK_SENSE_JOINT_FAULT);
    assert_float_equal(h.joints[j], f.joints[j], 1e-6);
    /* a real jump across a lost frame: still a fault, and not used */
    f.time_s = 1.14f;
    f.joints[j] = q0[j] + 0.09f * v - 1.2f;
    faults = bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    assert_true(faults & BK_SENSE_JOINT_FAULT);
    /* the allowance is bounded: a 10 s gap (a stall) adds only BK_SENSE_JUMP_MAX_GAP_S */
    bk_sensor_health_init(&h, q0);
    f.joints[j] = q0[j];
    f.time_s = 1.0f;
    (void)bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    f.time_s = 11.0f;
    f.joints[j] = q0[j] + 2.0f * v * (BK_FRAME_DT_S + BK_SENSE_JUMP_MAX_GAP_S) + 0.05f;
    faults = bk_sensor_health_update(&h, rm, &f, NULL, 0, BK_FRAME_DT_S);
    assert_true(faults & BK_SENSE_JOINT_FAULT);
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
        cmocka_unit_test(test_held_joint_deviation),
        cmocka_unit_test(test_fast_joint_across_lost_frames),
        cmocka_unit_test(test_bad_dt),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
