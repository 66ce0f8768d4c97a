/* bk_swing_clear.h - the swing foot's target kept out of the standing foot, faded in and out
 * (issue 27 item 2: "the swing foot never enters the standing foot's margin, every frame";
 * docs/engine.md "Safety" 3).
 *
 * Why: the motions' lifts (kick_forward and kick_diag in the outward band, phase 1, the sole
 * 20-35 mm up) and kick_long's +15 deg retraction bring the swing sole's outline over the
 * standing foot's below the pass-over height: make report-feet, balancers off, 8.8 / 7.8 /
 * 2.2 mm deep (bk_swing_clearance_pose's definition: the standing foot a solid up to 40 mm,
 * its body's 30 mm and a 10 mm margin, and a 25 mm column around its ankle). Moving the
 * motions' paths in the planner (bk_swing_clearance_fix) made the turned kick fall in SIL,
 * and refusing the kicks would cut most of the turned kicks' regions.
 *
 * What: each one-leg frame, on the sole targets as the curves give them (before the COM
 * balancer, so that a kick runs the same rule with the balancers on and off; the shift is
 * added to the balanced targets, bk_swing_clear_shift), the feet's gap g by that one
 * definition; where it is smaller than B = BK_SWING_CLEAR_BAND_M the swing sole's target moves
 * horizontally (the standing sole's plane) away from the standing outline's centre (this
 * frame's direction: it turns with the feet), by the least distance (bisection, at most
 * BK_SWING_CLEAR_MAX_M) whose gap reaches the fade's target: g + (B - g)^2 / 4B within B of 0
 * (B at g = B: it starts without a step; B/4 at 0), 0 below -B; where even the largest shift
 * does not reach it, 90 % of what that gains, nothing where it gains nothing. The wanted
 * shift is scaled down near the floor (lift-off, touch-down) and is 0 until the contact is
 * over (BK_SWING_CLEAR_BEFORE_CONTACT, bk_swing_clear_to_contact: the lift and the wind-up are
 * left to the motion); the applied distance follows it by at most BK_SWING_CLEAR_RATE_M_S
 * growing and BK_SWING_CLEAR_RELEASE_M_S shrinking, in double-support frames too (where
 * nothing is wanted: it fades out on the foot it was made for).
 *
 * What it reaches (make report-feet, 320 runs; docs/engine.md "Safety" 3): kick_long's
 * retraction 2.2 -> 1.1 mm deep (balancers on 1.8 -> 0.3), kick_cross's closest gap 0.9 ->
 * 1.6 mm; the lifts of kick_forward (8.8 mm) and kick_diag (7.8 mm) are before the contact,
 * where the rule made the turned kick fall in SIL (BK_SWING_CLEAR_BEFORE_CONTACT).
 *
 * Tried first and not kept (measured, make report-feet and test_engine_continuity.c): the same
 * on the COMMAND in the safety stage (forward kinematics of the joints sent, balancers
 * included), moving the five swing joints by the least-norm change on the gap's gradient. It
 * cleared every touch (balancers off 8.8 -> -1.0 mm, on 19.0 -> 2.6 mm) but the nearest
 * cleared pose of a union (outlines apart along any edge normal OR the sole above 40 mm)
 * switches between sideways and up from frame to frame: the knee by 0.05-0.25 rad a frame.
 * Rate-limited to 0.003-0.008 rad a frame per joint it no longer cleared the balancers' share
 * (on: 11-14 mm) and, reacting to the balancers, it added its own steps to theirs: the
 * balancer-made step (on minus off) 0.0097 -> 0.012-0.020 rad (bound 0.01). A fixed sideways
 * direction (hip and ankle roll, pitch pairs) on the command: the same trade. Up instead of
 * away on the targets: kick_forward 7.4, kick_diag 5.8 mm. Pure, caller-owned state. */
#ifndef BK_SWING_CLEAR_H
#define BK_SWING_CLEAR_H

#include "bk_kinematics.h"
#include "bk_trajectory.h"

/* The fade's band B, m: the rule starts where the feet are 20 mm apart (a target followed at a
 * bounded rate needs the lead; 15 mm left kick_forward 0.6 mm deep) and keeps 5 mm at a
 * touch's depth. */
#ifndef BK_SWING_CLEAR_BAND_M
#define BK_SWING_CLEAR_BAND_M BK_R(0.02)
#endif
/* The applied shift changes by at most this much a second, m/s: 75 mm/s = 1.5 mm per 20 ms
 * frame, about 0.007 rad of hip roll (test_engine_continuity.c measures the steps). */
#ifndef BK_SWING_CLEAR_RATE_M_S
#define BK_SWING_CLEAR_RATE_M_S BK_R(0.075)
#endif
/* ... and falls by at most this much, m/s (30 mm/s: test_engine_continuity.c 0.028 rad at -90
 * deg, the shift held longer into the retraction). */
#ifndef BK_SWING_CLEAR_RELEASE_M_S
#define BK_SWING_CLEAR_RELEASE_M_S BK_R(0.075)
#endif
/* The wanted shift is scaled by the swing sole's lowest corner's height above the standing
 * sole's plane: 0 up to BK_SWING_CLEAR_FLOOR_M, all of it BK_SWING_CLEAR_FLOOR_BAND_M above
 * that, m (lift-off and landing where the motion puts the foot). */
