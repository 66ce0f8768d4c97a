/* test_kick_contact_clear.c - step 9a of the planner (bk_kick_contact_clear.h, issue 27 item 2):
 * kick_long's strike kept off the standing foot. Over kick_long's whole band (-30..+16 deg,
 * every degree, both feet, the region's centre and four corners) the planner's whole-motion
 * check (the engine's commanded soles, balancers off) finds the feet apart; on main a4fc1dd,
 * without the rule, the -10 deg back-left corner touched by 1.5 mm and +15 / +16 deg by 0.1 /
 * 1.1 mm. The rule itself: it moves only the contact target (outward) and its yaw, clears the
 * contact phase by at least its gap, leaves a kick clear by the wanted gap, one it cannot
 * clear, and every bad call as it was. Its shared runs (a check that stops after the contact
 * phase, re-checks from the run stopped where it starts: bk_kick_contact_clear.c) give, bit
 * for bit, what the rule with a whole check per move gives (whole_checks below, the rule as it
 * was before them). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_contact_clear.h"
#include "bk_kick_planner.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846

static bk_test_kicks g_k;
static int g_long = -1;

static int setup(void **state)
{
    char err[256];
    int i;
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    for (i = 0; i < BK_TEST_KICKS; ++i)
        if (strcmp(bk_test_kick_names[i], "kick_long") == 0)
            g_long = i;
    return g_long >= 0 ? 0 : -1;
}

/* The ball at the region's centre (ca = cb = 0) or a corner (ca -1 back / +1 forward, cb -1
 * right / +1 left), as bezkick-motion feet places it. */
static int region_ball(const bk_motion *m, double th, double ca, double cb, bk_vec3 *ball)
{
    bk_kick_plan_info reg;
    double da, db;
    if (bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &reg) != 0)
        return -1;
    da = ca > 0 ? ca * (double)reg.forward_m : ca * (double)reg.back_m;
    db = cb > 0 ? cb * (double)reg.left_m : cb * (double)reg.right_m;
    *ball = bk_v3(reg.kick_position.x + (bk_real)(da * cos(th) - db * sin(th)),
                  reg.kick_position.y + (bk_real)(da * sin(th) + db * cos(th)), m->nominal_ball.z);
    return 0;
}

static void test_kick_long_band_keeps_the_feet_apart(void **state)
{
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    double worst = 1.0;
    int foot, d, c, kicks = 0;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = -30; d <= 16; ++d) {
            /* the right foot's outward (-) is the left foot's + */
            const double th = (foot == BK_FOOT_RIGHT ? d : -d) * PI / 180.0;
            const bk_motion *m = &g_k.m[g_long][foot];
            assert_int_equal(bk_test_kicks_choice(foot, th), g_long);
            for (c = 0; c < 5; ++c) {
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                bk_kick_plan_info inf;
                bk_vec3 ball;
                int n = 0, f;
                assert_int_equal(region_ball(m, th, at[c][0], at[c][1], &ball), 0);
                f = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf);
                assert_int_equal(f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
                if (inf.feet_gap_m < 0.0f || (f & BK_PLAN_FEET_TOUCH))
                    fprintf(stderr, "  foot %d %+d deg corner %d: feet touch by %.2f mm\n", foot, d, c,
                            -1000.0 * (double)inf.feet_gap_m);
                assert_false(f & (BK_PLAN_FEET_TOUCH | BK_PLAN_SWING_FLOOR));
                if ((double)inf.feet_gap_m < worst)
                    worst = (double)inf.feet_gap_m;
                ++kicks;
            }
        }
    fprintf(stderr, "  kick_long, %d kicks: closest gap %.2f mm\n", kicks, 1000.0 * worst);
    assert_true(worst >= 0.0);
}

/* A pose function that leaves the target and the yaw as given. */
static void keep_pose(const void *ctx, bk_vec3 *t, bk_real *yaw_rad)
{
    (void)ctx;
    (void)t;
    (void)yaw_rad;
}

/* The planned points of kick_long, right foot, at -10 deg, the region's back-left corner (the
 * one that touched by 1.5 mm), and the index of the contact phase's kicking-foot points. */
