/* test_planner_clearance.c - the kick planner's step 7 (bk_kick_planner.c): a wind-up target
 * never puts the foot on the ball. In SIL a 90 deg kick of a ball in front of the kicking foot
 * had its strike-out clamped to a point right above the ball; the robot then stood on the
 * ball and fell. Tested on the shipped motions/kick_forward.json (tests run from the
 * repository root), authored and mirrored, for balls in the experiments' box and directions
 * all around. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
/* The planner's numbers restated (NAO_FACTS.md sole outline, 65 mm ball, 1 cm clearance). */
#define FRONT 0.114
#define BACK 0.048
#define INNER 0.038
#define OUTER 0.048
#define BALL_R 0.0325
#define CLEARANCE 0.01

static bk_motion kick, kick_left;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_load_file("motions/kick_forward.json", &kick, err, sizeof err) != 0)
        return -1;
    bk_motion_mirror(&kick_left, &kick);
    return 0;
}

/* Distance from the ball centre (robot frame of the phase) to the sole outline of a flat foot
 * with its sole point at t and yaw 0 (the shipped kick's feet are not turned). */
static double outline_distance(int foot, bk_vec3 t, double bx, double by)
{
    const double left = foot == BK_FOOT_LEFT ? OUTER : INNER;
    const double right = foot == BK_FOOT_LEFT ? INNER : OUTER;
    const double px = bx - (double)t.x, py = by - (double)t.y;
    const double ex = px > FRONT ? px - FRONT : px < -BACK ? -BACK - px : 0.0;
    const double ey = py > left ? py - left : py < -right ? -right - py : 0.0;
    return sqrt(ex * ex + ey * ey);
}

/* The ball in phase k's robot frame: the standing foot's shift against the reference pose. */
static void ball_in_phase(const bk_motion *m, int k, bk_vec3 ball, double *bx, double *by)
{
    const int sl = m->phases[k].stand == BK_STAND_LEFT;
    const int limb = sl ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    const bk_vec3 now = m->phases[k].p3[limb], ref = m->phases[m->num_phases - 1].p3[limb];
    *bx = (double)ball.x + (double)(now.x - ref.x);
    *by = (double)ball.y + (double)(now.y - ref.y);
}

static int is_wind_up(const bk_dynamic_point *p, int n, int i)
{
    int j;
    for (j = i + 1; j < n; ++j)
        if (p[j].limb == p[i].limb)
            return 1;
    return 0;
}

static void check_clearance(const bk_motion *m, int foot, double *min_seen, int *moved)
{
    const double sign = foot == BK_FOOT_LEFT ? -1.0 : 1.0; /* mirror y for the left foot */
    int ix, iy, id;
    *min_seen = 1.0;
    *moved = 0;
    for (ix = -2; ix <= 2; ++ix)
        for (iy = -2; iy <= 2; ++iy)
            for (id = 0; id < 16; ++id) {
                const bk_vec3 ball = bk_v3((bk_real)(0.17 + 0.01 * ix),
                                           (bk_real)(sign * (-0.05 + 0.01 * iy)), BK_R(-0.1925));
                const double theta = -PI + (2.0 * PI / 16.0) * id;
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                int n = 0, i, flags;
                flags = bk_kick_plan(m, ball, (bk_real)theta, p, &n);
                assert_false(flags & BK_PLAN_BAD_INPUT);
                for (i = 0; i < n; ++i) {
                    double bx, by, dist;
                    if (!is_wind_up(p, n, i))
                        continue;
                    ball_in_phase(m, p[i].phase, ball, &bx, &by);
                    dist = outline_distance(foot, p[i].target, bx, by);
                    if (dist < *min_seen)
                        *min_seen = dist;
                    if (dist < BALL_R + CLEARANCE + 0.005)
                        (*moved)++;
                    /* Moved or not, the wind-up keeps the ball radius plus the clearance. */
                    assert_true(dist >= BALL_R + CLEARANCE - 1e-4);
                    if (dist < BALL_R + CLEARANCE + 1e-3)
                        assert_true(flags & BK_PLAN_SWING_CLAMPED);
                }
            }
}

static void test_wind_up_keeps_clear_of_the_ball(void **state)
{
    double min_right, min_left;
    int moved_right, moved_left;
    (void)state;
    check_clearance(&kick, BK_FOOT_RIGHT, &min_right, &moved_right);
    check_clearance(&kick_left, BK_FOOT_LEFT, &min_left, &moved_left);
    /* The rule was needed somewhere (turned kicks), and mirroring changes nothing. */
    assert_true(moved_right > 0);
    assert_int_equal(moved_right, moved_left);
    assert_true(fabs(min_right - min_left) < 1e-5);
}

static void test_straight_kick_is_untouched(void **state)
{
    /* At 0 deg the wind-up is far behind the ball: the authored strike-out point stays. */
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0, i;
    (void)state;
    assert_int_equal(bk_kick_plan(&kick, kick.nominal_ball, BK_R(0.0), p, &n), 0);
    for (i = 0; i < n; ++i) {
        const bk_vec3 a = kick.phases[p[i].phase].p3[p[i].limb];
        assert_true(fabs((double)(p[i].target.x - a.x)) < 1e-6);
        assert_true(fabs((double)(p[i].target.y - a.y)) < 1e-6);
    }
}

static void test_side_kick_wind_up_stays_behind_the_ball(void **state)
{
    /* 90 deg, ball in front of the kicking foot: the wind-up cannot get to the ball's right
     * side (roll range), so it is kept behind the ball: toe at least 1 cm behind it. */
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0, i, flags, found = 0;
    (void)state;
    flags = bk_kick_plan(&kick, kick.nominal_ball, BK_R(PI / 2.0), p, &n);
    assert_true(flags & BK_PLAN_SWING_CLAMPED);
    for (i = 0; i < n; ++i) {
        double bx, by;
        if (!is_wind_up(p, n, i))
            continue;
        ball_in_phase(&kick, p[i].phase, kick.nominal_ball, &bx, &by);
        assert_true((double)p[i].target.x + FRONT <= bx - BALL_R - CLEARANCE + 1e-5);
        found = 1;
    }
    assert_true(found);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_wind_up_keeps_clear_of_the_ball),
        cmocka_unit_test(test_straight_kick_is_untouched),
        cmocka_unit_test(test_side_kick_wind_up_stays_behind_the_ball),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
