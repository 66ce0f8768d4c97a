/* test_pid.c - bounded PID (bk_pid.h): terms, anti-windup, bad input leaves state intact. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "bk_pid.h"

static bk_pid_gains gains(float kp, float ki, float kd, float ilim, float olim)
{
    bk_pid_gains g;
    g.kp = kp;
    g.ki = ki;
    g.kd = kd;
    g.integral_limit = ilim;
    g.output_limit = olim;
    return g;
}

static void test_p_term(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(2.0f, 0.0f, 0.0f, 1.0f, 10.0f);
    (void)st;
    bk_pid_reset(&s);
    assert_float_equal(bk_pid_update(&s, &g, 0.5f, 0.02f), 1.0f, 1e-6);
    assert_float_equal(bk_pid_update(&s, &g, -0.25f, 0.02f), -0.5f, 1e-6);
    /* ki = 0: the integral must not accumulate (it would wind up unseen). */
    assert_float_equal(s.integral, 0.0f, 0.0);
}

static void test_i_term_and_first_derivative(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(0.0f, 1.0f, 0.0f, 10.0f, 10.0f);
    float u = 0.0f;
    int i;
    (void)st;
    bk_pid_reset(&s);
    for (i = 0; i < 50; ++i)
        u = bk_pid_update(&s, &g, 1.0f, 0.02f);
    assert_float_equal(u, 1.0f, 1e-4); /* 50 * 0.02 s * 1 */

    /* Derivative: zero on the first update, then de/dt. */
    g = gains(0.0f, 0.0f, 0.5f, 1.0f, 100.0f);
    bk_pid_reset(&s);
    assert_float_equal(bk_pid_update(&s, &g, 3.0f, 0.02f), 0.0f, 0.0);
    assert_float_equal(bk_pid_update(&s, &g, 3.2f, 0.02f), 0.5f * 0.2f / 0.02f, 1e-3);
}

static void test_integral_limit(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(0.0f, 2.0f, 0.0f, 0.3f, 10.0f);
    float u = 0.0f;
    int i;
    (void)st;
    bk_pid_reset(&s);
    for (i = 0; i < 1000; ++i)
        u = bk_pid_update(&s, &g, 5.0f, 0.02f);
    assert_float_equal(u, 0.3f, 1e-6);
    assert_true(fabsf(g.ki * s.integral) <= 0.3f + 1e-6f);
    /* Recovery is immediate: the integral did not wind beyond its bound. */
    u = bk_pid_update(&s, &g, -5.0f, 0.02f);
    assert_true(u < 0.3f);
}

static void test_output_limit_and_antiwindup(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(1.0f, 1.0f, 0.0f, 100.0f, 0.5f);
    float u = 0.0f, integral_saturated;
    int i;
    (void)st;
    bk_pid_reset(&s);
    /* P alone saturates: the integral must not grow (conditional integration). */
    for (i = 0; i < 100; ++i) {
        u = bk_pid_update(&s, &g, 2.0f, 0.02f);
        assert_true(u <= 0.5f && u >= -0.5f);
    }
    assert_float_equal(u, 0.5f, 1e-6);
    integral_saturated = s.integral;
    assert_float_equal(integral_saturated, 0.0f, 1e-6);
    /* An error in the other direction unwinds at once. */
    u = bk_pid_update(&s, &g, -0.1f, 0.02f);
    assert_true(u < 0.0f);
}

static void test_bad_input_keeps_state(void **st)
{
    bk_pid_state s, before;
    bk_pid_gains g = gains(1.0f, 1.0f, 0.1f, 1.0f, 2.0f);
    bk_pid_gains bad;
    float held;
    (void)st;
    bk_pid_reset(&s);
    (void)bk_pid_update(&s, &g, 0.2f, 0.02f);
    (void)bk_pid_update(&s, &g, 0.3f, 0.02f);
    before = s;
    held = bk_pid_update(&s, &g, NAN, 0.02f);
    assert_memory_equal(&s, &before, sizeof s);
    assert_float_equal(held, 1.0f * 0.3f + 1.0f * before.integral, 1e-6);
    assert_float_equal(bk_pid_update(&s, &g, INFINITY, 0.02f), held, 0.0);
    assert_float_equal(bk_pid_update(&s, &g, 0.1f, 0.0f), held, 0.0);
    assert_float_equal(bk_pid_update(&s, &g, 0.1f, -0.02f), held, 0.0);
    assert_float_equal(bk_pid_update(&s, &g, 0.1f, NAN), held, 0.0);
    assert_float_equal(bk_pid_update(&s, &g, 0.1f, 5.0f), held, 0.0);
    assert_memory_equal(&s, &before, sizeof s);
    bad = g;
    bad.kd = NAN;
    assert_float_equal(bk_pid_update(&s, &bad, 0.1f, 0.02f), 0.0f, 0.0);
    assert_float_equal(bk_pid_update(&s, NULL, 0.1f, 0.02f), 0.0f, 0.0);
    assert_memory_equal(&s, &before, sizeof s);
    assert_float_equal(bk_pid_update(NULL, &g, 0.1f, 0.02f), 0.0f, 0.0);
    bk_pid_reset(NULL); /* must not crash */
}

static void test_negative_limits_mean_zero_output(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(1.0f, 1.0f, 0.0f, -1.0f, -1.0f);
    (void)st;
    bk_pid_reset(&s);
    assert_float_equal(bk_pid_update(&s, &g, 1.0f, 0.02f), 0.0f, 0.0);
    assert_float_equal(s.integral, 0.0f, 0.0);
}

static void test_huge_values_stay_finite(void **st)
{
    bk_pid_state s;
    bk_pid_gains g = gains(1e6f, 1e6f, 1e6f, 1e6f, 3.0f);
    float u;
    int i;
    (void)st;
    bk_pid_reset(&s);
    for (i = 0; i < 20; ++i) {
        u = bk_pid_update(&s, &g, (i & 1) ? 1e6f : -1e6f, 1e-6f);
        assert_true(isfinite(u));
        assert_true(fabsf(u) <= 3.0f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_p_term),
        cmocka_unit_test(test_i_term_and_first_derivative),
        cmocka_unit_test(test_integral_limit),
        cmocka_unit_test(test_output_limit_and_antiwindup),
        cmocka_unit_test(test_bad_input_keeps_state),
        cmocka_unit_test(test_negative_limits_mean_zero_output),
        cmocka_unit_test(test_huge_values_stay_finite),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
