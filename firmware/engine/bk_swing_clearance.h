/* bk_swing_clearance.h - the swing foot against the standing foot and the floor over a whole
 * motion, through the joints the engine would command (issue 27 item 2).
 *
 * Why not the targets: the planner's own rules look at the dynamic points (the curves' end
 * poses) up to the contact; in between, a Bezier curve bulges, the retraction and the landing
 * are never looked at, and the IK meets a target beyond the leg's reach or a joint limit only
 * approximately (the foot ends up elsewhere, usually tilted), and the safety stage's speed
 * limits move the commanded foot off its target (make report-feet: by 2-5 mm in kick_cross's
 * crossing; kick_long's toe 14 mm below the floor in its follow-through, 15 mm above in the
 * targets).
 *
 * What it does: the motion as the engine runs it with the balancers off, frame by frame
 * (bk_engine_step's stages between the curves and the command): the clock advances dt_s a
 * frame, a phase's overshoot carries into the next, whose dynamic points apply at its start;
 * the curves (bk_trajectory.h), the floor rule's fading lift (bk_swing_floor.h), the leg IK (the
 * standing foot the HipYawPitch master), the safety stage (bk_output_safety.h: joint limits,
 * speed, acceleration, the swing leg's scaling that also slows the clock), and forward
 * kinematics of that command give the sole poses the robot is sent to. (The check sampled
 * the IK's targets before: where the safety stage slowed the swing leg, kick_cross at +75 deg,
 * the commanded sole went 5 mm lower than the target, below the 4 cm pass-over height, and the
 * engine's soles overlapped by 43 mm where the check saw none.) In the standing sole's frame:
 *  - the lowest corner of the swing sole's outline (robot model) above the standing sole's
 *    plane ("floor"), over the one-leg frames;
 *  - the feet's gap (bk_swing_clearance_pose, the definition below), over every frame.
 * Balancers: they change the joints after this check. tilt_rad is the rotation of the swing leg
 * about the standing hip that the check allows for: the gap shrinks by tilt_rad times the
 * standing hip's height above the swing corner, the floor by tilt_rad times the corner's
 * horizontal distance from that hip (small-angle bounds of a rigid rotation). Pure, no heap. */
#ifndef BK_SWING_CLEARANCE_H
#define BK_SWING_CLEARANCE_H

#include "bk_kinematics.h"
#include "bk_trajectory.h"

/* "The feet touch" (one definition: this check, the planner's rule, make report-feet and
 * test_swing_clearance all call bk_swing_clearance_pose). In the standing sole's frame the
 * standing foot is a solid: its sole outline (robot model) up to the foot body's top,
 * BK_SWING_CLEARANCE_FOOT_TOP_M, plus BK_SWING_CLEARANCE_MARGIN_M; and its leg above the
 * ankle, a vertical column of radius BK_SWING_CLEARANCE_LEG_RADIUS_M around the sole point
 * (the ankle's projection) that no height passes over. The swing sole is its outline at its
 * lowest corner's height and above. The gap is the larger separation of the outlines or of
 * the heights against the foot body (separating axes of two convex solids), the smaller of
 * that and the swing outline's distance to the leg column: < 0 they touch, by that depth.
 * Continuous: a swing sole just above the pass-over height over an overlap of 50 mm has a
 * gap of a millimetre, not "nothing" (the old rule looked at the outlines only below 4 cm, so
 * 1 mm of servo lag decided between 0 and 50 mm of overlap; make report-feet, kick_cross).
 * Sources: the foot body 30 mm high above the sole over the whole outline is the simulator's
 * foot collision box (docs/sim.md "Collision geometry"; the URDF's toe bumpers sit at 9.9 mm,
 * 87.6 mm forward of the ankle: naoV50.urdf LFoot/Bumper frames at z -35.3 mm below the ankle,
 * the sole 45.19 mm below it); the leg column's 25 mm is the simulator's tibia capsule radius
 * (sim_host/models/nao_v5.xml RTibia_capsule); the margin covers what neither models (shell
 * edges, the sole's rubber) and the balancers' small changes. */
#define BK_SWING_CLEARANCE_FOOT_TOP_M BK_R(0.03)
#define BK_SWING_CLEARANCE_MARGIN_M BK_R(0.01)
/* body top plus margin: a swing sole this far above the standing sole's plane passes over the
 * standing foot (the planner's BK_PLAN_PASS_OVER_M), m */
#define BK_SWING_CLEARANCE_PASS_OVER_M BK_R(0.04)
#define BK_SWING_CLEARANCE_LEG_RADIUS_M BK_R(0.025)
/* The engine's frame (BK_FRAME_DT_S of bk_engine.h). */
#define BK_SWING_CLEARANCE_DT_S BK_R(0.02)
/* A motion longer than this many frames is checked up to there (60 s at 50 Hz). */
#define BK_SWING_CLEARANCE_MAX_FRAMES 3000

/* One frame (bk_swing_clearance_pose), m. */
typedef struct {
    bk_real gap_m;     /* the feet's gap (header; < 0: they touch by that depth) */
    bk_real outline_m; /* the outlines' gap on the standing sole's plane (< 0: overlap) */
    bk_real foot_m;    /* the gap to the foot body (outlines or height) */
    bk_real leg_m;     /* the swing outline's distance to the leg column (< 0: inside) */
    bk_real low_m;     /* the swing sole's lowest corner above the standing sole's plane */
} bk_swing_clearance_sample;

