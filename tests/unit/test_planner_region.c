/* test_planner_region.c - one source of truth for the kick region (issue 27): for every
 * direction from -90 to +90 deg and both feet, with the motion the planner picks for it
 * (bk_kick_choose_motion_foot), the box bk_kick_region gives (what bezkick-motion region
 * prints) is accepted at every point - corners, edges, a grid inside - and refused just beyond
 * each edge and corner with the reason of that edge: back -> too close (or behind the robot),
 * forward -> too far, sides -> sideways (or too close: the ball would lie on a foot). A ball
 * at the region's centre is never moved (no flag but CONTACT_REACH / SWING_CLAMPED). */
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

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static const char *const g_names[4] = {"kick_forward", "kick_long", "kick_inside", "kick_cross"};
static bk_motion g_m[2][4]; /* [foot][motion] */

static int setup(void **state)
{
    char err[256], path[128];
    int i;
    (void)state;
    for (i = 0; i < 4; ++i) {
        bk_motion m;
        snprintf(path, sizeof path, "motions/%s.json", g_names[i]);
        if (bk_motion_load_file(path, &m, err, sizeof err) != 0)
            fail_msg("%s", err);
        if (m.kicking_foot == BK_FOOT_RIGHT) {
            g_m[BK_FOOT_RIGHT][i] = m;
            bk_motion_mirror(&g_m[BK_FOOT_LEFT][i], &m);
        } else {
            g_m[BK_FOOT_LEFT][i] = m;
            bk_motion_mirror(&g_m[BK_FOOT_RIGHT][i], &m);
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
            return &g_m[foot][i];
    fail_msg("no motion %s", name);
    return NULL;
}

static bk_vec3 at(const bk_kick_plan_info *r, double th, double a, double b, bk_real z)
{
    return bk_v3(r->kick_position.x + (bk_real)(a * cos(th) - b * sin(th)),
                 r->kick_position.y + (bk_real)(a * sin(th) + b * cos(th)), z);
}

static int plan_at(const bk_motion *m, bk_vec3 b, double th, bk_kick_plan_info *info)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0;
    return bk_kick_plan(&bk_robot_nao_v5, m, b, (bk_real)th, p, &n, info);
}

static int failures;

static void expect_accepted(const bk_motion *m, const bk_kick_plan_info *r, double th, double a,
                            double b, const char *what, int foot, int deg)
{
    bk_kick_plan_info info;
    const int f = plan_at(m, at(r, th, a, b, m->nominal_ball.z), th, &info);
    if (f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT)) {
        if (failures++ < 20)
            printf("  %s foot %+d deg (%s): %s (%.1f, %.1f) mm refused: %s\n",
                   foot == BK_FOOT_LEFT ? "left" : "right", deg, m->name, what, 1000 * a, 1000 * b,
                   bk_kick_plan_refusal_text(info.refusal));
    }
}

static void expect_refused(const bk_motion *m, const bk_kick_plan_info *r, double th, double a,
                           double b, int edge, int foot, int deg)
{
    bk_kick_plan_info info;
    const bk_vec3 p = at(r, th, a, b, m->nominal_ball.z);
    const int f = plan_at(m, p, th, &info);
    int ok;
    if (!(f & BK_PLAN_REFUSED)) {
        ok = 0;
    } else if (edge == 0) { /* back */
        ok = info.refusal == BK_PLAN_REFUSE_TOO_CLOSE ||
             (info.refusal == BK_PLAN_REFUSE_BEHIND && p.x < 0.0f);
    } else if (edge == 1) {
        ok = info.refusal == BK_PLAN_REFUSE_TOO_FAR || info.refusal == BK_PLAN_REFUSE_TOO_CLOSE;
    } else {
        ok = info.refusal == BK_PLAN_REFUSE_SIDEWAYS || info.refusal == BK_PLAN_REFUSE_TOO_CLOSE;
    }
    if (!ok && failures++ < 20)
        printf("  %s foot %+d deg (%s): (%.1f, %.1f) mm beyond edge %d: %s\n",
               foot == BK_FOOT_LEFT ? "left" : "right", deg, m->name, 1000 * a, 1000 * b, edge,
               (f & BK_PLAN_REFUSED) ? bk_kick_plan_refusal_text(info.refusal) : "accepted");
}

