/* bk_test_motion.h - deterministic random numbers and random valid motions for the motion
 * tests (test code: doubles allowed). */
#ifndef BK_TEST_MOTION_H
#define BK_TEST_MOTION_H

#include <stdint.h>

#include "bk_motion.h"

typedef struct {
    uint64_t s;
} bk_test_rng;

void bk_test_rng_seed(bk_test_rng *r, uint64_t seed);
double bk_test_rng_uniform(bk_test_rng *r, double lo, double hi);
int bk_test_rng_int(bk_test_rng *r, int lo, int hi_inclusive);

/* A valid motion (bk_motion_valid) with num_phases phases: durations 0.05..2 s (unequal),
 * positions within +-0.5 m, angles within +-1 rad, random stand cases, random dynamic bits on
 * position curves, default balancing. The struct is zeroed first, so padding and unused phases
 * are deterministic. */
void bk_test_random_motion(bk_test_rng *r, bk_motion *m, int num_phases);

#endif
