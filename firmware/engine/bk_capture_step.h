/* bk_capture_step.h - the capture step: when a push would carry the robot over the edge of
 * its one standing sole, the lifted foot is put down where it catches the fall (beyond the
 * paper's section 4: the "capture-point ideas"; the capture point is Pratt et al.,
 * "Capture Point: A Step toward Humanoid Push Recovery", Humanoids 2006).
 *
 * Why: the paper's PIDs act through the standing ankle and hip, i.e. by moving the centre of
 * pressure inside one sole (86 x 162 mm). The pendulum hit of the paper's rig from the side or
 * the front gives the one-leg robot far more energy than that can absorb (SIL traces: the
 * joints hold their commands, the whole robot rolls over the sole edge at ~1 rad/s). Only a
 * larger support area helps, and the lifted foot is 20-35 mm above the floor.
 *
 * Estimate (every frame of a one-leg stand case, standing sole frame S, origin the sole point):
 *   c   = the measured COM from the joints (bk_com_balancer: eq. 7), height h = c.z;
 *   tilt = the sole's own tilt on the floor: IMU torso roll / pitch minus the torso angles the
 *         command implies for a flat standing sole (minus its rpy target and the gyro offsets);
 *   com = c + h * (sin pitch_tilt, -sin roll_tilt), velocity v = h * (gyro_y, -gyro_x)
 *         (a whole-body rotation about the sole: gyro x = roll, right side down positive);
 *   capture point cp = com + v * sqrt(h / g) (linear inverted pendulum).
 * Trigger: cp outside the sole outline (bk_robot_model sole_*) by more than margin_m for
 * trigger_frames frames in a row, while the motion is in a one-leg stand case, balancing is
 * on, and gyro and IMU are good this frame (a faulty sensor never makes a step) and the tilt
 * estimate is within max_tilt_rad.
 *
 * Step: the target of the lifted foot's sole point is the capture point predicted for the
 * landing (cp moved away from the sole by lead times its excess, the LIPM's growth over the
 * step), minus the foot-centre offset, clamped into the reachable, collision-free box beside
 * the standing foot (x in [-reach_back_m, reach_front_m] of it, lateral distance of the sole points in
 * [min_width_m, max_width_m]); flat and parallel to the standing sole, at the height of the
 * real floor there: the standing sole is tilted on its edge, so the floor is the sole plane
 * turned back by the tilt about the edge point (z = pitch (x - e_x) - roll (y - e_y), small
 * angles). Aiming at the sole plane instead put the foot up to 2 cm into the floor: the leg
 * then threw the robot over the other side (SIL, hits from the front and the right). The
 * foot follows a cubic Bezier (eq. 1) from where it is to the target in step_time_s, lift_m
 * above the straight line, its rotation eased (3u^2 - 2u^3). The standing foot and the hands
 * hold the targets of the trigger frame, but the body already moves sideways towards the
 * landed foot by step_shift_y of the step's lateral distance while it swings: the landed foot
 * is beside the COM, so the support force that stops the fall (pointing from the foot at the
 * COM) pushes the COM sideways, over the standing foot's outer side, unless the body is on its
 * way over (SIL, kick_long pushed from the front in its wind-up: without it the step caught
 * the fall backwards and the robot went over the standing foot's outer back corner, docs/
 * engine.md); the motion's clock stops. After landing the robot
 * holds both feet for hold_s (the stand case is "both") while the landed foot's height eases
 * back to the sole plane over settle_s (the robot rights itself on both feet). Then, by the
 * motion's choice (bk_capture_step_resume; balance.capture_resume):
 *   - resume (stand_left): the body moves back over the standing foot on both feet over
 *     back_s (the hold's shift undone, the landed foot stays where it is), the landed foot
 *     rises back to the motion's own target of the trigger frame over return_s (a cubic
 *     Bezier return_lift_m above the straight line, the standing leg balanced again) and the
 *     motion's clock runs on from where it stopped: the robot goes on doing its job;
 *   - end (the kicks, whose ball has moved relative to the foot): the motion ends early (the
 *     firmware reports ABORT_ENGINE) and the stand behaviour takes over. */
