/* feet_clearance.c (make report-feet, make check-feet) - the swing foot against the standing
 * foot and the floor, every frame of the whole motion (issue 27, item 2; docs/engine.md
 * "Safety" 3): the kick runs in the engine with servos that lag (bk_test_servo), balancers on
 * and off, for directions over -90..+90 deg (the motion the planner picks) and the ball at the
 * region's centre and its four corners (bk_kick_region); each frame the soles come from the
 * COMMANDED joints (bk_fk, balancer corrections and every rule after them included), measured
 * by the planner's own definition (bk_swing_clearance_pose: the feet's gap, < 0 the depth of
 * the touch; bk_test_feet.c). Printed for each run beyond a bound (feet touching, or the swing
 * sole more than BK_TEST_FLOOR_TOL_M below the standing sole's plane in a one-leg phase), with
 * the planner-side whole-motion check of the same kick (bk_swing_clearance_check from the same
 * start pose) beside it; then per family and overall the worst touch and floor depth, and how
 * far the check and the engine differ with the balancers off (they run the same stages: 0).
 * Exit status 0 (report); with --check (make check-feet) 1 when a swing sole goes below the
 * floor plane (balancers off or on) or a family touches (balancers off) beyond what
 * tests/data/feet_known_touching.txt lists for it. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_engine.h"
#include "bk_motion_loader.h"
#include "bk_swing_clearance.h"
#include "bk_test_engine.h"
#include "bk_test_feet.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define BK_TEST_FLOOR_TOL_M 0.001  /* 1 mm: rounding of a sole that stands on the floor */

#define BK_TEST_TOUCH_ROUND_M 0.00005 /* the list's 0.1 mm rounding */
#define BK_TEST_KNOWN_PATH "tests/data/feet_known_touching.txt"

static bk_test_kicks g_k; /* the engine mirrors the authored file itself */

/* The deepest touch tests/data/feet_known_touching.txt allows family name, m (0 when it is
 * not listed: it must not touch). */
static double known_touch_m(const char *name)
{
    char line[512], fam[64];
    double mm, found = 0.0;
    FILE *f = fopen(BK_TEST_KNOWN_PATH, "r");
    if (f == NULL)
        fail_msg("cannot read %s", BK_TEST_KNOWN_PATH);
    while (fgets(line, sizeof line, f) != NULL)
        if (line[0] != '#' && sscanf(line, "%63s %lf", fam, &mm) == 2 && strcmp(fam, name) == 0)
            found = mm / 1000.0;
    fclose(f);
    return found;
}
static int g_check;       /* --check (make check-feet): fail when a kick is beyond a bound */

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

/* check-feet's verdict over the per-family worsts of report_swing_foot_clearance (balancers
 * off [0] / on [1], m). The rule over every region kick: no swing sole below the floor plane
 * (balancers off and on: the safety stage holds it, bk_swing_step_floor.h); no touch, balancers
 * off and on (issue 27 item 2: "with the balancers' corrections included"), but in the families
 * of tests/data/feet_known_touching.txt, and there no deeper than listed with the balancers off
 * (the motion as planned; their balancers-on depth is reported, not bounded). */
static void check_feet_rule(const double fam_touch[BK_TEST_KICKS][2],
                            const double fam_floor[BK_TEST_KICKS][2])
{
    int beyond = 0, i;
    for (i = 0; i < BK_TEST_KICKS; ++i) {
        const double known = known_touch_m(bk_test_kick_names[i]);
        if (fam_floor[i][0] > BK_TEST_FLOOR_TOL_M || fam_floor[i][1] > BK_TEST_FLOOR_TOL_M) {
            printf("  check-feet: %s: swing sole %.1f / %.1f mm below the floor plane (balancers off / on)\n",
                   bk_test_kick_names[i], 1000 * fam_floor[i][0], 1000 * fam_floor[i][1]);
            beyond++;
        }
        if (fam_touch[i][0] > known + BK_TEST_TOUCH_ROUND_M) {
            printf("  check-feet: %s: feet touch by %.1f mm, %s %.1f mm\n", bk_test_kick_names[i],
                   1000 * fam_touch[i][0], known > 0.0 ? "known up to" : "not a known-touching family:",
                   1000 * known);
            beyond++;
        }
        if (known == 0.0 && fam_touch[i][1] > BK_TEST_TOUCH_ROUND_M) {
            printf("  check-feet: %s: feet touch by %.1f mm with the balancers on (not a known-touching family)\n",
                   bk_test_kick_names[i], 1000 * fam_touch[i][1]);
            beyond++;
        }
    }
    if (beyond > 0)
        fail_msg("%d kick families beyond the feet rule (tests/data/feet_known_touching.txt)", beyond);
    printf("  check-feet: no swing sole below the floor plane; touches (balancers off or on) only in "
           "the known families, no deeper than listed (tests/data/feet_known_touching.txt)\n");
}

