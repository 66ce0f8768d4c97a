/* test_kick_follow.c - the dynamic points follow a ball off the region's centre (issue 19):
 * bk_kick_follow_windup splits a ball offset into its part across the kick line (in full)
 * and along it (times the forward or back gain of bk_kick_follow.h), for straight and turned
 * kick lines; and the planner on motions/kick_long.json: a ball further along the line moves
 * the contact target with it and the wind-up by the forward gain, a nearer ball by the back
 * gain (a shorter swing from the same run-up when the gain is below 1), a ball across moves the
 * whole swing sideways, and a ball inward beyond the standing foot's clearance is still
 * accepted with the contact pose stopped BK_PLAN_CONTACT_CLEARANCE_M (3 mm) beside the
 * standing sole (the toe's inner half meets it); turned 15 deg outward with the ball 40 mm
 * inward, the whole kick phase as the trajectory runs it keeps 5 mm from the standing sole
 * (SIL: at 1.4 mm the swing leg was blocked and the robot fell). */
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
#include "bk_trajectory.h"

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

static void test_contact_share(void **state)
{
    /* Kick line at +15 deg: beyond the centre and across in full, nearer by the back gain. */
    const double th = 15.0 * PI / 180.0;
    const double cases[3][2] = {{0.03, 0.0}, {-0.02, 0.01}, {0.0, -0.04}};
    int i;
    (void)state;
    for (i = 0; i < 3; ++i) {
        const double a = cases[i][0], b = cases[i][1];
        const double g = a < 0.0 ? BK_FOLLOW_CONTACT_BACK_GAIN : 1.0;
        const double ox = a * cos(th) - b * sin(th), oy = a * sin(th) + b * cos(th);
        const bk_vec3 w = bk_kick_follow_contact(bk_v3((bk_real)ox, (bk_real)oy, 0.01f), (bk_real)th);
        assert_near(w.x, g * a * cos(th) - b * sin(th), TOL, "contact x");
        assert_near(w.y, g * a * sin(th) + b * cos(th), TOL, "contact y");
        assert_near(w.z, 0.0, TOL, "contact z dropped");
    }
    /* the gain is a share: the contact never moves past the ball nor away from it */
    assert_true(BK_FOLLOW_CONTACT_BACK_GAIN >= 0.0 && BK_FOLLOW_CONTACT_BACK_GAIN <= 1.0);
}

/* bk_kick_follow_windup_reach: the wind-up's part along the line beyond the centre less what
 * the reach held the contact back, never behind the centre's wind-up; across, and for a nearer
 * ball, as bk_kick_follow_windup. */
static void test_windup_reach(void **state)
{
    const double th = 15.0 * PI / 180.0;
    const double ux = cos(th), uy = sin(th), vx = -sin(th), vy = cos(th);
    const double a = 0.04, b = -0.02;
    const bk_vec3 o = bk_v3((bk_real)(a * ux + b * vx), (bk_real)(a * uy + b * vy), 0.0f);
    const bk_vec3 w0 = bk_kick_follow_windup(o, (bk_real)th);
    bk_vec3 w;
    (void)state;
    w = bk_kick_follow_windup_reach(o, (bk_real)th, 0.0f);
    assert_near(w.x, w0.x, TOL, "no loss x");
    assert_near(w.y, w0.y, TOL, "no loss y");
    w = bk_kick_follow_windup_reach(o, (bk_real)th, 0.015f);
    assert_near(w.x * ux + w.y * uy, a * BK_FOLLOW_WINDUP_FORWARD_GAIN - 0.015, TOL, "along less the loss");
    assert_near(w.x * vx + w.y * vy, b, TOL, "across kept");
    w = bk_kick_follow_windup_reach(o, (bk_real)th, 0.2f);
    assert_near(w.x * ux + w.y * uy, 0.0, TOL, "not behind the centre's wind-up");
    assert_near(w.x * vx + w.y * vy, b, TOL, "across kept at the bound");
    /* a nearer ball: its wind-up does not depend on a loss beyond the centre */
    {
        const bk_vec3 on = bk_v3((bk_real)(-0.01 * ux), (bk_real)(-0.01 * uy), 0.0f);
        const bk_vec3 wn0 = bk_kick_follow_windup(on, (bk_real)th);
        w = bk_kick_follow_windup_reach(on, (bk_real)th, 0.01f);
        assert_near(w.x, wn0.x, TOL, "nearer x");
        assert_near(w.y, wn0.y, TOL, "nearer y");
    }
}

