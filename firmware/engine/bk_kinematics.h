/* bk_kinematics.h - forward kinematics, the coupled leg IK (Graf, Haertl, Roefer, Laue 2009,
 * cited by the paper for section 2), the arm IK, and the centre of mass (equation 7).
 *
 * Robot frame (every input and output here): origin at the hip midpoint, the point halfway
 * between the two HipYawPitch joint origins, which is HipOffsetZ (85 mm) below the Aldebaran
 * torso origin; axes of the torso: x forward, y left, z up. Metres, radians.
 *
 * Sole point: the ankle (the crossing of the AnklePitch and AnkleRoll axes) moved FootHeight
 * (45.19 mm, V3.3 and later) along the foot's own -z. The sole frame has the ankle-roll link's
 * orientation (the URDF's l_ankle/r_ankle; parallel to the torso in the zero posture). Note the
 * URDF's l_sole/r_sole frames sit 45.11 mm below the ankle (the V3.2 foot height): our sole
 * point is 0.08 mm lower than theirs, on purpose, everywhere (IK, FK, oracle).
 * Straight legs, zero posture: soles at (0, +/-50, -248.09) mm.
 *
 * Hand point: HandOffsetX (57.75 mm) beyond the WristYaw joint along the wrist's x axis, i.e.
 * the LHand/RHand joint origin of the URDF without its HandOffsetZ (12.31 mm) drop. Keeping it on
 * the WristYaw axis makes it independent of WristYaw, so four arm joints place it.
 *
 * Mass model: the torso plus the 24 bodies of bk_link, URDF masses and COMs (bk_robot_model.h). */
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
 * as 0 (the result stays finite); angles outside the limits are used as given (measured
 * joints). Returns 0, or -1 (out untouched) when an argument is NULL. */
int bk_fk(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], bk_fk_result *out);
/* The sole poses of bk_fk only (the legs; the same numbers), for the per-frame feet check
 * (bk_swing_clearance.c). Returns 0, or -1 for a NULL argument. */
int bk_fk_soles(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], bk_pose sole[2]);
/* The four corners of foot f's sole outline (robot model: sole_front / sole_back / sole_inner
 * / sole_outer) with the sole at pose p, in the frame of pose ref (z: height over ref's plane);
 * in order front-left, front-right, back-right, back-left. Used by the feet check
 * (bk_swing_clearance.c) and the command's floor rule (bk_swing_step_floor.c). */
void bk_fk_sole_corners(const bk_robot_model *rm, int f, const bk_pose *p, const bk_pose *ref,
                        bk_vec3 out[4]);

/* The HipYawPitch rotation of one side (enum bk_foot) by q rad, about the URDF's axis; the _cs
 * form from c = cos q, s = sin q (both sides share them). */
bk_mat3 bk_hip_yaw_pitch_rot(int side, bk_real q);
bk_mat3 bk_hip_yaw_pitch_rot_cs(int side, bk_real c, bk_real s);

/* Equation 7: com = sum(part_i * m_i) / m_total over all bodies, robot frame. The origin for
 * a NULL argument. */
bk_vec3 bk_com_eq7(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS]);
/* Equation 7 itself, from the bodies' COMs (robot frame) that bk_fk computed. */
bk_vec3 bk_com_eq7_links(const bk_robot_model *rm, const bk_vec3 link_com[BK_NUM_LINKS]);
/* Equation 7 in one sole's frame: bk_point_in_sole(&fk.sole[foot], fk.com) of bk_fk, for the
 * COM balancer, without bk_fk's 25 body frames (bk_com.c; the same within float rounding,
 * tests/unit/test_kinematics_fk.c). Non-finite angles count as 0, as in bk_fk; a NULL
 * argument gives the origin. */
