/* bk_rt_request.h - a kick request from the wire, checked and turned into an engine request.
 *
 * Policy (docs/runtime.md): the motion name must be NUL-terminated inside its 32 bytes, made
 * of [A-Za-z0-9_-] and name a loaded motion; kicking_foot 0 or 1; booleans 0 or 1; the ball
 * inside |x|, |y| <= 1 m and |z| <= 0.5 m (the planner refuses what its region excludes); the
 * direction and every point direction in [-pi, pi]; num_points 0..16; each point's phase
 * inside the motion, its limb 0..5, its target within 1 m (position curves) or pi (rotation
 * curves) per axis. Anything else is refused with a reason and never reaches the engine. */
#ifndef BK_RT_REQUEST_H
#define BK_RT_REQUEST_H

#include <stddef.h>

#include "bezkick_kick_request_t.h"
#include "bk_engine.h"
#include "bk_motion_loader.h"

/* Request motion name that lets the kick planner choose from the target direction
 * (bk_kick_choose_motion_foot: inward, across the body, kick_inside beyond 16.5 deg and
 * kick_cross beyond 50 deg; outward beyond 74.5 deg kick_side; outward 30-74.5 deg no motion
 * of this foot: refused REQUEST_OUT_OF_REGION, the reason naming the other foot's kick; else
 * kick_long within 30 deg of straight ahead, kick_forward beyond: no foot given). */
#define BK_RT_AUTO_MOTION "kick"

#define BK_RT_BALL_MAX_XY_M 1.0f
#define BK_RT_BALL_MAX_Z_M 0.5f
#define BK_RT_POINT_MAX_M 1.0f

/* Returns REQUEST_STARTED-style codes: 0 ok (out filled), or
 * BEZKICK_ENGINE_STATUS_T_REQUEST_INVALID / _UNKNOWN_MOTION / _OUT_OF_REGION (motion "kick"
 * for a direction this foot does not kick) with a reason in err. */
int bk_rt_request_convert(const bezkick_kick_request_t *in, const bk_motion_set *set,
                          bk_kick_request *out, char *err, size_t errlen);

#endif /* BK_RT_REQUEST_H */