/* The kick's reference ball (the points follow the offset from it): the printed centre less
 * its shift along the kick line (bk_kick_planner.c step 5b). */
static bk_vec3 reference_ball(const bk_kick_plan_info *reg, double th)
{
    return bk_v3(reg->kick_position.x - reg->centre_shift_m * (bk_real)cos(th),
                 reg->kick_position.y - reg->centre_shift_m * (bk_real)sin(th), g_long.nominal_ball.z);
}

/* Plan kick_long straight for the kick's reference ball plus (dx, dy); the kicking
 * foot's position targets of the wind-up (strike_out) and the contact (kick) phases. */
static int plan(bk_real dx, bk_real dy, bk_vec3 *windup, bk_vec3 *contact, bk_kick_plan_info *info)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info reg;
    int n = 0, i, flags, found = 0;
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_long, 0.0f, 0.0f, &reg), 0);
    {
        const bk_vec3 r0 = reference_ball(&reg, 0.0);
        flags = bk_kick_plan(&bk_robot_nao_v5, &g_long, bk_v3(r0.x + dx, r0.y + dy, r0.z), 0.0f, p, &n, info);
    }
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
    /* the wind-up by the gain, less what the reach held the contact back (0.75 mm here) */
    assert_near(w.x - w0.x, 0.02 * BK_FOLLOW_WINDUP_FORWARD_GAIN - (0.02 - (c.x - c0.x)), 1e-4, "wind-up forward");
    assert_near(w.y - w0.y, 0.0, 1e-4, "no sideways move");
    /* 1 cm nearer: the contact 1 cm back, the wind-up by the back gain: a shorter swing. */
    assert_false(plan(-0.01f, 0.0f, &w, &c, &info) & BK_PLAN_REFUSED);
    assert_near(c.x - c0.x, -0.01 * BK_FOLLOW_CONTACT_BACK_GAIN, 1e-4, "contact follows back by its gain");
    assert_near(w.x - w0.x, -0.01 * BK_FOLLOW_WINDUP_BACK_GAIN, 1e-4, "wind-up back");
    assert_true(c.x - w.x <= c0.x - w0.x + 1e-4);
}

/* A ball beyond the leg's reach (45 mm beyond the straight centre: the contact target held
 * back by the reach clamp) gets the centre's swing length: its wind-up moves forward only as
 * far as the contact target did, so the foot runs the same 0.15 s swing instead of a shorter,
 * slower one (bk_kick_follow_windup_reach). */
static void test_planner_reach_keeps_swing(void **state)
{
    bk_vec3 w0, c0, w, c;
    bk_kick_plan_info info;
    (void)state;
    assert_false(plan(0.0f, 0.0f, &w0, &c0, &info) & BK_PLAN_REFUSED);
    assert_true(plan(0.045f, 0.0f, &w, &c, &info) & BK_PLAN_CONTACT_REACH);
    assert_true(info.contact_reach_m > 0.01f); /* the test's premise: the reach holds it back */
    assert_true(c.x - c0.x < 0.045 - 0.01);
    assert_near(c.x - w.x, c0.x - w0.x, 1e-4, "swing length along the line kept");
    assert_true(w.x - w0.x > -1e-4); /* not behind the centre's wind-up */
    assert_near(w.y - w0.y, 0.0, 1e-4, "no sideways move");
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

/* Corners of a sole outline (front, back, left, right extents from its sole point), yawed. */
static void sole_corners(double x, double y, double yaw, double fr, double bk, double l, double r,
                         double cx[4], double cy[4])
{
    const double a[4] = {fr, fr, -bk, -bk}, b[4] = {l, -r, -r, l};
    int i;
    for (i = 0; i < 4; ++i) {
        cx[i] = x + a[i] * cos(yaw) - b[i] * sin(yaw);
        cy[i] = y + a[i] * sin(yaw) + b[i] * cos(yaw);
    }
}

static double seg_dist(double px, double py, double ax, double ay, double bx, double by)
{
    const double dx = bx - ax, dy = by - ay;
    double t = ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy);
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    return hypot(px - ax - t * dx, py - ay - t * dy);
}

