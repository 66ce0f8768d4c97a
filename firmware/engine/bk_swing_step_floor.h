/* bk_swing_step_floor.h - the safety stage keeps the swing sole it COMMANDS on or above the
 * standing sole's plane (issue 27 item 2; docs/engine.md "Safety": the swing sole never goes
 * below the floor plane).
 *
 * Why: the floor rule on the targets (bk_swing_floor.h) keeps the sole the IK aims at above the
 * plane, but the safety stage's speed limits then leave a joint at its limit behind while the
 * others are on time, and that bends the leg off its path: kick_long at its region's forward
 * corners (make report-feet), right after the strike, the knee 0.13 rad a frame (its limit)
 * behind its target, the hip already retracting: the shank stands vertical, the sole pitches
 * toe down by 0.1 rad and its toe goes 14.3 mm below the plane while the target is 15 mm
 * above it.
 *
 * What: where the command's swing sole (forward kinematics, the standing leg as commanded)
 * has its lowest corner (outline of the robot model) below the plane, the swing leg's five
 * joints (hip roll and pitch, knee, ankle pitch and roll; HipYawPitch belongs to both legs)
 * move by the least joint change (least squares on the corner's height gradient, by finite
 * differences) that lifts that corner back onto the plane, each joint within what the speed
 * and acceleration rules allow from the last command and its joint limits (it runs after
 * them, on the command sent: run before them, the acceleration rule bent the lifted leg
 * again, 0.5 mm below at kick_long's 0 deg forward corner); a few rounds, since the lowest
 * corner and the gradient change as the leg moves.
 * Tried first and not kept: raising rule 2's share of whole-leg scaling until the blend's
 * sole stays on the plane. It holds the floor, but a share moves every swing joint: where the
 * COM balancer's standing-sole tilt alone put the corner 1 mm below (kick_forward, -90 deg),
 * the share of 0.18 it took stepped RAnklePitch by 0.015 rad against the run without
 * balancing (test_engine_continuity's bound: 0.01); with the clock slowed by that share too
 * (as rule 2 does), kick_long at -30 deg fell in SIL. The least-norm lift changes a joint by
 * about 5 mrad per millimetre, and the motion's clock is not touched.
 * Pure, no state. */
#ifndef BK_SWING_STEP_FLOOR_H
#define BK_SWING_STEP_FLOOR_H

#include "bk_kinematics.h"

/* Rounds of the lift: the lowest corner changes as the leg moves (toe, heel), so a round on one
 * corner can lower another; at kick_long's 0 deg forward corner with the balancers on 3 rounds
 * left 0.5 mm, 6 left 0.1 mm, 10 none (they end as soon as the sole is on the plane). */
#ifndef BK_SWING_STEP_FLOOR_ROUNDS
#define BK_SWING_STEP_FLOOR_ROUNDS 10
#endif
/* Finite-difference step of the gradient, rad: 0.01 rad moves a corner 1-3 mm, > 60 LSB of
 * Q16.16 (bk_real.h), so the fixed build's gradient keeps its precision. */
#define BK_SWING_STEP_FLOOR_DQ_RAD BK_R(0.01)
/* Aimed a little above the plane so the rounding of the last round leaves it on or above. */
#ifndef BK_SWING_STEP_FLOOR_AIM_M
#define BK_SWING_STEP_FLOOR_AIM_M BK_R(0.0001)
#endif

/* The lowest corner of swing_leg's sole outline (robot model) above the standing sole's plane
 * for the joints q (forward kinematics), m. */
bk_real bk_swing_step_floor_clearance(const bk_robot_model *rm, int swing_leg,
                                      const bk_real q[BK_NUM_JOINTS]);

/* One frame: q, the command (the safety stage's other rules applied), changed in place where
 * its swing sole lies below the plane (header); each swing joint j stays within lo[j]..hi[j]
 * (the command bounds of the speed and acceleration rules from the last command, inside the
 * joint limits; lo[j] <= q[j] <= hi[j]); swing_leg: enum bk_foot. Returns 1 when it changed
 * q, 0 otherwise (also for a bad argument, q untouched). */
int bk_swing_step_floor_apply(const bk_robot_model *rm, int swing_leg, const bk_real lo[BK_NUM_JOINTS],
                              const bk_real hi[BK_NUM_JOINTS], bk_real q[BK_NUM_JOINTS]);

#endif /* BK_SWING_STEP_FLOOR_H */
