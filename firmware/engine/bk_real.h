/* bk_real.h - the engine's one scalar type and its tiny math layer.
 *
 * One engine source, three builds of this header:
 *   (default)      bk_real = float; every function below is the single-precision libm routine
 *                  or the bare operator, inlined: the float build compiles to what it always did.
 *   BK_REAL_FIX16  bk_real = fix16_t, Q16.16 fixed point (Debian's libfixmath; `make fixed`),
 *                  for a CPU without an FPU. Trig is ours (bk_real_fix16.c): libfixmath's
 *                  sin is 7.8e-3 off near pi and its atan2 1.0e-2 off, too coarse for 2 mrad.
 *   BK_REAL_CHECK  bk_real = long double, declarations only, never linked: the operator
 *                  checker (tools/check-real-ops.py, `make check-real-ops`) parses the engine
 *                  with clang in this mode, where every bk_real expression has a type no other
 *                  engine expression has.
 *
 * The rules every engine file follows (the checker rejects each violation with file:line and
 * the fix; a float operand also fails the fixed build, compiled with -mgeneral-regs-only, but
 * a bare * or / between two bk_real compiles there and computes garbage: only the checker
 * sees it):
 *   - products and quotients go through bk_mul(a, b) and bk_div(a, b): a bare * or / on two
 *     fix16_t multiplies raw integers (0.5 * 0.5 would be 2^30 / 2^16 = 16384.0);
 *   - +, -, unary -, +=, -=, comparisons and ! between bk_real are bare (exact in Q16.16);
 *   - no operand of another type: literals through BK_R(0.5), ints through bk_from_int(i)
 *     (x + 1 would add one LSB, 1.5e-5, in Q16.16); no ++ / -- on bk_real;
 *   - no float or double anywhere in the engine, no libm call outside this file;
 *   - bounded loops, fixed-size arrays, no heap (the rest of the engine's rules).
 *
 * Range and precision of the fixed build (docs/engine.md, "Fixed point", has the full list):
 *   Q16.16 spans [-32768, 32768) with a resolution of 2^-16 = 1.53e-5 (0.015 mm, 0.015 mrad).
 *   Engine quantities are metres, radians, seconds, kilograms and gains: all |v| <= 100, so
 *   sums of a few stay far inside the range. Squares of lengths lose digits ((0.1 m)^2 is 655
 *   LSB): bk_v3_dot and bk_v3_norm work in 64 bits with one rounding (bk_vec3.h), the laws of
 *   cosines in 1/16 m (bk_leg_ik.c, bk_arm_ik.c). BK_REAL_SANE_MAX is 4096 in the fixed build (1e6
 *   does not fit) so that the sum of up to 8 sane values cannot overflow. Products are where
 *   range is lost: bk_mul and bk_div use libfixmath's overflow detection (fix16_mul, fix16_div:
 *   rounding, 64-bit intermediate) and return fix16_overflow (-32768.0) on overflow or a zero
 *   divisor; bk_from_int and bk_sqrt of a negative number do the same. That value fails
 *   bk_is_sane like NaN does in the float build, and adding sane values to it keeps it insane,
 *   so it is flagged by the engine's sanity checks (BK_STATUS_* / the output safety) - never
 *   silently wrapped into a plausible number. The fixed build is compiled with -fwrapv so
 *   even that addition is defined. */
#ifndef BK_REAL_H
#define BK_REAL_H

#if defined(BK_REAL_FIX16) && defined(BK_REAL_CHECK)
#error "bk_real.h: BK_REAL_FIX16 and BK_REAL_CHECK exclude each other"
#endif

#if defined(BK_REAL_FIX16)
/* ------------------------------------------------------------------ Q16.16 (libfixmath) */
#include <stdint.h>
#include <libfixmath/fix16.h>

typedef fix16_t bk_real;
#define BK_REAL_IS_FIXED 1

/* Literal, rounded to the nearest Q16.16 value at compile time (an arithmetic constant
 * expression: fine in static tables, and no FP instruction is ever emitted for it). A literal
 * outside the range is a compile error (-Woverflow under -Werror). Only for literals: a
 * variable argument would compute in double at run time (the no-FP check rejects it). */
