/* test_sensor_joints.c - bk_sensor_health's joint rules on the frame where every joint passes
 * (issue 25: such a frame takes a branch-free test over all joints and plain stores instead of
 * the per-joint rules). Two health states see the same readings; in the second one extra joint
 * reads an implausible value every frame, so it always runs the per-joint rules. Every other
 * joint's state (estimate, COM joint, filter, last reading, its age) must come out bit for bit
 * the same in both, frame after frame, while the readings move, lag the commands and jump. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_sensor_health.h"
#include "bk_test_engine.h"

#define ODD_JOINT (BK_NUM_JOINTS - 1) /* the joint that reads garbage in the second state */

static void frame_of(bk_sensor_frame *f, const bk_real q[BK_NUM_JOINTS], bk_real t)
{
    bk_sensors s;
    int j;
    bk_test_sensors(&s, q, t);
    f->time_s = s.time_s;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        f->joints[j] = s.joints[j];
    f->gyro = s.gyro;
    f->accel = bk_v3(0.1f, -0.2f, 9.81f);
    f->torso_roll = s.torso_roll;
    f->torso_pitch = s.torso_pitch;
    for (j = 0; j < 8; ++j)
        f->fsr[j] = s.fsr[j];
}

static void same_joint_state(const bk_sensor_health *a, const bk_sensor_health *b, int frame)
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        if (j == ODD_JOINT)
            continue;
        if (memcmp(&a->joints[j], &b->joints[j], sizeof(bk_real)) != 0 ||
            memcmp(&a->com_joints[j], &b->com_joints[j], sizeof(bk_real)) != 0 ||
            memcmp(&a->filtered[j], &b->filtered[j], sizeof(bk_real)) != 0 ||
            memcmp(&a->last_raw[j], &b->last_raw[j], sizeof(bk_real)) != 0 || a->raw_age[j] != b->raw_age[j])
            fail_msg("frame %d joint %d: %a/%a %a/%a %a/%a %a/%a %d/%d", frame, j, (double)a->joints[j],
                     (double)b->joints[j], (double)a->com_joints[j], (double)b->com_joints[j],
                     (double)a->filtered[j], (double)b->filtered[j], (double)a->last_raw[j],
                     (double)b->last_raw[j], a->raw_age[j], b->raw_age[j]);
    }
    assert_int_equal(a->joint_known & ~(1u << ODD_JOINT), b->joint_known & ~(1u << ODD_JOINT));
    assert_int_equal(a->joint_bad & ~(1u << ODD_JOINT), b->joint_bad & ~(1u << ODD_JOINT));
}

static void test_all_pass_frames_match_the_per_joint_rules(void **st)
{
    bk_engine e;
    bk_sensor_health h1, h2;
    bk_real q0[BK_NUM_JOINTS], cmd[BK_SENSE_CMD_HISTORY][BK_NUM_JOINTS];
    int frame, j, k, fast_frames = 0;
    (void)st;
    bk_engine_init(&e, NULL);
    memcpy(q0, e.meas_joints, sizeof q0);
    bk_sensor_health_init(&h1, q0);
    bk_sensor_health_init(&h2, q0);
    for (k = 0; k < BK_SENSE_CMD_HISTORY; ++k)
        memcpy(cmd[k], q0, sizeof q0);
    for (frame = 0; frame < 120; ++frame) {
        bk_real q[BK_NUM_JOINTS], t = 0.02f * (bk_real)frame;
        bk_sensor_frame f1, f2;
        uint32_t r1, r2;
        /* Commands move each joint smoothly; the readings follow them by 0.01-0.05 rad
         * (a servo's lag), with a 0.12 rad step (within its jump bound, beyond the 0.1 floor)
         * at frame 40 and a 0.2 rad lag (beyond the deviation) at frames 70-74 on joint 3. */
        memmove(cmd[1], cmd[0], sizeof cmd[0] * (BK_SENSE_CMD_HISTORY - 1));
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            cmd[0][j] = q0[j] + 0.05f * sinf(0.1f * (bk_real)frame + 0.3f * (bk_real)j);
            q[j] = cmd[0][j] - 0.01f * (bk_real)(1 + j % 5);
        }
        if (frame == 40)
            q[7] += 0.12f;
        if (frame >= 70 && frame < 75)
            q[3] -= 0.2f;
        frame_of(&f1, q, t);
        f2 = f1;
        f2.joints[ODD_JOINT] = 100.0f; /* implausible: the second state never takes the fast way */
        r1 = bk_sensor_health_update(&h1, &bk_robot_nao_v5, &f1, (const bk_real(*)[BK_NUM_JOINTS])cmd,
                                     BK_SENSE_CMD_HISTORY, 0.02f);
        r2 = bk_sensor_health_update(&h2, &bk_robot_nao_v5, &f2, (const bk_real(*)[BK_NUM_JOINTS])cmd,
                                     BK_SENSE_CMD_HISTORY, 0.02f);
        assert_true(r2 & BK_SENSE_JOINT_FAULT);
        same_joint_state(&h1, &h2, frame);
        if (!(r1 & (BK_SENSE_JOINT_FAULT | BK_SENSE_JOINT_DEVIATION)))
            ++fast_frames;
        /* the joint rules' verdicts of the lagging frames: a deviation, and nothing else */
        if (frame >= 72 && frame < 75)
            assert_true(r1 & BK_SENSE_JOINT_DEVIATION);
        if (frame == 40)
            assert_false(r1 & BK_SENSE_JOINT_FAULT);
    }
    assert_true(fast_frames > 100); /* most frames were all-pass ones */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_pass_frames_match_the_per_joint_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
