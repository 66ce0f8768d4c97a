/* test_real_fix16.c - the Q16.16 scalar layer (bk_real.h with BK_REAL_FIX16, bk_real_fix16.c).
 *
 * Built and run on both fixed builds (build/fixed, build/fixed-32) by `make check-fixed`. Each
 * test states its tolerance in LSB (1 LSB = 2^-16 = 1.53e-5) against the exact function of the
 * (already Q16.16) input, computed in double. The largest error found is printed. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bk_vec3.h"

#define LSB (1.0 / 65536.0)

static double D(bk_real v) { return (double)v * LSB; }

/* Error of a result in LSB against the exact value. */
static double lsb_err(bk_real got, double exact) { return fabs(D(got) - exact) / LSB; }

static void report(const char *what, double worst, double tol)
{
    printf("  %-34s max error %.3f LSB (%.2e), tolerance %.1f LSB\n", what, worst, worst * LSB, tol);
    assert_true(worst <= tol);
}

static void test_literals(void **state)
{
    (void)state;
    /* BK_R rounds to nearest; tiny literals vanish (documented: BK_EPS is 1 LSB here). */
    assert_int_equal(BK_R(0.5), 32768);
    assert_int_equal(BK_R(-1.5), -98304);
    assert_int_equal(BK_R(0.02), 1311);
    assert_int_equal(BK_R(1e-6), 0);
    assert_int_equal(BK_EPS, 1);
    assert_int_equal(BK_PI, 205887);
    assert_int_equal(bk_from_int(-7), -7 * 65536);
    assert_int_equal(bk_from_int(40000), BK_REAL_OVERFLOW);
    assert_int_equal(bk_floor(BK_R(-1.5)), BK_R(-2.0));
    assert_int_equal(bk_floor(BK_R(2.75)), BK_R(2.0));
}

/* Products and quotients: libfixmath rounds the exact 64-bit result, tolerance 0.5 LSB. */
static void test_mul_div(void **state)
{
    double wm = 0.0, wd = 0.0;
    int i, j;
    (void)state;
    for (i = -300; i <= 300; ++i)
        for (j = -300; j <= 300; j += 7) {
            const bk_real a = (bk_real)(i * 11731 + 17), b = (bk_real)(j * 2399 - 5); /* +-53, +-11 */
            double e = lsb_err(bk_mul(a, b), D(a) * D(b));
            if (e > wm)
                wm = e;
            if (b != 0 && fabs(D(a) / D(b)) < 30000.0) {
                e = lsb_err(bk_div(a, b), D(a) / D(b));
                if (e > wd)
                    wd = e;
            }
        }
    report("bk_mul (|a| < 54, |b| < 12)", wm, 0.5);
    report("bk_div", wd, 0.5);
}

/* bk_mul and bk_div are our inline versions (issue 25). bk_mul is bit for bit libfixmath's
 * fix16_mul. bk_div is the correctly rounded quotient (exact 64-bit integer division, halves
 * away from zero): fix16_div is not always (for |b| >= 16 its first estimate is truncated and
 * about 1 in 1000 quotients just below a half come out 1 LSB high), so the two differ by at most
 * that 1 LSB, and flag overflow (b = 0, |a / b| >= 32768) for exactly the same pairs. Checked over
 * edge values (0, +-1 LSB, +-0.5, +-1, halfway products, the range ends, INT32_MIN) and 4
 * million random pairs of every magnitude; the exact quotient is computed here by a different
 * route (long division bit by bit, in the test only). */
