/* test_kinematics_fk.c - robot model tables, forward kinematics and the COM (equation 7).
 * Expected values are computed by hand here from the URDF numbers (doubles in the test). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_kinematics.h"

#define MM 1e-3

static void zero_q(bk_real q[BK_NUM_JOINTS])
{
    int i;
    for (i = 0; i < BK_NUM_JOINTS; ++i)
        q[i] = 0.0f;
}

static void assert_vec_near(bk_vec3 v, double x, double y, double z, double tol)
{
    assert_true(fabs(v.x - x) <= tol);
    assert_true(fabs(v.y - y) <= tol);
    assert_true(fabs(v.z - z) <= tol);
}

static void test_model_lookup(void **st)
{
    (void)st;
    assert_ptr_equal(bk_robot_model_by_name("nao_v5"), &bk_robot_nao_v5);
    assert_ptr_equal(bk_robot_model_by_name("v5"), &bk_robot_nao_v5);
    assert_ptr_equal(bk_robot_model_by_name("nao_v4"), &bk_robot_nao_v4);
    assert_ptr_equal(bk_robot_model_by_name("v33"), &bk_robot_nao_v33);
    assert_ptr_equal(bk_robot_model_by_name("nao_v33"), &bk_robot_nao_v33);
    assert_ptr_equal(bk_robot_model_by_name("nao_v6"), &bk_robot_nao_v6);
    assert_ptr_equal(bk_robot_model_by_name("v6"), &bk_robot_nao_v6);
    assert_null(bk_robot_model_by_name("nao_v7"));
    assert_null(bk_robot_model_by_name(""));
    assert_null(bk_robot_model_by_name(NULL));
    assert_string_equal(bk_robot_nao_v5.name, "nao_v5");
}

/* total_mass equals the sum of the links, and the sums match NAO_FACTS.md. */
static void test_total_mass(void **st)
{
    /* V6: V5 with the 0.65973 kg head (NAO_FACTS.md): 5.30535 - 0.60533 + 0.65973. */
    const bk_robot_model *m[4] = {&bk_robot_nao_v5, &bk_robot_nao_v4, &bk_robot_nao_v33, &bk_robot_nao_v6};
    const double facts[4] = {5.3054, 5.1954, 5.0060, 5.35975};
    int k, i;
    (void)st;
    for (i = 0; i < BK_NUM_LINKS; ++i)
        if (i != BK_LINK_HEAD)
            assert_true(bk_robot_nao_v6.link_mass[i] == bk_robot_nao_v5.link_mass[i]);
    assert_true(fabs(bk_robot_nao_v6.link_mass[BK_LINK_HEAD] - 0.65973) < 1e-6);
    assert_true(fabs(bk_robot_nao_v6.link_com[BK_LINK_HEAD].z - 0.05719) < 1e-6);
    for (k = 0; k < 4; ++k) {
        double sum = 0.0;
        for (i = 0; i < BK_NUM_LINKS; ++i) {
            assert_true(m[k]->link_mass[i] > 0.0f);
            sum += m[k]->link_mass[i];
        }
        assert_true(fabs(sum - m[k]->total_mass) < 1e-5);
        assert_true(fabs(sum - facts[k]) < 1e-4);
    }
}

/* Limits are ordered, and the right side is the left mirrored where the URDF says so. */
static void test_limits_sane(void **st)
{
    int i;
    (void)st;
    for (i = 0; i < BK_NUM_JOINTS; ++i) {
        assert_true(bk_robot_nao_v5.joint_min[i] < bk_robot_nao_v5.joint_max[i]);
        assert_true(bk_robot_nao_v5.joint_max_speed[i] > 0.0f);
    }
    assert_float_equal(bk_robot_nao_v5.joint_min[BK_J_R_HIP_ROLL], -bk_robot_nao_v5.joint_max[BK_J_L_HIP_ROLL], 1e-6);
    assert_float_equal(bk_robot_nao_v5.joint_max[BK_J_R_ELBOW_ROLL], -bk_robot_nao_v5.joint_min[BK_J_L_ELBOW_ROLL], 1e-6);
    assert_float_equal(bk_robot_nao_v5.joint_min[BK_J_R_ANKLE_PITCH], -1.1863f, 1e-6);
}

