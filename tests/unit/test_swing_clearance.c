/* test_swing_clearance.c - the whole-motion swing-foot check (bk_swing_clearance.h, issue 27
 * item 2), over directions -90..+90 deg, both feet, the region's centre and its four corners
 * (bk_kick_region): the planner flags (BK_PLAN_FEET_TOUCH / SWING_FLOOR, info.feet_gap_m /
 * swing_floor_m) exactly the kicks the check finds; the check agrees with the engine's
 * commanded soles (make report-feet's measure, bk_test_feet.c) with the balancers off to
 * 0.1 mm (on d873ad0 it did not: kick_cross +75 deg, 43.5 mm of overlap in the engine, none in
 * the check); and bk_swing_clearance_fix, the path rule the planner does not call
 * (docs/engine.md "Safety" 3), clears many of the touching kicks without moving the contact or
 * sweeping the ball. Where the planner gives a direction to the other foot (outward 30-74.5
 * deg) the file that served it before, kick_diag or kick_wide, is checked by name (kick_index):
 * its kicks touch, so the flags are tested on touching kicks too. That no kick the planner
 * picks touches is make check-feet. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"
#include "bk_test_feet.h"
#include "bk_test_kicks.h"
#include "bk_swing_clearance.h"

#define PI 3.14159265358979323846

static bk_test_kicks g_k; /* g_k.m[motion][foot] */

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

/* The kick checked at foot and th: the planner's pick, or where the other foot kicks that
 * direction (BK_KICK_CHOICE_OTHER_FOOT, outward 30-74.5 deg) the file that served it before,
 * requested by name (kick_diag up to 64 deg, kick_wide beyond): its kicks touch, so the flags
 * and the check are compared on touching kicks too. Index into g_k.m. */
static int kick_index(int foot, double th)
{
    int i = bk_test_kicks_choice(foot, th);
    if (i < 0 && bk_kick_choose_motion_foot((bk_real)th, 0.0f, foot) == BK_KICK_CHOICE_OTHER_FOOT)
        i = bk_test_kicks_index(fabs(th) <= (double)BK_KICK_DIAG_MAX_DIRECTION_RAD ? "kick_diag" : "kick_wide");
    if (i < 0)
        fail_msg("no motion for foot %d at %.4f rad", foot, th);
    return i;
}

static void check_points(const bk_motion *m, const bk_dynamic_point *p, int n, bk_swing_clearance *sc)
{
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS];
    int i;
    for (i = 0; i < BK_NUM_LIMBS; ++i)
        start[i] = m->phases[m->num_phases - 1].p3[i];
    assert_int_equal(bk_trajectory_init(&tr, m, start), 0);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, p, n, m->kicking_foot,
                                              BK_SWING_CLEARANCE_DT_S, 0.0f, sc), 0);
}

/* The ball of corner c (0 centre, 1-4 corners) of direction th's region. */
static bk_vec3 corner_ball(const bk_motion *m, double th, int c, bk_kick_plan_info *reg)
{
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    double da, db;
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, reg), 0);
    da = at[c][0] > 0 ? at[c][0] * reg->forward_m : at[c][0] * reg->back_m;
    db = at[c][1] > 0 ? at[c][1] * reg->left_m : at[c][1] * reg->right_m;
    return bk_v3(reg->kick_position.x + (bk_real)(da * cos(th) - db * sin(th)),
                 reg->kick_position.y + (bk_real)(da * sin(th) + db * cos(th)), m->nominal_ball.z);
}

static const double g_dirs[] = {-90, -75, -60, -45, -30, -15, 0, 15, 16, 20, 30, 45, 60, 65, 75, 90};
#define NUM_DIRS ((int)(sizeof g_dirs / sizeof g_dirs[0]))

/* The planner's kicks (bk_kick_plan, step 9 included) over directions -90..+90 deg, both feet,
 * the region's centre and corners, checked again here from their points: a kick is flagged
 * BK_PLAN_FEET_TOUCH exactly when the check finds the feet touching (gap < 0) somewhere, with
 * the gap in info.feet_gap_m, and BK_PLAN_SWING_FLOOR exactly when the swing sole goes below
 * the floor plane, with its height in info.swing_floor_m. */
