/* bk_one_leg_balancer.c - capture-point one-leg balance (what and why: the header). */
#include "bk_one_leg_balancer.h"

#include <stddef.h>

#include "bk_capture_step.h"
#include "bk_kinematics.h"
#include "bk_com_balancer.h"
#include "bk_trajectory.h"

/* A sole tilt estimate beyond this is an IMU fault or a fall past catching (as the capture
 * step's max_tilt_rad). */
#define BK_ONE_LEG_MAX_TILT_RAD BK_R(0.5)
#define BK_ONE_LEG_BIAS_TAU_S BK_R(0.5)

void bk_one_leg_balancer_reset(bk_one_leg_balancer *b)
{
    if (b == NULL)
        return;
    b->cp = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    b->err[0] = b->err[1] = BK_R(0.0);
    b->bias[0] = b->bias[1] = BK_R(0.0);
    b->has_bias = 0;
    b->ankle[0] = b->ankle[1] = BK_R(0.0);
    b->hip[0] = b->hip[1] = BK_R(0.0);
    b->swing[0] = b->swing[1] = BK_R(0.0);
    b->sole_prev[0] = b->sole_prev[1] = BK_R(0.0);
    b->sole_rate[0] = b->sole_rate[1] = BK_R(0.0);
    b->has_sole = 0;
    b->com_prev[0] = b->com_prev[1] = BK_R(0.0);
    b->com_last[0] = b->com_last[1] = BK_R(0.0);
    b->com_rate[0] = b->com_rate[1] = BK_R(0.0);
    b->has_com = 0;
    b->com_foot = BK_FOOT_LEFT;
    b->motion_com[0] = b->motion_com[1] = BK_R(0.0);
    b->motion_moving = 0;
    b->pulse[0] = b->pulse[1] = 0;
    b->swing_pulse[0] = b->swing_pulse[1] = 0;
    bk_push_lean_reset(&b->push);
    b->push_lean[0] = b->push_lean[1] = BK_R(0.0);
    b->fade = BK_R(0.0);
    b->stand_foot = BK_FOOT_LEFT;
    b->active = 0;
    b->frames_active = 0;
}

void bk_one_leg_balancer_motion_com(bk_one_leg_balancer *b, const bk_real offset_m[2])
{
    bk_real x, y;
    if (b == NULL)
        return;
    x = offset_m != NULL && bk_is_sane(offset_m[0]) ? offset_m[0] : BK_R(0.0);
    y = offset_m != NULL && bk_is_sane(offset_m[1]) ? offset_m[1] : BK_R(0.0);
    b->motion_moving = x != b->motion_com[0] || y != b->motion_com[1];
    b->motion_com[0] = x;
    b->motion_com[1] = y;
}

/* v moved towards target by at most step. */
static bk_real bk_towards(bk_real v, bk_real target, bk_real step)
{
    return bk_clamp(target, v - step, v + step);
}

/* The sole's tilt and rotation rate from the MEASURED joints: tilt = IMU torso angles + the
 * measured sole orientation relative to the torso (forward kinematics; small angles as in
 * bk_capture_sole_tilt), rate = gyro + that orientation's rate (torso rate = sole rate - d
 * sole_in_torso / dt). The commanded angles would not do: this stage's own hip turn moves the
 * torso, not the sole, with the servo's lag, and read as more fall on its way out and as the
 * fall ending on its way back. The orientation's rate is the mean over two frames (12-bit
 * encoders: 1.5 mrad steps are 0.08 rad/s in one frame). */
static int bk_one_leg_sole_motion(bk_one_leg_balancer *b, const bk_pose *sole_in_torso,
                                  bk_real imu_roll, bk_real imu_pitch, bk_real dt_s,
                                  bk_real tilt[2], bk_vec3 *gyro)
{
    bk_vec3 rpy = bk_m3_to_rpy(&sole_in_torso->rot);
    tilt[0] = imu_roll + rpy.x;
    tilt[1] = imu_pitch + rpy.y;
    if (b->has_sole) {
        bk_real rx = bk_div(rpy.x - b->sole_prev[0], dt_s), ry = bk_div(rpy.y - b->sole_prev[1], dt_s);
        gyro->x += bk_mul(BK_R(0.5), rx + b->sole_rate[0]);
        gyro->y += bk_mul(BK_R(0.5), ry + b->sole_rate[1]);
        b->sole_rate[0] = rx;
        b->sole_rate[1] = ry;
    }
    b->sole_prev[0] = rpy.x;
    b->sole_prev[1] = rpy.y;
    b->has_sole = 1;
    return bk_fabs(tilt[0]) <= BK_ONE_LEG_MAX_TILT_RAD && bk_fabs(tilt[1]) <= BK_ONE_LEG_MAX_TILT_RAD;
}

