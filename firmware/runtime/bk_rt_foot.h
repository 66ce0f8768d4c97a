/* bk_rt_foot.h - a kick request that leaves the foot to the planner (kicking_foot FOOT_EITHER):
 * the foot whose region holds the ball.
 *
 * Why: outward 30-74.5 deg a foot has no kick of its own (bk_kick_choose_motion_foot gives the
 * direction to the other foot), and elsewhere the two feet's regions overlap only in part; a
 * behaviour that knows where the ball is but not which foot's box it lies in would have to ask
 * twice. Policy (docs/runtime.md "Either foot"): for each foot, the motion the request names
 * ("kick": the planner's pick for that foot; none where the other foot kicks), mirrored for
 * that foot, and its region for the direction (bk_kick_region: exactly what the planner
 * accepts); the ball's margin inside each box (the smallest distance to an edge, < 0 outside);
 * the foot with the larger margin, the right one on a tie. A ball in neither box is refused
 * with both feet's reasons. A request that updates a running kick keeps its foot (a kick
 * cannot change feet; bezkickd does that before calling this). */
#ifndef BK_RT_FOOT_H
#define BK_RT_FOOT_H

#include <stddef.h>

#include "bezkick_kick_request_t.h"
#include "bk_kinematics.h"
#include "bk_motion_loader.h"

/* kicking_foot value of a request that lets the planner choose (kick_request_t FOOT_EITHER) */
#define BK_RT_FOOT_EITHER 2

/* The foot (BK_FOOT_LEFT / BK_FOOT_RIGHT) for request in (its kicking_foot ignored; use_ball
 * must be set, its ball, direction and distance sane: bk_rt_request_convert checks them after);
 * -1 when the ball lies in neither foot's region, with both reasons in err. A motion name the
 * set lacks, or a request without use_ball, gives the right foot: the request's own check
 * then refuses it with its reason. */
int bk_rt_choose_foot(const bk_robot_model *rm, const bk_motion_set *set,
                      const bezkick_kick_request_t *in, char *err, size_t errlen);

#endif /* BK_RT_FOOT_H */
