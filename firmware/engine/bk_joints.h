/* bk_joints.h - the Nao's 25 joints in LoLA order (NAO_FACTS.md, Aldebaran LoLA docs).
 * One HipYawPitch: LHipYawPitch and RHipYawPitch are the same motor, index BK_J_HIP_YAW_PITCH.
 * This order is used by every joint vector in the engine, on the wire and in CSV output. */
#ifndef BK_JOINTS_H
#define BK_JOINTS_H

enum bk_joint {
    BK_J_HEAD_YAW = 0,
    BK_J_HEAD_PITCH,
    BK_J_L_SHOULDER_PITCH,
    BK_J_L_SHOULDER_ROLL,
    BK_J_L_ELBOW_YAW,
    BK_J_L_ELBOW_ROLL,
    BK_J_L_WRIST_YAW,
    BK_J_HIP_YAW_PITCH, /* LHipYawPitch == RHipYawPitch (one motor) */
    BK_J_L_HIP_ROLL,
    BK_J_L_HIP_PITCH,
    BK_J_L_KNEE_PITCH,
    BK_J_L_ANKLE_PITCH,
    BK_J_L_ANKLE_ROLL,
    BK_J_R_HIP_ROLL,
    BK_J_R_HIP_PITCH,
    BK_J_R_KNEE_PITCH,
    BK_J_R_ANKLE_PITCH,
    BK_J_R_ANKLE_ROLL,
    BK_J_R_SHOULDER_PITCH,
    BK_J_R_SHOULDER_ROLL,
    BK_J_R_ELBOW_YAW,
    BK_J_R_ELBOW_ROLL,
    BK_J_R_WRIST_YAW,
    BK_J_L_HAND,
    BK_J_R_HAND,
    BK_NUM_JOINTS /* 25 */
};

/* Names as in LoLA / NAOqi (for CSV headers, logs and the MJCF). Index with enum bk_joint. */
const char *bk_joint_name(int joint);

#endif /* BK_JOINTS_H */
