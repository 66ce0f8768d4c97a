/* bk_cli_feet.h - `bezkick-motion feet`: the whole-motion feet check (bk_swing_clearance.h,
 * the planner's step 9) over every kick of a motion's regions: per direction, the region's
 * centre and its four corners, each foot. A motion file whose regions hold a kick whose swing
 * foot touches the standing foot or leg, or whose commanded swing sole goes below the floor
 * plane, fails (issue 27 item 2: such a kick is never run silently; the planner flags it). */
#ifndef BK_CLI_FEET_H
#define BK_CLI_FEET_H

#include <stdio.h>

#include "bk_kick_planner.h"

typedef struct {
    int kicks;            /* kicks checked */
    int touching;         /* of them, feet touching (gap < 0) */
    int digging;          /* of them, swing sole below the floor plane beyond the tolerance */
    double worst_gap_m;   /* smallest gap over the kicks (< 0: the deepest touch), m */
    double worst_floor_m; /* lowest swing sole corner over the kicks, m */
} bk_cli_feet_stats;

/* One direction th_rad for the motion m as it runs (already mirrored for its kicking foot):
 * its region's centre and corners; one line on out per kick beyond a bound, prefixed with
 * label. Returns 0 when the direction has a region (stats updated), 1 when it has none. */
int bk_cli_feet_direction(FILE *out, const char *label, const bk_robot_model *rm,
                          const bk_motion *m, double th_rad, bk_cli_feet_stats *stats);

#endif
