/* bk_swing_floor.h - the swing-foot floor rule (bk_output_safety_swing_floor) with a lift that
 * fades out instead of switching off.
 *
 * Why: the rule lifts the swing sole when a target corner lies below the standing sole's
 * plane; late in a one-leg phase that happens because the COM balancer tilts the standing
 * sole. When double support starts the rule no longer applies, and dropping the lift in one
 * frame made a step in the kicking leg (issue 27: RKneePitch 0.0136-0.0293 rad at -0.5..-1.2
 * rad directions, beyond the 0.01 rad bound of balancer-made steps). So the applied lift is
 * the larger of what the rule needs this frame and last frame's lift less
 * BK_SWING_FLOOR_FADE_M_S * dt: it falls at a bounded rate, in one-leg and double-support
 * frames alike, on the foot it was made for. It also fades IN: the rule's lift for a lowest
 * corner at clearance c above the standing sole's plane is not max(0, -c) but the soft
 * (B - c)^2 / 4B for |c| < B (B = BK_SWING_FLOOR_BAND_M), -c below -B, 0 above B: a smooth
 * function of c that is never less than -c ((B - c)^2 >= -4Bc), so the sole never goes below
 * the plane and the lift starts gently B above it instead of jumping in when the corner
 * crosses the plane (issue 27: at -0.5 rad the lift came in within one frame, 0.013 rad of
 * RKneePitch). Pure, caller-owned state. */
#ifndef BK_SWING_FLOOR_H
#define BK_SWING_FLOOR_H

#include "bk_kinematics.h"

/* 20 mm/s = 0.4 mm per 20 ms frame: at the Nao's leg lengths about 0.004 rad of knee per frame
 * (test_engine_continuity.c measures the resulting steps). */
#define BK_SWING_FLOOR_FADE_M_S BK_R(0.02)
/* 5 mm: below the 6 mm the forward kick's strike keeps (bk_output_safety.h), so the strike
 * is not lifted; a landing foot is lifted by at most B/4 = 1.25 mm as it touches down. */
#define BK_SWING_FLOOR_BAND_M BK_R(0.005)

typedef struct {
    bk_vec3 normal; /* direction of the last frame's lift (the standing sole's normal then) */
    bk_real lift_m; /* its length, m (a scalar: in Q16.16 the norm of a mm vector is 0) */
    int foot;       /* enum bk_foot it was applied to, -1 none */
} bk_swing_floor;

void bk_swing_floor_reset(bk_swing_floor *f);
/* One frame on the sole targets (stand: enum bk_stand_case). Returns 1 when a corner of the
 * swing sole target lay below the standing sole's plane this frame (BK_STATUS_SWING_FLOOR: the
 * hard rule of bk_output_safety_swing_floor would have acted); *clearance_m (may be NULL) the
 * lowest corner's height above the plane after the lift (0 outside one-leg phases). */
int bk_swing_floor_apply(bk_swing_floor *f, int stand, bk_real dt_s, bk_pose soles[2],
                         bk_real *clearance_m);

#endif /* BK_SWING_FLOOR_H */