static void test_planner_flags_every_kick_that_touches_the_standing_foot(void **state)
{
    double worst = 0.0;
    int foot, d, c, kicks = 0, touching = 0;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < NUM_DIRS; ++d)
            for (c = 0; c < 5; ++c) {
                const double th = (foot == BK_FOOT_RIGHT ? g_dirs[d] : -g_dirs[d]) * PI / 180.0;
                const bk_motion *m = &g_k.m[kick_index(foot, th)][foot];
                bk_kick_plan_info reg, inf;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                bk_swing_clearance sc;
                int n, f;
                const bk_vec3 ball = corner_ball(m, th, c, &reg);
                f = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf);
                assert_int_equal(f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
                check_points(m, p, n, &sc);
                kicks++;
                assert_true(fabs((double)(sc.gap_m - inf.feet_gap_m)) < 1e-6);
                assert_int_equal((f & BK_PLAN_FEET_TOUCH) != 0, sc.gap_m < 0.0f);
                assert_true(fabs((double)(sc.floor_m - inf.swing_floor_m)) < 1e-6);
                assert_int_equal((f & BK_PLAN_SWING_FLOOR) != 0, sc.floor_m < -BK_SWING_CLEARANCE_FLOOR_TOL_M);
                if (sc.gap_m < 0.0f) {
                    touching++;
                    worst = fmin(worst, (double)sc.gap_m);
                }
            }
    printf("  %d kicks, %d flagged touching the standing foot (overlap up to %.1f mm)\n", kicks,
           touching, -1000.0 * worst);
}

/* The check and make report-feet's measure agree (one definition of "the feet touch",
 * bk_swing_clearance_pose; one pipeline, the engine's): every kick over directions -90..+90
 * deg, both feet, the region's centre and corners, run in the engine with servos that lag
 * and the balancers off, its commanded joints' soles measured every frame, against the
 * planner's check of the same kick: the worst touch depth and the floor depth within 0.1 mm.
 * (On d873ad0 the check sampled the IK targets and looked at the outlines only below 4 cm:
 * kick_cross at +75 deg, ball at the centre, engine 43.5 mm of overlap, check none.) */
static void test_check_agrees_with_the_engine(void **state)
{
    double worst_touch = 0.0, worst_floor = 0.0;
    int foot, d, c, runs = 0;
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < NUM_DIRS; ++d)
            for (c = 0; c < 5; ++c) {
                const double th = (foot == BK_FOOT_RIGHT ? g_dirs[d] : -g_dirs[d]) * PI / 180.0;
                const int i = kick_index(foot, th);
                bk_test_feet_result res;
                bk_test_feet_run(&g_k.m[i][g_k.authored_foot[i]], foot, th, at[c][0], at[c][1], 0, &res);
                if (res.refusal != 0)
                    continue; /* refused by the rule: nothing ran */
                runs++;
                worst_touch = fmax(worst_touch, fabs(res.touch + (double)res.pred.gap_m));
                worst_floor = fmax(worst_floor, fabs(res.floor_depth + (double)res.pred.floor_m));
                if (fabs(res.touch + (double)res.pred.gap_m) > 1e-4 ||
                    fabs(res.floor_depth + (double)res.pred.floor_m) > 1e-4)
                    fail_msg("%s foot %+.0f deg ball (%+.0f, %+.0f): engine touch %.2f mm floor %.2f mm, "
                             "check touch %.2f mm floor %.2f mm",
                             foot == BK_FOOT_LEFT ? "left" : "right", th * 180.0 / PI, at[c][0], at[c][1],
                             1000 * res.touch, 1000 * res.floor_depth, -1000 * (double)res.pred.gap_m,
                             -1000 * (double)res.pred.floor_m);
            }
    printf("  %d kicks run: check and engine differ by up to %.3f mm (touch), %.3f mm (floor)\n", runs,
           1000 * worst_touch, 1000 * worst_floor);
    assert_true(runs > 0);
}

/* bk_swing_clearance_fix on one kick's points (motion m, direction th, corner c) when they
 * touch: it never moves the contact point or any point but the kicking foot's positions, and
 * leaves every kick it reports clear (0) with gap >= 0 and the sole above the floor (checked
 * again here). Counts into *touching / *cleared, the worst gap left into *worst_left. */
static void fix_one(const bk_motion *m, double th, int c, int *touching, int *cleared, double *worst_left)
{
    const int kpos = m->kicking_foot == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    bk_kick_plan_info reg, inf;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    bk_swing_clearance before, after, again;
    bk_real moved;
    int n, i, rc, contact = -1, k;
    const bk_vec3 ball = corner_ball(m, th, c, &reg);
    (void)bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf);
    check_points(m, p, n, &before);
    if (before.gap_m >= 0.0f)
        return;
    (*touching)++;
    memcpy(q, p, sizeof q);
    rc = bk_swing_clearance_fix(&bk_robot_nao_v5, m, q, n, 0.0f, 0.0f, &ball, &moved, &after);
    assert_true(rc == 0 || rc == 1);
    for (k = 0; k < m->num_phases; ++k)
        if ((m->phases[k].dynamic_limbs >> kpos) & 1)
            contact = k;
    for (i = 0; i < n; ++i)
        if (q[i].limb != kpos || q[i].phase == contact)
            assert_memory_equal(&q[i], &p[i], sizeof q[i]);
    check_points(m, q, n, &again);
    assert_true(fabs((double)(again.gap_m - after.gap_m)) < 1e-6);
    if (rc == 0) {
        assert_true(again.gap_m >= 0.0f);
        assert_true(again.floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M);
        (*cleared)++;
    } else {
        *worst_left = fmin(*worst_left, (double)again.gap_m);
    }
}

