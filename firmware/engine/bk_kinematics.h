/* bk_kinematics.h - forward kinematics, the coupled leg IK (Graf, Haertl, Roefer, Laue 2009,
 * cited by the paper for section 2), the arm IK, and the centre of mass (equation 7).
 * All in the robot frame of bk_limb.h: hip midpoint, torso axes, metres, radians. */
#ifndef BK_KINEMATICS_H
#define BK_KINEMATICS_H

#include "bk_limb.h"
#include "bk_robot_model.h"

typedef struct {
    bk_vec3 pos;  /* m, robot frame */
    bk_mat3 rot;  /* frame orientation in the robot frame */
} bk_pose;

typedef struct {
    bk_pose sole[2];               /* [BK_FOOT_LEFT], [BK_FOOT_RIGHT]: sole point and frame */
    bk_vec3 hand[2];               /* hand points, left and right */
    bk_vec3 link_com[BK_NUM_LINKS];/* every body's COM, robot frame */
    bk_vec3 com;                   /* whole-body COM, equation 7 */
} bk_fk_result;

/* Forward kinematics from 25 joint angles (LoLA order). Non-finite input angles are treated
 * as 0 (the result stays finite). */
void bk_fk(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], bk_fk_result *out);

/* Equation 7: com = sum(part_i * m_i) / m_total over all bodies, robot frame. */
bk_vec3 bk_com_eq7(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS]);
/* A robot-frame point expressed in a sole frame (for the COM relative to the standing foot). */
bk_vec3 bk_point_in_sole(const bk_pose *sole, bk_vec3 p_robot);

/* Reasons an IK target could not be met exactly (bit flags, per limb). */
enum bk_ik_flags {
    BK_IK_OUT_OF_REACH = 1 << 0,   /* too far (or too close): the leg/arm was clamped */
    BK_IK_JOINT_LIMIT = 1 << 1,    /* a joint hit its limit */
    BK_IK_BAD_INPUT = 1 << 2,      /* NaN or inf in the target: a safe pose was used */
    BK_IK_YAW_RESIDUAL = 1 << 3    /* shared HipYawPitch: this foot's yaw is not exact */
};

typedef struct {
    int flags[4];            /* [0] left leg, [1] right leg, [2] left arm, [3] right arm */
    bk_real yaw_residual_rad;/* kicking (non-master) foot's yaw error from the shared joint */
} bk_ik_report;

#define BK_IK_LIMB_LEFT_LEG 0
#define BK_IK_LIMB_RIGHT_LEG 1
#define BK_IK_LIMB_LEFT_ARM 2
#define BK_IK_LIMB_RIGHT_ARM 3

/* Both legs from two sole poses, with one shared HipYawPitch. yaw_master (enum bk_foot) is
 * the leg whose foot yaw is met exactly (the standing leg); the other foot's remaining yaw
 * error is reported in rep->yaw_residual_rad. Writes the 11 leg joints of q (HipYawPitch and
 * both legs' five others); other entries untouched. Output always finite and inside limits. */
void bk_leg_ik(const bk_robot_model *rm, const bk_pose *left_sole, const bk_pose *right_sole,
               int yaw_master, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep);

/* One arm (enum bk_foot used as the side) from the hand point: writes ShoulderPitch,
 * ShoulderRoll, ElbowYaw, ElbowRoll of that side (WristYaw and Hand untouched). Sets
 * rep->flags[2 + side]. */
void bk_arm_ik(const bk_robot_model *rm, int side, bk_vec3 hand, bk_real q[BK_NUM_JOINTS],
               bk_ik_report *rep);

#endif /* BK_KINEMATICS_H */
