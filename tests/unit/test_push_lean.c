/* test_push_lean.c - the one-leg stage's push-aware stance (bk_push_lean.h): off by default;
 * a push arms a COM shift AWAY from it, bounded by the sole edge minus the margin and by
 * push_max, moving at most the servos' speed; held while the push lasts, then back to 0; no
 * new lean until e was back in the deadband; its own motion does not arm it; through the
 * stage, the lean turns the standing foot's target. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_balance_params.h"
#include "bk_engine.h"
#include "bk_one_leg_balancer.h"
#include "bk_push_lean.h"

#define DT 0.02f
#define H 0.25f
#define ROLL -0.25f /* rad: both legs rolled, the body over the left sole (c.y -16 mm) */

static void params(bk_one_leg_params *p)
{
    bk_one_leg_params_default(p);
    p->push_max_m = 0.03f;
    p->push_margin_m = 0.01f;
    p->push_trigger_m = 0.02f;
    p->push_lag_s = 0.0f;
}

static void steps(bk_push_lean *s, const bk_one_leg_params *p, int n, bk_real ex, bk_real ey,
                  bk_vec3 c, bk_real lean[2], bk_real *max_step)
{
    int k;
    for (k = 0; k < n; ++k) {
        bk_real e[2], before[2];
        /* the measured e: the push plus the shift's own motion after the lag (the COM's
         * velocity over the sole, two-frame mean, times Tc) */
        int lag = (int)(p->push_lag_s / DT + 0.5f);
        bk_real tc = sqrtf(H / 9.81f);
        e[0] = ex + tc * (s->hist[lag][0] - s->hist[lag + 2][0]) / (2.0f * DT);
        e[1] = ey + tc * (s->hist[lag][1] - s->hist[lag + 2][1]) / (2.0f * DT);
        before[0] = s->shift[0];
        before[1] = s->shift[1];
        bk_push_lean_step(s, p, &bk_robot_nao_v5, 1, e, c, BK_FOOT_LEFT, H, DT, lean);
        if (max_step != NULL)
            *max_step = fmaxf(*max_step, hypotf(s->shift[0] - before[0], s->shift[1] - before[1]));
    }
}

/* The room along a direction: to the toe 114 mm, the heel 48, the left foot's outer side (+y)
 * 48 and inner side 38 mm from the sole point; 0 outside the sole. */
static void test_room(void **st)
{
    const bk_real fwd[2] = {1.0f, 0.0f}, back[2] = {-1.0f, 0.0f}, left[2] = {0.0f, 1.0f},
                  right[2] = {0.0f, -1.0f};
    bk_real diag[2] = {0.70710678f, -0.70710678f};
    bk_vec3 c = bk_v3(0.02f, 0.0f, H);
    (void)st;
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, fwd), 0.094f, 1e-5f);
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, back), 0.068f, 1e-5f);
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, left), 0.048f, 1e-5f);
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, right), 0.038f, 1e-5f);
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_RIGHT, c, right), 0.048f, 1e-5f);
    /* diagonally: the inner side (38 mm across) comes first, at 38 / cos 45 */
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, diag), 0.0537401f, 1e-4f);
    c.x = 0.2f;
    assert_float_equal(bk_push_lean_room(&bk_robot_nao_v5, BK_FOOT_LEFT, c, back), 0.0f, 0.0f);
}

/* push_max 0 (the default): nothing, whatever the push. */
static void test_off_by_default(void **st)
{
    bk_push_lean s;
    bk_one_leg_params p;
    bk_real lean[2];
    (void)st;
    bk_one_leg_params_default(&p);
    assert_true(bk_one_leg_params_valid(&p));
    assert_float_equal(p.push_max_m, 0.0f, 0.0f);
    bk_push_lean_reset(&s);
    steps(&s, &p, 20, 0.08f, 0.0f, bk_v3(0.02f, 0.0f, H), lean, NULL);
    assert_true(bk_push_lean_idle(&s));
    assert_float_equal(lean[0], 0.0f, 0.0f);
    assert_float_equal(lean[1], 0.0f, 0.0f);
    p.push_max_m = NAN;
    assert_false(bk_one_leg_params_valid(&p));
    bk_one_leg_params_default(&p);
    p.push_max_m = 0.09f; /* beyond any sole */
    assert_false(bk_one_leg_params_valid(&p));
}