#define BK_R(x) ((bk_real)((x) >= 0 ? (x) * 65536.0 + 0.5 : (x) * 65536.0 - 0.5))
#define BK_PI ((bk_real)205887) /* pi, rounded: 3.14159393 */
/* The smallest positive value: tests like "dt > BK_EPS" mean "dt > 0" here. */
#define BK_EPS ((bk_real)1)
#define BK_REAL_SANE_MAX BK_R(4096.0)
/* What overflow produces (libfixmath's fix16_overflow): outside the sane range. */
#define BK_REAL_OVERFLOW ((bk_real)INT32_MIN)

/* Product and quotient, inline (issue 25: the calls into libfixmath's fix16_mul and fix16_div
 * were 47 % of a fixed-point frame, most of it call overhead and fix16_div's bit-by-bit long
 * division). The same rounding and overflow rules as libfixmath's, which the range reasoning
 * above relies on (tests/fixed/test_real_fix16.c checks them over edge cases and 4 million
 * random pairs):
 *   bk_mul: the exact 64-bit product, rounded to the nearest LSB, halves away from zero; the
 *           overflow value when the exact product is outside [-32768, 32768). Bit for bit
 *           fix16_mul.
 *   bk_div: a / b rounded the same way from the exact quotient (one 64-bit division of
 *           |a| 2^17 by |b|: its last bit is the rounding bit); the overflow value for b = 0 or
 *           a rounded |quotient| of 32768 or more, for exactly the pairs fix16_div flags. It is
 *           correctly rounded (0.5 LSB) where fix16_div, whose first estimate for |b| >= 16 is
 *           truncated, is 1 LSB high for about 1 in 1000 quotients just below a half. On a
 *           32-bit CPU the 64-bit division is one libgcc call (__udivdi3). */
static inline bk_real bk_mul(bk_real a, bk_real b)
{
    const int64_t p = (int64_t)a * (int64_t)b;
    if (p >= INT64_C(0x800000000000) || p < -INT64_C(0x800000000000))
        return BK_REAL_OVERFLOW;
    /* The exactly halfway product of a maximal pair rounds to 2^31, whose conversion wraps to
     * the overflow value (gcc's documented modulo conversion), as libfixmath's does. */
    return (bk_real)(int32_t)(uint32_t)(p >= 0 ? (p + 0x8000) >> 16 : -((-p + 0x8000) >> 16));
}
static inline bk_real bk_div(bk_real a, bk_real b)
{
    const uint64_t ua = a < 0 ? (uint64_t)0 - (uint64_t)(int64_t)a : (uint64_t)a;
    const uint64_t ub = b < 0 ? (uint64_t)0 - (uint64_t)(int64_t)b : (uint64_t)b;
    uint64_t q;
    if (b == 0)
        return BK_REAL_OVERFLOW;
    q = ((ua << 17) / ub + 1) >> 1; /* |a / b| in LSB, rounded half away from zero */
    if (q >= UINT64_C(0x80000000))
        return BK_REAL_OVERFLOW;
    return (a < 0) != (b < 0) ? -(bk_real)q : (bk_real)q;
}
static inline bk_real bk_from_int(int i)
{
    return (i > 32767 || i < -32768) ? BK_REAL_OVERFLOW : (bk_real)(i * 65536);
}
static inline bk_real bk_fabs(bk_real a) { return a < 0 ? -a : a; } /* -(-32768.0) is insane anyway */
static inline bk_real bk_floor(bk_real a) { return (bk_real)(a & ~(bk_real)0xFFFF); }
static inline bk_real bk_sqrt(bk_real a) { return a < 0 ? BK_REAL_OVERFLOW : fix16_sqrt(a); }

/* Dot product of (ax, ay, az) and (bx, by, bz) with the three products summed exactly in 64
 * bits and rounded once (0.5 LSB, where three bk_mul would round three times). Components
 * beyond +-16384 give the overflow value (their products could exceed 64 bits). */
