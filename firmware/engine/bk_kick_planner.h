/* bk_kick_planner.h - ball position and target direction -> dynamic points (paper section
 * 3.2 and Fig. 3: the same motion gives a straight kick at 0 deg and a side kick at 90 deg).
 *
 * For every (phase, limb) that the motion marks dynamic, the planner computes where that curve
 * must end so the kicking foot meets the ball and moves along the target direction, and the
 * direction by which P2 turns about P3. Targets the leg cannot reach are clamped into the
 * reachable region and reported. */
#ifndef BK_KICK_PLANNER_H
#define BK_KICK_PLANNER_H

#include "bk_trajectory.h"

#define BK_MAX_DYNAMIC_POINTS 16

enum bk_plan_flags {
    BK_PLAN_BALL_CLAMPED = 1 << 0, /* the ball was out of reach: targets were clamped */
    BK_PLAN_BAD_INPUT = 1 << 1     /* non-finite ball or direction: no points produced */
};

/* ball: ball centre in the robot frame (m); direction_rad: the direction the ball should go,
 * robot frame, 0 = straight ahead (+x), +pi/2 = to the robot's left. m is the motion as it
 * will run (already mirrored for the kicking foot). Writes up to BK_MAX_DYNAMIC_POINTS points,
 * sets *count, returns the bk_plan_flags. */
int bk_kick_plan(const bk_motion *m, bk_vec3 ball, bk_real direction_rad,
                 bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count);

#endif /* BK_KICK_PLANNER_H */
