/* test_kinematics_arm.c - the arm IK (bk_arm_ik): round trips, the fixed ElbowYaw, reach,
 * limits and bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_kinematics.h"

static const bk_robot_model *const RM = &bk_robot_nao_v5;

static uint32_t rng_state;
static double urand(double lo, double hi)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return lo + (hi - lo) * (rng_state / 4294967296.0);
}

static double dist(bk_vec3 a, bk_vec3 b)
{
    double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}

static int arm_j0(int side) { return side == BK_FOOT_LEFT ? BK_J_L_SHOULDER_PITCH : BK_J_R_SHOULDER_PITCH; }

static void assert_arm_finite_in_limits(const bk_real q[BK_NUM_JOINTS], int side)
{
    int j;
    for (j = arm_j0(side); j < arm_j0(side) + 4; ++j) {
        assert_true(isfinite(q[j]));
        assert_true(q[j] >= RM->joint_min[j] && q[j] <= RM->joint_max[j]);
    }
}

/* FK -> IK -> FK for 10,000 random arm postures with the IK's ElbowYaw (any WristYaw). */
static void test_arm_round_trip(void **st)
{
    double max_e = 0.0;
    int i, side;
    (void)st;
    rng_state = 0xabcdef01u;
    for (i = 0; i < 10000; ++i) {
        bk_real q[BK_NUM_JOINTS] = {0}, q2[BK_NUM_JOINTS] = {0};
        bk_fk_result a, b;
        bk_ik_report rep;
        int j0;
        side = i % 2;
        j0 = arm_j0(side);
        q[j0] = (bk_real)urand(RM->joint_min[j0], RM->joint_max[j0]);
        q[j0 + 1] = (bk_real)urand(RM->joint_min[j0 + 1], RM->joint_max[j0 + 1]);
        q[j0 + 2] = side == BK_FOOT_LEFT ? -1.5707963f : 1.5707963f;
        q[j0 + 3] = (bk_real)urand(RM->joint_min[j0 + 3], RM->joint_max[j0 + 3]);
        q[j0 + 4] = (bk_real)urand(RM->joint_min[j0 + 4], RM->joint_max[j0 + 4]);
        assert_int_equal(bk_fk(RM, q, &a), 0);
        q2[j0 + 4] = -q[j0 + 4]; /* WristYaw differs on purpose: it must not matter */
        assert_int_equal(bk_arm_ik(RM, side, a.hand[side], q2, &rep), 0);
        assert_arm_finite_in_limits(q2, side);
        assert_int_equal(rep.flags[2 + side], 0);
        assert_float_equal(q2[j0 + 4], -q[j0 + 4], 0.0); /* WristYaw untouched */
        assert_int_equal(bk_fk(RM, q2, &b), 0);
        max_e = fmax(max_e, dist(a.hand[side], b.hand[side]));
    }
    fprintf(stderr, "arm IK after FK, 10000 postures: max hand error %.5f mm\n", max_e * 1e3);
    assert_true(max_e < 1e-4);
}

/* Hand targets at hip level beside the body, as kicks use them, are reachable exactly. */
static void test_arm_typical_targets(void **st)
{
    const bk_vec3 t[4] = {{0.05f, 0.14f, -0.005f}, {0.0f, 0.14f, -0.005f},
                          {0.07f, -0.14f, -0.005f}, {0.04f, -0.14f, -0.005f}};
    int i;
    (void)st;
    for (i = 0; i < 4; ++i) {
        int side = t[i].y > 0 ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
        bk_real q[BK_NUM_JOINTS] = {0};
        bk_fk_result fk;
        bk_ik_report rep;
        assert_int_equal(bk_arm_ik(RM, side, t[i], q, &rep), 0);
        assert_int_equal(rep.flags[2 + side], 0);
        assert_int_equal(bk_fk(RM, q, &fk), 0);
        assert_true(dist(fk.hand[side], t[i]) < 1e-5);
    }
}

