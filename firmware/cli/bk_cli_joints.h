/* bk_cli_joints.h - the `bezkick-motion sample --joints` columns: the 25 joint angles the
 * engine's IK gives for one sample of the six limb curves, and the IK's reachability flags. */
#ifndef BK_CLI_JOINTS_H
#define BK_CLI_JOINTS_H

#include <stdio.h>

#include "bk_kinematics.h"

/* Counters over a whole CSV, for the closing note. */
typedef struct {
    long rows;
    long unreachable_rows;  /* a limb OUT_OF_REACH, at a JOINT_LIMIT or BAD_INPUT */
    long yaw_residual_rows; /* the kicking foot's yaw differs (shared HipYawPitch) */
    double first_unreachable_t;
    int first_unreachable_phase;
} bk_cli_joints_stats;

/* ",HeadYaw,...,RHand,yaw_residual_rad,ik_flags" (LoLA names). */
void bk_cli_joints_header(FILE *f);
/* The columns for one sample: feet as sole poses (position + rpy rotation), hands as hand
 * points; yaw_master = the phase's standing foot (left when both). Joints the IK does not set
 * (head, wrists, hands) are 0. ik_flags is "ok" or, per limb with a flag,
 * limb:reason+reason... separated by spaces (reasons: reach, limit, bad_input, yaw). */
void bk_cli_joints_row(FILE *f, const bk_robot_model *rm, const bk_vec3 pos[BK_NUM_LIMBS],
                       int stand, double t, int phase, bk_cli_joints_stats *stats);

#endif /* BK_CLI_JOINTS_H */