/* The COM's velocity over the standing sole from the measured joints (m/s, x and y): the mean
 * of the last two frames' differences, as the sole's rate (12-bit encoders: one 1.5 mrad step
 * of the ankle moves the COM ~0.4 mm, 0.02 m/s in one frame). A hit turns the body about the
 * ankle first (the servo gives under the load: 0.05 rad in the hit's frame in nao_sim) while
 * the sole stays flat, and the sole's tilt and rate do not see that; after a stance change the
 * rate starts from 0. */
static void bk_one_leg_com_rate(bk_one_leg_balancer *b, bk_vec3 c, bk_real dt_s)
{
    if (b->has_com && b->com_foot == b->stand_foot) {
        bk_real rx = bk_div(c.x - b->com_prev[0], dt_s), ry = bk_div(c.y - b->com_prev[1], dt_s);
        bk_real mx = bk_mul(BK_R(0.5), rx + b->com_last[0]), my = bk_mul(BK_R(0.5), ry + b->com_last[1]);
        b->com_last[0] = rx;
        b->com_last[1] = ry;
        b->com_rate[0] = bk_is_sane(mx) ? mx : BK_R(0.0);
        b->com_rate[1] = bk_is_sane(my) ? my : BK_R(0.0);
    } else {
        b->com_last[0] = b->com_last[1] = BK_R(0.0);
        b->com_rate[0] = b->com_rate[1] = BK_R(0.0);
    }
    b->com_prev[0] = c.x;
    b->com_prev[1] = c.y;
    b->com_foot = b->stand_foot;
    b->has_com = 1;
}

/* An offset towards its target: away from 0 as fast as the servos go (step per frame), back
 * towards 0 only exponentially (decay per frame, release_tau_s): the hip's turn into the fall
 * took momentum out of the legs, and turning it back fast would put it in again. */
static bk_real bk_one_leg_move(bk_real cur, bk_real target, bk_real step, bk_real decay)
{
    int outwards = (cur >= BK_R(0.0) && target >= cur) || (cur <= BK_R(0.0) && target <= cur) ||
                   (cur > BK_R(0.0) && target < BK_R(0.0)) || (cur < BK_R(0.0) && target > BK_R(0.0));
    if (outwards)
        return bk_towards(cur, target, step);
    return bk_towards(cur, target, bk_min(step, bk_mul(decay, bk_fabs(cur)) + BK_R(0.0002)));
}

/* e = cp - c minus the motion's own undisturbed offset: a one-leg pose on real servos leans a
 * little (the stance's compliance and gear play: 3 deg of roll in nao_sim), which puts the
 * capture point of the unpushed robot up to 15 mm off c. That offset is learned with
 * BK_ONE_LEG_BIAS_TAU_S while the robot is not pushed (e within the deadband of it), and held
 * while it is, so only a push is e. */
static void bk_one_leg_error(bk_one_leg_balancer *b, bk_real ex, bk_real ey, bk_real band,
                             bk_real dt_s)
{
    if (!b->has_bias) {
        b->bias[0] = ex;
        b->bias[1] = ey;
        b->has_bias = 1;
    } else if (bk_fabs(ex - b->bias[0]) <= band && bk_fabs(ey - b->bias[1]) <= band) {
        bk_real a = bk_div(dt_s, dt_s + BK_ONE_LEG_BIAS_TAU_S);
        b->bias[0] += bk_mul(a, ex - b->bias[0]);
        b->bias[1] += bk_mul(a, ey - b->bias[1]);
    }
    b->err[0] = ex - b->bias[0];
    b->err[1] = ey - b->bias[1];
}

/* The hip turn is a pulse (the flywheel's bang-bang of Pratt et al.): out into the fall at
 * the servo's speed while the wanted turn grows, then - once it stops growing or reaches
 * hip_max_rad - back to 0 with release_tau_s, whatever e does; a new pulse only after e fell
 * back into the deadband. Held out, the turned torso puts its mass over the edge the robot
 * falls to (SIL, pushes from the side: the legs kept rolling over the sole edge under a torso
 * held 0.25 rad into the fall). The swing foot's move is the same kind of pulse (its own
 * state, cur and *pulse): moved back and forth with e every frame, its reaction reached e
 * again 2-3 frames later through the servos and kept stand_left shaking after a hit (SIL,
 * results.md's pendulum: +-1 rad/s at ~6 Hz for 4 s). */