static uint32_t rng_state = 12345u;
static uint32_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}
/* round(a 2^16 / b), halves away from zero, or the overflow value: restoring long division. */
static int32_t exact_div(int32_t a, int32_t b)
{
    uint64_t n = a < 0 ? (uint64_t)(-(int64_t)a) : (uint64_t)a, d = b < 0 ? (uint64_t)(-(int64_t)b) : (uint64_t)b;
    uint64_t q = 0, r = 0;
    int i;
    if (b == 0)
        return INT32_MIN;
    n <<= 17; /* 16 fraction bits and the rounding bit */
    for (i = 63; i >= 0; --i) {
        r = (r << 1) | ((n >> i) & 1u);
        q <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    q = (q + 1) >> 1;
    if (q >= 0x80000000u)
        return INT32_MIN;
    return (a < 0) != (b < 0) ? -(int32_t)q : (int32_t)q;
}
static long check_pair(int32_t a, int32_t b, long *off_by_one)
{
    long bad = 0;
    int32_t d = bk_div(a, b), l = fix16_div(a, b);
    bad += bk_mul(a, b) != fix16_mul(a, b);
    bad += d != exact_div(a, b);
    bad += (d == INT32_MIN) != (l == INT32_MIN);
    if (d != INT32_MIN && l != INT32_MIN) {
        bad += (d > l ? (int64_t)d - l : (int64_t)l - d) > 1;
        *off_by_one += d != l;
    }
    if (bad)
        printf("  mismatch a=%ld b=%ld: mul %ld/%ld div %ld/%ld/%ld\n", (long)a, (long)b, (long)bk_mul(a, b),
               (long)fix16_mul(a, b), (long)d, (long)exact_div(a, b), (long)l);
    return bad;
}
static void test_mul_div_match_libfixmath(void **state)
{
    static const int32_t edge[] = {0, 1, -1, 2, -2, 0x7FFF, 0x8000, -0x8000, 0x8001, 0x10000, -0x10000,
                                   0x18000, -0x18000, 0xB504F3, -0xB504F3, 0xB504F4, 0x7FFFFFFF,
                                   -0x7FFFFFFF, INT32_MIN, 0x40000000, -0x40000000, 0x00FFFFFF, 3, 7};
    const int ne = (int)(sizeof edge / sizeof edge[0]);
    long i, bad = 0, off = 0, n = 0;
    int x, y;
    (void)state;
    for (x = 0; x < ne; ++x)
        for (y = 0; y < ne; ++y, ++n)
            bad += check_pair(edge[x], edge[y], &off);
    for (i = 0; i < 4000000L && bad < 5; ++i, ++n) {
        /* random magnitude: a random word shifted right by 0..31 bits, random sign */
        uint32_t wa = rng(), sa = rng() & 31u, wb = rng(), sb = rng() & 31u;
        int32_t a = (int32_t)(wa >> sa), b = (int32_t)(wb >> sb);
        if (rng() & 1u)
            a = -a;
        if (rng() & 1u)
            b = -b;
        bad += check_pair(a, b, &off);
    }
    printf("  bk_mul = fix16_mul, bk_div exact over %ld pairs: %ld mismatches; fix16_div 1 LSB off "
           "the exact quotient in %ld\n", n, bad, off);
    assert_int_equal(bad, 0);
}

/* Overflow is flagged, never wrapped: the result is the overflow value, which is insane, and
 * stays insane when any sane value is added to it (-fwrapv). */
static void test_overflow(void **state)
{
    int v;
    (void)state;
    assert_int_equal(bk_mul(BK_R(300.0), BK_R(300.0)), BK_REAL_OVERFLOW);
    assert_int_equal(bk_mul(BK_R(-300.0), BK_R(300.0)), BK_REAL_OVERFLOW);
    assert_int_equal(bk_div(BK_R(1000.0), BK_R(0.01)), BK_REAL_OVERFLOW);
    assert_int_equal(bk_div(BK_R(1.0), BK_R(0.0)), BK_REAL_OVERFLOW);
    assert_int_equal(bk_sqrt(BK_R(-0.5)), BK_REAL_OVERFLOW);
    assert_false(bk_is_sane(BK_REAL_OVERFLOW));
    assert_false(bk_is_sane(BK_R(4096.5)));
    assert_true(bk_is_sane(BK_R(-4096.0)));
    for (v = -4096; v <= 4096; ++v) {
        assert_false(bk_is_sane(BK_REAL_OVERFLOW + bk_from_int(v)));
        assert_false(bk_is_sane(BK_REAL_OVERFLOW - bk_from_int(v)));
    }
    /* A dot product whose components are beyond +-16384 cannot be summed in 64 bits. */
    assert_int_equal(bk_v3_dot(bk_v3(BK_R(20000.0), 0, 0), bk_v3(BK_R(1.0), 0, 0)), BK_REAL_OVERFLOW);
}

/* sin, cos over [-8 pi, 8 pi] and at +-1000 rad: tolerance 1 LSB (polynomial 3.7e-9, the
 * rest is the final rounding and the 2^32/(2 pi) constant). */
static void test_sin_cos(void **state)
{
    double ws = 0.0, wc = 0.0;
    bk_real a;
    (void)state;
    for (a = -1647099; a <= 1647099; a += 13) {
        double e = lsb_err(bk_sin(a), sin(D(a)));
        if (e > ws)
            ws = e;
        e = lsb_err(bk_cos(a), cos(D(a)));
        if (e > wc)
            wc = e;
    }
    for (a = BK_R(-1000.0); a <= BK_R(1000.0); a += 997) {
        double e = lsb_err(bk_sin(a), sin(D(a)));
        if (e > ws)
            ws = e;
    }
    report("bk_sin [-8pi, 8pi], +-1000 rad", ws, 1.0);
    report("bk_cos [-8pi, 8pi]", wc, 1.0);
    assert_int_equal(bk_sin(0), 0);
    assert_int_equal(bk_cos(0), BK_R(1.0));
}

/* atan2 over a grid of y, x in [-4, 4] and at small and large magnitudes: tolerance 1 LSB. */
static void test_atan2(void **state)
{
    double w = 0.0;
    int i, j;
    (void)state;
    for (i = -400; i <= 400; ++i)
        for (j = -400; j <= 400; j += 3) {
            const bk_real y = (bk_real)(i * 655 + 3), x = (bk_real)(j * 655 - 1);
            double e = lsb_err(bk_atan2(y, x), atan2(D(y), D(x)));
            if (e > w)
                w = e;
        }
    for (i = 1; i < 30; ++i) { /* tiny and huge arguments, all octants */
        const bk_real y = (bk_real)(i * 7), x = (bk_real)(i * 70000000);
        double e = lsb_err(bk_atan2(y, -x), atan2(D(y), -D(x)));
        if (e > w)
            w = e;
        e = lsb_err(bk_atan2(-x, y), atan2(-D(x), D(y)));
        if (e > w)
            w = e;
    }
    report("bk_atan2", w, 1.0);
    assert_int_equal(bk_atan2(0, 0), 0);
    assert_int_equal(bk_atan2(0, BK_R(-1.0)), BK_PI);
}

/* asin, acos over every Q16.16 value in [-1, 1]: atan2 of a and sqrt((1 - a)(1 + a)), the root
 * exact in 64 bits. Tolerance 1 LSB (measured 0.99: the slope grows like 1/sqrt(1 - a^2), so
 * the input's own half LSB shows near |a| = 1). */
static void test_asin_acos(void **state)
{
    double ws = 0.0, wc = 0.0;
    bk_real a;
    (void)state;
    for (a = -65536; a <= 65536; ++a) {
        double e = lsb_err(bk_asin(a), asin(D(a)));
        if (e > ws)
            ws = e;
        e = lsb_err(bk_acos(a), acos(D(a)));
        if (e > wc)
            wc = e;
    }
    report("bk_asin [-1, 1]", ws, 1.0);
    report("bk_acos [-1, 1]", wc, 1.0);
    assert_int_equal(bk_asin(BK_R(2.0)), bk_asin(BK_R(1.0))); /* clamped */
}

/* sqrt (libfixmath) and our 64-bit norm: correctly rounded, tolerance 0.5 LSB (+ the exact
 * value's own rounding: 0.5 LSB against double). */
static void test_sqrt_norm(void **state)
{
    double ws = 0.0, wn = 0.0, wd = 0.0;
    int i;
    (void)state;
    for (i = 0; i < 2000000; i += 7) {
        const bk_real v = (bk_real)i * 997;
        const double e = lsb_err(bk_sqrt(v), sqrt(D(v)));
        if (e > ws)
            ws = e;
    }
    for (i = -3000; i <= 3000; ++i) {
        const bk_vec3 v = bk_v3((bk_real)(i * 37), (bk_real)(i * -53 + 11), (bk_real)(i * 19 - 7));
        const bk_vec3 u = bk_v3((bk_real)(i * 29 + 5), (bk_real)(-i * 31), (bk_real)(i * 17));
        double ex = sqrt(D(v.x) * D(v.x) + D(v.y) * D(v.y) + D(v.z) * D(v.z));
        double e = lsb_err(bk_v3_norm(v), ex);
        if (e > wn)
            wn = e;
        ex = D(v.x) * D(u.x) + D(v.y) * D(u.y) + D(v.z) * D(u.z);
        e = lsb_err(bk_v3_dot(v, u), ex);
        if (e > wd)
            wd = e;
    }
    report("bk_sqrt [0, 30000]", ws, 1.0);
    report("bk_v3_norm (64-bit)", wn, 0.5);
    report("bk_v3_dot (64-bit, one rounding)", wd, 0.5);
}

/* wrap_angle: into [-pi, pi), and the same angle (sin and cos within 2 LSB). */
static void test_wrap(void **state)
{
    bk_real a;
    (void)state;
    for (a = BK_R(-20.0); a <= BK_R(20.0); a += 101) {
        const bk_real w = bk_wrap_angle(a);
        assert_true(w >= -BK_PI - 2 && w < BK_PI + 2);
        assert_true(fabs(sin(D(w)) - sin(D(a))) <= 4 * LSB);
        assert_true(fabs(cos(D(w)) - cos(D(a))) <= 4 * LSB);
    }
}

/* The runtime's frame dt: 20 ms frames sum to the clock within 1 LSB over 10 minutes. */
static void test_frame_dt(void **state)
{
    int64_t t, sum = 0;
    (void)state;
    for (t = 0; t < 30000; ++t) {
        const bk_real dt = bk_real_dt_from_us(t * 20000, (t + 1) * 20000);
        assert_true(dt == 1310 || dt == 1311);
        sum += dt;
    }
    assert_true(llabs(sum - (int64_t)(600.0 * 65536.0)) <= 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_literals),  cmocka_unit_test(test_mul_div),
        cmocka_unit_test(test_mul_div_match_libfixmath),
        cmocka_unit_test(test_overflow),  cmocka_unit_test(test_sin_cos),
        cmocka_unit_test(test_atan2),     cmocka_unit_test(test_asin_acos),
        cmocka_unit_test(test_sqrt_norm), cmocka_unit_test(test_wrap),
        cmocka_unit_test(test_frame_dt),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
