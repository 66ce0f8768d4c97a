/* bk_kick_roll_lean.h - how far a leg may lean outward when its sole is authored rolled.
 *
 * Why: the planner keeps every kicking-foot target within the sideways lean a flat foot
 * allows (bk_kick_planner.c step 6: tan 0.369 rad of the ankle's height below the hip; the
 * ankle roll range is the limit). A sole rolled with its outer edge up by r (the leg's own
 * tilt, as a side kick's follow-through has it) needs r less ankle roll at the same lean, so
 * the leg may lean r further outward; inward the flat-foot limit stays. kick_side.json rolls
 * the foot in its kick and follow-through so that the outward sweep reaches a ball 2 cm
 * beyond the flat-foot limit (docs/tuning.md "Outward side kick"). Pure. */
#ifndef BK_KICK_ROLL_LEAN_H
#define BK_KICK_ROLL_LEAN_H

#include "bk_real.h"

/* The outward roll used is at most this, rad: the right HipRoll reaches -0.790 rad outward
 * (NAO_FACTS.md joint ranges), so the flat-foot lean 0.369 plus 0.4 stays inside it. */
#define BK_ROLL_LEAN_MAX_RAD BK_R(0.4)

/* Tangent of the outward lean limit: tan(atan(tan_flat) + r_out) with r_out = out_sign * roll
 * clamped to [0, BK_ROLL_LEAN_MAX_RAD] (out_sign -1 for the right foot, whose outer edge
 * rises with a negative roll; +1 for the left, mirrored). roll 0 (or rolled the other way)
 * returns tan_flat exactly. */
bk_real bk_kick_roll_lean_tan(bk_real tan_flat, bk_real out_sign, bk_real roll_rad);

#endif
