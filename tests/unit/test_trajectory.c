/* test_trajectory.c - control points (phase 0 at rest, equation 6 with the true ratio), C1
 * continuity of random motions with unequal durations (also after dynamic points), dynamic
 * point geometry, sampling by phase and by motion time, and bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_bezier.h"
#include "bk_test_motion.h"
#include "bk_trajectory.h"

static void random_start(bk_test_rng *r, bk_vec3 start[BK_NUM_LIMBS])
{
    int l;
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        start[l] = bk_v3((bk_real)bk_test_rng_uniform(r, -0.3, 0.3), (bk_real)bk_test_rng_uniform(r, -0.3, 0.3),
                         (bk_real)bk_test_rng_uniform(r, -0.3, 0.3));
}

static double vdist(bk_vec3 a, bk_vec3 b)
{
    const double dx = (double)a.x - (double)b.x, dy = (double)a.y - (double)b.y, dz = (double)a.z - (double)b.z;
    return sqrt(dx * dx + dy * dy + dz * dz);
}
static double vnorm(bk_vec3 a) { return vdist(a, bk_v3(0, 0, 0)); }

/* Velocity (m/s or rad/s) agrees within 1e-4 relative; 1e-6 absolute for limbs at rest. */
static int velocity_agrees(bk_vec3 a, bk_vec3 b)
{
    const double scale = fmax(vnorm(a), vnorm(b));
    return vdist(a, b) <= 1e-4 * scale + 1e-6;
}

/* Every boundary of tr: position equal, velocity in time equal. */
static void assert_c1(const bk_trajectory *tr)
{
    int k, l;
    for (k = 0; k + 1 < tr->num_phases; ++k) {
        bk_vec3 pa[BK_NUM_LIMBS], va[BK_NUM_LIMBS], pb[BK_NUM_LIMBS], vb[BK_NUM_LIMBS];
        assert_int_equal(bk_trajectory_sample_phase(tr, k, tr->duration_s[k], pa, va), 0);
        assert_int_equal(bk_trajectory_sample_phase(tr, k + 1, BK_R(0.0), pb, vb), 0);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            assert_true(vdist(pa[l], pb[l]) < 1e-7);
            if (!velocity_agrees(va[l], vb[l]))
                fail_msg("velocity jump at boundary %d limb %d: %g vs %g m/s", k, l, vnorm(va[l]),
                         vnorm(vb[l]));
        }
    }
}

static void test_phase0_starts_at_rest_and_p1_from_eq6(void **state)
{
    bk_test_rng r;
    bk_motion m;
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS], p[4], vel[BK_NUM_LIMBS];
    int k, l;
    (void)state;
    bk_test_rng_seed(&r, 10);
    bk_test_random_motion(&r, &m, 5);
    random_start(&r, start);
    assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
    for (l = 0; l < BK_NUM_LIMBS; ++l) {
        assert_int_equal(bk_trajectory_control_points(&tr, 0, l, p), 0);
        assert_true(memcmp(&p[0], &start[l], sizeof p[0]) == 0 && memcmp(&p[1], &start[l], sizeof p[1]) == 0);
        assert_true(memcmp(&p[2], &m.phases[0].p2[l], sizeof p[2]) == 0);
    }
    assert_int_equal(bk_trajectory_sample_phase(&tr, 0, BK_R(0.0), NULL, vel), 0);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        assert_true(vnorm(vel[l]) == 0.0);
    for (k = 1; k < m.num_phases; ++k)
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            const bk_vec3 q1 = bk_bezier_eq6_p1(m.phases[k - 1].p2[l], m.phases[k - 1].p3[l],
                                                m.phases[k - 1].duration_s, m.phases[k].duration_s);
            assert_int_equal(bk_trajectory_control_points(&tr, k, l, p), 0);
            assert_true(memcmp(&p[0], &m.phases[k - 1].p3[l], sizeof p[0]) == 0);
            assert_true(memcmp(&p[1], &q1, sizeof q1) == 0);
            assert_true(memcmp(&p[3], &m.phases[k].p3[l], sizeof p[3]) == 0);
        }
}

static void test_random_motions_are_c1(void **state)
{
    bk_test_rng r;
    int n;
    (void)state;
    bk_test_rng_seed(&r, 11);
    for (n = 0; n < 300; ++n) {
        bk_motion m;
        bk_trajectory tr;
        bk_vec3 start[BK_NUM_LIMBS];
        bk_test_random_motion(&r, &m, bk_test_rng_int(&r, 2, BK_MAX_PHASES));
        random_start(&r, start);
        assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
        assert_c1(&tr);
    }
}

