/* bk_limb.h - the six curves of a phase (paper section 2: both feet's positions and
 * rotations, both hands' positions), and the stand cases of section 4.1.
 *
 * Frame of every limb target (the robot frame): origin at the hip midpoint (the point between
 * the two HipYawPitch joint origins, 85 mm below the Aldebaran torso origin), axes of the
 * torso (x forward, y left, z up), metres.
 * - Foot position: the sole point = the ankle (AnkleRoll/AnklePitch axes' crossing) moved
 *   FootHeight (45.19 mm) along the foot's own -z, i.e. the point of the sole plane under the
 *   ankle. A standing Nao has its soles near z = -0.23 m.
 * - Foot rotation: (roll, pitch, yaw) of the sole frame relative to the torso frame, radians,
 *   R = Rz(yaw) Ry(pitch) Rx(roll) (bk_m3_from_rpy). Stored in a bk_vec3 as (x=roll, y=pitch,
 *   z=yaw).
 * - Hand position: the hand point, HandOffsetX (57.75 mm) beyond WristYaw on its axis
 *   (exact definition in bk_kinematics.h). */
#ifndef BK_LIMB_H
#define BK_LIMB_H

enum bk_limb {
    BK_LIMB_LEFT_FOOT_POS = 0,
    BK_LIMB_RIGHT_FOOT_POS,
    BK_LIMB_LEFT_FOOT_ROT,
    BK_LIMB_RIGHT_FOOT_ROT,
    BK_LIMB_LEFT_HAND_POS,
    BK_LIMB_RIGHT_HAND_POS,
    BK_NUM_LIMBS /* 6 */
};

enum bk_stand_case {
    BK_STAND_BOTH = 0,
    BK_STAND_LEFT, /* standing on the left foot (the right one is free) */
    BK_STAND_RIGHT
};

enum bk_foot { BK_FOOT_LEFT = 0, BK_FOOT_RIGHT = 1 };

/* Names used in motion files, CSV headers and logs: "left_foot_pos", ... and "both", "left",
 * "right". Return NULL for an out-of-range value. */
const char *bk_limb_name(int limb);
const char *bk_stand_case_name(int stand);
/* Reverse look-ups; return -1 for an unknown name. */
int bk_limb_from_name(const char *name);
int bk_stand_case_from_name(const char *name);

#endif /* BK_LIMB_H */