#ifndef BK_CAPTURE_STEP_H
#define BK_CAPTURE_STEP_H

#include <stdint.h>

#include "bk_kinematics.h"
#include "bk_limb.h"
#include "bk_robot_model.h"

typedef struct {
    int enabled;            /* 0: never steps */
    bk_real margin_m;       /* cp beyond the sole outline by more than this: candidate, m */
    int trigger_frames;     /* frames in a row with the cp outside */
    bk_real lead;           /* landing cp = sole edge + (1 + lead) * excess (unitless) */
    bk_real step_time_s;    /* swing to the target, s */
    bk_real lift_m;         /* Bezier control points above the start and the target, m */
    bk_real hold_s;         /* both feet held after landing, s */
    bk_real settle_s;       /* the landed foot back to the sole plane, s (<= hold_s) */
    bk_real land_tilt_share;/* floor at landing: tilt + share * gyro * step_time_s (unitless) */
    bk_real reach_back_m;   /* x of the target relative to the standing sole point in */
    bk_real reach_front_m;  /* [-reach_back_m, reach_front_m], m */
    bk_real shift_x, shift_y; /* share of the step the body moves over while holding */
    bk_real shift_s;        /* ...eased over this time, s (<= hold_s) */
    bk_real step_shift_y;   /* share of the step's lateral distance the body moves over
                               towards the landed foot while the foot swings there (eased with
                               the step; the hold then goes on from it to shift_y), 0..1 */
    bk_real min_width_m;    /* lateral distance of the sole points, m (feet do not touch) */
    bk_real max_width_m;
    bk_real max_tilt_rad;   /* a sole tilt estimate beyond this is not believed: no step */
    int step_forward;       /* 0: a capture point beyond the toe (the largest excess) makes
                               no step: the PIDs hold those pushes (see the .c) */
    /* The last resort behind the one-leg stage (bk_one_leg_balancer.h; bk_capture_step_gate):
     * while it runs, a step needs the capture point beyond the sole by margin_one_leg_m (what
     * the hip strategy can still bring back, tools/balance_ceiling.py) AND a push: the stage's
     * e (the capture point's offset from the motion's own undisturbed one) beyond
     * push_min_m. A kick's own swing moves the capture point but is no push: no step. */
    bk_real margin_one_leg_m;
    bk_real push_min_m;
    /* Behind the stage too: a lifted foot at most catch_height_m above the standing sole's
     * plane and beside the standing foot (within 20 mm fore / aft) catches a roll towards it by
 * itself (the robot tips onto it). A capture point
     * between the standing sole and the lifted one's far edge, within both soles' fore / aft
     * range, then makes no step (bk_capture_lifted_catches); 0: always step. */
    bk_real catch_height_m;
    int step_outward;       /* 0: a capture point beyond the standing sole's outer side (the
                               largest excess; bk_capture_outward) makes no step: the lifted
                               foot cannot land there */
    int growing_only;       /* 1: a capture point beyond the edge opposite to the push's
                               direction (the rebound; behind the one-leg stage and on the
                               paper's PIDs alike) counts towards the trigger only while its
                               excess is not smaller than last frame's (a rebound the one-leg
                               controller is catching makes no step) */
    bk_real rebound_margin_m; /* ...and only beyond this excess, m */
    int rebound_frames;     /* ...for this many frames in a row (not trigger_frames): a sole
                               slapping back flat from its toe reads as a fall over the heel
                               for 2-3 frames */
    int rebound_hold_frames;/* ...unless it stays beyond half the trigger's margin this many
                               frames in a row, growing or not: the robot rests on that edge,
                               which no slap does; then it steps (0: never by this rule) */
    bk_real first_m;        /* the push's direction: the capture point this far from rest, m */
    bk_real quiet_m;        /* it is forgotten after quiet_frames frames with the capture */
    int quiet_frames;       /* point this far inside the sole, m */
    /* Resuming the motion after the hold (bk_capture_step_resume): */
    bk_real back_s;         /* the body back over the standing foot, on both feet, s */
    bk_real return_s;       /* the landed foot back to the motion's target, s */
    bk_real return_lift_m;  /* Bezier control points above its start and end, m */
} bk_capture_params;

