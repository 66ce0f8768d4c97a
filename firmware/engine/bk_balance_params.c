/* bk_balance_params.c - documented default balancing gains (paper sections 4.1 and 4.2) and
 * their range check. The defaults are tuned for a Nao V5 at 50 Hz in the SIL (docs/tuning.md).
 * Units: COM PID m -> m, gyro PID rad/s -> rad; ki in output units per (error unit * s),
 * kd in output units per (error unit/s). */
#include "bk_balance_params.h"

#include <stddef.h>

void bk_balance_params_default(bk_balance_params *p)
{
    if (p == NULL)
        return;
    /* Tuned in the MuJoCo SIL against the sim's delays (docs/tuning.md): one frame of command
     * delay, a 20 ms gyro transport delay plus 10 ms lag, and the servo's own ~30 ms response.
     * Everything below is chosen so the loops stay stable with that ~0.1 s of dead time. */
    /* COM, equation 8: balance (m) becomes a tilt atan2(balance, com_z) with com_z ~ 0.25 m.
     * These are the kick's values: during a kick the swinging leg pulls the body about, and a
     * stiff COM loop keeps the robot up (SIL side kicks with kp 0.2, kd 0: 1 fall in 25; with
     * these: none). A motion that only holds a pose under pushes wants a softer loop: the
     * measured COM comes from the encoders and sees the servos yield under a push, and a stiff
     * loop answers that by tilting the torso further (motions/stand_left.json: kp 0.1). */
    /* kp 0.8: a 1 cm COM error tilts the legs by ~1.8 deg. */
    p->com_x.kp = BK_R(0.8);
    /* ki 0.5 /s: removes a steady COM offset (mass model error) in about two seconds. */
    p->com_x.ki = BK_R(0.5);
    /* kd 0.02 s: light damping of the kick's swing; in SIL it halves the side kick's torso
     * tilt (4.5 -> 2.8 deg). More amplifies the 20 ms encoder noise. */
    p->com_x.kd = BK_R(0.02);
    /* Integral term at most 2 cm: the authored weight shift of a one-leg pose leaves up to
     * ~2 cm of static COM offset, which a 1 cm bound could not cancel. */
    p->com_x.integral_limit = BK_R(0.02);
    /* At most 4 cm of balance = ~9 deg of tilt at com_z 0.25 m, inside the ankle and hip range. */
    p->com_x.output_limit = BK_R(0.04);
    /* y like x: the foot is narrower (86 mm) than long (162 mm), but the same error costs the
     * same tilt, so the same gains are the neutral start. */
    p->com_y = p->com_x;
    /* 15 frames = 0.3 s ahead: the COM starts towards the next standing foot about half of a
     * 0.6 s mass shift early (section 4.1's foresight), without leaving the current foot. */
    p->com_preview_frames = 15;

    /* Gyro, equations 11-13. The hip offset moves the torso itself, which the gyro sees ~0.1 s
     * later: a loop of gain kp * omega with that dead time oscillates (about 5 Hz) for
     * kp above ~0.05 and any kd; the old defaults (kp 0.05, ki 0.2, kd 0.001) made the
     * one-leg robot shake before the pendulum hit and could throw it over. */
    /* alpha 0.8: little smoothing, each frame of smoothing adds lag (alpha 0.6 ~ 13 ms). */
    p->gyro_alpha = BK_R(0.8);
    /* kp 0.04 s: the largest value with a clear margin; 0.5 rad/s answers with 0.02 rad. */
    p->gyro_roll.kp = BK_R(0.04);
    /* ki 0.02: small; a larger integral keeps the torso swinging after a push (ki 0.1:
     * settling 58 -> 67 frames). Kept above 0 to remove a slow drift (section 4.2's PID). */
    p->gyro_roll.ki = BK_R(0.02);
    /* kd 0: with the dead time the derivative destabilises the loop (kd 0.001 with kp 0.04
     * threw the robot over in the pendulum test). */
    p->gyro_roll.kd = BK_R(0.0);
    /* Integral term at most 0.05 rad (~3 deg). */
    p->gyro_roll.integral_limit = BK_R(0.05);
    /* Offset at most 0.15 rad (~9 deg) on hip roll / pitch: room inside the hip roll range
     * (-0.38..0.79 rad) while the leg holds the kick pose. */
    p->gyro_roll.output_limit = BK_R(0.15);
    /* Pitch like roll: the same loop delay bounds both axes. */
    p->gyro_pitch = p->gyro_roll;
    /* The capture step is on unless the motion says otherwise: a one-leg pose under pushes
     * wants it. The kicks switch it off: their own swing moves the capture point estimate out
     * of the standing sole (SIL, kick_forward at +-75/90 deg: most trials ended early by a
     * step, without falls when it is off; motions/README.md). */
    p->capture_step = 1;
    /* After a step the motion goes on: the robot keeps doing its job (issue 20: a one-leg
     * stand caught by a step stands on one leg again). The kicks say otherwise. */
    p->capture_resume = 1;
    /* The paper's PIDs alone unless the motion selects the capture-point stage (old motion
     * files keep their behaviour; stand_left selects it: docs/balance.md). */
    p->one_leg = 0;
    bk_one_leg_params_default(&p->one_leg_gains);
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
           p->com_preview_frames >= 1 && p->com_preview_frames <= BK_MAX_PREVIEW &&
           (p->capture_step == 0 || p->capture_step == 1) &&
           (p->capture_resume == 0 || p->capture_resume == 1) && (p->one_leg == 0 || p->one_leg == 1) &&
           bk_one_leg_params_valid(&p->one_leg_gains);
}