typedef struct {
    bk_real gap_m;            /* smallest gap of the feet over the motion (header; < 0: they
                                 touch by that depth), m */
    bk_real gap_height_m;     /* the swing sole's lowest corner at that frame, m */
    bk_real gap_outline_m;    /* the outlines' gap at that frame (< 0: overlap), m */
    int gap_phase;            /* its phase, -1 none */
    bk_real floor_m;          /* lowest swing corner above the standing sole's plane over the
                                 one-leg frames (< 0: below it), m; 1 when there are none */
    int floor_phase;          /* its phase, -1 none */
    int frames;               /* samples checked */
    bk_real ball_gap_m;       /* bk_swing_clearance_fix only: the swing sole's outline to the
                                 ball's centre before the contact phase, m (1: not measured) */
    bk_real phase_gap_m[BK_MAX_PHASES];   /* per phase: smallest gap (1: no frame) */
    bk_real phase_floor_m[BK_MAX_PHASES]; /* per one-leg phase: lowest corner (1: none) */
    bk_real phase_gap_at[BK_MAX_PHASES];  /* where in the phase (0 start .. 1 end) its smallest
                                             gap lies */
} bk_swing_clearance;

/* rm: robot model; tr: the trajectory as initialised for the run (bk_trajectory_init, no
 * points applied); pts/n: the dynamic points (any phase, applied at that phase's start as
 * bk_engine does); kicking_foot: enum bk_foot (the swing foot of the one-leg phases; in
 * double-support phases the outlines are compared too); dt_s: sample spacing (> 0, the frame
 * length); tilt_rad >= 0 (header). Fills *out; returns 0, or -1 (out set to "nothing checked")
 * for a NULL or invalid argument or a point that does not apply. */
int bk_swing_clearance_check(const bk_robot_model *rm, const bk_trajectory *tr,
                             const bk_dynamic_point *pts, int n, int kicking_foot, bk_real dt_s,
                             bk_real tilt_rad, bk_swing_clearance *out);

/* One frame of the check: the swing sole sw (enum bk_foot swing_foot) against the standing
 * foot (sole pose st), in the standing sole's frame (definition above); tilt_rad as above. */
void bk_swing_clearance_pose(const bk_robot_model *rm, int swing_foot, const bk_pose *sw,
                             const bk_pose *st, bk_real tilt_rad, bk_swing_clearance_sample *out);

#endif /* BK_SWING_CLEARANCE_H */

/* The same for the motion m as it will run (mirrored for its kicking foot) from its reference
 * pose (its last phase's end: the stand the engine starts from), no balancer allowance: what
 * the planner's step 9 reports (bk_kick_planner.c). Returns 0 or -1 as above. */
int bk_swing_clearance_check_motion(const bk_robot_model *rm, const bk_motion *m,
                                    const bk_dynamic_point *pts, int n, bk_swing_clearance *out);

/* A rule that moves the path (NOT called by the planner: in SIL its moved paths made the
 * turned kick fall, docs/engine.md "Safety" 3; kept for motion authors and its test). The motion m (as it will run, mirrored for its
 * kicking foot) from its reference pose with the points pts[0..n) is checked; while the
 * outlines come closer than min_gap_m in a phase, a kicking-foot position point moves: the one
 * nearer in time to that phase's worst frame (its end point for the second half, its start
 * point for the first), else the other; the phase with the smallest such gap first; by the
 * gap missing (at least BK_SWING_CLEARANCE_STEP_M, at most BK_SWING_CLEARANCE_STEP_MAX_M a
 * round, BK_SWING_CLEARANCE_MAX_SHIFT_M a point, BK_SWING_CLEARANCE_ROUNDS rounds). Before the
 * contact it moves away from the standing foot along the ground line from that foot's sole
 * point; after the contact (and where that would sweep the ball, below) it rises. The contact
 * point (the last phase whose kicking-foot position is dynamic) never moves. *moved_m: the
 * largest move of a point (m); *out the check of the final points. Returns 0 when the final
 * points keep the outlines apart (gap >= 0) and the swing sole above
 * -BK_SWING_CLEARANCE_FLOOR_TOL_M, 1 when they do not (the points as far as they were moved),
 * -1 for a bad argument. */
#define BK_SWING_CLEARANCE_STEP_M BK_R(0.002)
#define BK_SWING_CLEARANCE_STEP_MAX_M BK_R(0.008)
#define BK_SWING_CLEARANCE_ROUNDS 16
#define BK_SWING_CLEARANCE_MAX_SHIFT_M BK_R(0.032)
#define BK_SWING_CLEARANCE_FLOOR_TOL_M BK_R(0.001)
/* ball (may be NULL): the ball centre in the reference frame: a move that brings the swing
 * sole's outline before the contact phase nearer to it than it was, and nearer than
 * BK_SWING_CLEARANCE_BALL_KEEP_M (by BK_SWING_CLEARANCE_BALL_TOL_M), is taken back and that
 * point rises instead (a rising point that does so too moves no more). */
#define BK_SWING_CLEARANCE_BALL_KEEP_M BK_R(0.0425) /* ball radius 32.5 mm + 1 cm */
/* ...by more than this (a side kick's wind-up passes the ball closer than KEEP by design; a
 * moved lift changes its path by a fraction of a millimetre), m. */
#define BK_SWING_CLEARANCE_BALL_TOL_M BK_R(0.001)
int bk_swing_clearance_fix(const bk_robot_model *rm, const bk_motion *m, bk_dynamic_point *pts,
                           int n, bk_real min_gap_m, bk_real tilt_rad, const bk_vec3 *ball,
                           bk_real *moved_m, bk_swing_clearance *out);
