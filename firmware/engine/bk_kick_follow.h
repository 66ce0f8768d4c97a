/* bk_kick_follow.h - how the wind-up follows a ball off the region's centre along the kick
 * line (paper section 3.2: the dynamic points bend the curves to where the ball is).
 *
 * The contact target moves with the ball by its whole offset (the toe meets the ball where it
 * lies), across the kick line the wind-up moves with it too (the swing stays a straight
 * hip-pitch swing, only beside the old one). Along the kick line the wind-up does NOT move with
 * the ball by default: a ball further away then gets a longer swing (the contact target is
 * clamped at the leg's reach, and a wind-up shifted forward with the ball made the swing short
 * and the ball slow: SIL, kick_long straight, balls 50-60 mm beyond the centre rolled 2.2-4.1 m
 * with the old whole-swing shift), a nearer ball a shorter one that starts from the same
 * run-up (docs/tuning.md "The straight band with point-following"). Used for toe kicks of
 * motions with boxes measured per direction, within their turns (kick_long: bk_kick_planner.c
 * follows_ball); elsewhere the whole swing moves with the ball. The gains (0 = the wind-up keeps its
 * place along the line, 1 = it moves with the ball, the old rule) are fit in SIL; overridable
 * at build time for the probe (tools/exp_region.py --probe). */
#ifndef BK_KICK_FOLLOW_H
#define BK_KICK_FOLLOW_H

#include "bk_vec3.h"

#ifndef BK_FOLLOW_WINDUP_FORWARD_GAIN
#define BK_FOLLOW_WINDUP_FORWARD_GAIN BK_R(1.0) /* ball beyond the centre */
#endif
#ifndef BK_FOLLOW_WINDUP_BACK_GAIN
#define BK_FOLLOW_WINDUP_BACK_GAIN BK_R(0.5)    /* ball nearer than the centre */
#endif

/* The wind-up's offset for a ball offset o (ground plane, m; z ignored) from the region's
 * centre, for the kick direction theta_rad (the kick line's unit vector (cos, sin)): o's part
 * across the line in full, its part along the line times the forward or back gain. z = 0. */
bk_vec3 bk_kick_follow_windup(bk_vec3 o, bk_real theta_rad);

#endif /* BK_KICK_FOLLOW_H */
