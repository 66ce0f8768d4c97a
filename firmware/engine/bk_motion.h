/* bk_motion.h - a motion as the paper defines it (sections 2 and 3): a sequence of phases,
 * each with six cubic Bezier curves (bk_limb.h), joined with continuous velocity (equation 6).
 *
 * This is the static part (MuJoCo's mjModel side): loaded once from a motion file, never
 * changed by running it. The running copy that dynamic points bend is bk_trajectory.
 *
 * Per curve a phase stores only P2 and P3. P0 is the previous phase's P3; P1 is derived by
 * equation 6 (bk_bezier_eq6_p1). Phase 0 starts from the start pose: P0 = P1 = start. */
#ifndef BK_MOTION_H
#define BK_MOTION_H

#include <stdint.h>

#include "bk_balance_params.h"
#include "bk_limb.h"
#include "bk_vec3.h"

#define BK_MAX_PHASES 16
#define BK_NAME_LEN 32 /* including the terminating NUL */
#define BK_MIN_PHASE_DURATION_S BK_R(0.001)
#define BK_MAX_PHASE_DURATION_S BK_R(10.0)
/* Bounds of control points: every Nao limb target lies well within 1 m of the hip midpoint;
 * rotation angles within one turn either way. */
#define BK_MOTION_MAX_POS_M BK_R(1.0)
#define BK_MOTION_MAX_ANGLE_RAD BK_PI

#define BK_MAX_REGION_BOXES 6

typedef struct {
    char name[BK_NAME_LEN];
    bk_real duration_s;                 /* (0, 10] s */
    int stand;                          /* enum bk_stand_case */
    bk_vec3 p2[BK_NUM_LIMBS];           /* third control point of each curve */
    bk_vec3 p3[BK_NUM_LIMBS];           /* fourth control point (end point) of each curve */
    uint8_t dynamic_limbs;              /* bit (1 << limb): the kick planner bends this curve */
} bk_phase;

typedef struct {
    char name[BK_NAME_LEN];
    int kicking_foot;    /* enum bk_foot the motion was authored for */
    bk_vec3 nominal_ball; /* ball centre (robot frame, m) the dynamic phases were designed for */
    int num_phases;       /* 1..BK_MAX_PHASES */
    bk_phase phases[BK_MAX_PHASES];
    bk_balance_params balance;
    /* The kick region measured for this motion (motion file "region", optional): within
     * region_max_turn_rad of its striking face's unturned direction the planner's box is
     * back / forward along the kick line and inward / outward across it (m, foot-relative, so
     * mirroring keeps them); 0 everywhere = the planner's default box. */
    bk_real region_max_turn_rad, region_back_m, region_forward_m, region_inward_m, region_outward_m;
    /* Or boxes measured per direction ("region": {"boxes": [...]}): region_num_boxes (0 = none,
     * else 2..BK_MAX_REGION_BOXES) boxes at strictly ascending inward turns of the striking face
     * (rad, + toward the standing foot: mirroring keeps them), each back, forward, inward,
     * outward (m); between two the planner interpolates the extents linearly, beyond the first
     * and the last it uses its default box. */
    int region_num_boxes;
    bk_real region_box_turn_rad[BK_MAX_REGION_BOXES];
    bk_real region_box_m[BK_MAX_REGION_BOXES][4];
} bk_motion;
/* Upper bound of the region block's extents, m. */
#define BK_MOTION_MAX_REGION_M BK_R(0.1)

/* Mirror a motion for the other kicking foot: left and right limbs swapped, y of positions
 * negated, roll and yaw of rotations negated, stand cases swapped, nominal ball y negated.
 * Mirroring twice gives the original bit for bit. out may equal in. NULL: nothing happens. */
void bk_motion_mirror(bk_motion *out, const bk_motion *in);

/* Total duration, the sum of the phase durations (s); 0 for NULL or a bad phase count. */
bk_real bk_motion_duration(const bk_motion *m);

/* 1 when m can run: 1..BK_MAX_PHASES phases, durations in [BK_MIN_PHASE_DURATION_S,
 * BK_MAX_PHASE_DURATION_S], known stand cases and kicking foot, NUL-terminated names, control
 * points and nominal ball finite and inside the bounds above, no dynamic bit on a rotation
 * curve or above the six limbs, valid balancing parameters. 0 otherwise (also for NULL). The
 * loader gives per-field messages; this is the engine's own backstop. */
int bk_motion_valid(const bk_motion *m);

/* 1 for the two foot-rotation curves (angles, rad), 0 for the position curves (m). */
int bk_limb_is_rotation(int limb);
/* The same curve on the other side (left <-> right), or -1 for an unknown limb. */
int bk_limb_mirror(int limb);

#endif /* BK_MOTION_H */
