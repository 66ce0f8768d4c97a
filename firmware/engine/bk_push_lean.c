/* bk_push_lean.c - the push-aware stance of the one-leg stage (what and why: the header). */
#include "bk_push_lean.h"

#include <stddef.h>

#include "bk_capture_step.h"

void bk_push_lean_reset(bk_push_lean *s)
{
    int i;
    if (s == NULL)
        return;
    s->shift[0] = s->shift[1] = BK_R(0.0);
    s->dir[0] = s->dir[1] = BK_R(0.0);
    s->e_prev[0] = s->e_prev[1] = BK_R(0.0);
    s->has_prev = 0;
    for (i = 0; i < BK_PUSH_LEAN_HIST; ++i)
        s->hist[i][0] = s->hist[i][1] = BK_R(0.0);
    s->phase = 0;
    s->held_s = BK_R(0.0);
    s->room_m = BK_R(0.0);
    s->peak_m = BK_R(0.0);
    s->peak_pred_m = BK_R(0.0);
    s->quiet_s = BK_PUSH_LEAN_QUIET_S;
    s->pushes = 0;
}

/* Distance along u from a (one coordinate) to the side at lo / hi it runs towards; a huge
 * value when u does not move that coordinate. */
static bk_real bk_push_lean_axis_room(bk_real a, bk_real u, bk_real lo, bk_real hi)
{
    if (u > BK_R(0.001))
        return bk_div(hi - a, u);
    if (u < BK_R(-0.001))
        return bk_div(lo - a, u);
    return BK_R(1.0);
}

bk_real bk_push_lean_room(const bk_robot_model *rm, int foot, bk_vec3 c, const bk_real u[2])
{
    /* The sole outline in S: x from -back to front, y from -right to left (the left foot's
     * outer side is +y, the right foot's -y: bk_fk_sole_corners). */
    bk_real left = foot == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    bk_real right = foot == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    bk_real r;
    if (c.x < -rm->sole_back || c.x > rm->sole_front || c.y < -right || c.y > left)
        return BK_R(0.0);
    r = bk_min(bk_push_lean_axis_room(c.x, u[0], -rm->sole_back, rm->sole_front),
               bk_push_lean_axis_room(c.y, u[1], -right, left));
    return bk_max(r, BK_R(0.0));
}

/* v moved towards target (both 2-D) by at most step as a vector, so its direction changes
 * smoothly. */
static void bk_push_lean_towards(bk_real v[2], const bk_real target[2], bk_real step)
{
    bk_real dx = target[0] - v[0], dy = target[1] - v[1];
    bk_real d = bk_sqrt(bk_mul(dx, dx) + bk_mul(dy, dy));
    if (!(d > step)) {
        v[0] = target[0];
        v[1] = target[1];
        return;
    }
    v[0] += bk_mul(dx, bk_div(step, d));
    v[1] += bk_mul(dy, bk_div(step, d));
}

/* The part of v beyond band, same sign. */
static bk_real bk_push_lean_beyond(bk_real v, bk_real band)
{
    return v > band ? v - band : (v < -band ? v + band : BK_R(0.0));
}

