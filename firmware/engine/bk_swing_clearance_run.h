/* bk_swing_clearance_run.h - the whole-motion check of bk_swing_clearance.h as a run that can
 * stop where a phase's dynamic points apply and go on from a saved copy (the planner's cost,
 * make bench-plan).
 *
 * Why: step 9a of the planner (bk_kick_contact_clear.h) checks the same kick again for every
 * move of its contact target, about 2 M instructions each on the host (149 frames of curves,
 * IK, safety stage, FK). The frames before the contact phase do not depend on that phase's
 * points: the engine applies a phase's points when the phase starts (bk_engine_advance), and
 * nothing earlier reads them. So a run stopped just before the contact phase's points apply
 * (bk_swing_clearance_run_until), copied (the state is one plain struct), and finished with the
 * moved points gives the same frames, bit for bit, as a run from the start: kick_long's contact
 * starts 70 frames in. Pure, no heap: the caller owns the struct (4.7 KB on x86-64; step 9a keeps
 * three on its stack). */
#ifndef BK_SWING_CLEARANCE_RUN_H
#define BK_SWING_CLEARANCE_RUN_H

#include "bk_output_safety.h"
#include "bk_swing_clear.h"
#include "bk_swing_clearance.h"
#include "bk_swing_floor.h"

typedef struct {
    const bk_robot_model *rm;
    int kicking_foot, sf;      /* swing / standing foot (enum bk_foot) */
    bk_real dt_s, tilt_rad;
    int has_ball, ball_until;  /* the ball gap (bk_swing_clearance_fix) before phase ball_until */
    bk_vec3 ball_s;            /* the ball in the standing sole's frame */
    bk_trajectory run;         /* the curves with the points applied so far */
    bk_swing_floor fl;
    bk_swing_clear cl;
    bk_output_safety saf;
    bk_real q[BK_NUM_JOINTS];  /* the last command, rad */
    bk_real t, scale;          /* time into phase k, s; the safety stage's clock factor */
    int k, frames, done;
    int pending;               /* 1: stopped where phase k's points are still to apply */
    bk_swing_clearance out;    /* the result so far */
} bk_swing_clearance_run;

/* Empty result ("nothing checked"): gaps and floors 1, phases -1, no frames. */
void bk_swing_clearance_reset(bk_swing_clearance *out);

/* Start the run of trajectory tr (as bk_swing_clearance_check takes it) with the points
 * pts[0..n) (those of phase 0 apply now); ball_s NULL or the ball (bk_swing_clearance_fix).
 * Returns 0, or -1 for a bad argument or a point that does not apply (r->out then reset). */
int bk_swing_clearance_run_start(bk_swing_clearance_run *r, const bk_robot_model *rm,
                                 const bk_trajectory *tr, const bk_dynamic_point *pts, int n,
                                 int kicking_foot, bk_real dt_s, bk_real tilt_rad,
                                 const bk_vec3 *ball_s, int ball_until);

/* bk_swing_clearance_run_start for the motion m as bk_swing_clearance_check_motion checks it
 * (from its reference pose, the engine's frame, no balancer allowance, no ball). Returns 0 or
 * -1 as above (also for an invalid motion). */
int bk_swing_clearance_run_motion(bk_swing_clearance_run *r, const bk_robot_model *rm, const bk_motion *m,
                                  const bk_dynamic_point *pts, int n);

/* Run frames with the points pts[0..n) (each applies when its phase starts) until the motion
 * ends, or, for stop_phase >= 1, until phase stop_phase starts: then the run stops before its
 * points apply. Returns 1 when stopped there, 0 when the motion ended (r->out is the check),
 * -1 when a point did not apply (r->out reset). Going on from a stop (or a copy of it) with
 * other points for phase stop_phase and later gives what a run from the start with those
 * points gives; the points of the earlier phases must be the same. */
int bk_swing_clearance_run_until(bk_swing_clearance_run *r, const bk_dynamic_point *pts, int n,
                                 int stop_phase);

#endif /* BK_SWING_CLEARANCE_RUN_H */
