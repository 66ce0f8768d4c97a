/* test_kick_roll_lean.c - the outward lean limit of a rolled sole (bk_kick_roll_lean.h): flat
 * or rolled the other way keeps the flat-foot limit exactly, a sole rolled outer edge up
 * widens it by the roll (both feet, mirrored signs), capped at BK_ROLL_LEAN_MAX_RAD; and the
 * planner lets kick_side's rolled follow-through lean past the flat-foot limit while every
 * target of the flat kick_forward stays within it. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_kick_roll_lean.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
#define TAN_FLAT 0.3868f /* bk_kick_planner.c BK_PLAN_TAN_MAX_LEG_ROLL */

static void test_flat_is_unchanged(void **state)
{
    (void)state;
    assert_true(bk_kick_roll_lean_tan(TAN_FLAT, -1.0f, 0.0f) == TAN_FLAT);
    assert_true(bk_kick_roll_lean_tan(TAN_FLAT, 1.0f, 0.0f) == TAN_FLAT);
    /* rolled the other way (inner edge up): no widening */
    assert_true(bk_kick_roll_lean_tan(TAN_FLAT, -1.0f, 0.3f) == TAN_FLAT);
    assert_true(bk_kick_roll_lean_tan(TAN_FLAT, 1.0f, -0.3f) == TAN_FLAT);
    assert_true(bk_kick_roll_lean_tan(TAN_FLAT, -1.0f, (bk_real)NAN) == TAN_FLAT);
}

static void test_outer_edge_up_widens_by_the_roll(void **state)
{
    const double a = atan((double)TAN_FLAT);
    (void)state;
    /* right foot: outer edge up is a negative roll; left foot mirrored */
    assert_true(fabs((double)bk_kick_roll_lean_tan(TAN_FLAT, -1.0f, -0.3f) - tan(a + 0.3)) < 1e-4);
    assert_true(fabs((double)bk_kick_roll_lean_tan(TAN_FLAT, 1.0f, 0.3f) - tan(a + 0.3)) < 1e-4);
    /* capped: a 1 rad roll counts as BK_ROLL_LEAN_MAX_RAD */
    assert_true(fabs((double)bk_kick_roll_lean_tan(TAN_FLAT, -1.0f, -1.0f) - tan(a + (double)BK_ROLL_LEAN_MAX_RAD)) < 1e-4);
}

/* The planned follow-through of kick_side (phase 4, rolled 0.35 rad) ends farther out from the
 * kicking hip than the flat-foot lean allows; kick_forward's targets never do. */
static void test_planner_uses_the_roll(void **state)
{
    char err[256];
    bk_motion side, fwd;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info, r;
    int n, i, seen = 0;
    (void)state;
    if (bk_motion_load_file("motions/kick_side.json", &side, err, sizeof err) != 0 ||
        bk_motion_load_file("motions/kick_forward.json", &fwd, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &side, (bk_real)(-PI / 2), 0.0f, &r), 0);
    assert_false(bk_kick_plan(&bk_robot_nao_v5, &side, r.kick_position, (bk_real)(-PI / 2), p, &n, &info) &
                 (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT));
    for (i = 0; i < n; ++i)
        if (p[i].limb == BK_LIMB_RIGHT_FOOT_POS && p[i].phase == 4) {
            const double lean = -0.05 - (double)p[i].target.y; /* outward of the right hip */
            const double height = -(double)(p[i].target.z + bk_robot_nao_v5.foot_height);
            assert_true(lean > (double)TAN_FLAT * height + 0.005);
            seen = 1;
        }
    assert_true(seen);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &fwd, -0.5f, 0.0f, &r), 0);
    assert_false(bk_kick_plan(&bk_robot_nao_v5, &fwd, r.kick_position, -0.5f, p, &n, &info) &
                 (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT));
    for (i = 0; i < n; ++i)
        if (p[i].limb == BK_LIMB_RIGHT_FOOT_POS) {
            const double dy = (double)p[i].target.y + 0.05, dx = (double)p[i].target.x;
            const double yaw = (double)p[i].direction_rad;
            const double across = -sin(yaw) * dx + cos(yaw) * dy; /* in the leg's yawed frame */
            const double height = -(double)(p[i].target.z + bk_robot_nao_v5.foot_height);
            assert_true(fabs(across) <= (double)TAN_FLAT * height + 1e-4);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_is_unchanged),
        cmocka_unit_test(test_outer_edge_up_widens_by_the_roll),
        cmocka_unit_test(test_planner_uses_the_roll),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
