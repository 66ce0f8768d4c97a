/* bk_balance_params.h - the balancing gains a motion file carries (sections 4.1 and 4.2). */
#ifndef BK_BALANCE_PARAMS_H
#define BK_BALANCE_PARAMS_H

#include "bk_pid.h"

/* The capture-point one-leg stage's gains (bk_one_leg_balancer.h has what they do). */
typedef struct {
    bk_real deadband_m;     /* |e| below this: no action, m */
    bk_real ankle_gain;     /* leg lean per unit e / h (rad per rad) */
    bk_real ankle_max_rad;  /* bound of the lean */
    bk_real hip_roll_gain;  /* hip turn into the fall per unit e / h, sideways */
    bk_real hip_pitch_gain; /* ...fore / aft */
    bk_real hip_max_rad;    /* bound of the hip turn */
    bk_real swing_gain;     /* lifted foot moved against the push, m per m of e */
    bk_real swing_max_m;    /* bound of that move */
    bk_real rate_rad_s;     /* fastest change of any offset */
    bk_real release_tau_s;  /* back to 0 once e is inside the deadband, s */
    /* The stance: the one-leg COM target's offset from the standing foot's centre (m; x
     * forward, y outwards, mirrored with the foot), the COM balancer's target in this mode's
     * one-leg stand cases (bk_com_balancer.h, "Stance"). */
    bk_real stance_x_m, stance_y_m;
    /* The push-aware stance (bk_push_lean.h): the COM target's largest move away from a seen
     * push (m; 0: off), the margin it keeps from the sole edge (m), the push that arms it (m of
     * the capture point beyond the deadband), the command's lag it is predicted over (s) and
     * the move per m of the predicted push (m per m). */
    bk_real push_max_m, push_margin_m, push_trigger_m, push_lag_s, push_gain;
} bk_one_leg_params;

typedef struct {
    /* Centre-of-mass balancing, equation 8: COM error (m) -> balance (m); equation 9 turns it
     * into a tilt angle with the COM height. */
    bk_pid_gains com_x, com_y;
    int com_preview_frames; /* n: the desired COM is the mean of the standing foot's centre
                               over the next n frames (section 4.1), 1..BK_MAX_PREVIEW */
    /* Gyro feedback, equation 11 smoothing factor alpha in (0, 1] and equation 13 PIDs:
     * angular-velocity error (rad/s) -> hip roll / hip pitch offset (rad). */
    bk_real gyro_alpha;
    bk_pid_gains gyro_roll, gyro_pitch;
    /* 1: the capture step (bk_capture_step.h) may act in this motion's one-leg phases; 0: it
     * never does (a motion whose own swing reads as a push, e.g. a side kick). */
    int capture_step;
    /* After a capture step: 1 the motion goes on (the foot back up, its clock runs on from where
     * it stopped: a one-leg stand keeps standing); 0 it ends early (ABORT_ENGINE; the kicks,
     * whose ball has moved relative to the foot). bk_capture_step.h. */
    int capture_resume;
    /* What balances the one-leg phases (enum bk_one_leg_mode of bk_one_leg_balancer.h): 0 the
     * paper's PIDs alone (the baseline), 1 the capture-point stage beside them. */
    int one_leg;
    bk_one_leg_params one_leg_gains;
} bk_balance_params;

#define BK_MAX_PREVIEW 50

/* Upper bound of every PID gain and limit a motion file may set: far above any useful value
 * (1 m of COM error -> 100 m of balance) yet small enough that products stay finite. */
#define BK_BALANCE_MAX_GAIN BK_R(100.0)

/* The documented defaults (values and reasons in bk_balance_params.c and motions/README). */
void bk_balance_params_default(bk_balance_params *p);
/* 1 when every gain and limit is finite and in [0, BK_BALANCE_MAX_GAIN], gyro_alpha is in
 * (0, 1] and com_preview_frames in 1..BK_MAX_PREVIEW; 0 otherwise (also for NULL). */
int bk_balance_params_valid(const bk_balance_params *p);
/* 1 when the one-leg gains are finite and in their ranges (bk_balance_params.c). */
int bk_one_leg_params_valid(const bk_one_leg_params *p);
void bk_one_leg_params_default(bk_one_leg_params *p);
/* 1 when one PID gain set is in the range above. */
int bk_balance_gains_valid(const bk_pid_gains *g);

#endif /* BK_BALANCE_PARAMS_H */
