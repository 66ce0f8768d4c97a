/* bk_kick_roll_lean.c - the outward lean limit of a rolled sole (bk_kick_roll_lean.h). */
#include "bk_kick_roll_lean.h"

bk_real bk_kick_roll_lean_tan(bk_real tan_flat, bk_real out_sign, bk_real roll_rad)
{
    const bk_real r = bk_clamp(bk_mul(out_sign, roll_rad), BK_R(0.0), BK_ROLL_LEAN_MAX_RAD);
    bk_real tr;
    if (!(r > BK_R(0.0)))
        return tan_flat; /* flat (or rolled inward, or NaN): the flat-foot limit, bit for bit */
    /* tan(a + r) = (tan a + tan r) / (1 - tan a tan r); a + r < pi/2 for a <= 0.4 rad. */
    tr = bk_tan(r);
    return bk_div(tan_flat + tr, BK_R(1.0) - bk_mul(tan_flat, tr));
}