static void test_clamp(void **st)
{
    bk_real q[BK_NUM_JOINTS];
    (void)st;
    zero_q(q);
    /* 0 is outside the elbow-roll ranges, so the zero vector already clamps two joints. */
    assert_int_equal(bk_robot_clamp_joints(&bk_robot_nao_v5, q), 2);
    assert_float_equal(q[BK_J_L_ELBOW_ROLL], -0.0349066f, 1e-7);
    assert_float_equal(q[BK_J_R_ELBOW_ROLL], 0.0349066f, 1e-7);
    assert_int_equal(bk_robot_clamp_joints(&bk_robot_nao_v5, q), 0);
    q[BK_J_HEAD_YAW] = 5.0f;
    q[BK_J_L_KNEE_PITCH] = NAN;
    q[BK_J_R_KNEE_PITCH] = -INFINITY;
    q[BK_J_HIP_YAW_PITCH] = -1e30f;
    assert_int_equal(bk_robot_clamp_joints(&bk_robot_nao_v5, q), 4);
    assert_float_equal(q[BK_J_HEAD_YAW], 2.08567f, 1e-6);
    assert_float_equal(q[BK_J_L_KNEE_PITCH], 0.0f, 0.0);
    assert_float_equal(q[BK_J_R_KNEE_PITCH], 0.0f, 0.0);
    assert_float_equal(q[BK_J_HIP_YAW_PITCH], 0.0f, 0.0); /* non-sane -> 0 */
    assert_int_equal(bk_robot_clamp_joints(NULL, q), -1);
    assert_int_equal(bk_robot_clamp_joints(&bk_robot_nao_v5, NULL), -1);
}

/* Zero posture: straight legs, arms forward. Soles 100 + 102.9 + 45.19 mm below the hips. */
static void test_fk_zero_pose(void **st)
{
    bk_real q[BK_NUM_JOINTS];
    bk_fk_result fk;
    int s, i, j;
    (void)st;
    zero_q(q);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    assert_vec_near(fk.sole[BK_FOOT_LEFT].pos, 0.0, 50 * MM, -248.09 * MM, 1e-6);
    assert_vec_near(fk.sole[BK_FOOT_RIGHT].pos, 0.0, -50 * MM, -248.09 * MM, 1e-6);
    for (s = 0; s < 2; ++s)
        for (i = 0; i < 3; ++i)
            for (j = 0; j < 3; ++j)
                assert_true(fabs(fk.sole[s].rot.m[i][j] - (i == j ? 1.0 : 0.0)) < 1e-6);
    /* Hand: shoulder (0, 98, 85 + 100) + upper arm (105, 15, 0) + lower arm 55.95 + 57.75. */
    assert_vec_near(fk.hand[BK_FOOT_LEFT], 218.70 * MM, 113 * MM, 185 * MM, 1e-6);
    assert_vec_near(fk.hand[BK_FOOT_RIGHT], 218.70 * MM, -113 * MM, 185 * MM, 1e-6);
}

/* Equation 7 in the zero posture, by hand: each body's COM is its joint origin (zero posture)
 * plus its URDF COM offset. */
static void test_com_zero_pose_by_hand(void **st)
{
    static const struct { double m, ox, oy, oz, cx, cy, cz; } b[] = {
        {1.04956, 0, 0, 85, -4.13, 0, 43.42},             /* torso */
        {0.07842, 0, 0, 211.5, -0.01, 0, -27.42},         /* neck */
        {0.60533, 0, 0, 211.5, -1.12, 0, 52.58},          /* head */
        {0.09304, 0, 98, 185, -1.65, -26.63, 0.14},       /* L shoulder */
        {0.15777, 0, 98, 185, 24.55, 5.63, 3.3},          /* L bicep */
        {0.06483, 105, 113, 185, -27.44, 0, -0.14},       /* L elbow */
        {0.07761, 105, 113, 185, 25.56, 2.81, 0.76},      /* L forearm */
        {0.18533, 160.95, 113, 185, 34.34, -0.88, 3.08},  /* L wrist+hand */
        {0.06981, 0, 50, 0, -7.81, -11.14, 26.61},        /* L pelvis */
        {0.14053, 0, 50, 0, -15.49, 0.29, -5.15},         /* L hip */
        {0.38968, 0, 50, 0, 1.38, 2.21, -53.73},          /* L thigh */
        {0.30142, 0, 50, -100, 4.53, 2.25, -49.36},       /* L tibia */
        {0.13416, 0, 50, -202.9, 0.45, 0.29, 6.85},       /* L ankle pitch */
        {0.17184, 0, 50, -202.9, 25.42, 3.3, -32.39}};    /* L foot */
    double sx = 0, sy = 0, sz = 0, mt = 0;
    bk_real q[BK_NUM_JOINTS];
    bk_fk_result fk;
    bk_vec3 c;
    size_t i;
    (void)st;
    for (i = 0; i < sizeof b / sizeof b[0]; ++i) {
        /* Every limb body twice (the right one mirrored), the three centre bodies once. */
        int twice = i >= 3;
        sx += b[i].m * (b[i].ox + b[i].cx) * (twice ? 2 : 1);
        sz += b[i].m * (b[i].oz + b[i].cz) * (twice ? 2 : 1);
        sy += twice ? 0.0 : b[i].m * (b[i].oy + b[i].cy);
        mt += b[i].m * (twice ? 2 : 1);
    }
    zero_q(q);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    assert_true(fabs(mt - 5.30535) < 1e-9);
    assert_vec_near(fk.com, sx / mt * MM, sy / mt * MM, sz / mt * MM, 1e-6);
    c = bk_com_eq7(&bk_robot_nao_v5, q);
    assert_vec_near(c, fk.com.x, fk.com.y, fk.com.z, 0.0);
    /* The thigh's COM by hand as one link check. */
    assert_vec_near(fk.link_com[BK_LINK_R_THIGH], 1.38 * MM, -52.21 * MM, -53.73 * MM, 1e-6);
}

