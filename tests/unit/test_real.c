/* test_real.c - the float build's own math of bk_real.h and bk_vec3.h: bk_atan2 (ours, not
 * libm's: issue 12, cost) against the exact atan2, its special values against atan2f, and the
 * written-out products (bk_m3_from_rpy, bk_m3_rot_z_mul) against the full matrix products.
 * (The Q16.16 versions have their own tests: tests/fixed/test_real_fix16.c.) */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_vec3.h"

/* A deterministic uniform value in [-1, 1]. */
static float uniform(uint32_t *s)
{
    *s = *s * 1103515245u + 12345u;
    return (float)((int32_t)((*s >> 8) % 2000001u) - 1000000) / 1000000.0f;
}

/* One unit in the last place of the float nearest to v. */
static double ulp_of(double v)
{
    float f = (float)fabs(v);
    return (double)(nextafterf(f, INFINITY) - f);
}

/* 10^6 pairs over all four quadrants, with one side up to 10^4 times the other (the range
 * reduction's both branches and every octant): at most 3 ulp from the exact (double) atan2,
 * i.e. at most 3.6e-7 rad near pi. */
static void test_atan2_accuracy(void **st)
{
    uint32_t s = 12345u;
    double worst_ulp = 0.0, worst_abs = 0.0;
    int i;
    (void)st;
    for (i = 0; i < 1000000; ++i) {
        float y = uniform(&s), x = uniform(&s);
        double exact, got;
        if (i % 4 == 1)
            y *= 1e-3f;
        else if (i % 4 == 2)
            x *= 1e-4f;
        else if (i % 4 == 3)
            y *= 100.0f;
        if (x == 0.0f && y == 0.0f)
            continue;
        exact = atan2((double)y, (double)x);
        got = (double)bk_atan2(y, x);
        worst_ulp = fmax(worst_ulp, fabs(got - exact) / ulp_of(exact));
        worst_abs = fmax(worst_abs, fabs(got - exact));
    }
    print_message("  bk_atan2: largest error %.2f ulp, %.3g rad over 10^6 pairs\n", worst_ulp, worst_abs);
    assert_true(worst_ulp <= 3.0);
    assert_true(worst_abs <= 3.6e-7);
}

/* Exact values and the cases left to atan2f: signed zeros, infinities, NaN, huge values. */
static void test_atan2_special_values(void **st)
{
    static const float v[][2] = {
        {0.0f, 1.0f},  {-0.0f, 1.0f},  {0.0f, -1.0f},     {-0.0f, -1.0f}, {1.0f, 0.0f},
        {1.0f, -0.0f}, {-1.0f, 0.0f},  {0.0f, 0.0f},      {-0.0f, -0.0f}, {0.0f, -0.0f},
        {1.0f, 1.0f},  {-1.0f, -1.0f}, {1.0f, -1.0f},     {1e-30f, 1.0f}, {1.0f, 1e-30f},
        {INFINITY, 1.0f}, {1.0f, INFINITY}, {-INFINITY, -INFINITY}, {1e7f, 1.0f}, {1.0f, -3e9f},
    };
    size_t i;
    (void)st;
    for (i = 0; i < sizeof v / sizeof v[0]; ++i) {
        float got = bk_atan2(v[i][0], v[i][1]), want = atan2f(v[i][0], v[i][1]);
        assert_true(fabsf(got - want) <= 2.5e-7f);
        assert_int_equal(signbit(got) != 0, signbit(want) != 0); /* atan2(-0, 1) = -0, (-0, -1) = -pi */
    }
    assert_true(bk_atan2(0.0f, 1.0f) == 0.0f);
    assert_true(bk_atan2(1.0f, 1.0f) == atan2f(1.0f, 1.0f)); /* pi/4 rounded */
    assert_true(bk_atan2(1.0f, 0.0f) == atan2f(1.0f, 0.0f)); /* pi/2 rounded */
    assert_true(bk_atan2(0.0f, -1.0f) == atan2f(0.0f, -1.0f)); /* pi rounded */
    assert_true(isnan(bk_atan2(NAN, 1.0f)));
    assert_true(isnan(bk_atan2(1.0f, NAN)));
}

/* The written-out rotations give the numbers of the full products (bit for bit). */
static void test_written_out_rotations_equal_products(void **st)
{
    uint32_t s = 7u;
    int i, r, c;
    (void)st;
    for (i = 0; i < 100000; ++i) {
        bk_vec3 rpy = bk_v3(3.2f * uniform(&s), 1.6f * uniform(&s), 3.2f * uniform(&s));
        bk_mat3 rz = bk_m3_rot_z(rpy.z), ry = bk_m3_rot_y(rpy.y), rx = bk_m3_rot_x(rpy.x);
        bk_mat3 t = bk_m3_mul(&rz, &ry), full = bk_m3_mul(&t, &rx), fast = bk_m3_from_rpy(rpy);
        bk_real d = 3.2f * uniform(&s);
        bk_mat3 rd = bk_m3_rot_z(d), turned_full = bk_m3_mul(&rd, &full);
        bk_mat3 turned_fast = bk_m3_rot_z_mul(d, &full);
        for (r = 0; r < 3; ++r)
            for (c = 0; c < 3; ++c) {
                assert_true(fast.m[r][c] == full.m[r][c]);
                assert_true(turned_fast.m[r][c] == turned_full.m[r][c]);
            }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_atan2_accuracy),
        cmocka_unit_test(test_atan2_special_values),
        cmocka_unit_test(test_written_out_rotations_equal_products),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