/* 1 when cp (standing sole frame) is beyond the standing sole's outer side (away from the
 * lifted foot) by at least excess_m, i.e. the outer side is where the fall goes. */
int bk_capture_outward(const bk_robot_model *rm, int stand_foot, bk_vec3 cp, bk_real excess_m);

/* 1 when the lifted foot (swing_sole, robot frame, parallel to the standing one) is within
 * p->catch_height_m of the standing sole's plane and cp (standing sole frame, m) lies inside
 * the two soles' common outline: from the standing sole towards the lifted one up to the
 * lifted sole's far edge, fore / aft within both. */
int bk_capture_lifted_catches(const bk_capture_params *p, const bk_robot_model *rm, int stand_foot,
                              const bk_pose *stand_sole, const bk_pose *swing_sole, bk_vec3 cp);

/* STEPPING -> HOLDING -> OVER (the motion ends), or with resume HOLDING -> SHIFTING_BACK ->
 * RETURNING -> IDLE (the motion's clock runs on). */
enum bk_capture_phase { BK_CAPTURE_IDLE = 0, BK_CAPTURE_STEPPING = 1, BK_CAPTURE_HOLDING = 2,
                        BK_CAPTURE_OVER = 3, BK_CAPTURE_SHIFTING_BACK = 4,
                        BK_CAPTURE_RETURNING = 5 };

typedef struct {
    int phase;              /* enum bk_capture_phase */
    int over_frames;        /* frames in a row with the cp outside */
    bk_vec3 cp;             /* last estimate, standing sole frame (z 0), m */
    bk_real excess_m;       /* how far cp is outside the sole outline (<= 0: inside), m */
    int has_excess;         /* excess_m is last frame's estimate (growing_only compares) */
    bk_vec3 rest_cp;        /* where the capture point rests before a push (slow follower) */
    bk_vec3 first_dir;      /* unit direction the capture point first moved in: the push's */
    int has_rest, has_first, first_foot, quiet_count;
    int rebound_over;       /* frames in a row on the rebound beyond half the trigger's margin */
    int stand_foot, swing_foot;
    bk_real t_s;            /* time into the step (then into the hold) */
    bk_vec3 held[BK_NUM_LIMBS]; /* limb targets of the trigger frame */
    bk_vec3 curve[4];       /* the swing sole's path, robot frame */
    bk_vec3 rot_from, rot_to; /* swing sole rpy at the start and the target */
    bk_vec3 target_in_sole; /* target sole point, standing sole frame, m (z: the floor) */
    bk_pose stand_sole;     /* the standing sole's target of the trigger frame, robot frame */
    bk_real tilt[2];        /* the sole tilt estimate (roll, pitch) of the trigger, rad */
    bk_real sole_tilt[2];   /* ...of the last frame with an estimate, rad */
    uint32_t steps;         /* capture steps begun since init */
    int want_resume;        /* this frame: the motion resumes after a step (..._resume) */
    int resume;             /* ...latched at the trigger for the running capture */
    int resumes;            /* captures after which the motion went on, since init */
    int gated;              /* this frame: the one-leg stage runs (bk_capture_step_gate) */
    bk_real push_m;         /* ...and its push |e|, m */
} bk_capture_step;

/* Defaults (values and reasons in bk_capture_step.c). */
void bk_capture_params_default(bk_capture_params *p);
/* 1 when every value is finite and in its documented range. */
int bk_capture_params_valid(const bk_capture_params *p);

void bk_capture_step_init(bk_capture_step *c);
/* Forget a running capture (a new motion starts, or it was aborted); keeps the counter. */
void bk_capture_step_reset(bk_capture_step *c);

/* The capture point (standing sole frame, z = 0) from the joint COM com_sole (z = height),
 * the sole tilt (roll, pitch, rad) and the gyro (x, y, rad/s). */
