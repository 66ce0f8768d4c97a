/* bk_push_lean.h - the one-leg stage's push-aware stance: once a push is seen, the COM target
 * moves AWAY from it, towards the sole edge the capture point is heading from, as far as that
 * edge minus a margin (the ankle strategy to its limit), and back once the push is taken out.
 *
 * Why: a one-leg robot's toppling mass from a side grows with the distance from its COM to the
 * sole edge it tips over (the capture point's excess over that edge grows with the bob's
 * impulse: tools/balance_ceiling.py), so one static stance is a compromise - stand_left's
 * 20 mm forward gained the front pushes and cost the ones from behind (docs/balance.md,
 * stance). A stance that follows the push can keep the undisturbed robot centred and still
 * give each push the room on the side it needs, for as long as the push lasts.
 *
 * What (every frame of the one-leg stage, standing sole frame S, m):
 *   e    = the stage's push (bk_one_leg_balancer: capture point minus the unpushed one) minus
 *          the shift's own motion as it reaches the capture point (the COM's velocity over the
 *          sole times Tc, push_lag_s after the command), beyond the deadband; predicted over
 *          the lag as ep = e + push_lag_s de/dt (push_lag_s: one 20 ms frame of command delay
 *          plus the servo's response, docs/sim.md);
 *   arm  when |ep| > push_trigger_m (with e itself beyond the deadband and the same way): a
 *          lean along u = -ep / |ep| (the direction the COM target goes), latched for this
 *          push; its size is push_gain times the largest ep along the push so far, within
 *          the room from the COM c to the sole outline along u minus push_margin_m (taken as
 *          the push is seen) and push_max_m;
 *   out  at the servos' speed while e along the push grows; once it fell back to
 *          BK_PUSH_LEAN_PEAK_SHARE of its peak (the push is taken out), or after
 *          BK_PUSH_LEAN_HOLD_S, back to 0 with the stage's release_tau_s (a pulse: held on, the
 *          leaned COM met the rebound on the other edge);
 *   re-armed only after e stayed in the deadband BK_PUSH_LEAN_QUIET_S (a push's rebounds are
 *          no new pushes: leaning into each of them rocked the robot for seconds in SIL).
 * The shift moves at most rate_rad_s * h per second (the leg servos' speed) and its vector
 * moves as a whole, so a new direction never steps. It is applied as a lean of the standing
 * leg about its ankle, shift / h (rad), with the stage's ankle lean (bk_com_balancer's
 * tilt shares): theta_x > 0 moves the COM forward, theta_y > 0 to the left.
 * push_max_m 0 (the default) switches it off. */
#ifndef BK_PUSH_LEAN_H
#define BK_PUSH_LEAN_H

#include "bk_balance_params.h"
#include "bk_limb.h"
#include "bk_robot_model.h"
#include "bk_vec3.h"

/* The longest a lean is held while the push lasts: a COM held leaned after the robot has
 * stopped would throw it back over the other edge; 1 s is longer than any pendulum push lasts
 * in SIL (the capture point is back inside 0.3-0.6 s after the hit). */
#define BK_PUSH_LEAN_HOLD_S BK_R(1.0)
/* A new lean only after e stayed inside the deadband this long (a push's rebounds are no new
 * pushes; the capture point settles within ~1.5 s of a hit in SIL). */
#define BK_PUSH_LEAN_QUIET_S BK_R(0.5)
/* The lean goes back once e along the push has fallen to this share of its peak. */
#define BK_PUSH_LEAN_PEAK_SHARE BK_R(0.8)

#define BK_PUSH_LEAN_HIST 8 /* frames of the shift kept (its own motion after the lag) */

typedef struct {
    bk_real hist[BK_PUSH_LEAN_HIST][2]; /* the shift of this and the last frames, m */
    bk_real shift[2];   /* applied COM shift (x, y in S), m */
    bk_real dir[2];     /* latched unit direction of this push's shift (opposite the push) */
    bk_real e_prev[2];  /* last e, m (for de/dt) */
    int has_prev;
    int phase;          /* 0 armed, 1 leaning (out / hold), 2 released (until e is back) */
    bk_real held_s;     /* time in phase 1 */
    bk_real quiet_s;    /* how long e has been inside the deadband (up to the QUIET time) */
    bk_real peak_m;     /* this push's largest e along -dir so far, m */
    bk_real peak_pred_m;/* ...of the predicted e, m (the lean's size) */
    bk_real room_m;     /* this push's shift: the room along dir at the trigger - margin */
    unsigned long pushes; /* leans armed so far */
} bk_push_lean;

void bk_push_lean_reset(bk_push_lean *s);

/* One frame. err: the stage's e (x, y, m; the deadband is taken here, after the shift's own
 * motion); c: the COM over the
 * standing sole (S, m); foot: BK_FOOT_LEFT / RIGHT (for the sole's inner / outer side); h: the
 * COM height, m; engaged: the stage has a valid estimate this frame (else the shift goes back
 * and nothing arms). Writes the lean (theta_x, theta_y, rad) to add to the standing leg's. */
void bk_push_lean_step(bk_push_lean *s, const bk_one_leg_params *p, const bk_robot_model *rm,
                       int engaged, const bk_real err[2], bk_vec3 c, int foot, bk_real h,
                       bk_real dt_s, bk_real lean[2]);

/* The room from c (S, m) to foot's sole outline along the unit direction u (x, y), m: the
 * distance to the first edge the ray meets; 0 when c is outside the sole. */
bk_real bk_push_lean_room(const bk_robot_model *rm, int foot, bk_vec3 c, const bk_real u[2]);

static inline int bk_push_lean_idle(const bk_push_lean *s)
{
    return s->shift[0] == BK_R(0.0) && s->shift[1] == BK_R(0.0);
}

#endif /* BK_PUSH_LEAN_H */
