/* bk_balance_params.h - the balancing gains a motion file carries (sections 4.1 and 4.2). */
#ifndef BK_BALANCE_PARAMS_H
#define BK_BALANCE_PARAMS_H

#include "bk_pid.h"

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
} bk_balance_params;

#define BK_MAX_PREVIEW 50

/* The documented defaults (values and reasons in bk_balance_params.c and motions/README). */
void bk_balance_params_default(bk_balance_params *p);

#endif /* BK_BALANCE_PARAMS_H */
