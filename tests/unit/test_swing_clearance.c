/* test_swing_clearance.c - the whole-motion swing-foot check and its path rule
 * (bk_swing_clearance.h, issue 27 item 2), over directions -90..+90 deg, both feet, the
 * region's centre and its four corners (bk_kick_region), with the planner's points:
 * each kick keeps the swing sole's outline off the standing sole's below the pass-over height
 * over every frame (checked again here from the points the planner hands out) or is flagged
 * BK_PLAN_FEET_TOUCH, and never goes below the floor. Against main's planner (no step 9) the
 * test fails: 92 of the 160 kicks overlap, unflagged, by up to 14.4 mm (make report-feet shows
 * the same overlaps in the engine's commanded joints). */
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
#include "bk_swing_clearance.h"

#define PI 3.14159265358979323846

static const char *const g_names[4] = {"kick_forward", "kick_long", "kick_inside", "kick_cross"};
static bk_motion g_m[4][2]; /* [motion][foot] */

static int setup(void **state)
{
    char err[256], path[128];
    int i, f;
    (void)state;
    for (i = 0; i < 4; ++i) {
        bk_motion m;
        snprintf(path, sizeof path, "motions/%s.json", g_names[i]);
        if (bk_motion_load_file(path, &m, err, sizeof err) != 0)
            fail_msg("%s", err);
        for (f = 0; f < 2; ++f) {
            g_m[i][f] = m;
            if (m.kicking_foot != f)
                bk_motion_mirror(&g_m[i][f], &m);
        }
    }
    return 0;
}

static const bk_motion *chosen(int foot, double th)
{
    const char *name = bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)th, 0.0f, foot));
    int i;
    for (i = 0; i < 4; ++i)
        if (strcmp(name, g_names[i]) == 0)
            return &g_m[i][foot];
    fail_msg("no motion %s", name);
    return NULL;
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

/* The planner's kicks (bk_kick_plan, step 9 included) over directions -90..+90 deg, both feet,
 * the region's centre and corners, checked again here from their points. Each kick either keeps
 * the outlines apart (gap >= 0) or says it does not (BK_PLAN_FEET_TOUCH with info.feet_gap_m);
 * the swing sole never goes below the floor. On main (no step 9) 92 of these 160 kicks overlap
 * by up to 14.4 mm, unflagged; with it the overlaps left are flagged, and at most
 * MAX_TOUCHING of them. */
#define MAX_TOUCHING 40
static void test_planned_kicks_clear_the_standing_foot_over_directions_and_corners(void **state)
{
    static const double dirs[] = {-90, -75, -60, -45, -30, -15, 0, 15, 16, 20, 30, 45, 60, 65, 75, 90};
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    double worst_clear = 1.0, worst_touch = 0.0, lowest = 1.0;
    int foot, d, c, kicks = 0, touching = 0, moved = 0;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < (int)(sizeof dirs / sizeof dirs[0]); ++d)
            for (c = 0; c < 5; ++c) {
                const double th = (foot == BK_FOOT_RIGHT ? dirs[d] : -dirs[d]) * PI / 180.0;
                const bk_motion *m = chosen(foot, th);
                bk_kick_plan_info reg, inf;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                bk_swing_clearance sc;
                double da, db;
                int n, f;
                bk_vec3 ball;
                assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &reg), 0);
                da = at[c][0] > 0 ? at[c][0] * reg.forward_m : at[c][0] * reg.back_m;
                db = at[c][1] > 0 ? at[c][1] * reg.left_m : at[c][1] * reg.right_m;
                ball = bk_v3(reg.kick_position.x + (bk_real)(da * cos(th) - db * sin(th)),
                             reg.kick_position.y + (bk_real)(da * sin(th) + db * cos(th)), m->nominal_ball.z);
                f = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &inf);
                assert_int_equal(f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
                check_points(m, p, n, &sc);
                kicks++;
                moved += (f & BK_PLAN_PATH_MOVED) != 0;
                /* The info is the check of the points handed out. */
                assert_true(fabs((double)(sc.gap_m - inf.feet_gap_m)) < 1e-6);
                assert_true(sc.floor_m >= -BK_SWING_CLEARANCE_FLOOR_TOL_M);
                lowest = fmin(lowest, (double)sc.floor_m);
                if (f & BK_PLAN_FEET_TOUCH) {
                    assert_true(sc.gap_m < 0.0f);
                    touching++;
                    worst_touch = fmin(worst_touch, (double)sc.gap_m);
                    printf("  touching: %s foot %+.0f deg (%s), ball (%+.0f, %+.0f): overlap %.1f mm "
                           "(phase %d, %.1f mm up)\n", foot == BK_FOOT_LEFT ? "left" : "right",
                           th * 180.0 / PI, m->name, at[c][0], at[c][1], -1000.0 * (double)sc.gap_m,
                           sc.gap_phase, 1000.0 * (double)sc.gap_height_m);
                } else {
                    assert_true(sc.gap_m >= 0.0f);
                    worst_clear = fmin(worst_clear, (double)sc.gap_m);
                }
            }
    printf("  %d kicks, %d with a moved swing path: %d clear (smallest gap %.1f mm), %d flagged "
           "touching (overlap up to %.1f mm); lowest swing corner %.1f mm\n", kicks, moved,
           kicks - touching, 1000.0 * worst_clear, touching, -1000.0 * worst_touch, 1000.0 * lowest);
    assert_true(touching <= MAX_TOUCHING);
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
    assert_int_equal(bk_swing_clearance_fix(&bk_robot_nao_v5, NULL, p, 0, 0.0f, 0.0f, &moved, &sc), -1);
    assert_true(moved == 0.0f);
    assert_int_equal(bk_swing_clearance_fix(&bk_robot_nao_v5, &g_m[0][1], p, 0, NAN, 0.0f, &moved, &sc), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planned_kicks_clear_the_standing_foot_over_directions_and_corners),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
