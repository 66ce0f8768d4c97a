/* test_swing_step_floor.c - the safety stage keeps the swing sole it commands on or above the
 * standing sole's plane (bk_swing_step_floor.h; issue 27 item 2, docs/engine.md "Safety" 2):
 * the rule on one command (lifted onto the plane by a small joint change inside the speed
 * limits; a command above the plane untouched; bad arguments change nothing), and the engine
 * over the kicks of every family's region, directions -90..+90 deg, both feet, the centre and
 * the four corners, balancers off and on, lagging servos: the commanded swing sole never goes
 * below the plane. On 0c945ff .. a07fe5b kick_long's forward corners put it 14.3 mm below
 * (make report-feet: the knee at its speed limit behind its target, the hip on time). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_engine.h"
#include "bk_swing_step_floor.h"
#include "bk_test_feet.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define DT 0.02f
/* the engine's tolerance for a sole that stands on the floor (BK_SOLE_FLOOR_TOL_M) */
#define FLOOR_TOL_M 0.0005

static bk_test_kicks g_k;

/* The speed rule's bounds of each joint's command a frame of dt after prev, inside its
 * limits (the safety stage adds its acceleration rule to these). */
static void speed_bounds(const bk_real prev[BK_NUM_JOINTS], float dt, bk_real lo[BK_NUM_JOINTS],
                         bk_real hi[BK_NUM_JOINTS])
{
    int j;
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        const bk_real lim = bk_robot_nao_v5.joint_max_speed[j] * dt;
        lo[j] = fmaxf(bk_robot_nao_v5.joint_min[j], prev[j] - lim);
        hi[j] = fminf(bk_robot_nao_v5.joint_max[j], prev[j] + lim);
    }
}

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

/* Joints for a left sole flat on the floor and a right sole at (x, -0.05, z) pitched by
 * pitch_rad (> 0: toe down), from the leg IK. */
static void pose_joints(float x, float z, float pitch_rad, bk_real q[BK_NUM_JOINTS])
{
    bk_pose l, r;
    memset(q, 0, sizeof(bk_real) * BK_NUM_JOINTS);
    l.pos = bk_v3(0.0f, 0.05f, -0.225f);
    l.rot = bk_m3_from_rpy(bk_v3(0.0f, 0.0f, 0.0f));
    r.pos = bk_v3(x, -0.05f, z);
    r.rot = bk_m3_from_rpy(bk_v3(0.0f, pitch_rad, 0.0f));
    assert_int_equal(bk_leg_ik(&bk_robot_nao_v5, &l, &r, BK_FOOT_LEFT, q, NULL), 0);
}

/* A command whose toe lies below the plane (toe down 0.1 rad, 3 mm low: the shape of
 * kick_long's follow-through) is lifted onto it; only the swing leg's five joints move, each
 * within its speed limit of the last command; by about 5 mrad per millimetre. */
static void test_dug_in_command_is_lifted_onto_the_plane(void **state)
{
    bk_real prev[BK_NUM_JOINTS], q[BK_NUM_JOINTS], before[BK_NUM_JOINTS], lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
    double c0, c1, norm = 0.0;
    int j;
    (void)state;
    pose_joints(0.08f, -0.228f, 0.1f, q);
    memcpy(prev, q, sizeof prev); /* room of a whole speed-limited step either way */
    memcpy(before, q, sizeof before);
    speed_bounds(prev, DT, lo, hi);
    c0 = bk_swing_step_floor_clearance(&bk_robot_nao_v5, BK_FOOT_RIGHT, q);
    assert_true(c0 < -0.010); /* the toe 11 mm + 3 mm below */
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, hi, q), 1);
    c1 = bk_swing_step_floor_clearance(&bk_robot_nao_v5, BK_FOOT_RIGHT, q);
    for (j = 0; j < BK_NUM_JOINTS; ++j) {
        const double d = (double)(q[j] - before[j]);
        if (j >= BK_J_R_HIP_ROLL && j <= BK_J_R_ANKLE_ROLL) {
            assert_true(fabs((double)(q[j] - prev[j])) <= (double)(bk_robot_nao_v5.joint_max_speed[j] * DT) + 1e-6);
            norm += d * d;
        } else {
            assert_true(q[j] == before[j]); /* the standing leg, HipYawPitch, the arms */
        }
    }
    norm = sqrt(norm);
    printf("  clearance %.2f -> %.3f mm, joint change %.4f rad (%.1f mrad per mm)\n", 1000 * c0, 1000 * c1,
           norm, norm / (-1000 * c0) * 1000);
    assert_true(c1 >= -2e-5);
    assert_true(c1 <= 0.001); /* onto the plane, not beyond: the least lift */
    assert_true(norm / -c0 <= 10.0); /* <= 10 mrad per mm */
}

