/* test_engine_fall.c - falls are seen and said (bk_fall_detect.h, issue 19): a torso tilt
 * beyond the falling angle ends the running kick (abort reason FELL, never DONE), the status
 * carries the fallen flag and state, the joints are held at the lowered stiffness of the
 * protection policy (lower once down), no kick starts from the ground, and the robot is up
 * again only after a second upright. One glitched frame or a broken IMU is not a fall. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_engine.h"
#include "bk_fall_detect.h"
#include "bk_test_engine.h"

static bk_motion g_kick;

static int setup(void **state)
{
    (void)state;
    bk_test_load_kick(&g_kick);
    return 0;
}

/* One frame with ideal servos (the joints echo the last command) and the given torso angles. */
static void step_tilted(bk_engine *e, bk_real *t, bk_real roll, bk_real pitch,
                        bk_joint_command *cmd, bk_engine_status *st)
{
    bk_sensors s;
    bk_test_sensors(&s, e->have_cmd ? e->last_cmd.position : e->meas_joints, *t);
    s.torso_roll = roll;
    s.torso_pitch = pitch;
    bk_engine_step(e, &s, BK_FRAME_DT_S, cmd, st);
    *t += BK_FRAME_DT_S;
}

static void start_kick(bk_engine *e, bk_real *t, bk_joint_command *cmd, bk_engine_status *st)
{
    bk_kick_request r;
    memset(cmd, 0, sizeof *cmd);
    memcpy(cmd->position, e->meas_joints, sizeof cmd->position);
    bk_test_run_ideal(e, 30, t, cmd, st);
    bk_test_request(&r, &g_kick, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(e, &r), BK_START_OK);
}

static void test_fall_aborts_the_kick_and_protects(void **state)
{
    static bk_engine e;
    bk_joint_command cmd, held;
    bk_engine_status st;
    bk_kick_request r;
    bk_real t = 0.0f;
    int i, j, saw_done = 0;
    (void)state;
    bk_engine_init(&e, NULL);
    start_kick(&e, &t, &cmd, &st);
    for (i = 0; i < 20; ++i) {
        step_tilted(&e, &t, 0.0f, 0.05f, &cmd, &st);
        assert_int_equal(st.state, BK_ENGINE_RUNNING);
        assert_int_equal(st.fall_state, BK_FALL_UP);
        assert_false(st.flags & BK_STATUS_FALLEN);
    }
    /* Tipping forward: 0.7 rad (beyond the falling angle). Confirmed after 3 frames. */
    for (i = 0; i < BK_FALL_CONFIRM_FRAMES; ++i) {
        step_tilted(&e, &t, 0.1f, 0.7f, &cmd, &st);
        saw_done |= st.state == BK_ENGINE_DONE;
    }
    assert_int_equal(st.state, BK_ENGINE_STAND);
    assert_int_equal(st.fall_state, BK_FALL_FALLING);
    assert_int_equal(st.abort_reason, BK_ABORT_FELL);
    assert_true(st.flags & BK_STATUS_FALLEN);
    assert_int_equal(st.falls, 1u);
    held = cmd;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        assert_true(cmd.stiffness[j] <= (float)BK_FALL_STIFFNESS_FALLING + 1e-6f);
    /* Lying: stiffness lower still, the joints held where they were, never DONE. */
    for (i = 0; i < 40; ++i) {
        step_tilted(&e, &t, 0.0f, 1.5f, &cmd, &st);
        saw_done |= st.state == BK_ENGINE_DONE;
        bk_test_assert_command_safe(&cmd);
    }
    assert_false(saw_done);
    assert_int_equal(st.fall_state, BK_FALL_DOWN);
    assert_true(st.flags & BK_STATUS_FALLEN);
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        assert_true(cmd.stiffness[j] <= (float)BK_FALL_STIFFNESS_DOWN + 1e-6f);
        assert_true(fabsf(cmd.position[j] - held.position[j]) < 1e-6f);
    }
    /* No kick from the ground; the state is kept. */
    bk_test_request(&r, &g_kick, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &r), BK_START_FALLEN);
    step_tilted(&e, &t, 0.0f, 1.5f, &cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_STAND);
    assert_true(st.flags & BK_STATUS_REQUEST_REJECTED);
    /* Put upright: still "down" until a second has passed, then up and kicking again. */
    for (i = 0; i < BK_FALL_UP_FRAMES - 1; ++i) {
        step_tilted(&e, &t, 0.0f, 0.02f, &cmd, &st);
        assert_int_not_equal(st.fall_state, BK_FALL_UP);
    }
    step_tilted(&e, &t, 0.0f, 0.02f, &cmd, &st);
    assert_int_equal(st.fall_state, BK_FALL_UP);
    assert_false(st.flags & BK_STATUS_FALLEN);
    assert_int_equal(st.abort_reason, BK_ABORT_FELL); /* kept until the next accepted request */
    step_tilted(&e, &t, 0.0f, 0.02f, &cmd, &st);
    /* The legs are stiff again (the stand behaviour's own stiffness). */
    for (j = BK_J_HIP_YAW_PITCH; j <= BK_J_R_ANKLE_ROLL; ++j)
        assert_true(cmd.stiffness[j] > (float)BK_FALL_STIFFNESS_FALLING);
    assert_int_equal(bk_engine_start(&e, &r), BK_START_OK);
    step_tilted(&e, &t, 0.0f, 0.02f, &cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_RUNNING);
    assert_int_equal(st.abort_reason, BK_ABORT_NONE);
}