/* Knee at 90 deg with the thigh horizontal: sole at (thigh, y, -tibia - foot height). */
static void test_fk_bent_leg_by_hand(void **st)
{
    bk_real q[BK_NUM_JOINTS];
    bk_fk_result fk;
    (void)st;
    zero_q(q);
    q[BK_J_L_HIP_PITCH] = -1.5707963f;
    q[BK_J_L_KNEE_PITCH] = 1.5707963f;
    q[BK_J_R_KNEE_PITCH] = 1.0f;
    q[BK_J_R_ANKLE_PITCH] = -1.0f; /* sole stays flat, ankle moves back */
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    assert_vec_near(fk.sole[BK_FOOT_LEFT].pos, 100 * MM, 50 * MM, -(102.9 + 45.19) * MM, 1e-6);
    assert_vec_near(fk.sole[BK_FOOT_RIGHT].pos, -102.9 * sin(1.0) * MM, -50 * MM,
                    (-100 - 102.9 * cos(1.0) - 45.19) * MM, 1e-6);
    assert_true(fabs(fk.sole[BK_FOOT_RIGHT].rot.m[2][2] - 1.0) < 1e-6);
    /* Shoulder pitch +90 deg points the arm down: hand 218.7 mm below the shoulder. */
    q[BK_J_R_SHOULDER_PITCH] = 1.5707963f;
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    assert_vec_near(fk.hand[BK_FOOT_RIGHT], 0.0, -113 * MM, (185 - 218.7) * MM, 1e-6);
}

/* HipYawPitch: a rotation by q about (0, 1, -/+1)/sqrt2. */
static void test_hip_yaw_pitch_axis(void **st)
{
    const double r = 0.70710678;
    int s;
    (void)st;
    for (s = 0; s < 2; ++s) {
        bk_mat3 m = bk_hip_yaw_pitch_rot(s, 0.6f);
        bk_vec3 axis = bk_v3(0.0f, (float)r, s == BK_FOOT_LEFT ? (float)-r : (float)r);
        bk_vec3 a2 = bk_m3_mul_v3(&m, axis);
        bk_vec3 ex = bk_m3_mul_v3(&m, bk_v3(1.0f, 0.0f, 0.0f));
        assert_vec_near(a2, axis.x, axis.y, axis.z, 1e-6);
        assert_true(fabs(ex.x - cos(0.6)) < 1e-6); /* e_x is normal to the axis */
        /* Sense of rotation: e_x x axis direction gets the sin component. */
        assert_true(fabs(bk_v3_dot(ex, bk_v3_cross(axis, bk_v3(1.0f, 0.0f, 0.0f))) - sin(0.6)) < 1e-6);
    }
}

/* Mirroring a joint vector (swap sides, negate rolls and yaws, keep pitches and HipYawPitch)
 * mirrors soles, hands and the COM in y. */
