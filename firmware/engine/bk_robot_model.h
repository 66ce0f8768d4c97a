/* bk_robot_model.h - the Nao's kinematic and mass model as data, one table per variant
 * (bk_robot_model_nao_v5.c, _v6.c, _v4.c, _v33.c), every number with its source. The engine takes a
 * `const bk_robot_model *` wherever it needs one; there is no global model. */
#ifndef BK_ROBOT_MODEL_H
#define BK_ROBOT_MODEL_H

#include "bk_joints.h"
#include "bk_vec3.h"

/* Rigid bodies of the mass model: the torso plus one body moved by each joint except the
 * hands' open/close (their mass is part of the wrist body, as in the URDF). */
enum bk_link {
    BK_LINK_TORSO = 0,
    BK_LINK_NECK,
    BK_LINK_HEAD,
    BK_LINK_L_SHOULDER,
    BK_LINK_L_BICEP,
    BK_LINK_L_ELBOW,
    BK_LINK_L_FOREARM,
    BK_LINK_L_HAND, /* l_wrist with the hand */
    BK_LINK_L_PELVIS,
    BK_LINK_L_HIP,
    BK_LINK_L_THIGH,
    BK_LINK_L_TIBIA,
    BK_LINK_L_ANKLE_PITCH,
    BK_LINK_L_FOOT,
    BK_LINK_R_PELVIS,
    BK_LINK_R_HIP,
    BK_LINK_R_THIGH,
    BK_LINK_R_TIBIA,
    BK_LINK_R_ANKLE_PITCH,
    BK_LINK_R_FOOT,
    BK_LINK_R_SHOULDER,
    BK_LINK_R_BICEP,
    BK_LINK_R_ELBOW,
    BK_LINK_R_FOREARM,
    BK_LINK_R_HAND,
    BK_NUM_LINKS /* 25 */
};

typedef struct {
    const char *name; /* "nao_v5", "nao_v6", "nao_v4", "nao_v33" */
    /* Lengths, m (NAO_FACTS.md "Lengths", Aldebaran links page). */
    bk_real neck_offset_z, shoulder_offset_y, shoulder_offset_z, upper_arm_length,
        elbow_offset_y, lower_arm_length, hand_offset_x, hand_offset_z, hip_offset_y,
        hip_offset_z, thigh_length, tibia_length, foot_height;
    /* Joint limits, rad, and no-load speeds, rad/s, in LoLA order. */
    bk_real joint_min[BK_NUM_JOINTS], joint_max[BK_NUM_JOINTS], joint_max_speed[BK_NUM_JOINTS];
    /* Mass model: kg, and COM in the link frame (m, zero posture, parallel to the torso). */
    bk_real link_mass[BK_NUM_LINKS];
    bk_vec3 link_com[BK_NUM_LINKS];
    bk_real total_mass; /* sum of link_mass, kg */
    /* Sole outline around the sole point (the ankle's projection), m: how far the foot
     * reaches forward (toe), back (heel), to the inner and to the outer side. The kick
     * planner uses it for contact and clearance (NAO_FACTS.md, B-Human's foot dimensions). */
    bk_real sole_front, sole_back, sole_inner, sole_outer;
} bk_robot_model;

extern const bk_robot_model bk_robot_nao_v5; /* default */
extern const bk_robot_model bk_robot_nao_v4;
extern const bk_robot_model bk_robot_nao_v6;
extern const bk_robot_model bk_robot_nao_v33;
/* By name ("nao_v5", "v5", ...); NULL when unknown. */
const bk_robot_model *bk_robot_model_by_name(const char *name);

/* Clamp a joint vector into the model's limits; returns how many joints were clamped (a NaN or
 * inf angle counts and becomes 0 clamped into its range), or -1 for a NULL argument. */
int bk_robot_clamp_joints(const bk_robot_model *rm, bk_real q[BK_NUM_JOINTS]);

#endif /* BK_ROBOT_MODEL_H */