#ifndef BK_SWING_CLEAR_FLOOR_M
#define BK_SWING_CLEAR_FLOOR_M BK_R(0.002)
#endif
#ifndef BK_SWING_CLEAR_FLOOR_BAND_M
#define BK_SWING_CLEAR_FLOOR_BAND_M BK_R(0.008)
#endif
/* ... in the landing (hold 0) from this height up, m. */
#ifndef BK_SWING_CLEAR_LANDING_M
#define BK_SWING_CLEAR_LANDING_M BK_R(0.03)
#endif
/* The largest shift, m: 10 mm (30 mm put kick_cross's crossing retraction, +75 deg, 18 mm into
 * the standing foot on main 8c0e4bc's kick_cross: the shifted target beyond the leg's reach). */
#ifndef BK_SWING_CLEAR_MAX_M
#define BK_SWING_CLEAR_MAX_M BK_R(0.01)
#endif
/* Bisection steps on the distance: 12 leave 0.007 mm of BK_SWING_CLEAR_MAX_M. */
#define BK_SWING_CLEAR_STEPS 12

typedef struct {
    bk_real shift_m; /* last frame's shift of the swing sole target, m (along this frame's
                        direction away from the standing foot) */
    bk_vec3 dir;     /* its direction, robot frame (unit, horizontal in the standing sole's
                        plane) */
    int foot;        /* enum bk_foot it was applied to, -1 none */
} bk_swing_clear;

void bk_swing_clear_reset(bk_swing_clear *c);

/* The fade (header): the gap aimed at for a target whose gap is gap_m, m (gap_m itself from
 * BK_SWING_CLEAR_BAND_M up). */
bk_real bk_swing_clear_target(bk_real gap_m);

/* One frame on the sole targets (robot frame; stand: enum bk_stand_case; rm: the sole outline;
 * hold (bk_swing_clear_holds): 2 in full; 1 (the landing): the wanted shift fades out from
 * BK_SWING_CLEAR_LANDING_M + BK_SWING_CLEAR_FLOOR_BAND_M above the floor down, so the foot sets
 * down where the motion puts it (held down to 10 mm, the shifted landing made the COM
 * balancer's standing-hip step 0.0103 rad at -90 deg against 0.0097 without the rule,
 * test_engine_continuity.c's bound 0.01; 20 and 12 mm: the same; 30 mm: 0.0099; none in the
 * landing: 0.0099 and kick_diag 5.4 mm deep instead of 4.2).
 * Returns 1 when the swing sole's target was moved this frame (BK_STATUS_SWING_CLEAR), 0
 * otherwise (also for a bad argument: soles untouched). */
int bk_swing_clear_apply(bk_swing_clear *c, const bk_robot_model *rm, int stand, int hold,
                         bk_real to_contact_s, bk_real dt_s, bk_pose soles[2]);
/* The hold of bk_swing_clear_apply for a frame of phase: 1 in the last one-leg phase (the
 * landing: from BK_SWING_CLEAR_LANDING_M up), 2 in the other phases (kicking_foot: enum
 * bk_foot). */
int bk_swing_clear_holds(const bk_trajectory *tr, int kicking_foot, int phase);
/* Its to_contact_s at t_s into phase: the time until the contact phase (the motion's last phase
 * whose kicking-foot position the planner bends, tr->dynamic_limbs) starts; 0 in it,
 * BK_SWING_CLEAR_NO_CONTACT_S after it or without one. The wanted shift is capped at
 * BK_SWING_CLEAR_RELEASE_M_S times it, so a shift is always gone when the contact starts and
 * the strike meets the ball where the planner aimed it (held into the wind-up and the strike,
 * SIL kick_diag at -60 deg, balls 10 mm beyond the centre: 2 of 3 missed, 0.0 m, against 1.1-2.2
 * m without the rule; test_engine.c's kick end target was passed 2.3 mm off). */
#define BK_SWING_CLEAR_NO_CONTACT_S BK_R(100.0)
/* 0: nothing wanted before the contact either (the lift, the wind-up); 1: the capped want there
 * too (SIL, right foot, no noise, 9 balls each at -45 / -60 deg against a build without it: a
 * fall at -60 deg, 10 mm right of the centre, where it kicked 2.2 m, and 4 of the other 11
 * balls shorter by 0.5-1.4 m; the lift's touches 8.8 -> 6.8 mm, kick_diag 7.8 -> 4.2). */
#ifndef BK_SWING_CLEAR_BEFORE_CONTACT
#define BK_SWING_CLEAR_BEFORE_CONTACT 0
#endif
bk_real bk_swing_clear_to_contact(const bk_trajectory *tr, int kicking_foot, int phase, bk_real t_s);

/* The shift of the last bk_swing_clear_apply added to soles (the engine measures the gap on the
 * targets before the balancers and shifts the balanced ones). */
void bk_swing_clear_shift(const bk_swing_clear *c, bk_pose soles[2]);

#endif /* BK_SWING_CLEAR_H */