static void report_swing_foot_clearance(void **state)
{
    /* per family (bk_test_kick_names), balancers off / on: worst touch depth, worst floor
     * depth, worst touch depth the check predicted, runs; largest |engine - check| off */
    double fam_touch[BK_TEST_KICKS][2], fam_floor[BK_TEST_KICKS][2], fam_check[BK_TEST_KICKS];
    int fam_runs[BK_TEST_KICKS][2], fam_bad[BK_TEST_KICKS][2];
    double worst_touch = -1, worst_floor = -1, worst_check = -1, worst_diff = 0;
    int bad = 0, runs = 0, i;
    (void)state;
    for (i = 0; i < BK_TEST_KICKS; ++i) {
        fam_touch[i][0] = fam_touch[i][1] = fam_floor[i][0] = fam_floor[i][1] = -1;
        fam_check[i] = -1;
        fam_runs[i][0] = fam_runs[i][1] = fam_bad[i][0] = fam_bad[i][1] = 0;
    }
    for (i = 0; i < BK_TEST_FEET_REGION_KICKS; ++i) {
        bk_test_feet_kick rk;
        bk_test_feet_result res;
        int fam, bal;
        bk_test_feet_region_kick(i, &rk);
        if (rk.family < 0)
            continue; /* the other foot kicks this direction (its own runs cover it) */
        fam = rk.family;
        bal = rk.balance;
        runs++;
        bk_test_feet_run_kick(&g_k, &rk, &res);
        fam_runs[fam][bal]++;
        if (res.touch > 0.0 || res.floor_depth > BK_TEST_FLOOR_TOL_M) {
            fam_bad[fam][bal]++;
            if (bad++ < 400)
                printf("  %s foot %+.0f deg (%s), ball (%+.0f, %+.0f), balance %s: touch %.1f mm (outlines %.1f mm, "
                       "%.1f mm up, phase %d), floor depth %.1f mm (phase %d); check: touch %.1f mm (phase %d), floor depth %.1f mm (phase %d)\n",
                       rk.foot == BK_FOOT_LEFT ? "left" : "right", rk.th_rad * 180.0 / PI,
                       bk_test_kick_names[fam], rk.da, rk.db, bal ? "on" : "off",
                       1000 * res.touch, 1000 * res.overlap, 1000 * res.overlap_height,
                       res.overlap_phase, 1000 * res.floor_depth, res.floor_phase,
                       -1000 * (double)res.pred.gap_m, res.pred.gap_phase,
                       -1000 * (double)res.pred.floor_m, res.pred.floor_phase);
        }
        fam_touch[fam][bal] = fmax(fam_touch[fam][bal], res.touch);
        fam_floor[fam][bal] = fmax(fam_floor[fam][bal], res.floor_depth);
        fam_check[fam] = fmax(fam_check[fam], -(double)res.pred.gap_m);
        worst_touch = fmax(worst_touch, res.touch);
        worst_floor = fmax(worst_floor, res.floor_depth);
        worst_check = fmax(worst_check, -(double)res.pred.gap_m);
        if (!bal)
            worst_diff = fmax(worst_diff, fabs(res.touch + (double)res.pred.gap_m));
    }
    printf("  per family (touch: the feet's depth into each other, bk_swing_clearance.h; < 0: the "
           "smallest gap; floor: the swing sole's depth below the standing sole's plane):\n");
    for (i = 0; i < BK_TEST_KICKS; ++i)
        if (fam_runs[i][0] + fam_runs[i][1] > 0)
            printf("    %-14s %3d runs: balancers off: touch %6.1f mm, floor %6.1f mm, %d beyond; on: touch "
                   "%6.1f mm, floor %6.1f mm, %d beyond; check %6.1f mm\n",
                   bk_test_kick_names[i], fam_runs[i][0] + fam_runs[i][1], 1000 * fam_touch[i][0],
                   1000 * fam_floor[i][0], fam_bad[i][0], 1000 * fam_touch[i][1],
                   1000 * fam_floor[i][1], fam_bad[i][1], 1000 * fam_check[i]);
    printf("  worst: touch %.1f mm (negative: the closest gap), swing sole %.1f mm below the "
           "standing sole's plane; %d of %d runs beyond the bounds\n",
           1000 * worst_touch, 1000 * worst_floor, bad, runs);
    printf("  the planner's whole-motion check (bk_swing_clearance) of the same kicks: worst touch "
           "%.1f mm; balancers off it differs from the engine by up to %.2f mm\n",
           1000 * worst_check, 1000 * worst_diff);
    if (g_check)
        check_feet_rule(fam_touch, fam_floor);
}

int main(int argc, char **argv)
{
    g_check = argc > 1 && strcmp(argv[1], "--check") == 0;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(report_swing_foot_clearance),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