void bk_push_lean_step(bk_push_lean *s, const bk_one_leg_params *p, const bk_robot_model *rm,
                       int engaged, const bk_real err[2], bk_vec3 c, int foot, bk_real h,
                       bk_real dt_s, bk_real lean[2])
{
    bk_real target[2] = {BK_R(0.0), BK_R(0.0)}, e[2], ep[2], step, mag;
    int i, lag_frames;
    lean[0] = lean[1] = BK_R(0.0);
    if (s == NULL || p == NULL || rm == NULL || err == NULL || !(dt_s > BK_R(0.0)))
        return;
    h = bk_is_sane(h) && h > BK_R(0.1) ? h : BK_R(0.1);
    step = bk_mul(bk_mul(p->rate_rad_s, h), dt_s);
    /* the lag in whole frames, rounded (no float: the fixed-point build has none) */
    lag_frames = 0;
    while (lag_frames < BK_PUSH_LEAN_HIST - 3 &&
           bk_mul(bk_from_int(lag_frames) + BK_R(0.5), dt_s) < p->push_lag_s)
        lag_frames++;
    if (!engaged || !(p->push_max_m > BK_R(0.0)) || !bk_is_sane(err[0]) || !bk_is_sane(err[1])) {
        if (!engaged) {
            s->phase = 0;
            s->quiet_s = BK_PUSH_LEAN_QUIET_S;
        }
        s->has_prev = 0;
    } else {
        /* The shift's own motion is in the capture point too (the COM's velocity over the
         * sole times Tc, the stage's two-frame mean), once the servos have followed it (the
         * lag): taken out, so the lean neither arms itself nor reads as the push ending. */
        bk_real tc = bk_capture_time_constant(h);
        bk_real k = bk_div(tc, bk_mul(BK_R(2.0), dt_s));
        for (i = 0; i < 2; ++i) {
            bk_real own = bk_mul(k, s->hist[lag_frames][i] - s->hist[lag_frames + 2][i]);
            e[i] = bk_push_lean_beyond(err[i] - own, p->deadband_m);
        }
        /* e predicted over the command's lag (header) */
        ep[0] = e[0];
        ep[1] = e[1];
        if (s->has_prev && p->push_lag_s > BK_R(0.0)) {
            bk_real kl = bk_div(p->push_lag_s, dt_s);
            ep[0] += bk_mul(kl, e[0] - s->e_prev[0]);
            ep[1] += bk_mul(kl, e[1] - s->e_prev[1]);
        }
        s->e_prev[0] = e[0];
        s->e_prev[1] = e[1];
        s->has_prev = 1;
        mag = bk_sqrt(bk_mul(ep[0], ep[0]) + bk_mul(ep[1], ep[1]));
        /* re-armed once e stayed in the deadband BK_PUSH_LEAN_QUIET_S: the rebounds of one push
         * are not new pushes (leaning into each of them kept the robot rocking fore / aft at
         * +-0.1 rad for 3 s in SIL, 225 deg) */
        if (e[0] == BK_R(0.0) && e[1] == BK_R(0.0)) {
            s->quiet_s = bk_min(s->quiet_s + dt_s, BK_PUSH_LEAN_QUIET_S);
            if (s->phase == 2 && s->quiet_s >= BK_PUSH_LEAN_QUIET_S)
                s->phase = 0;
        } else {
            s->quiet_s = BK_R(0.0);
        }
        /* armed by a push that is there (e beyond the deadband) and predicted beyond the
         * trigger; e's own fall back at the end of a push predicts a push the other way */
        if (s->phase == 0 && (e[0] != BK_R(0.0) || e[1] != BK_R(0.0)) &&
            bk_mul(ep[0], e[0]) + bk_mul(ep[1], e[1]) > BK_R(0.0) && mag > p->push_trigger_m &&
            bk_is_sane(mag)) {
            s->dir[0] = -bk_div(ep[0], mag);
            s->dir[1] = -bk_div(ep[1], mag);
            s->phase = 1;
            s->held_s = BK_R(0.0);
            s->peak_m = BK_R(0.0);
            s->peak_pred_m = BK_R(0.0);
            s->pushes++;
            /* the room from where the COM is as the push is seen (a target that stays put) */
            s->room_m = bk_clamp(bk_push_lean_room(rm, foot, c, s->dir) - p->push_margin_m,
                                 BK_R(0.0), p->push_max_m);
        }
        if (s->phase == 1) {
            /* still pushed the push's way: e against the shift's direction and not yet fallen
             * back from its peak (BK_PUSH_LEAN_PEAK_SHARE: the capture point turning back is the
             * push taken out; a lean held beyond it throws the rebound over the other edge) */
            bk_real along = -(bk_mul(e[0], s->dir[0]) + bk_mul(e[1], s->dir[1]));
            s->held_s += dt_s;
            s->peak_m = bk_max(s->peak_m, along);
            if (!(along > bk_mul(BK_PUSH_LEAN_PEAK_SHARE, s->peak_m)) || s->held_s > BK_PUSH_LEAN_HOLD_S)
                s->phase = 2;
        }
        if (s->phase == 1) {
            /* sized to the push: push_gain times the largest predicted e along it so far,
             * within the room (a full lean against a small push threw the robot over the
             * other edge: SIL, 45 deg, 0.25 kg, 45 mm back) */
            bk_real along_p = -(bk_mul(ep[0], s->dir[0]) + bk_mul(ep[1], s->dir[1]));
            bk_real size;
            s->peak_pred_m = bk_max(s->peak_pred_m, along_p);
            size = bk_min(s->room_m, bk_mul(p->push_gain, s->peak_pred_m));
            target[0] = bk_mul(size, s->dir[0]);
            target[1] = bk_mul(size, s->dir[1]);
        }
    }
    if (s->phase != 1) {
        /* back exponentially (release_tau_s), at most at the servos' speed */
        bk_real a = bk_div(dt_s, dt_s + p->release_tau_s);
        bk_real n = bk_sqrt(bk_mul(s->shift[0], s->shift[0]) + bk_mul(s->shift[1], s->shift[1]));
        step = bk_min(step, bk_mul(a, n) + BK_R(0.0002));
    }
    bk_push_lean_towards(s->shift, target, step);
    for (i = BK_PUSH_LEAN_HIST - 1; i > 0; --i) {
        s->hist[i][0] = s->hist[i - 1][0];
        s->hist[i][1] = s->hist[i - 1][1];
    }
    s->hist[0][0] = s->shift[0];
    s->hist[0][1] = s->shift[1];
    lean[0] = bk_div(s->shift[0], h);
    lean[1] = bk_div(s->shift[1], h);
}
