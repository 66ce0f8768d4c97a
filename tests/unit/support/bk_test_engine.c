/* bk_test_engine.c - engine test helpers (bk_test_engine.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_motion_loader.h"
#include "bk_test_engine.h"

void bk_test_sensors(bk_sensors *s, const bk_real q[BK_NUM_JOINTS], bk_real time_s)
{
    int j;
    memset(s, 0, sizeof *s);
    s->time_s = time_s;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        s->joints[j] = q[j];
    s->accel = bk_v3(0.0f, 0.0f, 9.81f);
    for (j = 0; j < 8; ++j)
        s->fsr[j] = 0.66f;
}

void bk_test_assert_command_safe(const bk_joint_command *c)
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        assert_true(isfinite(c->position[j]));
        assert_true(c->position[j] >= bk_robot_nao_v5.joint_min[j]);
        assert_true(c->position[j] <= bk_robot_nao_v5.joint_max[j]);
        assert_true(c->stiffness[j] >= 0.0f && c->stiffness[j] <= 1.0f);
    }
}

void bk_test_load_kick(bk_motion *m)
{
    char err[256];
    if (bk_motion_load_file(BK_TEST_KICK_PATH, m, err, sizeof err) != 0) {
        fprintf(stderr, "cannot load %s: %s\n", BK_TEST_KICK_PATH, err);
        fail();
    }
}

void bk_test_mirror_joints(const bk_real in[BK_NUM_JOINTS], bk_real out[BK_NUM_JOINTS])
{
    /* (left, right, sign) */
    static const int pairs[][3] = {
        {BK_J_L_SHOULDER_PITCH, BK_J_R_SHOULDER_PITCH, 1}, {BK_J_L_SHOULDER_ROLL, BK_J_R_SHOULDER_ROLL, -1},
        {BK_J_L_ELBOW_YAW, BK_J_R_ELBOW_YAW, -1},          {BK_J_L_ELBOW_ROLL, BK_J_R_ELBOW_ROLL, -1},
        {BK_J_L_WRIST_YAW, BK_J_R_WRIST_YAW, -1},          {BK_J_L_HIP_ROLL, BK_J_R_HIP_ROLL, -1},
        {BK_J_L_HIP_PITCH, BK_J_R_HIP_PITCH, 1},           {BK_J_L_KNEE_PITCH, BK_J_R_KNEE_PITCH, 1},
        {BK_J_L_ANKLE_PITCH, BK_J_R_ANKLE_PITCH, 1},       {BK_J_L_ANKLE_ROLL, BK_J_R_ANKLE_ROLL, -1},
        {BK_J_L_HAND, BK_J_R_HAND, 1}};
    size_t i;
    out[BK_J_HEAD_YAW] = -in[BK_J_HEAD_YAW];
    out[BK_J_HEAD_PITCH] = in[BK_J_HEAD_PITCH];
    out[BK_J_HIP_YAW_PITCH] = in[BK_J_HIP_YAW_PITCH];
    for (i = 0; i < sizeof pairs / sizeof pairs[0]; ++i) {
        out[pairs[i][0]] = (float)pairs[i][2] * in[pairs[i][1]];
        out[pairs[i][1]] = (float)pairs[i][2] * in[pairs[i][0]];
    }
}

void bk_test_request(bk_kick_request *r, const bk_motion *m, int foot)
{
    memset(r, 0, sizeof *r);
    r->motion = m;
    r->kicking_foot = foot;
}

void bk_test_run_ideal(bk_engine *e, int n, bk_real *t, bk_joint_command *cmd,
                       bk_engine_status *st)
{
    int i;
    for (i = 0; i < n; ++i) {
        bk_sensors s;
        bk_test_sensors(&s, cmd->position, *t);
        bk_engine_step(e, &s, BK_FRAME_DT_S, cmd, st);
        *t += BK_FRAME_DT_S;
    }
}

void bk_test_servo_init(bk_test_servo *sv, const bk_real q[BK_NUM_JOINTS])
{
    memcpy(sv->meas, q, sizeof sv->meas);
    memcpy(sv->prev_cmd, q, sizeof sv->prev_cmd);
}

void bk_test_servo_step(bk_test_servo *sv, const bk_real cmd[BK_NUM_JOINTS])
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        sv->meas[j] += 0.5f * (sv->prev_cmd[j] - sv->meas[j]);
        sv->prev_cmd[j] = cmd[j];
    }
}

void bk_test_step_lagging(bk_engine *e, bk_test_servo *sv, bk_real *t, bk_joint_command *cmd,
                          bk_engine_status *st)
{
    bk_sensors s;
    bk_test_sensors(&s, sv->meas, *t);
    bk_engine_step(e, &s, BK_FRAME_DT_S, cmd, st);
    bk_test_servo_step(sv, cmd->position);
    *t += BK_FRAME_DT_S;
}