/* A push forward (e.x > 0, the robot falls to the toe) moves the COM target back, to the heel
 * minus the margin or push_max, whichever is nearer, at most rate * h per second; the lean is
 * the shift over h with theta_x < 0 (COM back). Noise inside the trigger does nothing. */
static void test_push_forward_leans_back(void **st)
{
    bk_push_lean s;
    bk_one_leg_params p;
    bk_real lean[2], max_step = 0.0f;
    const bk_vec3 c = bk_v3(0.02f, 0.0f, H);
    (void)st;
    params(&p);
    bk_push_lean_reset(&s);
    steps(&s, &p, 50, 0.012f, -0.01f, c, lean, NULL); /* beyond the deadband, below the trigger */
    assert_true(bk_push_lean_idle(&s));
    steps(&s, &p, 30, 0.06f, 0.0f, c, lean, &max_step);
    assert_int_equal(s.pushes, 1);
    assert_float_equal(s.shift[0], -0.03f, 1e-6f); /* push_max: the heel is 68 mm back */
    assert_float_equal(s.shift[1], 0.0f, 1e-6f);
    assert_true(max_step <= p.rate_rad_s * H * DT + 1e-6f);
    assert_true(max_step > 0.5f * p.rate_rad_s * H * DT); /* as fast as the servos */
    assert_float_equal(lean[0], -0.03f / H, 1e-5f);
    /* near the heel the edge bounds it: 5 mm of room minus nothing left past the margin */
    bk_push_lean_reset(&s);
    steps(&s, &p, 30, 0.06f, 0.0f, bk_v3(-0.025f, 0.0f, H), lean, NULL);
    assert_float_equal(s.shift[0], -0.013f, 1e-5f); /* 48 - 25 - 10 mm */
}

/* Sideways: a push to the right (e.y < 0) moves the target left, towards the outer side. */
static void test_push_sideways(void **st)
{
    bk_push_lean s;
    bk_one_leg_params p;
    bk_real lean[2];
    (void)st;
    params(&p);
    bk_push_lean_reset(&s);
    steps(&s, &p, 30, 0.0f, -0.05f, bk_v3(0.02f, 0.0f, H), lean, NULL);
    assert_float_equal(s.shift[1], 0.03f, 1e-6f);
    assert_true(lean[1] > 0.1f);
    /* to the left: towards the inner side, 38 - 10 mm */
    bk_push_lean_reset(&s);
    steps(&s, &p, 30, 0.0f, 0.05f, bk_v3(0.02f, 0.0f, H), lean, NULL);
    assert_float_equal(s.shift[1], -0.028f, 1e-5f);
}

/* Held while the push lasts; once e is back the shift returns (release_tau) to 0; a rebound
 * the other way leans only after e stayed inside the deadband BK_PUSH_LEAN_QUIET_S. */
static void test_release_and_rearm(void **st)
{
    bk_push_lean s;
    bk_one_leg_params p;
    bk_real lean[2], max_step = 0.0f;
    const bk_vec3 c = bk_v3(0.02f, 0.0f, H);
    (void)st;
    params(&p);
    bk_push_lean_reset(&s);
    steps(&s, &p, 10, 0.06f, 0.0f, c, lean, NULL);
    assert_int_equal(s.phase, 1);
    /* the rebound right away (e through 0 without a frame in the deadband is impossible for
     * a real e; here it jumps): released, not re-armed */
    steps(&s, &p, 1, -0.06f, 0.0f, c, lean, NULL);
    assert_int_equal(s.phase, 2);
    steps(&s, &p, 10, -0.06f, 0.0f, c, lean, &max_step);
    assert_int_equal(s.pushes, 1);
    assert_true(s.shift[0] < 0.0f && s.shift[0] > -0.03f); /* going back, not the other way */
    /* e back in the deadband for less than BK_PUSH_LEAN_QUIET_S: a rebound, no new lean */
    steps(&s, &p, (int)(BK_PUSH_LEAN_QUIET_S / DT) - 5, 0.0f, 0.0f, c, lean, NULL);
    steps(&s, &p, 5, -0.06f, 0.0f, c, lean, NULL);
    assert_int_equal(s.pushes, 1);
    assert_true(s.shift[0] <= 0.0f);
    steps(&s, &p, 200, 0.0f, 0.0f, c, lean, NULL);
    assert_true(bk_push_lean_idle(&s));
    assert_int_equal(s.phase, 0);
    steps(&s, &p, 30, -0.06f, 0.0f, c, lean, NULL);
    assert_int_equal(s.pushes, 2);
    assert_float_equal(s.shift[0], 0.03f, 1e-6f);
    /* a push that stays is not held forever */
    steps(&s, &p, (int)(BK_PUSH_LEAN_HOLD_S / DT) + 60, -0.06f, 0.0f, c, lean, NULL);
    assert_true(fabsf(s.shift[0]) < 0.01f);
    /* not engaged (a stance change, a bad sensor): back, and armed again */
    bk_push_lean_reset(&s);
    steps(&s, &p, 10, 0.06f, 0.0f, c, lean, NULL);
    {
        bk_real e[2] = {0.06f, 0.0f};
        bk_push_lean_step(&s, &p, &bk_robot_nao_v5, 0, e, c, BK_FOOT_LEFT, H, DT, lean);
    }
    assert_int_equal(s.phase, 0);
    assert_true(s.shift[0] > -0.03f);
}

