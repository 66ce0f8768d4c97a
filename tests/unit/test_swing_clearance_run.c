/* test_swing_clearance_run.c - the whole-motion check as a run that stops where a phase's
 * points apply and goes on from a copy (bk_swing_clearance_run.h): over the planner's kicks
 * of every family (both feet, every 10 deg, the region's centre and two corners) a run stopped
 * at the contact phase (and one stopped after it) and then finished gives, bit for bit, the
 * result of bk_swing_clearance_check_motion; a copy of the stopped run finished with the
 * contact target moved gives what a whole check of the moved points gives (and not what the
 * unmoved one gives: the move matters); a point that does not apply fails where the whole
 * check fails; bad calls fail with the result reset. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_swing_clearance_run.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846

static bk_test_kicks g_k;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

/* The planned points of the planner's pick for foot at deg, the ball at the region's centre
 * (corner 0) or a corner (1 back-left, 2 forward-right of the kick line); the contact phase and
 * its kicking-foot position point's index. 0 points when the planner picks nothing there. */
static int planned(int foot, int deg, int corner, const bk_motion **mo, bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS],
                   int *contact, int *ipos)
{
    static const double ca[3] = {0, -1, 1}, cb[3] = {0, 1, -1};
    const double th = deg * PI / 180.0;
    const int i = bk_test_kicks_choice(foot, th);
    const int kpos = foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    bk_kick_plan_info reg, inf;
    bk_vec3 ball;
    double da, db;
    int n = 0, k, rc;
    if (i < 0)
        return 0;
    *mo = &g_k.m[i][foot];
    if (bk_kick_region(&bk_robot_nao_v5, *mo, (bk_real)th, 0.0f, &reg) != 0)
        return 0;
    da = 0.999 * ca[corner] * (double)(ca[corner] > 0 ? reg.forward_m : reg.back_m);
    db = 0.999 * cb[corner] * (double)(cb[corner] > 0 ? reg.left_m : reg.right_m);
    ball = bk_v3((bk_real)((double)reg.kick_position.x + da * cos(th) - db * sin(th)),
                 (bk_real)((double)reg.kick_position.y + da * sin(th) + db * cos(th)), (*mo)->nominal_ball.z);
    rc = bk_kick_plan(&bk_robot_nao_v5, *mo, ball, (bk_real)th, p, &n, &inf);
    assert_int_equal(rc & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
    *contact = -1;
    for (k = 0; k < (*mo)->num_phases; ++k)
        if (((*mo)->phases[k].dynamic_limbs >> kpos) & 1)
            *contact = k;
    *ipos = -1;
    for (k = 0; k < n; ++k)
        if (p[k].phase == *contact && p[k].limb == kpos)
            *ipos = k;
    assert_true(*contact >= 1 && *ipos >= 0);
    return n;
}

static void test_stopped_runs_finish_as_whole_checks(void **state)
{
    int foot, deg, corner, kicks = 0, differ = 0;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (deg = -90; deg <= 90; deg += 10)
            for (corner = 0; corner < 3; ++corner) {
                const bk_motion *m = NULL;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
                bk_swing_clearance whole, moved_whole;
                bk_swing_clearance_run r, at, after;
                int contact, ipos;
                const int n = planned(foot, deg, corner, &m, p, &contact, &ipos);
                if (n == 0)
                    continue;
                ++kicks;
                assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, p, n, &whole), 0);
                /* stopped where the contact phase starts, then on to the end */
                assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, p, n), 0);
                assert_int_equal(bk_swing_clearance_run_until(&r, p, n, contact), 1);
                assert_int_equal(r.k, contact);
                at = r;
                /* stopped again where the next phase starts (the kicks have one after it) */
                assert_int_equal(bk_swing_clearance_run_until(&r, p, n, contact + 1), 1);
                after = r;
                assert_int_equal(bk_swing_clearance_run_until(&r, p, n, -1), 0);
                assert_memory_equal(&r.out, &whole, sizeof whole);
                assert_int_equal(bk_swing_clearance_run_until(&after, p, n, -1), 0);
                assert_memory_equal(&after.out, &whole, sizeof whole);
                /* the copy stopped at the contact, finished with the contact target 3 mm inward */
                memcpy(q, p, sizeof p);
                q[ipos].target.y += foot == BK_FOOT_RIGHT ? 0.003f : -0.003f;
                assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, q, n, &moved_whole), 0);
                assert_int_equal(bk_swing_clearance_run_until(&at, q, n, -1), 0);
                assert_memory_equal(&at.out, &moved_whole, sizeof whole);
                differ += memcmp(&moved_whole, &whole, sizeof whole) != 0;
            }
    fprintf(stderr, "  %d kicks, %d of them checked differently with the moved contact\n", kicks, differ);
    assert_true(kicks >= 60);
    assert_int_equal(differ, kicks); /* the frames after the contact depend on its point */
}