/* Behind the shoulder at hip level needs ShoulderPitch beyond 2.0857 rad with the forward
 * bending elbow: clamped, flagged, and still the nearest the clamped joint allows. */
static void test_arm_limit_behind(void **st)
{
    bk_real q[BK_NUM_JOINTS] = {0};
    bk_fk_result fk;
    bk_ik_report rep;
    bk_vec3 t = bk_v3(-0.01f, 0.14f, -0.005f);
    (void)st;
    assert_int_equal(bk_arm_ik(RM, BK_FOOT_LEFT, t, q, &rep), 0);
    assert_arm_finite_in_limits(q, BK_FOOT_LEFT);
    assert_int_equal(rep.flags[2], BK_IK_JOINT_LIMIT);
    assert_float_equal(q[BK_J_L_SHOULDER_PITCH], RM->joint_max[BK_J_L_SHOULDER_PITCH], 1e-6);
    assert_int_equal(bk_fk(RM, q, &fk), 0);
    assert_true(dist(fk.hand[0], t) < 0.012);
}

static void test_arm_unreachable_and_bad(void **st)
{
    const float bad[] = {NAN, INFINITY, -INFINITY, 1e30f};
    bk_real q[BK_NUM_JOINTS] = {0}, before[BK_NUM_JOINTS];
    bk_ik_report rep;
    bk_fk_result fk;
    size_t i;
    int k;
    (void)st;
    /* Far away: the arm points at the target, stretched as far as ElbowRoll allows. */
    assert_int_equal(bk_arm_ik(RM, BK_FOOT_LEFT, bk_v3(2.0f, 0.098f, 0.185f), q, &rep), 0);
    assert_arm_finite_in_limits(q, BK_FOOT_LEFT);
    assert_true(rep.flags[2] & BK_IK_OUT_OF_REACH);
    assert_int_equal(bk_fk(RM, q, &fk), 0);
    assert_true(fk.hand[0].x > 0.2f);
    /* At the shoulder itself: no direction, still finite. */
    assert_int_equal(bk_arm_ik(RM, BK_FOOT_RIGHT, bk_v3(0.0f, -0.098f, 0.185f), q, &rep), 0);
    assert_arm_finite_in_limits(q, BK_FOOT_RIGHT);
    assert_true(rep.flags[3] & BK_IK_OUT_OF_REACH);
    /* Behind the back and across the body: beyond the shoulder limits. */
    assert_int_equal(bk_arm_ik(RM, BK_FOOT_LEFT, bk_v3(-0.05f, -0.1f, 0.0f), q, &rep), 0);
    assert_arm_finite_in_limits(q, BK_FOOT_LEFT);
    assert_true(rep.flags[2] & (BK_IK_JOINT_LIMIT | BK_IK_OUT_OF_REACH));
    /* Huge but finite. */
    assert_int_equal(bk_arm_ik(RM, BK_FOOT_RIGHT, bk_v3(9e5f, -9e5f, -9e5f), q, &rep), 0);
    assert_arm_finite_in_limits(q, BK_FOOT_RIGHT);
    assert_true(rep.flags[3] & BK_IK_OUT_OF_REACH);
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        for (k = 0; k < 3; ++k) {
            bk_vec3 h = bk_v3(0.05f, 0.14f, 0.0f);
            ((bk_real *)&h)[k] = bad[i];
            assert_int_equal(bk_arm_ik(RM, BK_FOOT_LEFT, h, q, &rep), 0);
            assert_arm_finite_in_limits(q, BK_FOOT_LEFT);
            assert_int_equal(rep.flags[2], BK_IK_BAD_INPUT);
            assert_float_equal(q[BK_J_L_SHOULDER_PITCH], 1.5707963f, 1e-6); /* hanging */
        }
    memcpy(before, q, sizeof q);
    assert_int_equal(bk_arm_ik(NULL, 0, bk_v3(0.05f, 0.14f, 0.0f), q, &rep), -1);
    assert_int_equal(bk_arm_ik(RM, 2, bk_v3(0.05f, 0.14f, 0.0f), q, &rep), -1);
    assert_int_equal(bk_arm_ik(RM, -1, bk_v3(0.05f, 0.14f, 0.0f), q, &rep), -1);
    assert_int_equal(bk_arm_ik(RM, 0, bk_v3(0.05f, 0.14f, 0.0f), NULL, &rep), -1);
    assert_memory_equal(q, before, sizeof q);
    assert_int_equal(bk_arm_ik(RM, 0, bk_v3(0.05f, 0.14f, 0.0f), q, NULL), 0);
}