static void test_random_motions_stay_c1_after_dynamic_points(void **state)
{
    bk_test_rng r;
    int n, i;
    (void)state;
    bk_test_rng_seed(&r, 12);
    for (n = 0; n < 300; ++n) {
        bk_motion m;
        bk_trajectory tr;
        bk_vec3 start[BK_NUM_LIMBS];
        bk_test_random_motion(&r, &m, bk_test_rng_int(&r, 2, BK_MAX_PHASES));
        random_start(&r, start);
        assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
        for (i = 0; i < 8; ++i) {
            bk_dynamic_point dp;
            dp.phase = bk_test_rng_int(&r, 0, m.num_phases - 1);
            dp.limb = bk_test_rng_int(&r, 0, BK_NUM_LIMBS - 1);
            dp.target = bk_v3((bk_real)bk_test_rng_uniform(&r, -0.4, 0.4), (bk_real)bk_test_rng_uniform(&r, -0.4, 0.4),
                              (bk_real)bk_test_rng_uniform(&r, -0.4, 0.4));
            dp.direction_rad = bk_limb_is_rotation(dp.limb) ? BK_R(0.0) : (bk_real)bk_test_rng_uniform(&r, -3.0, 3.0);
            assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, &dp), 0);
        }
        assert_c1(&tr);
    }
}

static void test_continuity_check_detects_the_inverted_ratio(void **state)
{
    /* Negative control: the reference implementation's P1 = P3 + (P3 - P2) dt_prev / dt_next
     * would fail the 1e-4 criterion above for unequal durations. */
    const bk_vec3 p2 = {0.0f, 0.0f, 0.0f}, p3 = {0.1f, 0.0f, 0.0f};
    const bk_real t1 = BK_R(0.3), t2 = BK_R(0.5);
    const bk_vec3 v_end = bk_v3_scale(bk_v3_sub(p3, p2), BK_R(3.0) / t1);
    const bk_vec3 q1_good = bk_bezier_eq6_p1(p2, p3, t1, t2);
    const bk_vec3 q1_bad = bk_v3_add(p3, bk_v3_scale(bk_v3_sub(p3, p2), t1 / t2));
    (void)state;
    assert_true(velocity_agrees(v_end, bk_v3_scale(bk_v3_sub(q1_good, p3), BK_R(3.0) / t2)));
    assert_false(velocity_agrees(v_end, bk_v3_scale(bk_v3_sub(q1_bad, p3), BK_R(3.0) / t2)));
}

static void test_dynamic_point_geometry(void **state)
{
    bk_test_rng r;
    int n;
    (void)state;
    bk_test_rng_seed(&r, 13);
    for (n = 0; n < 500; ++n) {
        bk_motion m;
        bk_trajectory tr;
        bk_vec3 start[BK_NUM_LIMBS], arm_before, arm_after;
        bk_dynamic_point dp;
        double turned;
        const int pos_limbs[4] = {BK_LIMB_LEFT_FOOT_POS, BK_LIMB_RIGHT_FOOT_POS, BK_LIMB_LEFT_HAND_POS,
                                  BK_LIMB_RIGHT_HAND_POS};
        bk_test_random_motion(&r, &m, 4);
        random_start(&r, start);
        assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
        dp.phase = bk_test_rng_int(&r, 0, 3);
        dp.limb = pos_limbs[bk_test_rng_int(&r, 0, 3)];
        dp.target = bk_v3((bk_real)bk_test_rng_uniform(&r, -0.4, 0.4), (bk_real)bk_test_rng_uniform(&r, -0.4, 0.4),
                          (bk_real)bk_test_rng_uniform(&r, -0.4, 0.4));
        dp.direction_rad = (bk_real)bk_test_rng_uniform(&r, -3.0, 3.0);
        arm_before = bk_v3_sub(tr.p3[dp.phase][dp.limb], tr.p2[dp.phase][dp.limb]);
        if (hypot((double)arm_before.x, (double)arm_before.y) < 0.02)
            continue; /* the turn of a nearly vertical tangent is ill-conditioned */
        assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, &dp), 0);
        /* P3 lands on the target exactly. */
        assert_true(memcmp(&tr.p3[dp.phase][dp.limb], &dp.target, sizeof dp.target) == 0);
        /* |P3 - P2| is kept and z of the tangent too. */
        arm_after = bk_v3_sub(tr.p3[dp.phase][dp.limb], tr.p2[dp.phase][dp.limb]);
        assert_true(fabs(vnorm(arm_after) - vnorm(arm_before)) < 2e-6);
        assert_true(fabs((double)arm_after.z - (double)arm_before.z) < 2e-6);
        /* The end tangent 3(P3 - P2) turned by the requested direction about z. */
        turned = atan2((double)arm_after.y, (double)arm_after.x) - atan2((double)arm_before.y, (double)arm_before.x);
        turned = remainder(turned - (double)dp.direction_rad, 2.0 * 3.14159265358979323846);
        assert_true(fabs(turned) < 1e-4);
    }
}