/* The shift's own motion, as it reaches the capture point through the COM's velocity after
 * the lag, is not a push: an e that is exactly that term arms nothing. */
static void test_own_motion_is_not_a_push(void **st)
{
    bk_push_lean s;
    bk_one_leg_params p;
    bk_real lean[2];
    const bk_vec3 c = bk_v3(0.02f, 0.0f, H);
    int k;
    (void)st;
    params(&p);
    p.push_lag_s = 0.06f;
    bk_push_lean_reset(&s);
    steps(&s, &p, 3, 0.06f, 0.0f, c, lean, NULL); /* one push: the lean goes back */
    for (k = 0; k < 40; ++k) {
        /* e = Tc * the two-frame mean rate of the shift 3 frames ago (the lag) */
        bk_real tc = sqrtf(H / 9.81f), e[2];
        e[0] = tc * (s.hist[3][0] - s.hist[5][0]) / (2.0f * DT);
        e[1] = 0.0f;
        if (k < 4)
            e[0] += 0.06f; /* the push itself for a few frames more */
        bk_push_lean_step(&s, &p, &bk_robot_nao_v5, 1, e, c, BK_FOOT_LEFT, H, DT, lean);
    }
    assert_int_equal(s.pushes, 1);
}

/* Through the stage: a lean moves the standing (left) foot's target relative to the hip,
 * i.e. the body about the ankle; without push_max nothing moves. */
static void test_stage_applies_the_lean(void **st)
{
    bk_one_leg_balancer b;
    bk_one_leg_params p;
    bk_engine e;
    bk_real q[BK_NUM_JOINTS];
    int k;
    bk_pose soles[2];
    (void)st;
    bk_engine_init(&e, NULL);
    memcpy(q, e.meas_joints, sizeof q);
    q[BK_J_L_HIP_ROLL] += ROLL;
    q[BK_J_L_ANKLE_ROLL] -= ROLL;
    q[BK_J_R_HIP_ROLL] += ROLL;
    q[BK_J_R_ANKLE_ROLL] -= ROLL;
    params(&p);
    bk_one_leg_balancer_reset(&b);
    for (k = 0; k < 60; ++k) {
        int push = k >= 50;
        soles[0].pos = bk_v3(0.0f, 0.05f, -0.2f);
        soles[1].pos = bk_v3(0.0f, -0.05f, -0.18f);
        soles[0].rot = soles[1].rot = bk_m3_from_rpy(bk_v3(0.0f, 0.0f, 0.0f));
        /* pitching forward 1 rad/s: the capture point runs ahead of the COM */
        bk_one_leg_balancer_stage(&b, &p, &bk_robot_nao_v5, 1, 1, BK_STAND_LEFT, q, 0.0f,
                                  push ? 0.03f : 0.0f, bk_v3(0.0f, push ? 1.0f : 0.0f, 0.0f), DT,
                                  soles);
    }
    assert_int_equal(b.push.pushes, 1);
    assert_true(b.push_lean[0] < -0.05f);
    /* a lean of the body back about the ankle: the foot target moves forward of the hip */
    assert_true(soles[0].pos.x > 0.005f);
    assert_float_equal(soles[1].pos.x, 0.0f, 1e-6f); /* the lifted foot's own target */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_room),
        cmocka_unit_test(test_off_by_default),
        cmocka_unit_test(test_push_forward_leans_back),
        cmocka_unit_test(test_push_sideways),
        cmocka_unit_test(test_release_and_rearm),
        cmocka_unit_test(test_own_motion_is_not_a_push),
        cmocka_unit_test(test_stage_applies_the_lean),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
