/* bk_cli_joints.c - joint-angle columns for `bezkick-motion sample --joints` (see header). */
#include "bk_cli_joints.h"

#include <string.h>

void bk_cli_joints_header(FILE *f)
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        fprintf(f, ",%s", bk_joint_name(j));
    fputs(",yaw_residual_rad,ik_flags", f);
}

static void write_flags(FILE *f, const bk_ik_report *rep)
{
    static const char *const limb[4] = {"left_leg", "right_leg", "left_arm", "right_arm"};
    static const struct { int bit; const char *name; } reason[] = {
        {BK_IK_OUT_OF_REACH, "reach"}, {BK_IK_JOINT_LIMIT, "limit"},
        {BK_IK_BAD_INPUT, "bad_input"}, {BK_IK_YAW_RESIDUAL, "yaw"}};
    int l, any = 0;
    size_t r;
    fputc(',', f);
    for (l = 0; l < 4; ++l) {
        int first = 1;
        if (rep->flags[l] == 0)
            continue;
        fprintf(f, "%s%s:", any ? " " : "", limb[l]);
        for (r = 0; r < sizeof reason / sizeof reason[0]; ++r)
            if (rep->flags[l] & reason[r].bit) {
                fprintf(f, "%s%s", first ? "" : "+", reason[r].name);
                first = 0;
            }
        any = 1;
    }
    if (!any)
        fputs("ok", f);
}

void bk_cli_joints_row(FILE *f, const bk_robot_model *rm, const bk_vec3 pos[BK_NUM_LIMBS],
                       int stand, double t, int phase, bk_cli_joints_stats *stats)
{
    const int hard = BK_IK_OUT_OF_REACH | BK_IK_JOINT_LIMIT | BK_IK_BAD_INPUT;
    bk_real q[BK_NUM_JOINTS];
    bk_ik_report rep;
    bk_pose sole[2];
    int j, l;
    memset(q, 0, sizeof q);
    memset(&rep, 0, sizeof rep);
    sole[BK_FOOT_LEFT].pos = pos[BK_LIMB_LEFT_FOOT_POS];
    sole[BK_FOOT_LEFT].rot = bk_m3_from_rpy(pos[BK_LIMB_LEFT_FOOT_ROT]);
    sole[BK_FOOT_RIGHT].pos = pos[BK_LIMB_RIGHT_FOOT_POS];
    sole[BK_FOOT_RIGHT].rot = bk_m3_from_rpy(pos[BK_LIMB_RIGHT_FOOT_ROT]);
    bk_leg_ik(rm, &sole[BK_FOOT_LEFT], &sole[BK_FOOT_RIGHT],
              stand == BK_STAND_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT, q, &rep);
    bk_arm_ik(rm, BK_FOOT_LEFT, pos[BK_LIMB_LEFT_HAND_POS], q, &rep);
    bk_arm_ik(rm, BK_FOOT_RIGHT, pos[BK_LIMB_RIGHT_HAND_POS], q, &rep);
    for (j = 0; j < BK_NUM_JOINTS; ++j)
        fprintf(f, ",%.6f", (double)q[j]);
    fprintf(f, ",%.6f", (double)rep.yaw_residual_rad);
    write_flags(f, &rep);
    if (stats == NULL)
        return;
    ++stats->rows;
    for (l = 0; l < 4; ++l)
        if (rep.flags[l] & hard) {
            if (stats->unreachable_rows == 0) {
                stats->first_unreachable_t = t;
                stats->first_unreachable_phase = phase;
            }
            ++stats->unreachable_rows;
            break;
        }
    if ((rep.flags[0] | rep.flags[1]) & BK_IK_YAW_RESIDUAL)
        ++stats->yaw_residual_rows;
}
