/* bk_rt_latency.h - receive-to-publish latency statistics in fixed memory: a histogram with
 * 1 us bins up to 4 ms and 100 us bins up to 1 s (beyond: the last bin); exact maximum.
 * Median and p99 are exact to the bin width (1 us where it matters, < 4 ms).
 *
 * Cost (issue 25: the status's quantiles scanned the 1 us bins linearly every frame, 0.9k
 * instructions at p99 = 75 us and 3-5.5k at 343-618 us, growing with the latency measured):
 * the bins are grouped in blocks of BK_LAT_BLOCK with a running count per block, so a
 * quantile walks at most BK_LAT_BLOCKS blocks and BK_LAT_BLOCK bins whatever the latency; and
 * the status's median / p99 (bk_latency_summary) are recomputed by bk_latency_add once every
 * BK_LAT_SUMMARY_EVERY samples (1 s at 50 Hz), not every frame. No allocation. */
#ifndef BK_RT_LATENCY_H
#define BK_RT_LATENCY_H

#include <stdint.h>

#define BK_LAT_FINE_BINS 4000   /* 1 us each: 0 .. 3999 us */
#define BK_LAT_COARSE_BINS 9960 /* 100 us each: 4000 us .. 1 s */
#define BK_LAT_BINS (BK_LAT_FINE_BINS + BK_LAT_COARSE_BINS)
#define BK_LAT_BLOCK 128        /* bins per block (about sqrt(BK_LAT_BINS)) */
#define BK_LAT_BLOCKS ((BK_LAT_BINS + BK_LAT_BLOCK - 1) / BK_LAT_BLOCK)
#define BK_LAT_SUMMARY_EVERY 50 /* samples between two recomputations of the summary */

typedef struct {
    uint32_t bins[BK_LAT_BINS];
    uint32_t blocks[BK_LAT_BLOCKS]; /* sum of the bins of each block */
    uint64_t count;
    uint32_t max_us;
    /* bk_latency_summary's last result and the count it was computed at */
    uint64_t summary_count;
    uint32_t summary_median_us, summary_p99_us;
} bk_latency;

void bk_latency_reset(bk_latency *l);
void bk_latency_add(bk_latency *l, uint32_t us);
/* q in [0, 1] (0.5 median, 0.99 p99): the smallest bin value v with at least q of the samples
 * <= v, in us (the bin's upper edge for coarse bins); 0 when empty. */
uint32_t bk_latency_quantile_us(const bk_latency *l, double q);
/* Median and p99 as bk_latency_quantile_us gave them when bk_latency_add last recomputed them:
 * after each of the first BK_LAT_SUMMARY_EVERY samples, then after every BK_LAT_SUMMARY_EVERY
 * more (at most 1 s old at 50 Hz); 0 when empty. */
void bk_latency_summary(const bk_latency *l, uint32_t *median_us, uint32_t *p99_us);

#endif /* BK_RT_LATENCY_H */
