/* bk_cli_feet.c - see bk_cli_feet.h. */
#include "bk_cli_feet.h"

#include <math.h>

#include "bk_swing_clearance.h"

int bk_cli_feet_direction(FILE *out, const char *label, const bk_robot_model *rm,
                          const bk_motion *m, double th_rad, bk_cli_feet_stats *st)
{
    /* the centre, then (back|forward) x (right|left) */
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    static const char *const name[5] = {"centre", "back-right", "back-left", "forward-right",
                                        "forward-left"};
    bk_kick_plan_info reg;
    int c;
    if (bk_kick_region(rm, m, (bk_real)th_rad, BK_R(0.0), &reg) != 0)
        return 1;
    for (c = 0; c < 5; ++c) {
        const double da = at[c][0] > 0 ? at[c][0] * (double)reg.forward_m : at[c][0] * (double)reg.back_m;
        const double db = at[c][1] > 0 ? at[c][1] * (double)reg.left_m : at[c][1] * (double)reg.right_m;
        const bk_vec3 ball = bk_v3(reg.kick_position.x + (bk_real)(da * cos(th_rad) - db * sin(th_rad)),
                                   reg.kick_position.y + (bk_real)(da * sin(th_rad) + db * cos(th_rad)),
                                   m->nominal_ball.z);
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info inf;
        int n = 0;
        const int f = bk_kick_plan(rm, m, ball, (bk_real)th_rad, p, &n, &inf);
        if (f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT)) {
            /* the region's own corner refused: said, not counted as checked */
            fprintf(out, "%s %+.1f deg %s: refused (%s)\n", label, th_rad * 180.0 / 3.14159265358979323846,
                    name[c], bk_kick_plan_refusal_text(inf.refusal));
            continue;
        }
        st->kicks++;
        if (inf.feet_gap_m < st->worst_gap_m)
            st->worst_gap_m = inf.feet_gap_m;
        if (inf.swing_floor_m < st->worst_floor_m)
            st->worst_floor_m = inf.swing_floor_m;
        if (f & BK_PLAN_FEET_TOUCH)
            st->touching++;
        if (f & BK_PLAN_SWING_FLOOR)
            st->digging++;
        if (f & (BK_PLAN_FEET_TOUCH | BK_PLAN_SWING_FLOOR))
            fprintf(out, "%s %+.1f deg %s ball (%.4f, %.4f): %s%.1f mm%s%s%.1f mm\n", label,
                    th_rad * 180.0 / 3.14159265358979323846, name[c], (double)ball.x, (double)ball.y,
                    (f & BK_PLAN_FEET_TOUCH) ? "feet touch by " : "feet apart by ",
                    1000.0 * fabs((double)inf.feet_gap_m),
                    (f & BK_PLAN_SWING_FLOOR) ? ", swing sole below the floor by " : ", swing sole up ",
                    "", 1000.0 * fabs((double)inf.swing_floor_m));
    }
    return 0;
}