static void test_fk_mirror_symmetry(void **st)
{
    static const int pairs[][2] = {
        {BK_J_L_SHOULDER_PITCH, BK_J_R_SHOULDER_PITCH}, {BK_J_L_SHOULDER_ROLL, BK_J_R_SHOULDER_ROLL},
        {BK_J_L_ELBOW_YAW, BK_J_R_ELBOW_YAW}, {BK_J_L_ELBOW_ROLL, BK_J_R_ELBOW_ROLL},
        {BK_J_L_WRIST_YAW, BK_J_R_WRIST_YAW}, {BK_J_L_HIP_ROLL, BK_J_R_HIP_ROLL},
        {BK_J_L_HIP_PITCH, BK_J_R_HIP_PITCH}, {BK_J_L_KNEE_PITCH, BK_J_R_KNEE_PITCH},
        {BK_J_L_ANKLE_PITCH, BK_J_R_ANKLE_PITCH}, {BK_J_L_ANKLE_ROLL, BK_J_R_ANKLE_ROLL}};
    bk_real q[BK_NUM_JOINTS] = {0.3f, 0.2f, 0.4f, 0.3f, -1.0f, -0.6f, 0.5f, -0.3f, 0.2f, -0.5f,
                                0.9f, -0.4f, 0.1f, -0.1f, -0.3f, 0.7f, -0.2f, 0.05f, 1.2f,
                                -0.2f, 1.1f, 0.9f, -0.4f, 0.5f, 0.5f};
    bk_real m[BK_NUM_JOINTS];
    bk_fk_result a, b;
    size_t i;
    (void)st;
    memcpy(m, q, sizeof m);
    m[BK_J_HEAD_YAW] = -q[BK_J_HEAD_YAW];
    for (i = 0; i < sizeof pairs / sizeof pairs[0]; ++i) {
        /* Negated: ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw, HipRoll, AnkleRoll. */
        int neg = (i == 1 || i == 2 || i == 3 || i == 4 || i == 5 || i == 9);
        m[pairs[i][0]] = neg ? -q[pairs[i][1]] : q[pairs[i][1]];
        m[pairs[i][1]] = neg ? -q[pairs[i][0]] : q[pairs[i][0]];
    }
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &a), 0);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, m, &b), 0);
    assert_vec_near(b.sole[BK_FOOT_RIGHT].pos, a.sole[BK_FOOT_LEFT].pos.x, -a.sole[BK_FOOT_LEFT].pos.y, a.sole[BK_FOOT_LEFT].pos.z, 1e-6);
    assert_vec_near(b.sole[BK_FOOT_LEFT].pos, a.sole[BK_FOOT_RIGHT].pos.x, -a.sole[BK_FOOT_RIGHT].pos.y, a.sole[BK_FOOT_RIGHT].pos.z, 1e-6);
    assert_vec_near(b.hand[BK_FOOT_RIGHT], a.hand[BK_FOOT_LEFT].x, -a.hand[BK_FOOT_LEFT].y, a.hand[BK_FOOT_LEFT].z, 1e-6);
    assert_vec_near(b.com, a.com.x, -a.com.y, a.com.z, 1e-6);
}

/* Non-finite angles count as 0; NULL arguments are refused and leave the output alone. */
static void test_fk_bad_input(void **st)
{
    bk_real q[BK_NUM_JOINTS], z[BK_NUM_JOINTS];
    bk_fk_result a, b;
    (void)st;
    zero_q(q);
    zero_q(z);
    q[BK_J_HEAD_YAW] = NAN;
    q[BK_J_L_KNEE_PITCH] = INFINITY;
    q[BK_J_R_HIP_ROLL] = 1e30f;
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &a), 0);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, z, &b), 0);
    assert_memory_equal(&a, &b, sizeof a);
    memset(&a, 0x5a, sizeof a);
    memcpy(&b, &a, sizeof a);
    assert_int_equal(bk_fk(NULL, q, &a), -1);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, NULL, &a), -1);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, NULL), -1);
    assert_memory_equal(&a, &b, sizeof a);
    assert_vec_near(bk_com_eq7(NULL, q), 0, 0, 0, 0);
}

/* The COM seen from a sole frame: the inverse of the sole's pose. */
static void test_point_in_sole(void **st)
{
    bk_real q[BK_NUM_JOINTS];
    bk_fk_result fk;
    bk_vec3 p, back;
    (void)st;
    zero_q(q);
    q[BK_J_L_HIP_ROLL] = 0.2f;
    q[BK_J_L_ANKLE_PITCH] = -0.3f;
    q[BK_J_HIP_YAW_PITCH] = -0.4f;
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    p = bk_point_in_sole(&fk.sole[BK_FOOT_LEFT], fk.com);
    back = bk_v3_add(fk.sole[BK_FOOT_LEFT].pos, bk_m3_mul_v3(&fk.sole[BK_FOOT_LEFT].rot, p));
    assert_vec_near(back, fk.com.x, fk.com.y, fk.com.z, 1e-6);
    /* Zero pose: the COM is about 31 mm above the hips, i.e. ~279 mm above each sole. */
    zero_q(q);
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    p = bk_point_in_sole(&fk.sole[BK_FOOT_RIGHT], fk.com);
    assert_vec_near(p, fk.com.x, fk.com.y + 0.05, fk.com.z + 0.24809, 1e-6);
}