static void check_direction(int foot, int deg, int grid)
{
    const double th = deg * DEG, out = 0.001;
    const bk_motion *m = chosen(foot, th);
    bk_kick_plan_info r, info;
    double a, b;
    int i, f;
    f = bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &r);
    if (f != 0) {
        if (failures++ < 20)
            printf("  %s foot %+d deg (%s): no region: %s\n", foot == BK_FOOT_LEFT ? "left" : "right",
                   deg, m->name, bk_kick_plan_refusal_text(r.refusal));
        return;
    }
    {
        const double ea[2] = {-(double)r.back_m, (double)r.forward_m};
        const double eb[2] = {-(double)r.right_m, (double)r.left_m};
        /* The box has an inside (at least 1 cm along and across). */
        assert_true(ea[1] - ea[0] >= 0.01 && eb[1] - eb[0] >= 0.01);
        /* A ball at the centre is never moved: only the foot-target flags may be set. */
        f = plan_at(m, at(&r, th, 0, 0, m->nominal_ball.z), th, &info);
        assert_int_equal(f & ~(BK_PLAN_CONTACT_REACH | BK_PLAN_SWING_CLAMPED | BK_PLAN_PATH_MOVED | BK_PLAN_FEET_TOUCH), 0);
        assert_true(fabs((double)(info.kick_position.x - r.kick_position.x)) < 1e-6 &&
                    fabs((double)(info.kick_position.y - r.kick_position.y)) < 1e-6);
        /* Corners and edge midpoints in, 1 mm beyond out. */
        for (i = 0; i < 4; ++i) {
            const double ca = ea[i & 1], cb = eb[i >> 1];
            expect_accepted(m, &r, th, ca, cb, "corner", foot, deg);
            expect_refused(m, &r, th, ca + (i & 1 ? out : -out), cb, i & 1, foot, deg);
            expect_refused(m, &r, th, ca, cb + (i >> 1 ? out : -out), i >> 1 ? 2 : 3, foot, deg);
        }
        expect_accepted(m, &r, th, ea[0], 0, "back edge", foot, deg);
        expect_accepted(m, &r, th, ea[1], 0, "forward edge", foot, deg);
        expect_accepted(m, &r, th, 0, eb[0], "right edge", foot, deg);
        expect_accepted(m, &r, th, 0, eb[1], "left edge", foot, deg);
        expect_refused(m, &r, th, ea[0] - out, 0, 0, foot, deg);
        expect_refused(m, &r, th, ea[1] + out, 0, 1, foot, deg);
        expect_refused(m, &r, th, 0, eb[0] - out, 3, foot, deg);
        expect_refused(m, &r, th, 0, eb[1] + out, 2, foot, deg);
        if (grid)
            for (a = ea[0]; a <= ea[1] + 1e-9; a += (ea[1] - ea[0]) / 8)
                for (b = eb[0]; b <= eb[1] + 1e-9; b += (eb[1] - eb[0]) / 8)
                    expect_accepted(m, &r, th, a, b, "inside", foot, deg);
    }
}

static void test_every_direction_box_is_the_accepted_region(void **state)
{
    int foot, deg;
    (void)state;
    failures = 0;
    for (foot = 0; foot < 2; ++foot)
        for (deg = -90; deg <= 90; ++deg)
            check_direction(foot, deg, deg % 5 == 0);
    printf("  %d region violations over 181 directions x 2 feet\n", failures);
    assert_int_equal(failures, 0);
}

static void test_region_bad_input(void **state)
{
    bk_kick_plan_info info;
    (void)state;
    assert_int_equal(bk_kick_region(NULL, &g_m[1][0], 0.0f, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, NULL, 0.0f, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_m[1][0], NAN, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_m[1][0], 0.0f, -1.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_m[1][0], 0.0f, 0.0f, NULL), BK_PLAN_BAD_INPUT);
    /* Outward beyond what the inside kick can turn: refused as a direction, no box. */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_m[1][2], (bk_real)(-80 * DEG), 0.0f, &info),
                     BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_DIRECTION);
}

/* kick_long's file carries the box measured in SIL ("region"): within its 15 deg the planner
 * uses it (10 mm back, 40 forward, 20 inward, 30 outward; the left foot mirrored), beyond the
 * default box; a motion without the block keeps the default box. */
static void test_motion_file_region(void **state)
{
    const bk_motion *lr = &g_m[BK_FOOT_RIGHT][1], *ll = &g_m[BK_FOOT_LEFT][1];
    const bk_motion *fr = &g_m[BK_FOOT_RIGHT][0];
    bk_kick_plan_info r;
    (void)state;
    assert_true(fabs((double)lr->region_forward_m - 0.040) < 1e-6);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, lr, 0.0f, 0.0f, &r), 0);
    assert_true(fabs((double)r.back_m - 0.010) < 1e-6 && fabs((double)r.forward_m - 0.040) < 1e-6);
    assert_true(fabs((double)r.left_m - 0.020) < 1e-6 && fabs((double)r.right_m - 0.030) < 1e-6);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, ll, 0.0f, 0.0f, &r), 0);
    assert_true(fabs((double)r.left_m - 0.030) < 1e-6 && fabs((double)r.right_m - 0.020) < 1e-6);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, lr, (bk_real)(-20 * DEG), 0.0f, &r), 0);
    assert_true(fabs((double)r.forward_m - (double)BK_PLAN_REGION_FORWARD_M) < 1e-6);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, fr, 0.0f, 0.0f, &r), 0);
    assert_true(fabs((double)r.forward_m - (double)BK_PLAN_REGION_FORWARD_M) < 1e-6);
    assert_true(fabs((double)r.back_m - (double)BK_PLAN_REGION_BACK_M) < 1e-6);
    /* A 35 mm-forward ball is kick_long's, not kick_forward's. */
    {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info;
        int n;
        assert_int_equal(bk_kick_region(&bk_robot_nao_v5, lr, 0.0f, 0.0f, &r), 0);
        assert_false(bk_kick_plan(&bk_robot_nao_v5, lr, bk_v3(r.kick_position.x + 0.035f, r.kick_position.y,
                                                             lr->nominal_ball.z), 0.0f, p, &n, &info) &
                     BK_PLAN_REFUSED);
        assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, fr, bk_v3(r.kick_position.x + 0.035f, r.kick_position.y,
                                                                 fr->nominal_ball.z), 0.0f, p, &n, &info),
                         BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
    }
    /* bk_motion_valid checks the block. */
    {
        bk_motion bad = *lr;
        bad.region_back_m = 0.2f;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_max_turn_rad = NAN;
        assert_false(bk_motion_valid(&bad));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_direction_box_is_the_accepted_region),
        cmocka_unit_test(test_motion_file_region),
        cmocka_unit_test(test_region_bad_input),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
