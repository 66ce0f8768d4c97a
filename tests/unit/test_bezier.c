/* test_bezier.c - equation 1 against its closed (power-basis) form, the derivative against the
 * analytic derivative and finite differences, equations 3-4 at the ends, and equation 6. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "bk_bezier.h"
#include "bk_test_motion.h"

/* Power basis in double: b(t) = P0 + 3t(P1-P0) + 3t^2(P0-2P1+P2) + t^3(P3-3P2+3P1-P0). */
static double closed_form(const double c[4], double t)
{
    return c[0] + 3.0 * t * (c[1] - c[0]) + 3.0 * t * t * (c[0] - 2.0 * c[1] + c[2]) +
           t * t * t * (c[3] - 3.0 * c[2] + 3.0 * c[1] - c[0]);
}
static double closed_form_derivative(const double c[4], double t)
{
    return 3.0 * (c[1] - c[0]) + 6.0 * t * (c[0] - 2.0 * c[1] + c[2]) +
           3.0 * t * t * (c[3] - 3.0 * c[2] + 3.0 * c[1] - c[0]);
}

static void random_points(bk_test_rng *r, bk_vec3 p[4])
{
    int i;
    for (i = 0; i < 4; ++i)
        p[i] = bk_v3((bk_real)bk_test_rng_uniform(r, -1, 1), (bk_real)bk_test_rng_uniform(r, -1, 1),
                     (bk_real)bk_test_rng_uniform(r, -1, 1));
}

static void axis(const bk_vec3 p[4], int a, double c[4])
{
    int i;
    for (i = 0; i < 4; ++i)
        c[i] = a == 0 ? (double)p[i].x : a == 1 ? (double)p[i].y : (double)p[i].z;
}

static double comp(bk_vec3 v, int a) { return a == 0 ? (double)v.x : a == 1 ? (double)v.y : (double)v.z; }

static void test_value_matches_closed_form(void **state)
{
    bk_test_rng r;
    int n, k, a;
    (void)state;
    bk_test_rng_seed(&r, 1);
    for (n = 0; n < 200; ++n) {
        bk_vec3 p[4];
        random_points(&r, p);
        for (k = 0; k <= 50; ++k) {
            const double t = k / 50.0;
            const bk_vec3 v = bk_bezier_eq1_value(p, (bk_real)t);
            for (a = 0; a < 3; ++a) {
                double c[4];
                axis(p, a, c);
                assert_true(fabs(comp(v, a) - closed_form(c, t)) < 2e-6);
            }
        }
    }
}

static void test_derivative_matches_closed_form_and_differences(void **state)
{
    bk_test_rng r;
    int n, k, a;
    (void)state;
    bk_test_rng_seed(&r, 2);
    for (n = 0; n < 200; ++n) {
        bk_vec3 p[4];
        random_points(&r, p);
        for (k = 1; k < 50; ++k) {
            const double t = k / 50.0, h = 1e-2;
            const bk_vec3 d = bk_bezier_eq1_derivative(p, (bk_real)t);
            const bk_vec3 lo = bk_bezier_eq1_value(p, (bk_real)(t - h));
            const bk_vec3 hi = bk_bezier_eq1_value(p, (bk_real)(t + h));
            for (a = 0; a < 3; ++a) {
                double c[4];
                axis(p, a, c);
                assert_true(fabs(comp(d, a) - closed_form_derivative(c, t)) < 1e-5);
                /* Central difference: truncation h^2/6 |b'''| <= 1e-4 * 6 * 8 / 6, rounding
                 * 1e-7 / h. */
                assert_true(fabs(comp(d, a) - (comp(hi, a) - comp(lo, a)) / (2.0 * h)) < 1e-3);
            }
        }
    }
}

