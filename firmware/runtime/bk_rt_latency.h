/* bk_rt_latency.h - receive-to-publish latency statistics in fixed memory: a histogram with
 * 1 us bins up to 4 ms and 100 us bins up to 1 s (beyond: the last bin); exact maximum.
 * Median and p99 are exact to the bin width (1 us where it matters, < 4 ms). */
#ifndef BK_RT_LATENCY_H
#define BK_RT_LATENCY_H

#include <stdint.h>

#define BK_LAT_FINE_BINS 4000   /* 1 us each: 0 .. 3999 us */
#define BK_LAT_COARSE_BINS 9960 /* 100 us each: 4000 us .. 1 s */
#define BK_LAT_BINS (BK_LAT_FINE_BINS + BK_LAT_COARSE_BINS)

typedef struct {
    uint32_t bins[BK_LAT_BINS];
    uint64_t count;
    uint32_t max_us;
} bk_latency;

void bk_latency_reset(bk_latency *l);
void bk_latency_add(bk_latency *l, uint32_t us);
/* q in [0, 1] (0.5 median, 0.99 p99): the smallest bin value v with at least q of the samples
 * <= v, in us (the bin's upper edge for coarse bins); 0 when empty. */
uint32_t bk_latency_quantile_us(const bk_latency *l, double q);

#endif /* BK_RT_LATENCY_H */