static inline bk_real bk_fix16_dot3(bk_real ax, bk_real ay, bk_real az, bk_real bx, bk_real by, bk_real bz)
{
    const bk_real lim = (bk_real)1 << 30;
    int64_t s;
    if (ax < -lim || ax > lim || ay < -lim || ay > lim || az < -lim || az > lim || bx < -lim ||
        bx > lim || by < -lim || by > lim || bz < -lim || bz > lim)
        return BK_REAL_OVERFLOW;
    s = (int64_t)ax * bx + (int64_t)ay * by + (int64_t)az * bz + (1 << 15);
    s >>= 16;
    return (s > INT32_MAX || s < -INT32_MAX) ? BK_REAL_OVERFLOW : (bk_real)s;
}

/* Ours, integer only (bk_real_fix16.c); error bounds tested in tests/fixed/test_real_fix16.c. */
/* |(x, y, z)| from the exact 64-bit sum of squares, correctly rounded (0.5 LSB at any size). */
bk_real bk_fix16_norm3(bk_real x, bk_real y, bk_real z);
/* sqrt((1 - a)(1 + a)) for a in [-1, 1], correctly rounded (asin, acos near |a| = 1). */
bk_real bk_fix16_cos_of_asin(bk_real a);
bk_real bk_fix16_sin(bk_real a);
bk_real bk_fix16_cos(bk_real a);
bk_real bk_fix16_atan2(bk_real y, bk_real x);
static inline bk_real bk_sin(bk_real a) { return bk_fix16_sin(a); }
static inline bk_real bk_cos(bk_real a) { return bk_fix16_cos(a); }
static inline bk_real bk_tan(bk_real a) { return bk_div(bk_fix16_sin(a), bk_fix16_cos(a)); }
static inline bk_real bk_atan2(bk_real y, bk_real x) { return bk_fix16_atan2(y, x); }

/* Outside the engine only (loader, runtime, tests): conversions that use float. The engine
 * library never calls them (the no-FP check of `make check-fixed` proves it). */
static inline float bk_real_to_float(bk_real a) { return (float)a / 65536.0f; }
static inline bk_real bk_real_from_double(double d)
{
    if (!(d > -32768.0 && d < 32768.0)) /* NaN, inf, out of range */
        return BK_REAL_OVERFLOW;
    return (bk_real)(d >= 0.0 ? d * 65536.0 + 0.5 : d * 65536.0 - 0.5);
}
static inline bk_real bk_real_from_float(float f) { return bk_real_from_double((double)f); }
/* Frame time from two clock readings in microseconds (the runtime's timestamps). 20 ms is
 * 1310.72 LSB: rounding each dt would run the engine's clock 2.2e-4 fast (0.7 ms over a 3 s
 * kick, up to 0.5 mm of foot position). Rounding both readings instead diffuses the error:
 * dt alternates 1310 / 1311 and the sum over any run of frames stays within 1 LSB of the
 * truth. */
static inline int32_t bk_real_q16_of_us(int64_t t_us)
{
    const int64_t num = t_us * 65536;
    return (int32_t)(num >= 0 ? (num + 500000) / 1000000 : -((-num + 500000) / 1000000));
}
static inline bk_real bk_real_dt_from_us(int64_t t_prev_us, int64_t t_now_us)
{
    /* The difference of two Q16 times: exact with -fwrapv even when they wrap (9 h). */
    return (bk_real)(int32_t)((uint32_t)bk_real_q16_of_us(t_now_us) - (uint32_t)bk_real_q16_of_us(t_prev_us));
}
/* A time stamp (s) from microseconds. The engine only checks that it is sane (|t| <= 4096 s
 * here), so the fixed build wraps it every 2048 s instead of rejecting sensors after 68 min. */
static inline bk_real bk_real_time_from_us(int64_t t_us)
{
    return (bk_real)bk_real_q16_of_us(t_us % INT64_C(2048000000));
}

#elif defined(BK_REAL_CHECK)
/* ------------------------------------------------------------------ checker's view */
typedef long double bk_real;
#define BK_REAL_IS_FIXED 0
#define BK_R(x) ((bk_real)(x))
#define BK_PI BK_R(3.14159265358979323846)
#define BK_EPS BK_R(1.52587890625e-05) /* what it is in Q16.16 (not a vanishing literal) */
#define BK_REAL_SANE_MAX BK_R(4096.0)
bk_real bk_mul(bk_real a, bk_real b);
bk_real bk_div(bk_real a, bk_real b);
bk_real bk_from_int(int i);
bk_real bk_fabs(bk_real a);
bk_real bk_floor(bk_real a);
bk_real bk_sqrt(bk_real a);
bk_real bk_sin(bk_real a);
bk_real bk_cos(bk_real a);
bk_real bk_tan(bk_real a);
bk_real bk_atan2(bk_real y, bk_real x);
float bk_real_to_float(bk_real a);
bk_real bk_real_from_double(double d);
bk_real bk_real_from_float(float f);
bk_real bk_real_dt_from_us(long long t_prev_us, long long t_now_us);
bk_real bk_real_time_from_us(long long t_us);