static int planned(bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], int *ipos, int *irot, int *contact)
{
    const bk_motion *m = &g_k.m[g_long][BK_FOOT_RIGHT];
    const double th = -10.0 * PI / 180.0;
    bk_kick_plan_info inf;
    bk_vec3 ball;
    int n = 0, i, k;
    assert_int_equal(region_ball(m, th, -1, 1, &ball), 0);
    assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf) &
                         (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT | BK_PLAN_FEET_TOUCH), 0);
    *contact = -1;
    for (k = 0; k < m->num_phases; ++k)
        if ((m->phases[k].dynamic_limbs >> BK_LIMB_RIGHT_FOOT_POS) & 1)
            *contact = k;
    assert_true(*contact >= 0);
    *ipos = *irot = -1;
    for (i = 0; i < n; ++i) {
        if (p[i].phase == *contact && p[i].limb == BK_LIMB_RIGHT_FOOT_POS)
            *ipos = i;
        if (p[i].phase == *contact && p[i].limb == BK_LIMB_RIGHT_FOOT_ROT)
            *irot = i;
    }
    assert_true(*ipos >= 0 && *irot >= 0);
    return n;
}

static void test_rule_moves_the_contact_outward_until_clear(void **state)
{
    const bk_motion *m = &g_k.m[g_long][BK_FOOT_RIGHT];
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance sc;
    bk_real moved = -1.0f;
    int ipos, irot, contact, i;
    const int n = planned(p, &ipos, &irot, &contact);
    (void)state;
    /* 4 mm further in: the strike comes into the standing foot */
    p[ipos].target.y += 0.004f;
    assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, p, n, &sc), 0);
    assert_true(sc.phase_gap_m[contact] < 0.0f);
    memcpy(q, p, sizeof p);
    assert_int_equal(bk_kick_contact_clear(&bk_robot_nao_v5, m, q, n, contact, BK_LIMB_RIGHT_FOOT_POS,
                                           BK_LIMB_RIGHT_FOOT_ROT, -1.0f, keep_pose, NULL, &moved, &sc),
                     0);
    fprintf(stderr, "  moved %.1f mm, contact phase gap %.2f mm\n", 1000.0 * (double)moved,
            1000.0 * (double)sc.phase_gap_m[contact]);
    assert_true(sc.phase_gap_m[contact] >= BK_CONTACT_CLEAR_GAP_M);
    assert_true(moved > 0.0f && moved <= BK_CONTACT_CLEAR_MAX_M + 1e-6f);
    /* outward (the right foot's -y) by the move, nothing else changed */
    assert_float_equal(q[ipos].target.y, p[ipos].target.y - moved, 1e-6);
    assert_float_equal(q[ipos].target.x, p[ipos].target.x, 0.0);
    assert_float_equal(q[ipos].target.z, p[ipos].target.z, 0.0);
    for (i = 0; i < n; ++i)
        if (i != ipos)
            assert_memory_equal(&q[i], &p[i], sizeof q[i]);
    /* the returned check is the check of the returned points */
    {
        bk_swing_clearance again;
        assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, q, n, &again), 0);
        assert_float_equal(again.gap_m, sc.gap_m, 0.0);
    }
    /* a kick clear by the wanted gap is left alone (the contact 8 mm outward of the plan's) */
    memcpy(q, p, sizeof p);
    q[ipos].target.y -= 0.012f;
    memcpy(p, q, sizeof q);
    assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, p, n, &sc), 0);
    assert_true(sc.phase_gap_m[contact] >= BK_CONTACT_CLEAR_WANT_M);
    assert_int_equal(bk_kick_contact_clear(&bk_robot_nao_v5, m, q, n, contact, BK_LIMB_RIGHT_FOOT_POS,
                                           BK_LIMB_RIGHT_FOOT_ROT, -1.0f, keep_pose, NULL, &moved, &sc),
                     0);
    assert_float_equal(moved, 0.0, 0.0);
    assert_memory_equal(q, p, (size_t)n * sizeof p[0]);
}

