/* bk_pid.h - a bounded PID controller (used by equation 8 and equation 13).
 * Anti-windup: the integral term's contribution is clamped to +/- integral_limit, and the
 * integral stops growing while the output is saturated in the same direction. */
#ifndef BK_PID_H
#define BK_PID_H

#include "bk_real.h"

typedef struct {
    bk_real kp, ki, kd;
    bk_real integral_limit; /* bound of |ki * integral|, in output units */
    bk_real output_limit;   /* bound of |output|, in output units */
} bk_pid_gains;

typedef struct {
    bk_real integral;   /* integral of the error, error units * s */
    bk_real prev_error; /* for the derivative */
    int has_prev;
} bk_pid_state;

void bk_pid_reset(bk_pid_state *s);
/* One update with error e over dt_s (> 0); returns the bounded output. A non-finite error or
 * dt <= 0 leaves the state untouched and returns the previous-style output of 0 change. */
bk_real bk_pid_update(bk_pid_state *s, const bk_pid_gains *g, bk_real error, bk_real dt_s);

#endif /* BK_PID_H */