/* The arm's model constants (bk_arm_consts): set for each model and side (its reach range
 * that of the ElbowRoll limits: the farthest hand point with the elbow as straight as they
 * allow, dmax, reached by the IK's own solution); constants of a NULL model or a bad side are
 * not set, and bk_arm_ik_k then refuses (-1) and writes nothing. */
static void test_arm_consts(void **st)
{
    const bk_robot_model *models[3] = {&bk_robot_nao_v5, &bk_robot_nao_v6, &bk_robot_nao_v33};
    bk_real q[BK_NUM_JOINTS], before[BK_NUM_JOINTS];
    bk_arm_consts k;
    bk_ik_report rep;
    int m, side, i;
    (void)st;
    for (m = 0; m < 3; ++m)
        for (side = 0; side < 2; ++side) {
            bk_fk_result fk;
            bk_vec3 d;
            bk_arm_consts_init(&k, models[m], side);
            assert_ptr_equal(k.rm, models[m]);
            assert_true(k.dmin > 0.05f && k.dmin < k.dmax && k.dmax < 0.25f);
            /* a hand point straight ahead at the far end of the range: in reach, met */
            memset(q, 0, sizeof q);
            memset(&rep, 0, sizeof rep);
            assert_int_equal(bk_arm_ik_k(&k, bk_v3_add(k.shoulder, bk_v3(k.dmax - 1e-4f, 0.0f, 0.0f)), q, &rep), 0);
            assert_false(rep.flags[BK_IK_LIMB_LEFT_ARM + side] & BK_IK_OUT_OF_REACH);
            assert_int_equal(bk_fk(models[m], q, &fk), 0);
            d = bk_v3_sub(fk.hand[side], bk_v3_add(k.shoulder, bk_v3(k.dmax - 1e-4f, 0.0f, 0.0f)));
            assert_true(bk_v3_norm(d) < 1e-4f);
            /* beyond it: out of reach */
            assert_int_equal(bk_arm_ik_k(&k, bk_v3_add(k.shoulder, bk_v3(k.dmax + 0.01f, 0.0f, 0.0f)), q, &rep), 0);
            assert_true(rep.flags[BK_IK_LIMB_LEFT_ARM + side] & BK_IK_OUT_OF_REACH);
        }
    for (i = 0; i < BK_NUM_JOINTS; ++i)
        before[i] = q[i] = 0.25f;
    bk_arm_consts_init(&k, NULL, BK_FOOT_LEFT);
    assert_null(k.rm);
    assert_int_equal(bk_arm_ik_k(&k, bk_v3(0.05f, 0.14f, 0.0f), q, NULL), -1);
    bk_arm_consts_init(&k, RM, 2);
    assert_null(k.rm);
    assert_int_equal(bk_arm_ik_k(&k, bk_v3(0.05f, 0.14f, 0.0f), q, NULL), -1);
    assert_int_equal(bk_arm_ik_k(NULL, bk_v3(0.05f, 0.14f, 0.0f), q, NULL), -1);
    assert_memory_equal(q, before, sizeof q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_arm_round_trip),
        cmocka_unit_test(test_arm_typical_targets),
        cmocka_unit_test(test_arm_limit_behind),
        cmocka_unit_test(test_arm_unreachable_and_bad),
        cmocka_unit_test(test_arm_consts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