bk_vec3 bk_com_eq7_in_sole(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], int foot);
/* The model's constant terms of bk_com_eq7_in_sole (bodies' mass moments m_i c_i, the chains'
 * mass sums times their offsets, the total mass), computed once per model by
 * bk_com_consts_init (issue 25: ~300 of the ~2,300 instructions of a call went to them), and
 * the COM from them: bk_com_eq7_in_sole_k(k, q, foot) is bk_com_eq7_in_sole(k->rm, q, foot)
 * bit for bit (the same expressions in the same order). Caller-owned; rm NULL: not set. */
typedef struct {
    const bk_robot_model *rm;  /* the model they belong to */
    bk_real m_total;           /* kg, summed over the links (as bk_com_eq7_links) */
    bk_vec3 torso;             /* torso's moment about the hip midpoint, kg m */
    bk_vec3 neck, head;        /* moments in their own frames */
    bk_vec3 head_base;         /* (neck + head mass) * the neck's offset */
    bk_vec3 arm[2][5];         /* per side, shoulder .. wrist: moment (+ the outer mass times
                                  the next body's offset) */
    bk_vec3 arm_base[2];       /* the arm's mass times the shoulder offset */
    bk_vec3 leg[2][6];         /* per side, pelvis .. foot, as arm */
    bk_vec3 leg_base[2];       /* the leg's mass times the hip offset */
    bk_vec3 hip[2];            /* the hip joint origins, m */
} bk_com_consts;
void bk_com_consts_init(bk_com_consts *k, const bk_robot_model *rm);
bk_vec3 bk_com_eq7_in_sole_k(const bk_com_consts *k, const bk_real q[BK_NUM_JOINTS], int foot);
/* A robot-frame point expressed in a sole frame (for the COM relative to the standing foot). */
bk_vec3 bk_point_in_sole(const bk_pose *sole, bk_vec3 p_robot);

/* Reasons an IK target could not be met exactly (bit flags, per limb). */
enum bk_ik_flags {
    BK_IK_OUT_OF_REACH = 1 << 0,   /* too far (or too close): the leg/arm was clamped */
    BK_IK_JOINT_LIMIT = 1 << 1,    /* a joint hit its limit */
    BK_IK_BAD_INPUT = 1 << 2,      /* NaN or inf in the target: a safe pose was used */
    BK_IK_YAW_RESIDUAL = 1 << 3    /* shared HipYawPitch: this foot's yaw is not exact */
};

/* A foot yaw error above this sets BK_IK_YAW_RESIDUAL (the IK tests' rotation tolerance). */
#define BK_IK_YAW_RESIDUAL_THRESHOLD_RAD BK_R(1e-3)

typedef struct {
    int flags[4];            /* [0] left leg, [1] right leg, [2] left arm, [3] right arm */
    bk_real yaw_residual_rad;/* kicking (non-master) foot's yaw error from the shared joint */
} bk_ik_report;

#define BK_IK_LIMB_LEFT_LEG 0
#define BK_IK_LIMB_RIGHT_LEG 1
#define BK_IK_LIMB_LEFT_ARM 2
#define BK_IK_LIMB_RIGHT_ARM 3

