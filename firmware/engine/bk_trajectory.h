/* bk_trajectory.h - the running copy of a motion: its curves after the start pose and the
 * dynamic points are applied (paper section 3.2). Caller-owned, no heap. */
#ifndef BK_TRAJECTORY_H
#define BK_TRAJECTORY_H

#include "bk_motion.h"

/* A time less than this before a phase's end already belongs to the next phase. Phases last
 * whole frames, so a frame time falls exactly on a phase end, and which side it lands on must
 * not depend on the last bit of the time (float sums 20 ms slightly low, Q16.16 rounds it to
 * 1310 or 1311 LSB; the COM preview adds up to 15 frames of that): the frame at the end is the
 * next phase's first, and a 3.00 s motion lasts 150 frames in both builds. 0.2 ms is 1 % of
 * a frame, 13 LSB in Q16.16; used by the phase switch, bk_trajectory_sample and the COM
 * preview. */
#define BK_PHASE_TIE_S BK_R(2e-4)

typedef struct {
    int num_phases;
    bk_real duration_s[BK_MAX_PHASES];
    int stand[BK_MAX_PHASES];
    unsigned dynamic_limbs[BK_MAX_PHASES];   /* the motion's (bk_motion.h): the curves the
                                                planner bends (bk_swing_clear.h finds the
                                                contact phase by them) */
    bk_vec3 start[BK_NUM_LIMBS];              /* P0 = P1 of phase 0 */
    bk_vec3 p2[BK_MAX_PHASES][BK_NUM_LIMBS];
    bk_vec3 p3[BK_MAX_PHASES][BK_NUM_LIMBS];
} bk_trajectory;

/* A dynamic point (section 3.2): moves P3 of (phase, limb) to target, translates P2 by the
 * same offset, then rotates P2 about P3 by direction_rad about the vertical axis (ground
 * plane). The next phase's P1 follows from equation 6, so continuity holds. */
typedef struct {
    int phase;
    int limb;            /* enum bk_limb */
    bk_vec3 target;      /* robot frame, m (rad for a rotation curve) */
    bk_real direction_rad;
} bk_dynamic_point;

/* Copy the motion's curves and set the start pose (one point per limb). Returns 0, or -1 with
 * *tr untouched for a NULL argument, a motion that fails bk_motion_valid or a non-finite
 * start pose. */
int bk_trajectory_init(bk_trajectory *tr, const bk_motion *m, const bk_vec3 start[BK_NUM_LIMBS]);
/* The four control points of (phase, limb), P0 and P1 derived (equation 6). Returns 0, or -1
 * with p set to zeros for a bad phase or limb. */
int bk_trajectory_control_points(const bk_trajectory *tr, int phase, int limb, bk_vec3 p[4]);
/* Apply one dynamic point; returns 0, or -1 (nothing changed) for a bad phase, limb or a
 * non-finite value, or a non-zero direction on a rotation curve (turning an angle triple about
 * z has no meaning). */
int bk_trajectory_apply_dynamic_point(bk_trajectory *tr, const bk_dynamic_point *dp);
/* Position and velocity (units per s) of all limbs at time t_s into `phase`
 * (0 <= t_s <= duration; clamped, NaN counts as 0). pos or vel may be NULL. Returns 0, or -1
 * with the outputs zeroed for a bad phase. */
int bk_trajectory_sample_phase(const bk_trajectory *tr, int phase, bk_real t_s,
                                bk_vec3 pos[BK_NUM_LIMBS], bk_vec3 vel[BK_NUM_LIMBS]);
/* Same at time t_s since the motion's start; returns the phase index (phase k covers
 * [start_k, start_k + duration_k); t < 0 or NaN gives phase 0 at its start, past the end the
 * last phase at its end), or -1 with the outputs zeroed for an uninitialised trajectory. */
int bk_trajectory_sample(const bk_trajectory *tr, bk_real t_s, bk_vec3 pos[BK_NUM_LIMBS],
                         bk_vec3 vel[BK_NUM_LIMBS]);
bk_real bk_trajectory_duration(const bk_trajectory *tr);

#endif /* BK_TRAJECTORY_H */