/* A command above the plane is left as it is, bit for bit. */
static void test_command_above_the_plane_is_untouched(void **state)
{
    bk_real prev[BK_NUM_JOINTS], q[BK_NUM_JOINTS], before[BK_NUM_JOINTS], lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
    (void)state;
    pose_joints(0.05f, -0.215f, 0.0f, q); /* 10 mm up, flat */
    memcpy(prev, q, sizeof prev);
    memcpy(before, q, sizeof before);
    speed_bounds(prev, DT, lo, hi);
    assert_true(bk_swing_step_floor_clearance(&bk_robot_nao_v5, BK_FOOT_RIGHT, q) > 0.005);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, hi, q), 0);
    assert_memory_equal(q, before, sizeof before);
}

/* Where the bounds allow less than the lift needs (the speed limits of a 0.5 ms frame: about
 * 3 mrad per joint), it lifts as far as they allow and no joint passes them. */
static void test_lift_stays_within_the_speed_limits(void **state)
{
    const float dt = 0.0005f;
    bk_real prev[BK_NUM_JOINTS], q[BK_NUM_JOINTS], lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
    double c0, c1;
    int j;
    (void)state;
    pose_joints(0.08f, -0.228f, 0.1f, q);
    memcpy(prev, q, sizeof prev);
    speed_bounds(prev, dt, lo, hi);
    c0 = bk_swing_step_floor_clearance(&bk_robot_nao_v5, BK_FOOT_RIGHT, q);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, hi, q), 1);
    c1 = bk_swing_step_floor_clearance(&bk_robot_nao_v5, BK_FOOT_RIGHT, q);
    for (j = BK_J_R_HIP_ROLL; j <= BK_J_R_ANKLE_ROLL; ++j)
        assert_true(fabs((double)(q[j] - prev[j])) <= (double)(bk_robot_nao_v5.joint_max_speed[j] * dt) + 1e-6);
    assert_true(c1 > c0 + 0.0005); /* lifted ... */
    assert_true(c1 < 0.0);         /* ... as far as the limits allow, not onto the plane */
}

/* The lifted command lies inside the bounds exactly, not within a rounding of them: the fuzzer
 * found a knee command 1 ulp below its limit (q + (lo - q) is not lo in floating point; the
 * output-safety promise is "inside the model's limits"). Over dug-in poses and frames of
 * 0.2 .. 20 ms, each swing joint's command is >= lo and <= hi as compared in bk_real. */
static void test_lift_stays_inside_the_bounds_exactly(void **state)
{
    int i, j, saturated = 0;
    (void)state;
    for (i = 0; i < 400; ++i) {
        bk_real prev[BK_NUM_JOINTS], q[BK_NUM_JOINTS], lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
        const float x = 0.02f + 0.0003f * (float)(i % 200), z = -0.232f + 0.00002f * (float)i;
        const float dt = 0.0002f * (float)(1 + i % 100);
        pose_joints(x, z, 0.05f + 0.0002f * (float)i, q);
        memcpy(prev, q, sizeof prev);
        speed_bounds(prev, dt, lo, hi);
        if (bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, hi, q) == 0)
            continue;
        for (j = BK_J_R_HIP_ROLL; j <= BK_J_R_ANKLE_ROLL; ++j) {
            if (!(q[j] >= lo[j] && q[j] <= hi[j]))
                fail_msg("pose %d joint %d: %.9g outside [%.9g, %.9g]", i, j, (double)q[j], (double)lo[j],
                         (double)hi[j]);
            saturated += q[j] == lo[j] || q[j] == hi[j];
        }
    }
    assert_true(saturated > 0); /* some lifts ran into the bounds: the case the clamp is for */
}