void bk_one_leg_params_default(bk_one_leg_params *p)
{
    if (p == NULL)
        return;
    /* 5 mm: the capture point of a standing robot wanders by the gyro noise times h * Tc
     * (0.01 rad/s -> 0.4 mm) and the kick's own swing turns the body a little. */
    p->deadband_m = BK_R(0.005);
    p->ankle_gain = BK_R(0.0);
    p->ankle_max_rad = BK_R(0.10);
    p->hip_roll_gain = BK_R(2.0);
    p->hip_pitch_gain = BK_R(0.0);
    p->hip_max_rad = BK_R(0.25);
    p->swing_gain = BK_R(0.0);
    p->swing_max_m = BK_R(0.05);
    p->rate_rad_s = BK_R(3.0);
    p->release_tau_s = BK_R(0.5);
    /* The foot centre itself unless the motion chooses its stance (stand_left does:
     * docs/balance.md, stance). */
    p->stance_x_m = BK_R(0.0);
    p->stance_y_m = BK_R(0.0);
    /* The push-aware stance off unless the motion chooses it (stand_left does:
     * docs/balance.md). Its other values are where it acts once on: 10 mm from the edge (the
     * sole's compliance and the estimate's error), a push of 5 mm beyond the deadband (twice
     * the 1-frame noise of the COM rate term), and 0.06 s of lag: one 20 ms frame of command
     * delay plus the servo's ~40 ms response (docs/sim.md). */
    p->push_max_m = BK_R(0.0);
    p->push_margin_m = BK_R(0.010);
    p->push_trigger_m = BK_R(0.005);
    p->push_lag_s = BK_R(0.06);
    /* 1: the COM target moves as far as the capture point ran past the COM (within the room). */
    p->push_gain = BK_R(1.0);
}

static int bk_ol_in(bk_real v, bk_real lo, bk_real hi)
{
    return v >= lo && v <= hi; /* NaN fails */
}

int bk_one_leg_params_valid(const bk_one_leg_params *p)
{
    return p != NULL && bk_ol_in(p->deadband_m, BK_R(0.0), BK_R(0.1)) &&
           bk_ol_in(p->ankle_gain, BK_R(-10.0), BK_R(10.0)) &&
           bk_ol_in(p->ankle_max_rad, BK_R(0.0), BK_R(0.5)) &&
           bk_ol_in(p->hip_roll_gain, BK_R(-10.0), BK_R(10.0)) &&
           bk_ol_in(p->hip_pitch_gain, BK_R(-10.0), BK_R(10.0)) &&
           bk_ol_in(p->hip_max_rad, BK_R(0.0), BK_R(0.8)) &&
           bk_ol_in(p->swing_gain, BK_R(0.0), BK_R(10.0)) &&
           bk_ol_in(p->swing_max_m, BK_R(0.0), BK_R(0.1)) &&
           bk_ol_in(p->rate_rad_s, BK_R(0.1), BK_R(10.0)) &&
           bk_ol_in(p->release_tau_s, BK_R(0.02), BK_R(5.0)) &&
           bk_ol_in(p->stance_x_m, BK_R(-0.04), BK_R(0.04)) &&
           bk_ol_in(p->stance_y_m, BK_R(-0.03), BK_R(0.03)) &&
           bk_ol_in(p->push_max_m, BK_R(0.0), BK_R(0.08)) &&
           bk_ol_in(p->push_margin_m, BK_R(0.0), BK_R(0.05)) &&
           bk_ol_in(p->push_trigger_m, BK_R(0.0), BK_R(0.1)) &&
           bk_ol_in(p->push_lag_s, BK_R(0.0), BK_R(0.2)) &&
           bk_ol_in(p->push_gain, BK_R(0.0), BK_R(10.0));
}

