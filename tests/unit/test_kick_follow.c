/* test_kick_follow.c - the dynamic points follow a ball off the region's centre (issue 19):
 * bk_kick_follow_windup splits a ball offset into its part across the kick line (in full)
 * and along it (times the forward or back gain of bk_kick_follow.h), for straight and turned
 * kick lines; and the planner on motions/kick_long.json: a ball further along the line moves
 * the contact target with it and the wind-up by the forward gain, a nearer ball by the back
 * gain (a shorter swing from the same run-up when the gain is below 1), a ball across moves the
 * whole swing sideways, and a ball inward beyond the standing foot's clearance is still
 * accepted with the contact pose stopped BK_PLAN_CONTACT_CLEARANCE_M (3 mm) beside the
 * standing sole (the toe's inner half meets it). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "bk_kick_follow.h"
#include "bk_kick_planner.h"
#include "bk_limb.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
#define TOL 1e-5

static bk_motion g_long;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_load_file("motions/kick_long.json", &g_long, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

static void assert_near(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: %.6f, want %.6f (+- %g)", what, got, want, tol);
}

static void test_windup_straight(void **state)
{
    bk_vec3 w;
    (void)state;
    w = bk_kick_follow_windup(bk_v3(0.03f, 0.0f, 0.0f), 0.0f);
    assert_near(w.x, 0.03 * BK_FOLLOW_WINDUP_FORWARD_GAIN, TOL, "forward x");
    assert_near(w.y, 0.0, TOL, "forward y");
    w = bk_kick_follow_windup(bk_v3(-0.01f, 0.0f, 0.0f), 0.0f);
    assert_near(w.x, -0.01 * BK_FOLLOW_WINDUP_BACK_GAIN, TOL, "back x");
    w = bk_kick_follow_windup(bk_v3(0.0f, -0.04f, 0.0f), 0.0f);
    assert_near(w.x, 0.0, TOL, "across x");
    assert_near(w.y, -0.04, TOL, "across y (in full)");
    w = bk_kick_follow_windup(bk_v3(0.0f, 0.0f, 0.0f), 0.3f);
    assert_near(w.x, 0.0, TOL, "zero x");
    assert_near(w.y, 0.0, TOL, "zero y");
    w = bk_kick_follow_windup(bk_v3(0.0f, 0.0f, 0.02f), 0.0f);
    assert_near(w.z, 0.0, TOL, "z dropped");
}

static void test_windup_turned(void **state)
{
    /* Kick line at -30 deg: 2 cm nearer along it plus 1 cm to its left. */
    const double th = -30.0 * PI / 180.0, a = -0.02, b = 0.01;
    const double ox = a * cos(th) - b * sin(th), oy = a * sin(th) + b * cos(th);
    const double g = BK_FOLLOW_WINDUP_BACK_GAIN;
    const bk_vec3 w = bk_kick_follow_windup(bk_v3((bk_real)ox, (bk_real)oy, 0.0f), (bk_real)th);
    (void)state;
    assert_near(w.x, g * a * cos(th) - b * sin(th), TOL, "turned x");
    assert_near(w.y, g * a * sin(th) + b * cos(th), TOL, "turned y");
}

/* Plan kick_long straight for the ball at the region's centre plus (dx, dy); the kicking
 * foot's position targets of the wind-up (strike_out) and the contact (kick) phases. */
static int plan(bk_real dx, bk_real dy, bk_vec3 *windup, bk_vec3 *contact, bk_kick_plan_info *info)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info reg;
    int n = 0, i, flags, found = 0;
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_long, 0.0f, 0.0f, &reg), 0);
    flags = bk_kick_plan(&bk_robot_nao_v5, &g_long,
                         bk_v3(reg.kick_position.x + dx, reg.kick_position.y + dy, g_long.nominal_ball.z),
                         0.0f, p, &n, info);
    for (i = 0; i < n; ++i) {
        if (p[i].limb != BK_LIMB_RIGHT_FOOT_POS)
            continue;
        if (p[i].phase == 2) {
            *windup = p[i].target;
            found |= 1;
        } else if (p[i].phase == 3) {
            *contact = p[i].target;
            found |= 2;
        }
    }
    if (!(flags & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT)) && found != 3)
        fail_msg("no wind-up / contact target among %d points", n);
    return flags;
}

