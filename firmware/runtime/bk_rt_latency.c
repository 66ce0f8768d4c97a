/* bk_rt_latency.c - see bk_rt_latency.h. */
#include "bk_rt_latency.h"

#include <string.h>

void bk_latency_reset(bk_latency *l) { memset(l, 0, sizeof *l); }

static uint32_t bin_of(uint32_t us)
{
    uint32_t b;
    if (us < BK_LAT_FINE_BINS)
        return us;
    b = BK_LAT_FINE_BINS + (us - BK_LAT_FINE_BINS) / 100u;
    return b < BK_LAT_BINS ? b : BK_LAT_BINS - 1;
}

static uint32_t value_of(uint32_t bin)
{
    if (bin < BK_LAT_FINE_BINS)
        return bin;
    return BK_LAT_FINE_BINS + (bin - BK_LAT_FINE_BINS + 1u) * 100u - 1u;
}

void bk_latency_add(bk_latency *l, uint32_t us)
{
    const uint32_t b = bin_of(us);
    l->bins[b]++;
    l->blocks[b / BK_LAT_BLOCK]++;
    l->count++;
    if (us > l->max_us)
        l->max_us = us;
    /* the status's median / p99: at first every sample, then once every
     * BK_LAT_SUMMARY_EVERY samples (1 s at 50 Hz) */
    if (l->count <= BK_LAT_SUMMARY_EVERY || l->count - l->summary_count >= BK_LAT_SUMMARY_EVERY) {
        l->summary_median_us = bk_latency_quantile_us(l, 0.5);
        l->summary_p99_us = bk_latency_quantile_us(l, 0.99);
        l->summary_count = l->count;
    }
}

uint32_t bk_latency_quantile_us(const bk_latency *l, double q)
{
    uint64_t need, seen = 0;
    uint32_t b, k, v;
    if (l->count == 0)
        return 0;
    if (q < 0.0)
        q = 0.0;
    if (q > 1.0)
        q = 1.0;
    /* rank ceil(q * n), at least 1 */
    need = (uint64_t)(q * (double)l->count);
    if ((double)need < q * (double)l->count)
        need++;
    if (need == 0)
        need = 1;
    /* whole blocks first, then the bins of the block that holds the rank */
    for (k = 0; k + 1 < BK_LAT_BLOCKS && seen + l->blocks[k] < need; ++k)
        seen += l->blocks[k];
    for (b = k * BK_LAT_BLOCK; b < BK_LAT_BINS; ++b) {
        seen += l->bins[b];
        if (seen >= need) {
            v = value_of(b);
            return v < l->max_us ? v : l->max_us;
        }
    }
    return l->max_us;
}

void bk_latency_summary(const bk_latency *l, uint32_t *median_us, uint32_t *p99_us)
{
    *median_us = l->summary_median_us;
    *p99_us = l->summary_p99_us;
}