static void test_rule_leaves_what_it_cannot_clear(void **state)
{
    const bk_motion *m = &g_k.m[g_long][BK_FOOT_RIGHT];
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance sc, plain;
    bk_real moved = -1.0f;
    int ipos, irot, contact;
    const int n = planned(p, &ipos, &irot, &contact);
    (void)state;
    /* 20 mm further in: more than the rule's 6 mm clear */
    p[ipos].target.y += 0.02f;
    memcpy(q, p, sizeof p);
    assert_int_equal(bk_kick_contact_clear(&bk_robot_nao_v5, m, q, n, contact, BK_LIMB_RIGHT_FOOT_POS,
                                           BK_LIMB_RIGHT_FOOT_ROT, -1.0f, keep_pose, NULL, &moved, &sc),
                     0);
    assert_float_equal(moved, 0.0, 0.0);
    assert_memory_equal(q, p, (size_t)n * sizeof p[0]);
    assert_int_equal(bk_swing_clearance_check_motion(&bk_robot_nao_v5, m, p, n, &plain), 0);
    assert_true(plain.phase_gap_m[contact] < 0.0f);
    assert_float_equal(sc.gap_m, plain.gap_m, 0.0);
}

/* The rule with a whole bk_swing_clearance_check_motion per move (before the shared runs of
 * bk_kick_contact_clear.c): the reference its results must equal bit for bit. */
static int whole_checks(const bk_motion *m, bk_dynamic_point *pts, int n, int contact, int ipos, int irot,
                        bk_real out_sign, bk_kick_contact_pose_fn pose, bk_real *moved_m, bk_swing_clearance *out)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_dynamic_point *p = &pts[ipos], *r = &pts[irot];
    bk_vec3 start, start_rot;
    bk_swing_clearance first;
    bk_real moved = 0.0f;
    int floor_ok;
    *moved_m = 0.0f;
    if (bk_swing_clearance_check_motion(rm, m, pts, n, out) != 0)
        return -1;
    if (!(out->phase_gap_m[contact] < BK_CONTACT_CLEAR_WANT_M) ||
        !(out->phase_gap_m[contact] + BK_CONTACT_CLEAR_MAX_M >= BK_CONTACT_CLEAR_GAP_M))
        return 0;
    start = p->target;
    start_rot = r->target;
    first = *out;
    floor_ok = out->floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M;
    while (out->phase_gap_m[contact] < BK_CONTACT_CLEAR_WANT_M && moved < BK_CONTACT_CLEAR_MAX_M &&
           out->phase_gap_m[contact] + (BK_CONTACT_CLEAR_MAX_M - moved) >= BK_CONTACT_CLEAR_GAP_M) {
        bk_vec3 t = start;
        bk_real yaw = start_rot.z;
        const bk_real at = moved, gap = out->phase_gap_m[contact];
        moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        while (moved < BK_CONTACT_CLEAR_MAX_M &&
               gap + (moved - at) + BK_CONTACT_CLEAR_SKIP_TOL_M < BK_CONTACT_CLEAR_WANT_M)
            moved = bk_min(BK_CONTACT_CLEAR_MAX_M, moved + BK_CONTACT_CLEAR_STEP_M);
        t.y += bk_mul(out_sign, moved);
        pose(NULL, &t, &yaw);
        p->target = t;
        r->target.z = yaw;
        if (bk_swing_clearance_check_motion(rm, m, pts, n, out) != 0)
            break;
    }
    if (!(out->phase_gap_m[contact] >= BK_CONTACT_CLEAR_GAP_M) || out->frames <= 0 ||
        (floor_ok && !(out->floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M))) {
        p->target = start;
        r->target = start_rot;
        *out = first;
        return 0;
    }
    *moved_m = bk_fabs(bk_mul(out_sign, p->target.y - start.y));
    return 0;
}

/* A pose function that turns the yaw with the target (as the planner's step 8 does). */
static void turn_pose(const void *ctx, bk_vec3 *t, bk_real *yaw_rad)
{
    (void)ctx;
    *yaw_rad += 0.5f * t->y;
}