static void test_planner_follows_along(void **state)
{
    bk_vec3 w0, c0, w, c;
    bk_kick_plan_info info;
    (void)state;
    assert_false(plan(0.0f, 0.0f, &w0, &c0, &info) & BK_PLAN_REFUSED);
    /* 2 cm beyond: within the leg's reach the contact moves 2 cm, the wind-up by the gain. */
    assert_false(plan(0.02f, 0.0f, &w, &c, &info) & BK_PLAN_REFUSED);
    /* (a reach clamp under 1 mm is not reported: BK_PLAN_CLAMP_REPORT_M) */
    assert_near(c.x - c0.x, 0.02 - info.contact_reach_m, 0.001 + 1e-4, "contact follows forward");
    assert_near(w.x - w0.x, 0.02 * BK_FOLLOW_WINDUP_FORWARD_GAIN, 1e-4, "wind-up forward");
    assert_near(w.y - w0.y, 0.0, 1e-4, "no sideways move");
    /* 1 cm nearer: the contact 1 cm back, the wind-up by the back gain: a shorter swing. */
    assert_false(plan(-0.01f, 0.0f, &w, &c, &info) & BK_PLAN_REFUSED);
    assert_near(c.x - c0.x, -0.01, 1e-4, "contact follows back");
    assert_near(w.x - w0.x, -0.01 * BK_FOLLOW_WINDUP_BACK_GAIN, 1e-4, "wind-up back");
    assert_true(c.x - w.x <= c0.x - w0.x + 1e-4);
}

static void test_planner_follows_across(void **state)
{
    bk_vec3 w0, c0, w, c;
    bk_kick_plan_info info;
    (void)state;
    assert_false(plan(0.0f, 0.0f, &w0, &c0, &info) & BK_PLAN_REFUSED);
    /* 3 cm outward (to the right for the right foot): the whole swing moves outward, as far as
     * the leg's sideways lean limit lets it (the clamp amounts say how much it kept back). */
    assert_false(plan(0.0f, -0.03f, &w, &c, &info) & BK_PLAN_REFUSED);
    assert_true(w.y - w0.y < -0.001);
    assert_near(w.y - w0.y, -0.03 + info.swing_clamp_m, 0.001 + 1e-4, "wind-up outward");
    assert_true(c.y - c0.y < -0.001);
    assert_near(c.y - c0.y, -0.03 + info.contact_reach_m, 0.001 + 1e-4, "contact outward");
    assert_near(w.x - w0.x, 0.0, 0.001 + 1e-4, "no move along");
}

static void test_planner_inward_contact_clear(void **state)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    bk_vec3 w0, c0, w, c;
    bk_kick_plan_info info, reg;
    double gap;
    (void)state;
    assert_int_equal(bk_kick_region(rm, &g_long, 0.0f, 0.0f, &reg), 0);
    if (!(reg.left_m >= 0.035f))
        fail_msg("kick_long's straight box reaches %.3f m inward, the test needs 0.035", reg.left_m);
    assert_false(plan(0.0f, 0.0f, &w0, &c0, &info) & BK_PLAN_REFUSED);
    /* 3.5 cm inward: accepted; the contact pose stops short of the standing sole (left foot,
     * sole point at y = 0 in the kick phase's frame, unturned at 0 deg). */
    assert_false(plan(0.0f, 0.035f, &w, &c, &info) & BK_PLAN_REFUSED);
    gap = (g_long.phases[3].p3[BK_LIMB_LEFT_FOOT_POS].y - rm->sole_inner) - (c.y + rm->sole_inner);
    if (!(gap >= 0.003 - 1e-4))
        fail_msg("contact sole %.4f m from the standing sole, want >= 0.003", gap);
    assert_true(c.y - c0.y < 0.035 - 0.001); /* stopped: did not follow the ball in full */
    assert_true(c.y - c0.y > 0.0);           /* but moved toward it */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_windup_straight),
        cmocka_unit_test(test_windup_turned),
        cmocka_unit_test(test_planner_follows_along),
        cmocka_unit_test(test_planner_follows_across),
        cmocka_unit_test(test_planner_inward_contact_clear),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
