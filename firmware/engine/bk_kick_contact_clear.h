/* bk_kick_contact_clear.h - the toe kick's strike kept off the standing foot, measured on the
 * motion as the engine commands it (issue 27 item 2; docs/engine.md "Safety" 3).
 *
 * Why: the planner's own contact rules (bk_kick_planner.c clear_standing_foot_contact) look at
 * the kick phase's curve on the targets, 8 samples with a 5 mm gap. The engine commands
 * something else there: the 0.15 s strike runs its swing joints at their speed limits, the
 * safety stage clips them and the foot falls behind and off its curve. So at kick_long's
 * region corners the commanded swing sole came 0.1-1.5 mm into the standing foot half-way
 * through the strike (bezkick-motion feet: -10 deg back-left 1.5 mm, 14.6 mm up; +15 deg
 * forward-right 0.1 mm; make report-feet, +16 deg: 1.1 mm) where the target curve kept 5 mm.
 *
 * What: the whole-motion check (bk_swing_clearance_check_motion: the engine's stages with the
 * balancers off, the one definition of "the feet touch") looks at the contact phase; while its
 * gap there is below BK_CONTACT_CLEAR_WANT_M the contact target moves away from the standing
 * foot along the torso's y (the kicking foot's outward side) in BK_CONTACT_CLEAR_STEP_M steps,
 * at most BK_CONTACT_CLEAR_MAX_M, and the move is kept when the gap reaches at least
 * BK_CONTACT_CLEAR_GAP_M; a gap further below than that bound can close (a translated
 * outline's gap changes by at most the move; the engine's commanded sole moved 0.7 mm per mm
 * at kick_long's corners) is not tried. A kick the rule cannot clear within that keeps its points
 * unchanged (its touch lies elsewhere or deeper, for its motion file to fix; bezkick-motion
 * feet says so), and so does one whose move puts the swing sole below the floor plane (by more
 * than BK_SWING_CLEARANCE_FLOOR_TOL_M) where it was not. Only the contact target moves: the wind-up, the ball's box and the retraction's
 * end stay; the next phase starts from the moved contact (equation 6 keeps it continuous).
 * One phase's gap, not the whole motion's: touches in other phases are other rules' (the feet
 * rule after the contact, bk_swing_clear.h) or the motion's. -DBK_KICK_CONTACT_CLEAR_OFF builds
 * the planner without it (for comparing in SIL). Pure, no heap. */
#ifndef BK_KICK_CONTACT_CLEAR_H
#define BK_KICK_CONTACT_CLEAR_H

#include "bk_swing_clearance.h"

/* The gap the contact phase must keep to the standing foot in the balancers-off check (a move
 * that does not reach it is not kept), and the gap the rule moves on toward within its bound,
 * m: the balancers' corrections take up to 4.5 mm from it (make report-feet, balancers on:
 * kick_long at -30 deg, the forward-inward corner, 4.2 mm in the check, 0.3 mm deep with them;
 * 5 mm clears it). */
#ifndef BK_CONTACT_CLEAR_GAP_M
#define BK_CONTACT_CLEAR_GAP_M BK_R(0.002)
#endif
#ifndef BK_CONTACT_CLEAR_WANT_M
#define BK_CONTACT_CLEAR_WANT_M BK_R(0.005)
#endif
#define BK_CONTACT_CLEAR_STEP_M BK_R(0.001)
/* The most the contact target moves, m: a few mm, a small part of the toe's width across the
 * ball (more would change where the toe meets the ball: the region's boxes were measured in
 * SIL without it). */
#define BK_CONTACT_CLEAR_MAX_M BK_R(0.006)
/* Rounding allowance of the step skip (bk_kick_contact_clear.c): a step is skipped only when
 * even a gap grown by the whole move stays this far short of the wanted one. */
#define BK_CONTACT_CLEAR_SKIP_TOL_M BK_R(0.0001)

/* The planner's own rule for a moved contact target: `pose` sets *yaw_rad to the kicking
 * sole's yaw target that makes the IK meet the foot's yaw exactly at *t (step 8 of
 * bk_kick_planner.c: the shared HipYawPitch turns the kicking foot by a residual that depends
 * on where the foot is); it may also change *t. */
typedef void (*bk_kick_contact_pose_fn)(const void *ctx, bk_vec3 *t, bk_real *yaw_rad);

/* rm, m: the robot model and the motion as the planner plans it; pts[0..n): the planned
 * dynamic points; contact: the contact phase's index; pos_limb / rot_limb: the kicking foot's
 * position and rotation limbs (enum bk_limb); out_sign: +1 when the kicking foot's outward
 * side is +y (left foot), -1 for the right foot; pose, ctx: as above (called with ctx for
 * each moved target). Moves the contact point (pos_limb) and sets the yaw (rot_limb target's
 * z) as the header says and fills *out with the whole-motion check of the final points;
 * *moved_m the move kept (0 when none or reverted). Returns 0, or -1 for a bad argument or a
 * check that fails (the points then as they came). */
int bk_kick_contact_clear(const bk_robot_model *rm, const bk_motion *m, bk_dynamic_point *pts, int n,
                          int contact, int pos_limb, int rot_limb, bk_real out_sign,
                          bk_kick_contact_pose_fn pose, const void *ctx, bk_real *moved_m,
                          bk_swing_clearance *out);

#endif /* BK_KICK_CONTACT_CLEAR_H */
