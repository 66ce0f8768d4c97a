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
 * differences) that lifts that corner back onto the plane, each joint within its speed
 * limit from the last command (so rule 3 does not cut it again) and its joint limits; a few
 * rounds, since the lowest corner and the gradient change as the leg moves.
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

/* Rounds of the lift (the corner's height is nearly linear in the joints over a few mrad). */
#define BK_SWING_STEP_FLOOR_ROUNDS 3
/* Finite-difference step of the gradient, rad: 0.01 rad moves a corner 1-3 mm, > 60 LSB of
 * Q16.16 (bk_real.h), so the fixed build's gradient keeps its precision. */
#define BK_SWING_STEP_FLOOR_DQ_RAD BK_R(0.01)
/* Aimed a little above the plane so the rounding of the last round leaves it on or above. */
#define BK_SWING_STEP_FLOOR_AIM_M BK_R(0.0001)

/* The lowest corner of swing_leg's sole outline (robot model) above the standing sole's plane
 * for the joints q (forward kinematics), m. */
bk_real bk_swing_step_floor_clearance(const bk_robot_model *rm, int swing_leg,
                                      const bk_real q[BK_NUM_JOINTS]);

/* One frame: q, the command so far (rules 1 and 2 applied), changed in place where its swing
 * sole lies below the plane (header); prev: the last command sent (each swing joint stays
 * within joint_max_speed * dt_s of it); swing_leg: enum bk_foot. Returns 1 when it changed q,
 * 0 otherwise (also for a bad argument, q untouched). */
int bk_swing_step_floor_apply(const bk_robot_model *rm, int swing_leg, bk_real dt_s,
                              const bk_real prev[BK_NUM_JOINTS], bk_real q[BK_NUM_JOINTS]);

#endif /* BK_SWING_STEP_FLOOR_H */