bk_vec3 bk_capture_point(bk_vec3 com_sole, const bk_real tilt[2], bk_vec3 gyro);
/* The linear inverted pendulum's time constant sqrt(h / g) (s) for a COM height h (m, at least
 * BK_COM_MIN_HEIGHT_M): what bk_capture_point multiplies the COM's velocity by. */
bk_real bk_capture_time_constant(bk_real com_height_m);
/* The standing sole's tilt on the floor (roll, pitch, rad): IMU torso angles plus the sole's
 * commanded rpy target relative to the torso plus last frame's gyro offsets (eq. 13). Returns
 * 0 when either is beyond max_tilt_rad (not believed). */
int bk_capture_sole_tilt(bk_vec3 sole_rpy, const bk_real gyro_offset[2], bk_real imu_roll,
                         bk_real imu_pitch, bk_real max_tilt_rad, bk_real tilt[2]);
/* How far p (sole frame of foot stand_foot) lies outside that sole's outline, m (<= 0:
 * inside; the largest of the four edge distances), and the nearest outline point in *edge. */
bk_real bk_capture_excess(const bk_robot_model *rm, int stand_foot, bk_vec3 p, bk_vec3 *edge);
/* The swing foot's target sole point in the standing sole frame for capture point cp and the
 * sole tilt (roll, pitch, rad): x, y clamped into the reach box, z the floor there (above). */
bk_vec3 bk_capture_target(const bk_capture_params *p, const bk_robot_model *rm, int stand_foot,
                          bk_vec3 cp, const bk_real tilt[2]);

/* Before bk_capture_step_check each frame: whether the one-leg stage runs and its push |e| (m);
 * gated 0 keeps the plain rule (margin_m, no push needed). */
void bk_capture_step_gate(bk_capture_step *c, int gated, bk_real push_m);
/* Before bk_capture_step_check each frame: 1 when the motion resumes after a step (its
 * balance.capture_resume), 0 when it ends; latched when a step begins. */
void bk_capture_step_resume(bk_capture_step *c, int resume);
/* 1 while the capture replaces the balancers' output (stepping, holding, its last frame OVER,
 * shifting back); 0 idle and while the landed foot returns on one leg (the motion's balancing
 * acts again). */
int bk_capture_step_holds_balance(const bk_capture_step *c);
/* One frame of a motion that is not stepping yet: the estimate and the trigger. stand: this
 * frame's stand case (enum bk_stand_case); on: balancing is on; sensors_ok: gyro and IMU good;
 * imu_roll / imu_pitch: the IMU torso angles, rad; gyro rad/s; com_sole: measured COM in the
 * standing sole frame (valid: com_ok); limbs: this frame's sampled limb targets (before the COM
 * tilt), soles: the standing sole's commanded pose (robot frame); gyro_offset: last frame's
 * eq. 13 offsets. Returns 1 when a step begins (c->phase STEPPING): the caller then takes its
 * targets from bk_capture_step_sample. */
int bk_capture_step_check(bk_capture_step *c, const bk_capture_params *p,
                          const bk_robot_model *rm, int stand, int on, int sensors_ok,
                          bk_real imu_roll, bk_real imu_pitch, bk_vec3 gyro, int com_ok,
                          bk_vec3 com_sole, const bk_vec3 limbs[BK_NUM_LIMBS],
                          const bk_pose soles[2], const bk_real gyro_offset[2]);
/* One frame of a running capture: advances by dt_s (scaled by the output safety afterwards,
 * see bk_capture_step_slow), writes the limb targets and returns the stand case (one leg while
 * stepping and returning, BK_STAND_BOTH while holding and shifting back). c->phase becomes
 * OVER at the end of the hold, or with resume IDLE at the end of the return (its last frame
 * writes the motion's targets of the trigger frame; c->resumes counts it). */
int bk_capture_step_sample(bk_capture_step *c, const bk_capture_params *p, bk_real dt_s,
                           bk_vec3 limbs[BK_NUM_LIMBS]);
/* The output safety slowed the swing leg to scale (0..1) this frame: so does the step. */
void bk_capture_step_slow(bk_capture_step *c, bk_real dt_s, bk_real scale);

#endif /* BK_CAPTURE_STEP_H */
