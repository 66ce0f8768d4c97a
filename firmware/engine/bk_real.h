/* bk_real.h - the engine's one scalar type and its tiny math layer.
 *
 * Every piece of engine arithmetic goes through bk_real and the bk_ functions below, so the
 * engine can later be rebuilt as Q16.16 fixed point (libfixmath's fix16_t) by replacing only
 * this header. Rules that keep that possible: no double, no bare libm call outside this file,
 * every literal through BK_R(), bounded loops, fixed-size arrays.
 *
 * float build: each function maps to the single-precision libm routine (sinf, atan2f, ...);
 * `make check` proves with nm that no double-precision libm symbol is referenced. */
#ifndef BK_REAL_H
#define BK_REAL_H

#include <math.h>

typedef float bk_real;

/* Constructor for literals: BK_R(0.5) is 0.5 in the scalar type, folded at compile time. */
#define BK_R(x) ((bk_real)(x))

#define BK_PI BK_R(3.14159265358979323846)
#define BK_EPS BK_R(1e-6)
/* Largest finite magnitude the engine accepts anywhere (m, rad, s); far beyond any physical
 * value and far inside float range, so products of two such numbers stay finite. */
#define BK_REAL_SANE_MAX BK_R(1e6)

static inline bk_real bk_sin(bk_real a) { return sinf(a); }
static inline bk_real bk_cos(bk_real a) { return cosf(a); }
static inline bk_real bk_tan(bk_real a) { return tanf(a); }
static inline bk_real bk_atan2(bk_real y, bk_real x) { return atan2f(y, x); }
static inline bk_real bk_sqrt(bk_real a) { return sqrtf(a); }
static inline bk_real bk_fabs(bk_real a) { return fabsf(a); }
static inline bk_real bk_floor(bk_real a) { return floorf(a); }

static inline bk_real bk_min(bk_real a, bk_real b) { return a < b ? a : b; }
static inline bk_real bk_max(bk_real a, bk_real b) { return a > b ? a : b; }
static inline bk_real bk_clamp(bk_real v, bk_real lo, bk_real hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}
/* acos/asin with the argument clamped into [-1, 1], so rounding never yields NaN. */
static inline bk_real bk_acos(bk_real a) { return acosf(bk_clamp(a, BK_R(-1.0), BK_R(1.0))); }
static inline bk_real bk_asin(bk_real a) { return asinf(bk_clamp(a, BK_R(-1.0), BK_R(1.0))); }

/* True for a finite number of sane magnitude; written without isfinite() (a double macro on
 * some libcs) and meaningful for fixed point too. NaN fails both comparisons. */
static inline int bk_is_sane(bk_real v)
{
    return v >= -BK_REAL_SANE_MAX && v <= BK_REAL_SANE_MAX;
}

/* Wrap an angle into [-pi, pi). */
static inline bk_real bk_wrap_angle(bk_real a)
{
    const bk_real two_pi = BK_R(2.0) * BK_PI;
    return a - two_pi * bk_floor((a + BK_PI) / two_pi);
}

#endif /* BK_REAL_H */