static void test_a_point_that_does_not_apply_fails_as_the_whole_check(void **state)
{
    const bk_motion *m = NULL;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance whole;
    bk_swing_clearance_run r;
    int contact, ipos, i, late = -1;
    const int n = planned(BK_FOOT_RIGHT, 0, 0, &m, p, &contact, &ipos);
    (void)state;
    for (i = 0; i < n; ++i)
        if (p[i].phase > contact)
            late = i;
    assert_true(late >= 0);
    p[late].target.x = (bk_real)NAN; /* a phase after the contact */
    assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, p, n, &whole), -1);
    assert_int_equal(whole.frames, 0);
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, p, n), 0);
    assert_int_equal(bk_swing_clearance_run_until(&r, p, n, contact), 1); /* not reached yet */
    assert_int_equal(bk_swing_clearance_run_until(&r, p, n, -1), -1);
    assert_memory_equal(&r.out, &whole, sizeof whole); /* reset: nothing checked */
}

static void test_bad_calls(void **state)
{
    const bk_motion *m = NULL;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance_run r;
    bk_trajectory tr;
    bk_motion bad;
    int contact, ipos;
    const int n = planned(BK_FOOT_RIGHT, 0, 0, &m, p, &contact, &ipos);
    (void)state;
    assert_int_equal(bk_swing_clearance_run_motion(NULL, &bk_robot_nao_v5, m, p, n), -1);
    assert_int_equal(bk_swing_clearance_run_motion(&r, NULL, m, p, n), -1);
    assert_int_equal(r.out.frames, 0);
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, NULL, p, n), -1);
    bad = *m;
    bad.num_phases = 0;
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, &bad, p, n), -1);
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, NULL, n), -1);
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, p, -1), -1);
    assert_int_equal(bk_swing_clearance_run_until(NULL, p, n, -1), -1);
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, p, n), 0);
    assert_int_equal(bk_swing_clearance_run_until(&r, NULL, n, -1), -1);
    assert_int_equal(bk_swing_clearance_run_until(&r, p, -1, -1), -1);
    memset(&tr, 0, sizeof tr);
    assert_int_equal(bk_swing_clearance_run_start(&r, &bk_robot_nao_v5, &tr, p, n, BK_FOOT_RIGHT, 0.02f, 0.0f,
                                                  NULL, 0), -1); /* no phases */
    assert_int_equal(r.out.frames, 0);
    assert_float_equal(r.out.gap_m, 1.0, 0.0);
    /* a stop beyond the phases: the run ends (0) */
    assert_int_equal(bk_swing_clearance_run_motion(&r, &bk_robot_nao_v5, m, p, n), 0);
    assert_int_equal(bk_swing_clearance_run_until(&r, p, n, m->num_phases + 3), 0);
    assert_true(r.out.frames > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stopped_runs_finish_as_whole_checks),
        cmocka_unit_test(test_a_point_that_does_not_apply_fails_as_the_whole_check),
        cmocka_unit_test(test_bad_calls),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