static bk_real bk_one_leg_pulse(int *pulse, bk_real cur, bk_real want, bk_real step,
                                bk_real decay)
{
    if (want == BK_R(0.0))
        *pulse = 0; /* re-armed */
    if (*pulse == 0 && want != BK_R(0.0)) {
        bk_real next = bk_towards(cur, want, step);
        if (bk_fabs(want) > bk_fabs(cur) + BK_R(0.001) && ((want > BK_R(0.0)) == (cur >= BK_R(0.0)) ||
                                                           cur == BK_R(0.0)))
            return next; /* still going out */
        *pulse = 1; /* the peak: from here back */
    }
    return bk_towards(cur, BK_R(0.0), bk_min(step, bk_mul(decay, bk_fabs(cur)) + BK_R(0.0002)));
}

/* The part of e beyond the deadband, same sign. */
static bk_real bk_beyond(bk_real e, bk_real band)
{
    return e > band ? e - band : (e < -band ? e + band : BK_R(0.0));
}

void bk_one_leg_balancer_stage(bk_one_leg_balancer *b, const bk_one_leg_params *p,
                               const bk_robot_model *rm, int on, int sensors_ok, int stand,
                               const bk_real q_meas[BK_NUM_JOINTS], bk_real imu_roll,
                               bk_real imu_pitch, bk_vec3 gyro, bk_real dt_s, bk_pose soles[2])
{
    bk_fk_result fk;
    bk_real want_ankle[2] = {BK_R(0.0), BK_R(0.0)}, want_hip[2] = {BK_R(0.0), BK_R(0.0)};
    bk_real want_swing[2] = {BK_R(0.0), BK_R(0.0)};
    bk_real step, decay, tilt[2], push_e[2] = {BK_R(0.0), BK_R(0.0)}, push_h = BK_R(0.25);
    bk_vec3 push_c = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    int one_leg = stand == BK_STAND_LEFT || stand == BK_STAND_RIGHT, i, engaged = 0;
    if (b == NULL || p == NULL || rm == NULL || soles == NULL || !(dt_s > BK_R(0.0)))
        return;
    /* Off and idle (every motion that keeps the paper's PIDs, the kicks): nothing to fade out
     * and no output, so the frame does what the full stage would (the re-armed pulse, no
     * lean) without its FK; ~220 instructions a kick frame. */
    if (!on && bk_one_leg_balancer_idle(b)) {
        b->active = 0;
        b->pulse[0] = b->pulse[1] = 0;
        b->swing_pulse[0] = b->swing_pulse[1] = 0;
        if (one_leg)
            b->stand_foot = stand == BK_STAND_LEFT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
        return;
    }
    step = bk_mul(p->rate_rad_s, dt_s);
    decay = bk_div(dt_s, dt_s + p->release_tau_s);
    b->active = 0;
    if (one_leg)
        b->stand_foot = stand == BK_STAND_LEFT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
    if (on && one_leg && sensors_ok && q_meas != NULL && bk_v3_is_sane(gyro) &&
        bk_is_sane(imu_roll) && bk_is_sane(imu_pitch) && bk_fk(rm, q_meas, &fk) == 0 &&
        bk_one_leg_sole_motion(b, &fk.sole[b->stand_foot], imu_roll, imu_pitch, dt_s, tilt,
                               &gyro)) {
        bk_vec3 c = bk_point_in_sole(&fk.sole[b->stand_foot], fk.com);
        if (bk_v3_is_sane(c)) {
            bk_real h = bk_max(c.z, BK_COM_MIN_HEIGHT_M), ex, ey;
            bk_real tc = bk_capture_time_constant(h); /* s */
            engaged = 1;
            b->cp = bk_capture_point(c, tilt, gyro);
            /* ... plus the COM's own velocity over the sole (.h: the body turning about a
             * compliant ankle while the sole stays flat) */
            {
                /* relative to the motion's own COM move (.h: bk_one_leg_balancer_motion_com) */
                bk_vec3 cr = c;
                cr.x -= b->motion_com[0];
                cr.y -= b->motion_com[1];
                bk_one_leg_com_rate(b, cr, dt_s);
            }
            b->cp.x += bk_mul(tc, b->com_rate[0]);
            b->cp.y += bk_mul(tc, b->com_rate[1]);
            bk_one_leg_error(b, b->cp.x - c.x, b->cp.y - c.y, p->deadband_m, dt_s);
            ex = bk_div(bk_beyond(b->err[0], p->deadband_m), h); /* rad of the body's lean */
            ey = bk_div(bk_beyond(b->err[1], p->deadband_m), h);
            b->active = ex != BK_R(0.0) || ey != BK_R(0.0);
            push_e[0] = b->err[0];
            push_e[1] = b->err[1];
            push_c = c;
            push_h = h;
            if (b->active)
                b->frames_active++;
            /* Ankle: lean the body back against the capture point (theta_x > 0 moves the COM
             * forward: bk_com_balancer.h). */
            want_ankle[0] = bk_clamp(-bk_mul(p->ankle_gain, ex), -p->ankle_max_rad, p->ankle_max_rad);
            want_ankle[1] = bk_clamp(-bk_mul(p->ankle_gain, ey), -p->ankle_max_rad, p->ankle_max_rad);
            /* Hip: turn the torso into the fall. A hip change d turns the torso by -d
             * (bk_gyro_balancer.h); a fall forward (ex > 0) wants the nose down (+ pitch), so
             * d = -gain ex; a fall to the right (ey < 0) wants the right side down (+ roll), so
             * d = +gain ey. */
            want_hip[0] = bk_clamp(bk_mul(p->hip_roll_gain, ey), -p->hip_max_rad, p->hip_max_rad);
            want_hip[1] = bk_clamp(-bk_mul(p->hip_pitch_gain, ex), -p->hip_max_rad, p->hip_max_rad);
            /* Swing leg: against the push (e in m again); sideways only away from the standing
             * leg (the left foot stands: the right foot moves only to -y). */
            want_swing[0] = bk_clamp(-bk_mul(p->swing_gain, bk_mul(ex, h)), -p->swing_max_m, p->swing_max_m);
            want_swing[1] = bk_clamp(-bk_mul(p->swing_gain, bk_mul(ey, h)), -p->swing_max_m, p->swing_max_m);
            if (b->stand_foot == BK_FOOT_LEFT)
                want_swing[1] = bk_min(want_swing[1], BK_R(0.0));
            else
                want_swing[1] = bk_max(want_swing[1], BK_R(0.0));
            /* The swing leg acts on pushes that are mostly fore / aft only: what it gains is
             * the reaction of its fast turn about the hip (moved at a quarter of that speed it
             * gained nothing in SIL), and sideways that reaction rolls the body over the
             * standing edge - in the rebound after a push towards the lifted foot it did (SIL,
             * stand_left from 270 deg: 1.02 -> 0.44 kg with it, 0.93 with this rule). */
            if (bk_fabs(ey) > bk_fabs(ex))
                want_swing[0] = want_swing[1] = BK_R(0.0);
            /* ...and none while the motion moves the COM itself (.h:
             * bk_one_leg_balancer_motion_com). */
            if (b->motion_moving)
                want_swing[0] = want_swing[1] = BK_R(0.0);
        }
    }
    b->fade = bk_towards(b->fade, engaged ? BK_R(1.0) : BK_R(0.0), bk_div(dt_s, BK_ONE_LEG_FADE_S));
    bk_push_lean_step(&b->push, p, rm, engaged, push_e, push_c, b->stand_foot, push_h, dt_s,
                      b->push_lean);
    for (i = 0; i < 2; ++i) {
        b->ankle[i] = bk_one_leg_move(b->ankle[i], bk_mul(want_ankle[i], b->fade), step, decay);
        b->swing[i] = bk_one_leg_pulse(&b->swing_pulse[i], b->swing[i],
                                       bk_mul(want_swing[i], b->fade), bk_mul(step, BK_R(0.2)),
                                       decay);
        b->hip[i] = bk_one_leg_pulse(&b->pulse[i], b->hip[i], bk_mul(want_hip[i], b->fade), step,
                                     decay);
    }
    {
        int sw = b->stand_foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
        soles[sw].pos.x += b->swing[0];
        soles[sw].pos.y += b->swing[1];
    }
    {
        /* the ankle lean and the push-aware stance's, both faded with the stage */
        bk_real lean[2];
        lean[0] = b->ankle[0] + bk_mul(b->push_lean[0], b->fade);
        lean[1] = b->ankle[1] + bk_mul(b->push_lean[1], b->fade);
        if (lean[0] != BK_R(0.0) || lean[1] != BK_R(0.0)) {
            bk_real share[2] = {BK_R(0.0), BK_R(0.0)};
            share[b->stand_foot] = BK_R(1.0);
            bk_com_balancer_apply_tilt_shares(lean, share, rm->hip_offset_y, soles);
        }
    }
}

void bk_one_leg_balancer_apply_joints(const bk_one_leg_balancer *b, bk_real q[BK_NUM_JOINTS])
{
    if (b == NULL || q == NULL)
        return;
    if (b->stand_foot == BK_FOOT_LEFT) {
        q[BK_J_L_HIP_ROLL] += b->hip[0];
        q[BK_J_L_HIP_PITCH] += b->hip[1];
    } else {
        q[BK_J_R_HIP_ROLL] += b->hip[0];
        q[BK_J_R_HIP_PITCH] += b->hip[1];
    }
}