static void test_end_points_and_tangents(void **state)
{
    /* b(0) = P0 and b(1) = P3 exactly; equations 3 and 4: b'(1) = 3(P3-P2), b'(0) = 3(P1-P0). */
    bk_vec3 p[4] = {{0.1f, -0.2f, 0.3f}, {0.4f, 0.5f, -0.6f}, {-0.7f, 0.8f, 0.9f}, {0.25f, -0.5f, 0.75f}};
    bk_vec3 b0 = bk_bezier_eq1_value(p, BK_R(0.0)), b1 = bk_bezier_eq1_value(p, BK_R(1.0));
    bk_vec3 d0 = bk_bezier_eq1_derivative(p, BK_R(0.0)), d1 = bk_bezier_eq1_derivative(p, BK_R(1.0));
    (void)state;
    assert_true(b0.x == p[0].x && b0.y == p[0].y && b0.z == p[0].z);
    assert_true(b1.x == p[3].x && b1.y == p[3].y && b1.z == p[3].z);
    assert_true(fabs((double)d0.x - 3.0 * ((double)p[1].x - (double)p[0].x)) < 1e-6);
    assert_true(fabs((double)d1.y - 3.0 * ((double)p[3].y - (double)p[2].y)) < 1e-6);
    assert_true(fabs((double)d1.z - 3.0 * ((double)p[3].z - (double)p[2].z)) < 1e-6);
}

static void test_parameter_is_clamped(void **state)
{
    bk_vec3 p[4] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
    bk_vec3 v;
    (void)state;
    v = bk_bezier_eq1_value(p, BK_R(-0.5));
    assert_true(v.x == 1.0f && v.z == 3.0f);
    v = bk_bezier_eq1_value(p, BK_R(7.0));
    assert_true(v.x == 10.0f && v.z == 12.0f);
    v = bk_bezier_eq1_value(p, (bk_real)NAN);
    assert_true(v.x == 1.0f && v.y == 2.0f);
    v = bk_bezier_eq1_derivative(p, (bk_real)NAN);
    assert_true(v.x == 9.0f); /* 3 (P1 - P0) */
    v = bk_bezier_eq1_value(p, (bk_real)INFINITY);
    assert_true(v.x == 10.0f);
}

static void test_eq6_true_time_ratio(void **state)
{
    /* (P3 - P2) / dt_prev = (Q1 - P3) / dt_next. With dt_prev 0.2 s and dt_next 0.4 s the
     * next curve's first leg is twice as long; the reference implementation's inverted ratio
     * would make it half as long. */
    const bk_vec3 p2 = {0.09f, -0.1f, -0.2f}, p3 = {0.1f, -0.1f, -0.2f};
    bk_vec3 q1 = bk_bezier_eq6_p1(p2, p3, BK_R(0.2), BK_R(0.4));
    (void)state;
    assert_true(fabs((double)q1.x - 0.12) < 1e-6);
    assert_true(fabs((double)q1.y + 0.1) < 1e-7 && fabs((double)q1.z + 0.2) < 1e-7);
    /* The velocities in time agree: 3 (P3-P2)/dt_prev == 3 (Q1-P3)/dt_next. */
    assert_true(fabs(((double)p3.x - (double)p2.x) / 0.2 - ((double)q1.x - (double)p3.x) / 0.4) < 1e-5);
    /* Equal durations: equation 5, Q1 - P3 = P3 - P2. */
    q1 = bk_bezier_eq6_p1(p2, p3, BK_R(0.3), BK_R(0.3));
    assert_true(fabs((double)q1.x - 0.11) < 1e-6);
}

static void test_eq6_bad_durations_start_at_rest(void **state)
{
    const bk_vec3 p2 = {0, 0, 0}, p3 = {1, 2, 3};
    const bk_real bad[] = {BK_R(0.0), BK_R(-1.0), (bk_real)NAN, (bk_real)INFINITY};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        bk_vec3 a = bk_bezier_eq6_p1(p2, p3, bad[i], BK_R(0.5));
        bk_vec3 b = bk_bezier_eq6_p1(p2, p3, BK_R(0.5), bad[i]);
        assert_true(a.x == 1.0f && a.y == 2.0f && a.z == 3.0f);
        assert_true(b.x == 1.0f && b.y == 2.0f && b.z == 3.0f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_value_matches_closed_form),
        cmocka_unit_test(test_derivative_matches_closed_form_and_differences),
        cmocka_unit_test(test_end_points_and_tangents),
        cmocka_unit_test(test_parameter_is_clamped),
        cmocka_unit_test(test_eq6_true_time_ratio),
        cmocka_unit_test(test_eq6_bad_durations_start_at_rest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
