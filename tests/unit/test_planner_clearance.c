/* test_planner_clearance.c - step 7b of bk_kick_planner.c: a wind-up that the ball offset
 * brings near the standing foot moves outward until the sole outlines keep the foot clearance
 * (15 mm). The balls are the perceived balls of the two SIL trials of the direction sweep in
 * which the turned kick_long's heel hit the standing foot's heel and the robot fell (right foot
 * -15 deg, left foot +30 deg; docs/tuning.md "Falls in the direction sweep"); the outline gap
 * is computed here independently of the planner (separating axes of the two sole rectangles
 * from the robot model's outline). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_kinematics.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
/* bk_kick_planner.c BK_PLAN_FOOT_CLEARANCE_M, less round-off. */
#define CLEARANCE_M 0.0149

static bk_motion g_long, g_long_left;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_load_file("motions/kick_long.json", &g_long, err, sizeof err) != 0)
        fail_msg("%s", err);
    bk_motion_mirror(&g_long_left, &g_long);
    return 0;
}

static const bk_dynamic_point *find(const bk_dynamic_point *p, int n, int phase, int limb)
{
    int i;
    for (i = 0; i < n; ++i)
        if (p[i].phase == phase && p[i].limb == limb)
            return &p[i];
    return NULL;
}

/* Corners of a sole outline (x, y) for foot f at (x, y) with yaw. */
static void corners(int f, double x, double y, double yaw, double c[4][2])
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    const double left = (double)(f == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner);
    const double right = (double)(f == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer);
    const double lx[4] = {(double)rm->sole_front, (double)rm->sole_front, -(double)rm->sole_back,
                          -(double)rm->sole_back};
    const double ly[4] = {left, -right, -right, left};
    int i;
    for (i = 0; i < 4; ++i) {
        c[i][0] = x + cos(yaw) * lx[i] - sin(yaw) * ly[i];
        c[i][1] = y + sin(yaw) * lx[i] + cos(yaw) * ly[i];
    }
}

/* Gap between two convex quadrilaterals along the best separating edge normal, m (< 0: they
 * overlap by at least that much along every edge normal). */
static double outline_gap(double a[4][2], double b[4][2])
{
    double best = -1.0;
    int poly, i, j;
    for (poly = 0; poly < 2; ++poly)
        for (i = 0; i < 4; ++i) {
            double(*p)[2] = poly == 0 ? a : b;
            const double ex = p[(i + 1) % 4][0] - p[i][0], ey = p[(i + 1) % 4][1] - p[i][1];
            const double len = sqrt(ex * ex + ey * ey), nx = ey / len, ny = -ex / len;
            double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
            for (j = 0; j < 4; ++j) {
                const double pa = a[j][0] * nx + a[j][1] * ny, pb = b[j][0] * nx + b[j][1] * ny;
                amin = fmin(amin, pa);
                amax = fmax(amax, pa);
                bmin = fmin(bmin, pb);
                bmax = fmax(bmax, pb);
            }
            best = fmax(best, fmax(bmin - amax, amin - bmax));
        }
    return best;
}

/* Smallest outline gap between the kicking and the standing sole over the planned wind-up
 * targets (dynamic kicking-foot points of phases before the contact, low enough to hit). */
static double wind_up_gap(const bk_motion *m, const bk_dynamic_point *p, int n, int *checked)
{
    const int kf = m->kicking_foot, sf = kf == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    const int kpos = kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    const int krot = kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    const int spos = sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    const int srot = sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    int contact = -1, k;
    double gap = 1.0;
    *checked = 0;
    for (k = 0; k < m->num_phases; ++k)
        if ((m->phases[k].dynamic_limbs >> kpos) & 1)
            contact = k;
    assert_true(contact > 0);
    for (k = 0; k < contact; ++k) {
        const bk_dynamic_point *t = find(p, n, k, kpos), *kr = find(p, n, k, krot),
                               *sr = find(p, n, k, srot);
        double ck[4][2], cs[4][2];
        const bk_vec3 sp = m->phases[k].p3[spos];
        if (t == NULL || !((m->phases[k].dynamic_limbs >> kpos) & 1))
            continue;
        assert_non_null(kr);
        assert_non_null(sr);
        if ((double)(t->target.z - sp.z) >= 0.04)
            continue; /* passes over the standing foot */
        corners(kf, (double)t->target.x, (double)t->target.y, (double)kr->target.z, ck);
        corners(sf, (double)sp.x, (double)sp.y, (double)sr->target.z, cs);
        gap = fmin(gap, outline_gap(ck, cs));
        (*checked)++;
    }
    return gap;
}

