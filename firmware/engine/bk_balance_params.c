/* bk_balance_params.c - documented default balancing gains (paper sections 4.1 and 4.2) and
 * their range check. The defaults are plausible starting values for a Nao V5 standing on one
 * leg at 50 Hz; the engine tuning will refine them. Units: COM PID m -> m, gyro PID
 * rad/s -> rad; ki in output units per (error unit * s), kd in output units per (error unit/s). */
#include "bk_balance_params.h"

#include <stddef.h>

void bk_balance_params_default(bk_balance_params *p)
{
    if (p == NULL)
        return;
    /* COM, equation 8: balance (m) becomes a tilt atan2(balance, com_z) with com_z ~ 0.25 m. */
    /* kp 0.8: a 1 cm COM error tilts the body by ~1.8 deg, fast but below one-frame overshoot. */
    p->com_x.kp = BK_R(0.8);
    /* ki 0.5 /s: removes a steady COM offset (mass model error) in about two seconds. */
    p->com_x.ki = BK_R(0.5);
    /* kd 0.02 s: light damping; larger values amplify the 20 ms joint-sensor noise. */
    p->com_x.kd = BK_R(0.02);
    /* Integral term at most 1 cm: model errors are of that size; more only winds up. */
    p->com_x.integral_limit = BK_R(0.01);
    /* At most 4 cm of balance = ~9 deg of tilt at com_z 0.25 m, inside the ankle and hip range. */
    p->com_x.output_limit = BK_R(0.04);
    /* y like x: the foot is narrower (86 mm) than long (162 mm), but the same error costs the
     * same tilt, so the same gains are the neutral start. */
    p->com_y = p->com_x;
    /* 15 frames = 0.3 s ahead: the COM starts towards the next standing foot about half of a
     * 0.6 s mass shift early (section 4.1's foresight), without leaving the current foot. */
    p->com_preview_frames = 15;

    /* Gyro, equations 11-13. alpha 0.6: the current reading dominates, yet one noisy frame
     * moves the estimate by only 60 % (the Nao's gyro lags a little, section 4.2). */
    p->gyro_alpha = BK_R(0.6);
    /* kp 0.05 s: a 0.5 rad/s disturbance (pendulum push) answers with 0.025 rad (1.4 deg). */
    p->gyro_roll.kp = BK_R(0.05);
    /* ki 0.2: small, removes a slow drift of the angular velocity error (section 4.2's
     * reason for a PID instead of a P controller). */
    p->gyro_roll.ki = BK_R(0.2);
    /* kd 0.001 s^2: nearly off; the derivative of a 50 Hz gyro signal is mostly noise. */
    p->gyro_roll.kd = BK_R(0.001);
    /* Integral term at most 0.05 rad (~3 deg). */
    p->gyro_roll.integral_limit = BK_R(0.05);
    /* Offset at most 0.15 rad (~9 deg) on hip roll / pitch: room inside the hip roll range
     * (-0.38..0.79 rad) while the leg holds the kick pose. */
    p->gyro_roll.output_limit = BK_R(0.15);
    /* Pitch like roll: the support is longer in x, but disturbances (the kick, a push from
     * behind) are larger in pitch, so equal gains are the neutral start. */
    p->gyro_pitch = p->gyro_roll;
}

static int bk_gain_in_range(bk_real v)
{
    return v >= BK_R(0.0) && v <= BK_BALANCE_MAX_GAIN; /* NaN fails */
}

int bk_balance_gains_valid(const bk_pid_gains *g)
{
    return g != NULL && bk_gain_in_range(g->kp) && bk_gain_in_range(g->ki) &&
           bk_gain_in_range(g->kd) && bk_gain_in_range(g->integral_limit) &&
           bk_gain_in_range(g->output_limit);
}

int bk_balance_params_valid(const bk_balance_params *p)
{
    if (p == NULL)
        return 0;
    return bk_balance_gains_valid(&p->com_x) && bk_balance_gains_valid(&p->com_y) &&
           bk_balance_gains_valid(&p->gyro_roll) && bk_balance_gains_valid(&p->gyro_pitch) &&
           p->gyro_alpha > BK_R(0.0) && p->gyro_alpha <= BK_R(1.0) &&
           p->com_preview_frames >= 1 && p->com_preview_frames <= BK_MAX_PREVIEW;
}
