/* bk_kick_follow.h - how the wind-up follows a ball off the region's centre along the kick
 * line (paper section 3.2: the dynamic points bend the curves to where the ball is).
 *
 * The contact target moves with the ball by its whole offset across the kick line and beyond
 * the centre (the toe meets the ball where it lies), by BK_FOLLOW_CONTACT_BACK_GAIN of it for a
 * nearer ball (the foot meets it before the end of its swing, below); across the kick line the
 * wind-up moves with it too (the swing stays a straight
 * hip-pitch swing, only beside the old one). Along the kick line the wind-up moves by a gain:
 * BK_FOLLOW_WINDUP_FORWARD_GAIN beyond the centre (1: the swing keeps its length; gain 0, a
 * longer swing in the same 0.15 s, was weaker), BK_FOLLOW_WINDUP_BACK_GAIN for a nearer ball (a
 * shorter swing from nearly the same run-up; docs/tuning.md "The straight band with
 * point-following"). Where the leg's reach holds the contact target back (a ball far beyond
 * the centre), the wind-up moves forward only as far as the contact target does
 * (bk_kick_follow_windup_reach), so the swing keeps the centre's length instead of shortening:
 * SIL, kick_long at -30 deg, balls 35-45 mm beyond the centre, -30..+20 mm across: 8 of 12 fell
 * with the shortened swing, 0 of 12 with the kept one (docs/tuning.md "The straight band: why
 * the ball goes off across, the swing kept at the reach"). Used for toe kicks of motions with
 * boxes measured per direction, within their turns (kick_long: bk_kick_planner.c
 * follows_ball); elsewhere the whole swing moves with the ball. The gains (0 = the wind-up
 * keeps its place along the line, 1 = it moves with the ball) are fit in SIL; overridable at
 * build time for the probe (tools/exp_region.py --probe). */
#ifndef BK_KICK_FOLLOW_H
#define BK_KICK_FOLLOW_H

#include "bk_vec3.h"

#ifndef BK_FOLLOW_WINDUP_FORWARD_GAIN
#define BK_FOLLOW_WINDUP_FORWARD_GAIN BK_R(1.0) /* ball beyond the centre */
#endif
#ifndef BK_FOLLOW_WINDUP_BACK_GAIN
#define BK_FOLLOW_WINDUP_BACK_GAIN BK_R(0.5)    /* ball nearer than the centre */
#endif

/* The contact target along the line: a ball nearer than the centre is met before the end of
 * the kick phase instead of the foot stopping at it: the contact target follows such a ball
 * by BK_FOLLOW_CONTACT_BACK_GAIN of its offset along the line (1: to the ball, the old rule),
 * so the foot passes through the ball's place at the speed it has near the end of the
 * (fast-ending) kick phase and follows through; beyond the centre and across the line the
 * contact follows the ball in full. SIL, kick_long, balls 9-19 mm nearer than the centre, 40 mm
 * either side: gain 0.5 rolled them 0.0-0.4 m further than gain 1 (3.8-4.8 m against 3.7-4.7),
 * the same direction within 0.3 deg; gain 0 sent 20 mm-near balls 30-50 mm inward only 2.3 m
 * (docs/tuning.md "The straight band's boxes re-probed"). */
#ifndef BK_FOLLOW_CONTACT_BACK_GAIN
#define BK_FOLLOW_CONTACT_BACK_GAIN BK_R(0.5) /* ball nearer than the centre */
#endif

/* The wind-up's offset for a ball offset o (ground plane, m; z ignored) from the region's
 * centre, for the kick direction theta_rad (the kick line's unit vector (cos, sin)): o's part
 * across the line in full, its part along the line times the forward or back gain. z = 0. */
bk_vec3 bk_kick_follow_windup(bk_vec3 o, bk_real theta_rad);

/* bk_kick_follow_windup for a ball whose contact target the leg's reach holds back: lost_m
 * (m, >= 0) is how much less the contact target moved along the kick line than the ball
 * beyond the centre (the reach clamp's share along the line, beyond the centre's own). The
 * wind-up's part along the line beyond the centre is that much smaller (not below 0), so the
 * swing keeps its length and its run-up instead of starting nearer a contact that cannot move:
 * the kick phase's 0.15 s then cover the centre's swing, not a shorter one at a lower speed. */
bk_vec3 bk_kick_follow_windup_reach(bk_vec3 o, bk_real theta_rad, bk_real lost_m);

/* The contact target's offset for a ball offset o (as bk_kick_follow_windup): o's part across
 * the line and beyond the centre in full, a part nearer than the centre times
 * BK_FOLLOW_CONTACT_BACK_GAIN. z = 0. */
bk_vec3 bk_kick_follow_contact(bk_vec3 o, bk_real theta_rad);
/* The same with the line's cosine and sine given (bk_cos / bk_sin of theta_rad: the same
 * result; the planner's box samples turn them once per region). */
bk_vec3 bk_kick_follow_contact_cs(bk_vec3 o, bk_real cos_theta, bk_real sin_theta);

#endif /* BK_KICK_FOLLOW_H */