static void test_dynamic_point_rejects_bad_input_unchanged(void **state)
{
    bk_test_rng r;
    bk_motion m;
    bk_trajectory tr, snap;
    bk_vec3 start[BK_NUM_LIMBS];
    bk_dynamic_point bad[7];
    int i;
    (void)state;
    bk_test_rng_seed(&r, 14);
    bk_test_random_motion(&r, &m, 3);
    random_start(&r, start);
    assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
    for (i = 0; i < 7; ++i) {
        bad[i].phase = 1;
        bad[i].limb = BK_LIMB_RIGHT_FOOT_POS;
        bad[i].target = bk_v3(0.1f, 0.1f, -0.2f);
        bad[i].direction_rad = BK_R(0.5);
    }
    bad[0].phase = -1;
    bad[1].phase = 3;
    bad[2].limb = -1;
    bad[3].limb = BK_NUM_LIMBS;
    bad[4].target.y = (bk_real)NAN;
    bad[5].direction_rad = (bk_real)INFINITY;
    bad[6].limb = BK_LIMB_LEFT_FOOT_ROT; /* a rotation curve cannot turn about z */
    memcpy(&snap, &tr, sizeof tr);
    for (i = 0; i < 7; ++i) {
        assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, &bad[i]), -1);
        assert_true(memcmp(&snap, &tr, sizeof tr) == 0);
    }
    assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, NULL), -1);
    assert_int_equal(bk_trajectory_apply_dynamic_point(NULL, &bad[0]), -1);
    /* A rotation curve with direction 0 is fine (moves the angle end point). */
    bad[6].direction_rad = BK_R(0.0);
    assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, &bad[6]), 0);
}

static void test_init_rejects_bad_input_unchanged(void **state)
{
    bk_test_rng r;
    bk_motion m;
    bk_trajectory tr, snap;
    bk_vec3 start[BK_NUM_LIMBS];
    (void)state;
    bk_test_rng_seed(&r, 15);
    bk_test_random_motion(&r, &m, 3);
    random_start(&r, start);
    memset(&tr, 0x5a, sizeof tr);
    memcpy(&snap, &tr, sizeof tr);
    assert_int_equal(bk_trajectory_init(NULL, &m, start), -1);
    assert_int_equal(bk_trajectory_init(&tr, NULL, start), -1);
    assert_int_equal(bk_trajectory_init(&tr, &m, NULL), -1);
    start[2].x = (bk_real)NAN;
    assert_int_equal(bk_trajectory_init(&tr, &m, start), -1);
    start[2].x = BK_R(0.0);
    m.phases[1].duration_s = BK_R(0.0);
    assert_int_equal(bk_trajectory_init(&tr, &m, start), -1);
    m.phases[1].duration_s = BK_R(0.5);
    m.num_phases = 0;
    assert_int_equal(bk_trajectory_init(&tr, &m, start), -1);
    m.num_phases = BK_MAX_PHASES + 1;
    assert_int_equal(bk_trajectory_init(&tr, &m, start), -1);
    assert_true(memcmp(&snap, &tr, sizeof tr) == 0);
}