/* Both legs from two sole poses, with one shared HipYawPitch. Closed form, geometric.
 *
 * HipYawPitch policy: the yaw_master leg (enum bk_foot; the standing leg) fixes HipYawPitch
 * so that its sole pose is met exactly. (Only where the master's pose does not determine the
 * joint - its foot x axis along its hip-ankle line, reachable with any HipYawPitch - does the
 * other leg's pose choose it: the master's constraint carries 10^6 times the weight.) The other leg uses the same HipYawPitch; with it, five
 * joints cannot meet a full 6-D pose, so its sole POSITION and its roll/pitch are met exactly
 * and its rotation becomes Rz(d) * R_target: the target turned about the robot's vertical
 * axis by the smallest d that makes the pose reachable. In rpy terms its roll and pitch are
 * exact and its yaw is off by exactly d = rep->yaw_residual_rad (BK_IK_YAW_RESIDUAL set on
 * that leg when |d| > BK_IK_YAW_RESIDUAL_THRESHOLD_RAD). If HipYawPitch itself must be clamped
 * to its limits, the master foot gets the same yaw treatment (flags JOINT_LIMIT|YAW_RESIDUAL).
 *
 * Reach: a sole whose ankle is farther from (or closer to) the hip than the leg can be is
 * moved along the hip-ankle line to the nearest reachable distance (OUT_OF_REACH); joints are
 * clamped into the limits (JOINT_LIMIT); a target with NaN/inf or a non-rotation matrix is
 * replaced by the straight-down safe pose of that leg (BAD_INPUT). The knee always bends
 * forward (KneePitch >= 0); the hyper-extended mirror solution is never chosen.
 *
 * Writes the 11 leg joints of q (HipYawPitch and both legs' five others); other entries
 * untouched. Overwrites rep->flags[0], rep->flags[1] and rep->yaw_residual_rad (rep may be
 * NULL). Output always finite and inside the limits. Returns 0, or -1 with nothing written
 * when rm, a pose or q is NULL or yaw_master is not a bk_foot. */
int bk_leg_ik(const bk_robot_model *rm, const bk_pose *left_sole, const bk_pose *right_sole,
              int yaw_master, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep);

/* One arm (enum bk_foot used as the side) from the hand point: writes ShoulderPitch,
 * ShoulderRoll, ElbowYaw, ElbowRoll of that side (WristYaw and Hand untouched).
 *
 * Redundancy: ElbowYaw is fixed at -pi/2 (left) / +pi/2 (right). The forearm then bends in
 * the plane of the upper arm and the bicep's z axis: with ShoulderRoll 0 that is the sagittal
 * plane, and a hanging arm bends its forearm forward. ElbowRoll then
 * follows from the shoulder-hand distance, ShoulderRoll and ShoulderPitch from the direction
 * (of the two ShoulderRoll solutions the one needing less clamping is taken).
 * Same reach and limit rules as the legs (OUT_OF_REACH, JOINT_LIMIT, BAD_INPUT -> arm hanging
 * down). Overwrites rep->flags[2 + side] (rep may be NULL). Returns 0, or -1 with nothing
 * written for a NULL rm/q or a bad side. */
int bk_arm_ik(const bk_robot_model *rm, int side, bk_vec3 hand, bk_real q[BK_NUM_JOINTS],
              bk_ik_report *rep);

/* One arm's model constants (issue 25: its reach limits, two cos and two sqrt, and the fixed
 * ElbowYaw's cos and sin were a fifth of each call), computed once by bk_arm_consts_init
 * (rm NULL or a bad side: k->rm stays NULL); bk_arm_ik_k(k, hand, q, rep) is then
 * bk_arm_ik(k->rm, k->side, hand, q, rep) bit for bit (-1 for k->rm NULL). Caller-owned. */
typedef struct {
    const bk_robot_model *rm;      /* the model they belong to */
    int side, j0;                  /* enum bk_foot; its ShoulderPitch joint */
    bk_real sy;                    /* +1 left, -1 right */
    bk_real ey, c_ey, s_ey;        /* the fixed ElbowYaw (rad), its cos and sin */
    bk_vec3 shoulder;              /* shoulder joint, robot frame, m */
    bk_real lu, e, lf;             /* upper arm, elbow offset, elbow to hand point, m */
    bk_real lus, es, lfs;          /* the same in ARM_LEN_SCALE units (bk_arm_ik.c) */
    bk_real lus2, es2, lfs2, two_lu_lf; /* their squares and 2 lu lf */
    bk_real dmin, dmax;            /* shoulder-hand distance range from the ElbowRoll limits, m */
} bk_arm_consts;
void bk_arm_consts_init(bk_arm_consts *k, const bk_robot_model *rm, int side);
int bk_arm_ik_k(const bk_arm_consts *k, bk_vec3 hand, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep);

#endif /* BK_KINEMATICS_H */