#else
/* ------------------------------------------------------------------ float (default) */
#include <math.h>
#include <stdint.h>

typedef float bk_real;
#define BK_REAL_IS_FIXED 0

/* Constructor for literals: BK_R(0.5) is 0.5 in the scalar type, folded at compile time. */
#define BK_R(x) ((bk_real)(x))
#define BK_PI BK_R(3.14159265358979323846)
#define BK_EPS BK_R(1e-6)
/* Largest finite magnitude the engine accepts anywhere (m, rad, s); far beyond any physical
 * value and far inside float range, so products of two such numbers stay finite. */
#define BK_REAL_SANE_MAX BK_R(1e6)

static inline bk_real bk_mul(bk_real a, bk_real b) { return a * b; }
static inline bk_real bk_div(bk_real a, bk_real b) { return a / b; }
static inline bk_real bk_from_int(int i) { return (bk_real)i; }
static inline bk_real bk_fabs(bk_real a) { return fabsf(a); }
static inline bk_real bk_floor(bk_real a) { return floorf(a); }
static inline bk_real bk_sqrt(bk_real a) { return sqrtf(a); }
static inline bk_real bk_sin(bk_real a) { return sinf(a); }
static inline bk_real bk_cos(bk_real a) { return cosf(a); }
static inline bk_real bk_tan(bk_real a) { return tanf(a); }
/* atan2 of our own (issue 12: glibc's atan2f, ~130 instructions a call through its wrapper,
 * was the largest libm cost of a frame, 25 calls; this is ~50, callgrind). The reduction of the fixed
 * build's (bk_real_fix16.c): r = min / max of |y|, |x| in [0, 1]; above tan(pi/8) atan(r) =
 * pi/4 + atan((r - 1) / (r + 1)); atan on [-tan(pi/8), tan(pi/8)] is r + r^3 P(r^2), P of
 * degree 4 fitted for the smallest absolute error (2e-10 rad, far below float's 6e-8 relative
 * step); the quadrant from the signs, pi/4, pi/2 and pi as float plus the rest. Within 3 ulp
 * of the exact atan2 (2.04 ulp over 10^6 random pairs, tests/unit/test_real.c; glibc's is
 * within 1.4); the same code everywhere (the 32-bit and 64-bit glibc atan2f round differently).
 * Zeros, NaN, inf and values beyond BK_REAL_SANE_MAX go to atan2f (its signed zeros and
 * infinities exactly). */
static inline bk_real bk_atan2(bk_real y, bk_real x)
{
    const float tan_pi_8 = 0.41421356237f;
    const float pi_4_hi = 0.78539818525f, pi_4_lo = -2.1855694e-08f;
    const float pi_2_hi = 1.5707963705f, pi_2_lo = -4.3711388e-08f;
    const float pi_hi = 3.1415927410f, pi_lo = -8.7422777e-08f;
    const float ax = fabsf(x), ay = fabsf(y);
    const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    float r, z, t;
    int upper;
    if (!(hi > 0.0f && hi <= BK_REAL_SANE_MAX))
        return atan2f(y, x);
    r = lo / hi;
    upper = r > tan_pi_8;
    if (upper)
        r = (lo - hi) / (lo + hi);
    z = r * r;
    t = r + r * z * (-0.33333302982f + z * (0.19997895409f + z * (-0.14234508881f +
                                                                    z * (0.10536117796f + z * -0.05948356743f))));
    if (upper)
        t = (t + pi_4_lo) + pi_4_hi;
    if (ay > ax)
        t = (pi_2_hi - t) + pi_2_lo;
    if (x < 0.0f)
        t = (pi_hi - t) + pi_lo;
    return copysignf(t, y);
}

