/* bk_output_safety.h - the safety stage after Algorithm 1: every command the engine sends
 * passes here, whatever the stages before it computed.
 *
 * Rules, in order:
 * 1. Finite and inside the joint limits (JOINT_LIMIT, counted).
 * 2. Swing leg (in a one-leg phase), where its step this frame is faster than a joint's speed
 *    limit: near the floor ALL its joints' steps are scaled by one factor (SWING_SCALED), so
 *    the foot moves along its commanded path, slower, and its sole keeps its orientation
 *    (per-joint clipping bent it by 0.15 rad near the ground, the toe 8.6 mm into the floor);
 *    the factor is returned so the engine slows the motion's time by it. With the target's
 *    clearance above the standing sole's plane the share of this scaling falls linearly to 0
 *    at BK_SWING_SCALE_HEIGHT_M, the rest being per-joint clipping, which keeps the strike's
 *    full hip and knee speed (scaling everywhere cost the forward kick 20 % of its ball
 *    distance in SIL: 0.84 instead of 1.0+ m).
 * 3. Speed: |q - prev| <= v_max dt per joint (SPEED_LIMITED, counted).
 * 4. Acceleration: the per-frame velocity changes by at most a_max dt, a_max = v_max /
 *    BK_SAFETY_ACCEL_TIME_S (the servo reaches full speed in about its own ~30 ms time constant;
 *    a faster commanded reversal only becomes tracking error and gear load), and the velocity
 *    towards the target, relative to the target's own velocity, is capped so that braking at
 *    a_max stops the joint on it without overshoot (v dt + v^2 / 2a <= distance), and so
 *    that it can always stop at the joint limits (ACCEL_LIMITED, counted).
 * 5. Safe start: before the first command, "prev" is the measured joint (where the servo is);
 *    a joint never measured is commanded at stiffness 0 (it is not driven anywhere). Each
 *    joint's stiffness ramps from 0 to its target over BK_SAFETY_STIFFNESS_RAMP_S from its
 *    first known reading (SAFE_START while any ramp runs).
 * 6. Last, on the command as rules 1-5 made it: the swing leg's sole (forward kinematics) on or
 *    above the standing sole's plane, by the least joint change rules 3 and 4 allow
 *    (bk_swing_step_floor.h; SWING_FLOOR).
 * Pure, caller-owned state, no heap. */
#ifndef BK_OUTPUT_SAFETY_H
#define BK_OUTPUT_SAFETY_H

#include <stdint.h>

#include "bk_kinematics.h"

#define BK_SAFETY_ACCEL_TIME_S BK_R(0.02)
/* 1 cm, not 3: the forward kick's strike passes the ball with the sole's lowest corner 11-13 mm
 * above the floor, so a 3 cm band scaled the strike and slowed the motion's clock right at the
 * ball (SIL straight kick 3.36 instead of 4.06 m; the turned kick_long's slowed retraction
 * stretched the one-leg phase: -30 deg 5 of 5 falls, 0 with 1 cm). In the strike the per-joint
 * clipping now bends the sole by up to 0.155 rad (toe down) with its corner still >= 6 mm above
 * the floor (test_engine_safety.c); at the floor the sole is scaled as a whole, as before. */
#define BK_SWING_SCALE_HEIGHT_M BK_R(0.01)
/* Short: the command starts at the measured position, so the servos' position error starts at
 * 0 and the ramp only softens the first jerk; a 0.5 s ramp let the standing SIL robot sag by
 * 3.5 deg before its servos held it (0.1 s: 1.1 deg, the stand test's bound is 2 deg). */
#define BK_SAFETY_STIFFNESS_RAMP_S BK_R(0.1)

enum bk_safety_flags {
    BK_SAFETY_JOINT_LIMIT = 1 << 0,
    BK_SAFETY_SPEED_LIMITED = 1 << 1,
    BK_SAFETY_ACCEL_LIMITED = 1 << 2,
    BK_SAFETY_SWING_SCALED = 1 << 3,
    BK_SAFETY_SAFE_START = 1 << 4,
    BK_SAFETY_SWING_FLOOR = 1 << 5  /* rule 2 raised its scaling's share to keep the commanded
                                       swing sole on the floor plane (bk_swing_step_floor.h) */
};