/* bk_com_eq7_in_sole (the COM balancer's measured COM, no body frames) against bk_fk's COM
 * seen from its sole frame: 10^5 random joint vectors inside the limits (and a few beyond),
 * every model, either foot; a NaN angle counts as 0 in both. Float rounding only: 1e-6 m. */
static void test_com_in_sole_equals_fk(void **st)
{
    const bk_robot_model *models[] = {&bk_robot_nao_v5, &bk_robot_nao_v4, &bk_robot_nao_v33};
    uint32_t s = 99u;
    double worst = 0.0;
    int i, j, k;
    (void)st;
    for (i = 0; i < 100000; ++i) {
        const bk_robot_model *rm = models[i % 3];
        const int foot = (i / 3) % 2 == 0 ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
        bk_real q[BK_NUM_JOINTS];
        bk_fk_result fk;
        bk_vec3 want, got;
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            float u;
            s = s * 1103515245u + 12345u;
            u = (float)((s >> 8) % 1000001u) / 1000000.0f * 1.2f - 0.1f; /* -0.1 .. 1.1 */
            q[j] = rm->joint_min[j] + u * (rm->joint_max[j] - rm->joint_min[j]);
        }
        if (i % 1000 == 7)
            q[(i / 1000) % BK_NUM_JOINTS] = NAN;
        assert_int_equal(bk_fk(rm, q, &fk), 0);
        want = bk_point_in_sole(&fk.sole[foot], fk.com);
        got = bk_com_eq7_in_sole(rm, q, foot);
        for (k = 0; k < 3; ++k) {
            double d = fabs((double)(k == 0 ? got.x - want.x : k == 1 ? got.y - want.y : got.z - want.z));
            worst = fmax(worst, d);
        }
    }
    print_message("  bk_com_eq7_in_sole vs bk_fk: largest difference %.3g m over 10^5 postures\n", worst);
    assert_true(worst <= 1e-6);
    {
        bk_real q[BK_NUM_JOINTS];
        zero_q(q);
        assert_vec_near(bk_com_eq7_in_sole(NULL, q, BK_FOOT_LEFT), 0, 0, 0, 0);
        assert_vec_near(bk_com_eq7_in_sole(&bk_robot_nao_v5, NULL, BK_FOOT_LEFT), 0, 0, 0, 0);
    }
}

/* bk_fk_soles (the feet checks' FK) is bk_fk's sole poses, bit for bit: 10^4 random joint
 * vectors (limits -10 % .. +110 %, a NaN now and then), every model; NULL arguments refused. */
static void test_fk_soles_equals_fk(void **st)
{
    const bk_robot_model *models[] = {&bk_robot_nao_v5, &bk_robot_nao_v4, &bk_robot_nao_v33};
    uint32_t s = 7u;
    int i, j;
    bk_pose soles[2];
    bk_real q0[BK_NUM_JOINTS];
    (void)st;
    for (i = 0; i < 10000; ++i) {
        const bk_robot_model *rm = models[i % 3];
        bk_real q[BK_NUM_JOINTS];
        bk_fk_result fk;
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            float u;
            s = s * 1103515245u + 12345u;
            u = (float)((s >> 8) % 1000001u) / 1000000.0f * 1.2f - 0.1f;
            q[j] = rm->joint_min[j] + u * (rm->joint_max[j] - rm->joint_min[j]);
        }
        if (i % 100 == 3)
            q[(i / 100) % BK_NUM_JOINTS] = NAN;
        assert_int_equal(bk_fk(rm, q, &fk), 0);
        assert_int_equal(bk_fk_soles(rm, q, soles), 0);
        assert_memory_equal(soles, fk.sole, sizeof soles);
    }
    zero_q(q0);
    assert_int_equal(bk_fk_soles(NULL, q0, soles), -1);
    assert_int_equal(bk_fk_soles(&bk_robot_nao_v5, NULL, soles), -1);
    assert_int_equal(bk_fk_soles(&bk_robot_nao_v5, q0, NULL), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_lookup),        cmocka_unit_test(test_total_mass),
        cmocka_unit_test(test_limits_sane),         cmocka_unit_test(test_clamp),
        cmocka_unit_test(test_fk_zero_pose),        cmocka_unit_test(test_com_zero_pose_by_hand),
        cmocka_unit_test(test_fk_bent_leg_by_hand), cmocka_unit_test(test_hip_yaw_pitch_axis),
        cmocka_unit_test(test_fk_mirror_symmetry),  cmocka_unit_test(test_fk_bad_input),
        cmocka_unit_test(test_point_in_sole),       cmocka_unit_test(test_com_in_sole_equals_fk),
        cmocka_unit_test(test_fk_soles_equals_fk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
