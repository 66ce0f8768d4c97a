/* test_kick_inside_reach.c - kick_inside's toe edge at 30-45 deg inward (issue 19).
 *
 * In SIL (docs/tuning.md "kick_inside: the body dips in the sweep") a ball toward the toe of
 * the turned foot kicks within tolerance while the leg's reach moves the planner's contact
 * target by up to about 45 mm (the ball then meets the inner side that much nearer the toe);
 * beyond, the toe's rounded end sends it 10-20 deg off. The outward edges of the file's
 * boxes stand on that: every ball on them, right foot and mirrored left, is planned with the
 * contact moved by at most BK_TEST_TOE_REACH_M. The edges are 10 mm wider than before because
 * the body dips 8.5 mm in the sweep and the run-on (the leg bent further reaches further
 * ahead); the same balls with the sweep and run-on back at the stand height (the file before)
 * move the contact about 10 mm more, beyond the bound. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
/* The contact target's largest reach move on the box edges that SIL still kicked within 10
 * deg: 42-46 mm from the middle to the forward corner of the edges of the file before the
 * dip (45 / 35 mm outward at +30 / +45 deg; SIL: 45/45 and 49/49 noisy balls within), m. */
#define BK_TEST_TOE_REACH_M 0.047
/* The kick and retraction phases (kick_inside.json) and how far the dip lowers the hip, m. */
#define KICK_PHASE 3
#define RUNON_PHASE 4
#define DIP_M 0.0085

static bk_motion g_m;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_load_file("motions/kick_inside.json", &g_m, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

/* The largest reach move of the contact target over the outward edge of the box at deg
 * (from its middle to the forward corner, every 5 mm) for foot, the ball mirrored for the
 * left foot; shipped: the file as it is, whose kicks must also keep the feet apart and the
 * sole above the floor. (Toward the back corner the wind-up is held at the leg's outward lean
 * and the ball met earlier in the sweep, another geometry: there SIL kicked within tolerance
 * with the contact moved 50-60 mm, tools/exp_region.py --probe.) */
static double toe_edge_reach(const bk_motion *m, int foot, int deg, int shipped)
{
    const double s = foot == BK_FOOT_RIGHT ? 1.0 : -1.0; /* +y inward for the right foot */
    const double th = s * deg * DEG;
    bk_kick_plan_info r, info;
    double worst = 0.0, out, a;
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &r), 0);
    out = foot == BK_FOOT_RIGHT ? (double)r.right_m : (double)r.left_m;
    for (a = 0.0; a <= (double)r.forward_m + 1e-9; a += 0.005) {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        int n = 0, f;
        const double b = -s * out; /* across the kick line, toward the toe */
        const bk_vec3 ball = bk_v3(r.kick_position.x + (bk_real)(a * cos(th) - b * sin(th)),
                                   r.kick_position.y + (bk_real)(a * sin(th) + b * cos(th)),
                                   m->nominal_ball.z);
        f = bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)th, p, &n, &info);
        if (f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT))
            fail_msg("%+d deg foot %d: the box's toe edge refused (%s)", deg, foot,
                     bk_kick_plan_refusal_text(info.refusal));
        if (shipped)
            assert_false(f & (BK_PLAN_FEET_TOUCH | BK_PLAN_SWING_FLOOR));
        if ((double)info.contact_reach_m > worst)
            worst = (double)info.contact_reach_m;
    }
    return worst;
}

static void test_toe_edge_within_the_reach_sil_kicks(void **state)
{
    int foot, deg;
    (void)state;
    for (foot = 0; foot < 2; ++foot) {
        bk_motion m = g_m;
        if (foot == BK_FOOT_LEFT)
            bk_motion_mirror(&m, &g_m);
        for (deg = 30; deg <= 45; ++deg) {
            const double w = toe_edge_reach(&m, foot, deg, 1);
            if (w > BK_TEST_TOE_REACH_M)
                fail_msg("%+d deg foot %d: contact moved %.1f mm by the reach at the toe edge", deg,
                         foot, 1000.0 * w);
        }
    }
}

/* The dip is what lets the edges out: undone (the kick's and the run-on's points raised back
 * by DIP_M relative to the hip, the standing sole at the stand height again), the same box
 * edges need the contact moved at least 8 mm further at every direction (9.6-9.7 mm with the
 * 8.5 mm dip), beyond the bound at every direction (48.9-55.5 mm). */
static void test_without_the_dip_the_toe_edge_is_out_of_reach(void **state)
{
    bk_motion m = g_m;
    int k, limb, deg, beyond = 0;
    (void)state;
    for (k = KICK_PHASE; k <= RUNON_PHASE; ++k)
        for (limb = BK_LIMB_LEFT_FOOT_POS; limb <= BK_LIMB_RIGHT_FOOT_POS; ++limb) {
            m.phases[k].p2[limb].z -= (bk_real)DIP_M;
            /* the run-on's end kept its height over the hip (-0.16 m) in the dipped file */
            if (k == KICK_PHASE || limb == BK_LIMB_LEFT_FOOT_POS)
                m.phases[k].p3[limb].z -= (bk_real)DIP_M;
        }
    /* the dip's own points: the standing sole back at the stand's -0.215 m */
    assert_true(fabs((double)m.phases[KICK_PHASE].p3[BK_LIMB_LEFT_FOOT_POS].z + 0.215) < 1e-6);
    for (deg = 30; deg <= 45; ++deg) {
        const double dipped = toe_edge_reach(&g_m, BK_FOOT_RIGHT, deg, 1);
        const double flat = toe_edge_reach(&m, BK_FOOT_RIGHT, deg, 0);
        if (flat < dipped + 0.008)
            fail_msg("%+d deg: the dip gains only %.1f mm of reach", deg, 1000.0 * (flat - dipped));
        beyond += flat > BK_TEST_TOE_REACH_M;
    }
    assert_int_equal(beyond, 16);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_toe_edge_within_the_reach_sil_kicks),
        cmocka_unit_test(test_without_the_dip_the_toe_edge_is_out_of_reach),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
