/* test_rt_latency.c - bk_rt_latency (issue 25): the block-walking quantile gives exactly what
 * a plain walk over every bin gives (the definition in bk_rt_latency.h), for samples of every
 * size (fine bins, coarse bins, beyond 1 s), and the status summary is that quantile, refreshed
 * after each of the first 50 samples and then every 50. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "bk_rt_latency.h"

/* The definition, computed from the samples themselves: the smallest sample-bin value with at
 * least ceil(q n) samples at or below it (bins as bk_rt_latency.h), capped at the maximum. */
static uint32_t bin_value(uint32_t us)
{
    uint32_t b;
    if (us < BK_LAT_FINE_BINS)
        return us;
    b = (us - BK_LAT_FINE_BINS) / 100u;
    if (b >= BK_LAT_COARSE_BINS)
        b = BK_LAT_COARSE_BINS - 1;
    return BK_LAT_FINE_BINS + (b + 1u) * 100u - 1u;
}
static uint32_t reference(const uint32_t *v, int n, double q)
{
    uint64_t need = (uint64_t)(q * n);
    uint32_t best = UINT32_MAX, mx = 0;
    int i, j;
    if ((double)need < q * n)
        need++;
    if (need == 0)
        need = 1;
    for (i = 0; i < n; ++i)
        mx = v[i] > mx ? v[i] : mx;
    for (i = 0; i < n; ++i) {
        uint64_t below = 0;
        for (j = 0; j < n; ++j)
            below += bin_value(v[j]) <= bin_value(v[i]);
        if (below >= need && bin_value(v[i]) < best)
            best = bin_value(v[i]);
    }
    return best < mx ? best : mx;
}

static uint32_t rng_state = 99u;
static uint32_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static void test_quantiles_match_definition(void **state)
{
    static bk_latency l;
    static uint32_t v[600];
    static const double qs[] = {0.0, 0.01, 0.5, 0.9, 0.99, 1.0};
    int round, i, k;
    (void)state;
    for (round = 0; round < 20; ++round) {
        const int n = 1 + (int)(rng() % 600u);
        bk_latency_reset(&l);
        assert_int_equal(bk_latency_quantile_us(&l, 0.5), 0);
        for (i = 0; i < n; ++i) {
            /* every range: a few us, a block edge, coarse bins, beyond 1 s */
            uint32_t r = rng();
            v[i] = (r & 3u) == 0 ? r % 200u : (r & 3u) == 1 ? r % 4000u : (r & 3u) == 2 ? r % 1000000u : r % 3000000u;
            bk_latency_add(&l, v[i]);
        }
        for (k = 0; k < 6; ++k)
            assert_int_equal(bk_latency_quantile_us(&l, qs[k]), reference(v, n, qs[k]));
    }
}

static void test_summary_refresh(void **state)
{
    static bk_latency l;
    uint32_t med, p99;
    int i;
    (void)state;
    bk_latency_reset(&l);
    bk_latency_summary(&l, &med, &p99);
    assert_int_equal(med, 0);
    /* the first 50 samples: up to date after each */
    for (i = 1; i <= BK_LAT_SUMMARY_EVERY; ++i) {
        bk_latency_add(&l, (uint32_t)i);
        bk_latency_summary(&l, &med, &p99);
        assert_int_equal(med, bk_latency_quantile_us(&l, 0.5));
        assert_int_equal(p99, bk_latency_quantile_us(&l, 0.99));
    }
    /* then held for 49 samples, refreshed on the 50th */
    for (i = 1; i < BK_LAT_SUMMARY_EVERY; ++i) {
        bk_latency_add(&l, 3000u);
        bk_latency_summary(&l, &med, &p99);
        assert_int_equal(med, 25);
        assert_int_equal(p99, 50);
    }
    bk_latency_add(&l, 3000u);
    bk_latency_summary(&l, &med, &p99);
    assert_int_equal(med, bk_latency_quantile_us(&l, 0.5));
    assert_int_equal(p99, 3000);
    assert_true(med > 25);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_quantiles_match_definition),
        cmocka_unit_test(test_summary_refresh),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
