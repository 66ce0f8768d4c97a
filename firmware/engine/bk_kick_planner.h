/* bk_kick_planner.h - ball position and target direction -> dynamic points (paper section
 * 3.2 and Fig. 3: the same motion gives a straight kick at 0 deg and a side kick at 90 deg).
 *
 * For every (phase, limb) that the motion marks dynamic, the planner computes where that curve
 * must end so the kicking foot meets the ball and moves along the target direction, and the
 * direction by which P2 turns about P3. Targets the leg cannot reach are clamped into the
 * reachable region and reported.
 *
 * Geometry in short (full text in bk_kick_planner.c and motions/README.md): the nominal ball
 * is in the robot frame of the reference pose (the end of the last phase); each dynamic end
 * point's offset from the nominal ball (in that phase's frame, shifted with the standing foot)
 * is turned by the direction about z and attached to the actual ball; a foot's along-direction
 * offset is corrected by h(0) - h(theta), h the support distance of the sole outline (front
 * 114, back 48, inner 38, outer 48 mm); P2 turns about P3 by the direction; z stays as
 * authored. The ball offset is clamped into a box (back 6, forward 4, 5 cm either side)
 * and foot targets into the leg's reach and roll range (BK_PLAN_BALL_CLAMPED for the ball and
 * the contact target, BK_PLAN_SWING_CLAMPED for a shortened wind-up). Rotation curves are
 * never bent. */
#ifndef BK_KICK_PLANNER_H
#define BK_KICK_PLANNER_H

#include "bk_trajectory.h"

#define BK_MAX_DYNAMIC_POINTS 16

enum bk_plan_flags {
    BK_PLAN_BALL_CLAMPED = 1 << 0, /* the ball was out of reach: the ball offset or a limb's
                                      last dynamic target (the contact) was clamped */
    BK_PLAN_BAD_INPUT = 1 << 1,    /* NULL or invalid motion (bk_motion_valid), non-finite ball
                                      or direction, more dynamic curves than
                                      BK_MAX_DYNAMIC_POINTS: no points produced, *count = 0 */
    BK_PLAN_SWING_CLAMPED = 1 << 2 /* only an earlier target of a limb (the wind-up, e.g.
                                      strike out) was shortened to stay in reach: the ball is
                                      still met, with a shorter swing. Informational. */
};

/* ball: ball centre in the robot frame (m); direction_rad: the direction the ball should go,
 * robot frame, 0 = straight ahead (+x), +pi/2 = to the robot's left. m is the motion as it
 * will run (already mirrored for the kicking foot). Writes up to BK_MAX_DYNAMIC_POINTS points,
 * sets *count, returns the bk_plan_flags. */
int bk_kick_plan(const bk_motion *m, bk_vec3 ball, bk_real direction_rad,
                 bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count);

#endif /* BK_KICK_PLANNER_H */