/* The fix over the planner's kicks (however many touch today), and over a motion known to
 * touch, tests/data/feet_touch_kick_inside.json (d873ad0's kick_inside: its 30 kicks at
 * 20-45 deg inward, both feet, all touch by up to 24.5 mm): there it clears at least
 * MIN_CLEARED. */
#define MIN_CLEARED 16 /* 18 of 30 on d873ad0 */
static void test_fix_moves_the_path_off_the_standing_foot(void **state)
{
    static const double inward[] = {20, 30, 45};
    double worst_left = 0.0;
    int foot, d, c, touching = 0, cleared = 0;
    bk_motion fx[2];
    char err[256];
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < NUM_DIRS; ++d)
            for (c = 0; c < 5; ++c) {
                const double th = (foot == BK_FOOT_RIGHT ? g_dirs[d] : -g_dirs[d]) * PI / 180.0;
                fix_one(&g_k.m[kick_index(foot, th)][foot], th, c, &touching, &cleared, &worst_left);
            }
    printf("  the region kicks (kick_diag by name where the other foot kicks): %d touching: %d cleared by "
           "moving the path, %d left (up to %.1f mm)\n",
           touching, cleared, touching - cleared, -1000.0 * worst_left);
    if (bk_motion_load_file("tests/data/feet_touch_kick_inside.json", &fx[BK_FOOT_RIGHT], err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(fx[BK_FOOT_RIGHT].kicking_foot, BK_FOOT_RIGHT);
    bk_motion_mirror(&fx[BK_FOOT_LEFT], &fx[BK_FOOT_RIGHT]);
    touching = cleared = 0;
    worst_left = 0.0;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < (int)(sizeof inward / sizeof inward[0]); ++d)
            for (c = 0; c < 5; ++c) {
                const double th = (foot == BK_FOOT_RIGHT ? inward[d] : -inward[d]) * PI / 180.0;
                fix_one(&fx[foot], th, c, &touching, &cleared, &worst_left);
            }
    printf("  d873ad0's kick_inside: %d touching: %d cleared by moving the path, %d left (up to %.1f mm)\n",
           touching, cleared, touching - cleared, -1000.0 * worst_left);
    assert_int_equal(touching, 30);
    assert_true(cleared >= MIN_CLEARED);
}

static void test_bad_input(void **state)
{
    bk_swing_clearance sc;
    bk_dynamic_point p[1];
    bk_trajectory tr;
    bk_real moved = 1.0f;
    (void)state;
    memset(&tr, 0, sizeof tr);
    assert_int_equal(bk_swing_clearance_check(NULL, &tr, NULL, 0, BK_FOOT_RIGHT, 0.02f, 0.0f, &sc), -1);
    assert_int_equal(sc.frames, 0);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, NULL, 0, BK_FOOT_RIGHT, 0.02f, 0.0f, &sc), -1);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, NULL, 1, BK_FOOT_RIGHT, 0.02f, 0.0f, &sc), -1);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, p, 0, 7, 0.02f, 0.0f, &sc), -1);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, p, 0, BK_FOOT_RIGHT, NAN, 0.0f, &sc), -1);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, p, 0, BK_FOOT_RIGHT, 0.02f, -1.0f, &sc), -1);
    assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, p, 0, BK_FOOT_RIGHT, 0.02f, 0.0f, NULL), -1);
    assert_int_equal(bk_swing_clearance_fix(&bk_robot_nao_v5, NULL, p, 0, 0.0f, 0.0f, NULL, &moved, &sc), -1);
    assert_true(moved == 0.0f);
    assert_int_equal(bk_swing_clearance_fix(&bk_robot_nao_v5, &g_k.m[0][1], p, 0, NAN, 0.0f, NULL, &moved, &sc), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planner_flags_every_kick_that_touches_the_standing_foot),
        cmocka_unit_test(test_check_agrees_with_the_engine),
        cmocka_unit_test(test_fix_moves_the_path_off_the_standing_foot),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
