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
    l->bins[bin_of(us)]++;
    l->count++;
    if (us > l->max_us)
        l->max_us = us;
}

uint32_t bk_latency_quantile_us(const bk_latency *l, double q)
{
    uint64_t need, seen = 0;
    uint32_t b, v;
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
    for (b = 0; b < BK_LAT_BINS; ++b) {
        seen += l->bins[b];
        if (seen >= need) {
            v = value_of(b);
            return v < l->max_us ? v : l->max_us;
        }
    }
    return l->max_us;
}
