/* bk_stand.h - the stand behaviour: the pose the engine holds when no motion runs, a smooth
 * move to it from wherever the robot is, and the stiffness the engine commands.
 *
 * Stand pose (robot frame, bk_limb.h): soles at (0, +/-0.05, -0.225) m, flat (rotation 0),
 * i.e. under the hip joints with the knees bent (~55 deg); hands at (0.04, +/-0.12, -0.01) m,
 * hanging at the sides slightly forward. This is the end pose of motions/kick_forward.json,
 * so a kick ends where the stand begins. Head, wrist yaws and hands are held at 0.
 *
 * Move to the stand: from the limb positions of the last command (or of the measured joints
 * after init) each limb target follows a cubic ease s(u) = 3u^2 - 2u^3 to the stand pose over
 * T = clamp(longest limb distance / BK_STAND_SPEED_M_S, BK_STAND_MIN_S, BK_STAND_MAX_S), so
 * it starts and ends at rest; head, wrist and hand joints are eased the same way in joint
 * space (T also covers their largest change at BK_STAND_JOINT_SPEED_RAD_S). The engine's
 * per-joint rate limit still applies on top.
 *
 * Stiffness (0..1, scales the servo's current limit): legs 1.0 while a motion runs (one-leg
 * stand and kick need the full torque) and 0.8 in the stand (enough to hold the knees bent
 * with margin, cooler motors); arms 0.6 running, 0.4 standing (they only balance their own
 * weight); head 0.5; hands 0.3 (grippers, nothing to hold). */
#ifndef BK_STAND_H
#define BK_STAND_H

#include "bk_joints.h"
#include "bk_limb.h"
#include "bk_vec3.h"

#define BK_STAND_SOLE_Y_M BK_R(0.05)
#define BK_STAND_SOLE_Z_M BK_R(-0.225)
#define BK_STAND_HAND_X_M BK_R(0.04)
#define BK_STAND_HAND_Y_M BK_R(0.12)
#define BK_STAND_HAND_Z_M BK_R(-0.01)
#define BK_STAND_SPEED_M_S BK_R(0.1)
#define BK_STAND_JOINT_SPEED_RAD_S BK_R(1.0)
#define BK_STAND_MIN_S BK_R(0.4)
#define BK_STAND_MAX_S BK_R(3.0)

/* Joints not placed by the IK (head, wrist yaws, hands). */
#define BK_STAND_NUM_FREE 6
extern const int bk_stand_free_joints[BK_STAND_NUM_FREE];

typedef struct {
    bk_vec3 from[BK_NUM_LIMBS];            /* limb targets where the move began */
    bk_real from_free[BK_STAND_NUM_FREE];  /* free joints where the move began, rad */
    bk_real t_s, duration_s;
} bk_stand;

/* The stand pose's limb targets. */
void bk_stand_pose(bk_vec3 limbs[BK_NUM_LIMBS]);
/* Begin a move to the stand from limb targets `from` and the joint vector q_from (only the
 * free joints are read). Non-finite values are replaced by the stand pose's. */
void bk_stand_begin(bk_stand *s, const bk_vec3 from[BK_NUM_LIMBS], const bk_real q_from[BK_NUM_JOINTS]);
/* Advance by dt_s and write this frame's limb targets and free joints (others untouched). */
void bk_stand_step(bk_stand *s, bk_real dt_s, bk_vec3 limbs[BK_NUM_LIMBS], bk_real q[BK_NUM_JOINTS]);
/* 1 once the move has reached the stand pose. */
int bk_stand_settled(const bk_stand *s);
/* The stiffness vector (see above); running: 1 while a motion runs. */
void bk_stand_stiffness(int running, bk_real stiffness[BK_NUM_JOINTS]);

#endif /* BK_STAND_H */