typedef struct {
    bk_real prev[BK_NUM_JOINTS];    /* last command sent, rad */
    bk_real vel[BK_NUM_JOINTS];     /* its per-frame velocity, rad/s */
    bk_real ramp[BK_NUM_JOINTS];    /* stiffness ramp 0..1 */
    bk_real target[BK_NUM_JOINTS];  /* last frame's target (before these rules), rad */
    uint32_t started;               /* bit j: prev[j] is a real position (command or reading) */
    uint32_t have_target;           /* bit j: target[j] is set */
    uint32_t ramped;                /* bit j: ramp[j] has reached 1 */
    uint32_t clamped_joints, speed_limited_joints, accel_limited_joints, swing_scaled_frames;
    /* Constants of the rules per model and dt, computed once for each (bk_output_safety.c):
     * two slots, so a dt that alternates between two values (bezkickd-fixed's 1310 / 1311 LSB,
     * bk_real.h) finds both. */
    struct bk_safety_consts {
        const bk_robot_model *rm;
        bk_real dt_s;
        bk_real amax[BK_NUM_JOINTS];        /* bk_output_safety_max_accel, rad/s^2 */
        bk_real vmax2[BK_NUM_JOINTS];       /* 2 v_max, rad/s */
        bk_real vmax_tol[BK_NUM_JOINTS];    /* v_max + 1e-4: beyond it a step is speed limited */
        bk_real amax_dt[BK_NUM_JOINTS];     /* its velocity change per frame, rad/s */
        bk_real brake_full[BK_NUM_JOINTS];  /* distance braking from v_max needs, rad */
        bk_real brake_full2[BK_NUM_JOINTS]; /* the same from 2 v_max, rad */
        bk_real ramp_step;                  /* stiffness ramp per frame */
    } consts[2];
    int consts_next;                        /* the slot a new (model, dt) replaces */
} bk_output_safety;

void bk_output_safety_init(bk_output_safety *o);

/* The acceleration bound of joint j, rad/s^2. */
bk_real bk_output_safety_max_accel(const bk_robot_model *rm, int j);

/* One frame. q: this frame's targets (changed in place into the command); stiffness: the
 * wanted stiffness (scaled by the ramp in place); meas/known: the joint estimates and the
 * bitmask of joints with a real reading; swing_leg: enum bk_foot of the swing leg, or -1;
 * swing_clearance_m: its sole target's lowest corner above the floor plane.
 * *time_scale gets the swing factor (1 when rule 2 did not act). Returns bk_safety_flags. */
uint32_t bk_output_safety_apply(bk_output_safety *o, const bk_robot_model *rm, bk_real dt_s,
                                const bk_real meas[BK_NUM_JOINTS], uint32_t known, int swing_leg,
                                bk_real swing_clearance_m, bk_real q[BK_NUM_JOINTS], bk_real stiffness[BK_NUM_JOINTS],
                                bk_real *time_scale);

/* Swing-foot floor rule (before the IK, on the targets): in a one-leg phase (stand: enum
 * bk_stand_case LEFT or RIGHT) no corner of the swing sole's outline (front 114, back 48,
 * inner 38, outer 48 mm around the sole point; NAO_FACTS.md) may lie below the standing sole's
 * plane; the swing target is lifted along the standing sole's normal by what is missing.
 * Returns 1 when it acted; *clearance_m (may be NULL) gets the lowest corner's height above
 * the plane after the rule (0 outside one-leg phases). */
#define BK_SOLE_FRONT_M BK_R(0.114)
#define BK_SOLE_BACK_M BK_R(0.048)
#define BK_SOLE_INNER_M BK_R(0.038)
#define BK_SOLE_OUTER_M BK_R(0.048)
#define BK_SOLE_FLOOR_TOL_M BK_R(0.0005) /* rounding of a sole that stands on the floor */
int bk_output_safety_swing_floor(int stand, bk_pose soles[2], bk_real *clearance_m);

#endif /* BK_OUTPUT_SAFETY_H */