static void check_ball(const bk_motion *m, bk_vec3 ball, double dir_deg)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = 0, checked, flags;
    double gap;
    flags = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)(dir_deg * DEG), p, &n, &info);
    if (flags & BK_PLAN_REFUSED) {
        /* The region's box (bk_kick_region) no longer reaches this ball: refused as lying
         * nearer than the back edge. Its nearest accepted neighbour, the box point closest to
         * it, is what a behaviour would send; that one's wind-up must keep clear. */
        const double th = dir_deg * DEG;
        const double a = fmax(-(double)info.back_m, fmin((double)info.forward_m, (double)info.along_m));
        const double b = fmax(-(double)info.right_m, fmin((double)info.left_m, (double)info.side_m));
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_CLOSE);
        ball.x = info.kick_position.x + (bk_real)(a * cos(th) - b * sin(th));
        ball.y = info.kick_position.y + (bk_real)(a * sin(th) + b * cos(th));
        flags = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &info);
    }
    assert_int_equal(flags & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
    gap = wind_up_gap(m, p, n, &checked);
    printf("  %s foot %+.0f deg, ball (%.3f, %.3f): wind-up gap to the standing sole %.1f mm, "
           "swing clamp %.1f mm\n", m->kicking_foot == BK_FOOT_LEFT ? "left" : "right", dir_deg,
           (double)ball.x, (double)ball.y, 1000.0 * gap, 1000.0 * (double)info.swing_clamp_m);
    assert_true(checked > 0);
    assert_true(gap >= CLEARANCE_M);
    /* A move is reported as a wind-up change, with its amount. */
    assert_true(((flags & BK_PLAN_SWING_CLAMPED) != 0) == (info.swing_clamp_m > BK_PLAN_CLAMP_REPORT_M));
}

static void test_inner_ball_wind_up_keeps_clear_of_the_standing_foot(void **state)
{
    (void)state;
    /* SIL falls: dir_right_-15_0 and dir_left_+30_2 (perceived balls). */
    check_ball(&g_long, bk_v3(0.149434f, -0.083128f, -0.192023f), -15.0);
    check_ball(&g_long_left, bk_v3(0.108294f, 0.133594f, -0.191592f), 30.0);
}

static void test_region_centre_wind_ups_are_clear(void **state)
{
    /* Over kick_long's directions (both feet, mirrored), the region's centre and balls across
     * its width keep the wind-up clear of the standing sole. */
    static const double dirs[] = {-30, -15, 0, 15};
    int d, side, foot;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < 4; ++d)
            for (side = -1; side <= 1; ++side) {
                const bk_motion *m = foot == 0 ? &g_long : &g_long_left;
                const double th = (foot == 0 ? dirs[d] : -dirs[d]) * DEG;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                bk_kick_plan_info info;
                int n, checked;
                bk_vec3 b;
                if (bk_kick_plan(&bk_robot_nao_v5, m, m->nominal_ball, (bk_real)th, p, &n, &info) &
                    BK_PLAN_REFUSED)
                    continue; /* a direction the foot cannot turn to */
                b = info.kick_position;
                b.z = m->nominal_ball.z;
                b.x += (bk_real)(-sin(th) * 0.015 * side);
                b.y += (bk_real)(cos(th) * 0.015 * side);
                assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, m, b, (bk_real)th, p, &n, &info) &
                                     (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT),
                                 0);
                assert_true(wind_up_gap(m, p, n, &checked) >= CLEARANCE_M);
            }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_inner_ball_wind_up_keeps_clear_of_the_standing_foot),
        cmocka_unit_test(test_region_centre_wind_ups_are_clear),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