static void test_a_kick_that_stays_up_is_done(void **state)
{
    static bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_real t = 0.0f;
    int i, done = 0;
    (void)state;
    bk_engine_init(&e, NULL);
    start_kick(&e, &t, &cmd, &st);
    /* A kick leans the torso by well under the falling angle: 0.3 rad all through. */
    for (i = 0; i < 1000 && !done; ++i) {
        step_tilted(&e, &t, 0.3f * (i & 1 ? 1.0f : -1.0f), 0.3f, &cmd, &st);
        done = st.state == BK_ENGINE_DONE;
        assert_false(st.flags & BK_STATUS_FALLEN);
    }
    assert_true(done);
    assert_int_equal(st.abort_reason, BK_ABORT_NONE);
    assert_int_equal(st.falls, 0u);
}

static void test_glitches_and_a_broken_imu_are_not_falls(void **state)
{
    static bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_real t = 0.0f;
    int i;
    (void)state;
    bk_engine_init(&e, NULL);
    start_kick(&e, &t, &cmd, &st);
    /* Two frames far over (an impact's spike), then upright: the kick runs on. */
    for (i = 0; i < BK_FALL_CONFIRM_FRAMES - 1; ++i)
        step_tilted(&e, &t, 0.0f, 1.5f, &cmd, &st);
    step_tilted(&e, &t, 0.0f, 0.0f, &cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_RUNNING);
    assert_int_equal(st.fall_state, BK_FALL_UP);
    /* A broken IMU (NaN angles: IMU_FAULT) neither starts a fall nor is a fall. */
    for (i = 0; i < 10; ++i)
        step_tilted(&e, &t, NAN, NAN, &cmd, &st);
    assert_true(st.flags & BK_STATUS_IMU_FAULT);
    assert_false(st.flags & BK_STATUS_FALLEN);
    assert_int_equal(st.state, BK_ENGINE_RUNNING);
}

static void test_detector_alone(void **state)
{
    bk_fall_detect f;
    int i;
    (void)state;
    bk_fall_detect_init(&f);
    /* Roll and pitch combine: 0.45 and 0.45 rad is a 0.63 rad tilt. */
    for (i = 0; i < BK_FALL_CONFIRM_FRAMES; ++i)
        (void)bk_fall_detect_update(&f, 1, 0.45f, 0.45f);
    assert_int_equal(f.state, BK_FALL_FALLING);
    assert_true(fabsf(f.tilt_rad - acosf(cosf(0.45f) * cosf(0.45f))) < 1e-4f);
    /* Straight to DOWN from UP when the robot is found lying (e.g. at start-up). */
    bk_fall_detect_init(&f);
    for (i = 0; i < BK_FALL_CONFIRM_FRAMES; ++i)
        (void)bk_fall_detect_update(&f, 1, 1.57f, 0.0f);
    assert_int_equal(f.state, BK_FALL_DOWN);
    /* Unusable frames keep the state and break the upright count. */
    for (i = 0; i < BK_FALL_UP_FRAMES - 1; ++i)
        (void)bk_fall_detect_update(&f, 1, 0.0f, 0.0f);
    (void)bk_fall_detect_update(&f, 0, 0.0f, 0.0f);
    (void)bk_fall_detect_update(&f, 1, 0.0f, 0.0f);
    assert_int_equal(f.state, BK_FALL_DOWN);
    assert_true(bk_fall_stiffness(BK_FALL_DOWN) < bk_fall_stiffness(BK_FALL_FALLING));
    assert_true(bk_fall_stiffness(BK_FALL_UP) == 1.0f);
    assert_int_equal(bk_fall_detect_update(NULL, 1, 1.0f, 1.0f), BK_FALL_UP);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fall_aborts_the_kick_and_protects),
        cmocka_unit_test(test_a_kick_that_stays_up_is_done),
        cmocka_unit_test(test_glitches_and_a_broken_imu_are_not_falls),
        cmocka_unit_test(test_detector_alone),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