static void test_bad_arguments_change_nothing(void **state)
{
    bk_real prev[BK_NUM_JOINTS], q[BK_NUM_JOINTS], before[BK_NUM_JOINTS], lo[BK_NUM_JOINTS], hi[BK_NUM_JOINTS];
    (void)state;
    pose_joints(0.08f, -0.228f, 0.1f, q);
    memcpy(prev, q, sizeof prev);
    memcpy(before, q, sizeof before);
    speed_bounds(prev, DT, lo, hi);
    assert_int_equal(bk_swing_step_floor_apply(NULL, BK_FOOT_RIGHT, lo, hi, q), 0);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, NULL, hi, q), 0);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, NULL, q), 0);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, lo, hi, NULL), 0);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, -1, lo, hi, q), 0);
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, 2, lo, hi, q), 0);
    assert_memory_equal(q, before, sizeof before);
    /* bounds that allow no move (lo = hi = q): nothing moves, the sole stays where it is */
    assert_int_equal(bk_swing_step_floor_apply(&bk_robot_nao_v5, BK_FOOT_RIGHT, q, q, q), 0);
    assert_memory_equal(q, before, sizeof before);
}

/* The engine (bk_test_feet_run: lagging servos, commanded joints' forward kinematics): every
 * kick the planner picks over -90..+90 deg, both feet, the region's centre and corners,
 * balancers off and on: the swing sole in the one-leg phases never below the plane. */
static void test_engine_swing_sole_never_below_the_floor_over_the_regions(void **state)
{
    double worst = -1.0;
    int i, runs = 0;
    (void)state;
    for (i = 0; i < BK_TEST_FEET_REGION_KICKS; ++i) {
        bk_test_feet_kick rk;
        bk_test_feet_result res;
        bk_test_feet_region_kick(i, &rk);
        if (rk.family < 0)
            continue; /* the other foot kicks this direction */
        bk_test_feet_run_kick(&g_k, &rk, &res);
        if (res.refusal != 0)
            continue;
        ++runs;
        if (res.floor_depth > worst)
            worst = res.floor_depth;
        if (res.floor_depth > FLOOR_TOL_M)
            fail_msg("%s foot %+.0f deg (%s), ball (%+.0f, %+.0f), balancers %s: swing sole %.2f mm "
                     "below the standing sole's plane (phase %d)",
                     rk.foot == BK_FOOT_LEFT ? "left" : "right", rk.th_rad * 180.0 / PI,
                     bk_test_kick_names[rk.family], rk.da, rk.db, rk.balance ? "on" : "off",
                     1000 * res.floor_depth, res.floor_phase);
    }
    printf("  %d kicks: the commanded swing sole at most %.2f mm below the plane (< 0: its lowest height)\n", runs,
           1000 * worst);
    assert_true(runs >= 270); /* 320 region kicks, 40 of them the other foot's (bk_kick_choose_motion_foot) */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dug_in_command_is_lifted_onto_the_plane),
        cmocka_unit_test(test_command_above_the_plane_is_untouched),
        cmocka_unit_test(test_lift_stays_within_the_speed_limits),
        cmocka_unit_test(test_lift_stays_inside_the_bounds_exactly),
        cmocka_unit_test(test_bad_arguments_change_nothing),
        cmocka_unit_test(test_engine_swing_sole_never_below_the_floor_over_the_regions),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