static int inside(double px, double py, const double cx[4], const double cy[4])
{
    int i, pos = 0, neg = 0;
    for (i = 0; i < 4; ++i) {
        const int j = (i + 1) % 4;
        const double cr = (cx[j] - cx[i]) * (py - cy[i]) - (cy[j] - cy[i]) * (px - cx[i]);
        pos += cr > 0;
        neg += cr < 0;
    }
    return pos == 0 || neg == 0;
}

/* Gap between two convex outlines (0 when they overlap), m. */
static double outline_gap(const double ax[4], const double ay[4], const double bx[4], const double by[4])
{
    double d = 1.0;
    int i, j;
    for (i = 0; i < 4; ++i) {
        if (inside(ax[i], ay[i], bx, by) || inside(bx[i], by[i], ax, ay))
            return 0.0;
        for (j = 0; j < 4; ++j) {
            d = fmin(d, seg_dist(ax[i], ay[i], bx[j], by[j], bx[(j + 1) % 4], by[(j + 1) % 4]));
            d = fmin(d, seg_dist(bx[i], by[i], ax[j], ay[j], ax[(j + 1) % 4], ay[(j + 1) % 4]));
        }
    }
    return d;
}

static void test_planner_kick_path_clear(void **state)
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    const double th = -15.0 * PI / 180.0;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info reg, info;
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS], pos[BK_NUM_LIMBS];
    double gap = 1.0, worst_t = 0.0;
    int n = 0, i, l, flags;
    (void)state;
    assert_int_equal(bk_kick_region(rm, &g_long, (bk_real)th, 0.0f, &reg), 0);
    if (!(reg.left_m >= 0.04f))
        fail_msg("kick_long's -15 deg box reaches %.3f m inward, the test needs 0.04", reg.left_m);
    {
        const bk_vec3 r0 = reference_ball(&reg, th);
        flags = bk_kick_plan(rm, &g_long,
                             bk_v3(r0.x - 0.04f * (bk_real)sin(th), r0.y + 0.04f * (bk_real)cos(th), r0.z),
                             (bk_real)th, p, &n, &info);
    }
    assert_false(flags & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT));
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        start[l] = g_long.phases[g_long.num_phases - 1].p3[l];
    assert_int_equal(bk_trajectory_init(&tr, &g_long, start), 0);
    for (i = 0; i < n; ++i)
        assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, &p[i]), 0);
    for (i = 0; i <= 150; ++i) {
        const double t = g_long.phases[3].duration_s * i / 150.0;
        double kx[4], ky[4], sx[4], sy[4], g;
        assert_int_equal(bk_trajectory_sample_phase(&tr, 3, (bk_real)t, pos, NULL), 0);
        if (pos[BK_LIMB_RIGHT_FOOT_POS].z - pos[BK_LIMB_LEFT_FOOT_POS].z >= 0.04f)
            continue; /* high enough to pass over the standing foot */
        sole_corners(pos[BK_LIMB_RIGHT_FOOT_POS].x, pos[BK_LIMB_RIGHT_FOOT_POS].y,
                     pos[BK_LIMB_RIGHT_FOOT_ROT].z, rm->sole_front, rm->sole_back, rm->sole_inner,
                     rm->sole_outer, kx, ky);
        sole_corners(pos[BK_LIMB_LEFT_FOOT_POS].x, pos[BK_LIMB_LEFT_FOOT_POS].y,
                     pos[BK_LIMB_LEFT_FOOT_ROT].z, rm->sole_front, rm->sole_back, rm->sole_outer,
                     rm->sole_inner, sx, sy);
        g = outline_gap(kx, ky, sx, sy);
        if (g < gap) {
            gap = g;
            worst_t = t;
        }
    }
    /* 5 mm, less 1 mm for the planner's 8 samples of the phase against these 150 */
    if (!(gap >= 0.004))
        fail_msg("the kick phase passes %.4f m from the standing sole at %.3f s, want >= 0.004", gap, worst_t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_windup_straight),
        cmocka_unit_test(test_windup_turned),
        cmocka_unit_test(test_contact_share),
        cmocka_unit_test(test_windup_reach),
        cmocka_unit_test(test_planner_follows_along),
        cmocka_unit_test(test_planner_reach_keeps_swing),
        cmocka_unit_test(test_planner_follows_across),
        cmocka_unit_test(test_planner_inward_contact_clear),
        cmocka_unit_test(test_planner_kick_path_clear),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
