/* bk_test_motion.c - see bk_test_motion.h. */
#include "bk_test_motion.h"

#include <stdio.h>
#include <string.h>

void bk_test_rng_seed(bk_test_rng *r, uint64_t seed) { r->s = seed * 2654435761u + 1u; }

/* xorshift64*: good enough and identical on every platform. */
static uint64_t bk_test_rng_next(bk_test_rng *r)
{
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 2685821657736338717ull;
}

double bk_test_rng_uniform(bk_test_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * ((double)(bk_test_rng_next(r) >> 11) / 9007199254740992.0);
}

int bk_test_rng_int(bk_test_rng *r, int lo, int hi_inclusive)
{
    return lo + (int)(bk_test_rng_next(r) % (uint64_t)(hi_inclusive - lo + 1));
}

static bk_vec3 bk_test_vec(bk_test_rng *r, double lim)
{
    return bk_v3((bk_real)bk_test_rng_uniform(r, -lim, lim), (bk_real)bk_test_rng_uniform(r, -lim, lim),
                 (bk_real)bk_test_rng_uniform(r, -lim, lim));
}

void bk_test_random_motion(bk_test_rng *r, bk_motion *m, int num_phases)
{
    int i, l;
    memset(m, 0, sizeof *m);
    snprintf(m->name, sizeof m->name, "random");
    m->kicking_foot = bk_test_rng_int(r, 0, 1);
    m->nominal_ball = bk_test_vec(r, 0.3);
    m->num_phases = num_phases;
    bk_balance_params_default(&m->balance);
    for (i = 0; i < num_phases; ++i) {
        bk_phase *ph = &m->phases[i];
        snprintf(ph->name, sizeof ph->name, "p%d", i);
        ph->duration_s = (bk_real)bk_test_rng_uniform(r, 0.05, 2.0);
        ph->stand = bk_test_rng_int(r, 0, 2);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            const double lim = bk_limb_is_rotation(l) ? 1.0 : 0.5;
            ph->p2[l] = bk_test_vec(r, lim);
            ph->p3[l] = bk_test_vec(r, lim);
            if (!bk_limb_is_rotation(l) && bk_test_rng_int(r, 0, 3) == 0)
                ph->dynamic_limbs = (uint8_t)(ph->dynamic_limbs | (1u << l));
        }
    }
}
