/* bk_joints.c - joint names in LoLA order. */
#include "bk_joints.h"

const char *bk_joint_name(int joint)
{
    static const char *const names[BK_NUM_JOINTS] = {
        "HeadYaw", "HeadPitch", "LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll",
        "LWristYaw", "LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch",
        "LAnkleRoll", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll",
        "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw", "LHand",
        "RHand"};
    if (joint < 0 || joint >= BK_NUM_JOINTS)
        return "?";
    return names[joint];
}