static void test_sampling_by_motion_time(void **state)
{
    bk_test_rng r;
    bk_motion m;
    bk_trajectory tr;
    bk_vec3 start[BK_NUM_LIMBS], pos[BK_NUM_LIMBS], vel[BK_NUM_LIMBS], ref[BK_NUM_LIMBS], refv[BK_NUM_LIMBS];
    bk_real t0 = BK_R(0.0), total = BK_R(0.0);
    int k, l;
    (void)state;
    bk_test_rng_seed(&r, 16);
    bk_test_random_motion(&r, &m, 6);
    random_start(&r, start);
    assert_int_equal(bk_trajectory_init(&tr, &m, start), 0);
    for (k = 0; k < m.num_phases; ++k)
        total += m.phases[k].duration_s;
    assert_true(fabs((double)bk_trajectory_duration(&tr) - (double)total) < 1e-6);
    assert_true(fabs((double)bk_motion_duration(&m) - (double)total) < 1e-6);
    for (k = 0; k < m.num_phases; ++k) {
        /* Middle of each phase: same as sampling the phase directly. */
        const bk_real mid = m.phases[k].duration_s * BK_R(0.5);
        assert_int_equal(bk_trajectory_sample(&tr, t0 + mid, pos, vel), k);
        assert_int_equal(bk_trajectory_sample_phase(&tr, k, mid, ref, refv), 0);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            assert_true(vdist(pos[l], ref[l]) < 1e-5);
            assert_true(vdist(vel[l], refv[l]) < 1e-3);
        }
        t0 += m.phases[k].duration_s;
    }
    /* Before the start (and NaN): phase 0 at its start = the start pose. */
    assert_int_equal(bk_trajectory_sample(&tr, BK_R(-1.0), pos, NULL), 0);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        assert_true(memcmp(&pos[l], &start[l], sizeof pos[l]) == 0);
    assert_int_equal(bk_trajectory_sample(&tr, (bk_real)NAN, pos, NULL), 0);
    assert_true(memcmp(&pos[3], &start[3], sizeof pos[3]) == 0);
    /* Past the end: the last phase's end point. */
    assert_int_equal(bk_trajectory_sample(&tr, total + BK_R(5.0), pos, vel), m.num_phases - 1);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        assert_true(memcmp(&pos[l], &m.phases[m.num_phases - 1].p3[l], sizeof pos[l]) == 0);
    /* Time inside a phase is clamped to its duration. */
    assert_int_equal(bk_trajectory_sample_phase(&tr, 2, BK_R(99.0), pos, NULL), 0);
    assert_true(memcmp(&pos[0], &m.phases[2].p3[0], sizeof pos[0]) == 0);
}

static void test_sampling_bad_input(void **state)
{
    bk_trajectory tr;
    bk_vec3 pos[BK_NUM_LIMBS], vel[BK_NUM_LIMBS], p[4];
    (void)state;
    memset(&tr, 0, sizeof tr); /* num_phases 0: never initialised */
    pos[0] = vel[0] = bk_v3(1, 1, 1);
    assert_int_equal(bk_trajectory_sample(&tr, BK_R(0.1), pos, vel), -1);
    assert_true(vnorm(pos[0]) == 0.0 && vnorm(vel[0]) == 0.0);
    assert_int_equal(bk_trajectory_sample(NULL, BK_R(0.1), pos, vel), -1);
    assert_int_equal(bk_trajectory_sample_phase(&tr, 0, BK_R(0.0), NULL, NULL), -1);
    assert_int_equal(bk_trajectory_control_points(&tr, 0, 0, p), -1);
    assert_int_equal(bk_trajectory_control_points(&tr, 0, 0, NULL), -1);
    assert_true(bk_trajectory_duration(&tr) == BK_R(0.0));
    assert_true(bk_trajectory_duration(NULL) == BK_R(0.0));
    tr.num_phases = 1;
    tr.duration_s[0] = BK_R(0.5);
    assert_int_equal(bk_trajectory_sample_phase(&tr, 1, BK_R(0.0), pos, vel), -1);
    assert_int_equal(bk_trajectory_sample_phase(&tr, -1, BK_R(0.0), pos, vel), -1);
    assert_int_equal(bk_trajectory_control_points(&tr, 0, BK_NUM_LIMBS, p), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phase0_starts_at_rest_and_p1_from_eq6),
        cmocka_unit_test(test_random_motions_are_c1),
        cmocka_unit_test(test_random_motions_stay_c1_after_dynamic_points),
        cmocka_unit_test(test_continuity_check_detects_the_inverted_ratio),
        cmocka_unit_test(test_dynamic_point_geometry),
        cmocka_unit_test(test_dynamic_point_rejects_bad_input_unchanged),
        cmocka_unit_test(test_init_rejects_bad_input_unchanged),
        cmocka_unit_test(test_sampling_by_motion_time),
        cmocka_unit_test(test_sampling_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