static inline float bk_real_to_float(bk_real a) { return a; }
static inline bk_real bk_real_from_double(double d) { return (bk_real)d; }
static inline bk_real bk_real_from_float(float f) { return f; }
static inline bk_real bk_real_dt_from_us(int64_t t_prev_us, int64_t t_now_us)
{
    return (bk_real)(t_now_us - t_prev_us) * BK_R(1e-6);
}
static inline bk_real bk_real_time_from_us(int64_t t_us) { return (bk_real)((double)t_us * 1e-6); }
#endif

/* ------------------------------------------------------------------ shared by all builds */
#if defined(BK_REAL_CHECK)
bk_real bk_min(bk_real a, bk_real b);
bk_real bk_max(bk_real a, bk_real b);
bk_real bk_clamp(bk_real v, bk_real lo, bk_real hi);
bk_real bk_acos(bk_real a);
bk_real bk_asin(bk_real a);
bk_real bk_cos_of_asin(bk_real a);
int bk_is_sane(bk_real v);
bk_real bk_wrap_angle(bk_real a);
#else
static inline bk_real bk_min(bk_real a, bk_real b) { return a < b ? a : b; }
static inline bk_real bk_max(bk_real a, bk_real b) { return a > b ? a : b; }
static inline bk_real bk_clamp(bk_real v, bk_real lo, bk_real hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}
/* acos/asin with the argument clamped into [-1, 1], so rounding never yields NaN. */
#if defined(BK_REAL_FIX16)
/* From atan2 and sqrt(1 - a^2), the latter exact in 64 bits (bk_real_fix16.c). */
static inline bk_real bk_acos(bk_real a)
{
    a = bk_clamp(a, BK_R(-1.0), BK_R(1.0));
    return bk_atan2(bk_fix16_cos_of_asin(a), a);
}
static inline bk_real bk_asin(bk_real a)
{
    a = bk_clamp(a, BK_R(-1.0), BK_R(1.0));
    return bk_atan2(a, bk_fix16_cos_of_asin(a));
}
/* sqrt(1 - a^2) for a clamped into [-1, 1]: sin(acos a) = cos(asin a), which the IKs take
 * instead of the sin/cos of an angle they got from acos/asin (issue 25). */
static inline bk_real bk_cos_of_asin(bk_real a) { return bk_fix16_cos_of_asin(bk_clamp(a, BK_R(-1.0), BK_R(1.0))); }
#else
static inline bk_real bk_acos(bk_real a) { return acosf(bk_clamp(a, BK_R(-1.0), BK_R(1.0))); }
static inline bk_real bk_asin(bk_real a) { return asinf(bk_clamp(a, BK_R(-1.0), BK_R(1.0))); }
/* sqrt(1 - a^2) for a clamped into [-1, 1], as sqrt((1 - a)(1 + a)) (1 - a is exact for
 * a >= 0.5: no cancellation near a = 1): sin(acos a) = cos(asin a), which the IKs take instead
 * of the sin/cos of an angle they got from acos/asin (issue 25). */
static inline bk_real bk_cos_of_asin(bk_real a)
{
    a = bk_clamp(a, BK_R(-1.0), BK_R(1.0));
    return bk_sqrt(bk_mul(BK_R(1.0) - a, BK_R(1.0) + a));
}
#endif

/* True for a finite number of sane magnitude; written without isfinite() (a double macro on
 * some libcs) and meaningful for fixed point too. NaN fails both comparisons. */
static inline int bk_is_sane(bk_real v)
{
#if BK_REAL_IS_FIXED
    return v >= -BK_REAL_SANE_MAX && v <= BK_REAL_SANE_MAX;
#else
    /* The same truth for every float (NaN: fabsf(NaN) <= max is false), one comparison: a
     * frame makes ~1,000 of these checks (issue 25: 1k instructions a frame, 6 %). */
    return fabsf(v) <= BK_REAL_SANE_MAX;
#endif
}

/* Wrap an angle into [-pi, pi). */
static inline bk_real bk_wrap_angle(bk_real a)
{
    const bk_real two_pi = BK_R(6.28318530717958647692);
    return a - bk_mul(two_pi, bk_floor(bk_div(a + BK_PI, two_pi)));
}
#endif

#endif /* BK_REAL_H */