static void test_shared_runs_equal_whole_checks(void **state)
{
    static const double corners[3][2] = {{0, 0}, {-1, 1}, {1, -1}};
    static const float inward_m[4] = {0.0f, 0.002f, 0.004f, 0.012f};
    const bk_motion *m = &g_k.m[g_long][BK_FOOT_RIGHT];
    int deg, c, o, k, cases = 0, moves = 0, reverts = 0;
    (void)state;
    for (deg = -30; deg <= 16; deg += 4)
        for (c = 0; c < 3; ++c)
            for (o = 0; o < 4; ++o) {
                const double th = deg * PI / 180.0;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
                bk_swing_clearance a, b;
                bk_kick_plan_info inf;
                bk_real ma = -1.0f, mb = -1.0f;
                bk_vec3 ball;
                int n = 0, i, ipos = -1, irot = -1, contact = -1, ra, rb;
                assert_int_equal(region_ball(m, th, corners[c][0], corners[c][1], &ball), 0);
                assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf) &
                                     (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
                for (k = 0; k < m->num_phases; ++k)
                    if ((m->phases[k].dynamic_limbs >> BK_LIMB_RIGHT_FOOT_POS) & 1)
                        contact = k;
                for (i = 0; i < n; ++i) {
                    if (p[i].phase == contact && p[i].limb == BK_LIMB_RIGHT_FOOT_POS)
                        ipos = i;
                    if (p[i].phase == contact && p[i].limb == BK_LIMB_RIGHT_FOOT_ROT)
                        irot = i;
                }
                assert_true(ipos >= 0 && irot >= 0);
                p[ipos].target.y += inward_m[o]; /* toward the standing foot: moves and reverts */
                memcpy(q, p, sizeof p);
                memset(&a, 0x55, sizeof a);
                memset(&b, 0x55, sizeof b);
                ra = whole_checks(m, p, n, contact, ipos, irot, -1.0f, turn_pose, &ma, &a);
                rb = bk_kick_contact_clear(&bk_robot_nao_v5, m, q, n, contact, BK_LIMB_RIGHT_FOOT_POS,
                                           BK_LIMB_RIGHT_FOOT_ROT, -1.0f, turn_pose, NULL, &mb, &b);
                assert_int_equal(ra, rb);
                assert_memory_equal(&a, &b, sizeof a);
                assert_memory_equal(p, q, (size_t)n * sizeof p[0]);
                assert_memory_equal(&ma, &mb, sizeof ma);
                ++cases;
                moves += ma > 0.0f;
                reverts += ma == 0.0f && a.phase_gap_m[contact] < BK_CONTACT_CLEAR_WANT_M;
            }
    fprintf(stderr, "  %d kicks: %d moved, %d left as planned below the wanted gap\n", cases, moves, reverts);
    assert_true(moves > 0 && reverts > 0); /* both ends of the rule were compared */
}

static void test_bad_calls_change_nothing(void **state)
{
    const bk_motion *m = &g_k.m[g_long][BK_FOOT_RIGHT];
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance sc;
    bk_real moved = -1.0f;
    int ipos, irot, contact;
    const int n = planned(p, &ipos, &irot, &contact);
    const int L = BK_LIMB_RIGHT_FOOT_POS, R = BK_LIMB_RIGHT_FOOT_ROT;
    const bk_robot_model *rm = &bk_robot_nao_v5;
    (void)state;
    p[ipos].target.y += 0.004f; /* one the rule would move */
    memcpy(q, p, sizeof p);
    assert_int_equal(bk_kick_contact_clear(NULL, m, q, n, contact, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_float_equal(moved, 0.0, 0.0);
    assert_int_equal(bk_kick_contact_clear(rm, NULL, q, n, contact, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, NULL, n, contact, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, -1, contact, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, -1, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, m->num_phases, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, 0.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, (bk_real)NAN, keep_pose, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, -1.0f, NULL, NULL, &moved, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, -1.0f, keep_pose, NULL, NULL, &sc), -1);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, -1.0f, keep_pose, NULL, &moved, NULL), -1);
    assert_memory_equal(q, p, (size_t)n * sizeof p[0]);
    /* a point that does not apply (a bad limb): the check fails, nothing moves */
    q[0].limb = 99;
    memcpy(p, q, sizeof q);
    assert_int_equal(bk_kick_contact_clear(rm, m, q, n, contact, L, R, -1.0f, keep_pose, NULL, &moved, &sc), -1);
    assert_memory_equal(q, p, (size_t)n * sizeof p[0]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kick_long_band_keeps_the_feet_apart),
        cmocka_unit_test(test_rule_moves_the_contact_outward_until_clear),
        cmocka_unit_test(test_rule_leaves_what_it_cannot_clear),
        cmocka_unit_test(test_shared_runs_equal_whole_checks),
        cmocka_unit_test(test_bad_calls_change_nothing),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
