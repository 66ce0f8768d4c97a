/* test_swing_clear.c - the feet rule (bk_swing_clear.h, issue 27 item 2): the swing sole's
 * target moves away from the standing foot where the feet come within the band, faded in and
 * out at a bounded rate; and over the region kicks (directions -90..+90 deg, the region's
 * centre and corners, both feet, balancers off and on) the engine's commanded feet touch less
 * than without it (with the rule compiled out, -DBK_SWING_CLEAR_OFF, kick_long's bound below
 * fails: 2.2 mm). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_swing_clear.h"
#include "bk_swing_clearance.h"
#include "bk_test_feet.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define DT 0.02f

static double gap_of(int sw, const bk_pose soles[2])
{
    bk_swing_clearance_sample s;
    bk_swing_clearance_pose(&bk_robot_nao_v5, sw, &soles[sw], &soles[1 - sw], 0.0f, &s);
    return s.gap_m;
}

/* The left foot stands; the right swing sole 25 mm up, its outline over the standing one's by
 * overlap_m sideways. */
static void touching_soles(double overlap_m, bk_pose soles[2])
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    memset(soles, 0, 2 * sizeof soles[0]);
    soles[BK_FOOT_LEFT].rot = soles[BK_FOOT_RIGHT].rot = bk_m3_from_rpy(bk_v3(0.0f, 0.0f, 0.0f));
    soles[BK_FOOT_LEFT].pos = bk_v3(0.0f, 0.05f, -0.23f);
    soles[BK_FOOT_RIGHT].pos =
        bk_v3(0.0f, (bk_real)(0.05 - rm->sole_inner - rm->sole_inner + overlap_m), -0.205f);
}

static void test_fade_is_continuous_and_ends_at_the_margin(void **state)
{
    const double b = BK_SWING_CLEAR_BAND_M;
    double g, last = -1.0;
    (void)state;
    assert_float_equal(bk_swing_clear_target((bk_real)b), b, 1e-6);
    assert_float_equal(bk_swing_clear_target((bk_real)-b), 0.0, 1e-6);
    assert_float_equal(bk_swing_clear_target(-0.05f), 0.0, 1e-6);
    assert_float_equal(bk_swing_clear_target(0.03f), 0.03, 1e-6);
    for (g = -2 * b; g <= 2 * b; g += 0.0001) {
        const double t = bk_swing_clear_target((bk_real)g);
        assert_true(t >= g - 1e-6);     /* never asks the feet closer */
        assert_true(t >= -1e-6);        /* a touch is always asked out of it */
        assert_true(t >= last - 1e-6);  /* monotone */
        if (last >= 0.0)
            assert_true(t - last <= 0.0001 + 1e-6); /* slope <= 1: no jump */
        last = t;
    }
}

static void test_touching_target_moves_away_at_the_rate(void **state)
{
    bk_swing_clear c;
    bk_pose soles[2];
    double last_y = 0.0, g0;
    int k, moved = 0;
    (void)state;
    bk_swing_clear_reset(&c);
    touching_soles(0.006, soles);
    g0 = gap_of(BK_FOOT_RIGHT, soles);
    assert_true(g0 < -0.005); /* 6 mm into each other (the largest shift, 10 mm, clears it) */
    for (k = 0; k < 40; ++k) {
        {
            bk_pose f[2] = {soles[0], soles[1]};
            const int acted = bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, f);
            const double dy = (double)f[BK_FOOT_RIGHT].pos.y - soles[BK_FOOT_RIGHT].pos.y;
            moved |= acted;
            /* sideways, away from the standing foot (to the right), never up or forward */
            assert_true(dy <= 1e-7);
            assert_float_equal(f[BK_FOOT_RIGHT].pos.z, soles[BK_FOOT_RIGHT].pos.z, 1e-7);
            assert_float_equal(f[BK_FOOT_RIGHT].pos.x, soles[BK_FOOT_RIGHT].pos.x, 1e-6);
            /* the standing sole is never moved */
            assert_memory_equal(&f[BK_FOOT_LEFT], &soles[BK_FOOT_LEFT], sizeof f[0]);
            /* at most the rate a frame */
            assert_true(fabs(dy - last_y) <= BK_SWING_CLEAR_RATE_M_S * DT + 1e-6);
            last_y = dy;
            if (k == 39)
                /* settled: the feet apart by the fade's target of a touch (>= 0) */
                assert_true(gap_of(BK_FOOT_RIGHT, f) >= 0.0);
        }
    }
    assert_true(moved);
    /* double support: the held shift falls at the release rate to 0 */
    for (k = 0; k < 40; ++k) {
        bk_pose f[2] = {soles[0], soles[1]};
        const int acted = bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_BOTH, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, f);
        const double dy = (double)f[BK_FOOT_RIGHT].pos.y - soles[BK_FOOT_RIGHT].pos.y;
        assert_true(fabs(dy - last_y) <= BK_SWING_CLEAR_RELEASE_M_S * DT + 1e-6);
        last_y = dy;
        if (!acted)
            assert_memory_equal(f, soles, sizeof f);
    }
    assert_float_equal(last_y, 0.0, 1e-9);
    assert_int_equal(c.foot, -1);
}

/* In the contact phase (to_contact_s 0) and, by default (BK_SWING_CLEAR_BEFORE_CONTACT 0),
 * before it, nothing is wanted: the targets stay as they are. */
static void test_contact_phase_wants_nothing(void **state)
{
    bk_swing_clear c;
    bk_pose soles[2];
    int k;
    (void)state;
    bk_swing_clear_reset(&c);
    touching_soles(0.012, soles);
    for (k = 0; k < 20; ++k) {
        bk_pose f[2] = {soles[0], soles[1]};
        assert_int_equal(bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, 0.0f, DT, f), 0);
        assert_memory_equal(f, soles, sizeof f);
#if !BK_SWING_CLEAR_BEFORE_CONTACT
        assert_int_equal(bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, 0.3f, DT, f), 0);
        assert_memory_equal(f, soles, sizeof f);
#endif
    }
}

static void test_apart_feet_are_untouched_and_bad_input(void **state)
{
    bk_swing_clear c;
    bk_pose soles[2], f[2];
    (void)state;
    bk_swing_clear_reset(&c);
    touching_soles(-0.04, soles); /* 40 mm apart: beyond the band */
    assert_true(gap_of(BK_FOOT_RIGHT, soles) > BK_SWING_CLEAR_BAND_M);
    memcpy(f, soles, sizeof f);
    assert_int_equal(bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, f), 0);
    assert_memory_equal(f, soles, sizeof f);
    assert_int_equal(bk_swing_clear_apply(NULL, &bk_robot_nao_v5, BK_STAND_LEFT, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, f), 0);
    assert_int_equal(bk_swing_clear_apply(&c, NULL, BK_STAND_LEFT, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, f), 0);
    assert_int_equal(bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, 1.0f, 0.0f, f), 0);
    assert_int_equal(bk_swing_clear_apply(&c, &bk_robot_nao_v5, BK_STAND_LEFT, 2, BK_SWING_CLEAR_NO_CONTACT_S, DT, NULL), 0);
    assert_memory_equal(f, soles, sizeof f);
    assert_int_equal(bk_swing_clear_holds(NULL, BK_FOOT_RIGHT, 0), 0);
}

/* The region kicks in the engine (bench/feet_clearance.c's runs): per family the deepest touch,
 * balancers off and on, within what the rule reaches (kick_diag and kick_wide, 7.8 / 17.2 and
 * 40.9 / 54.3 mm, are no longer the planner's: the other foot kicks their band, issue 27 item 2;
 * measured on h27 after merging main 37241e3: balancers off kick_long 1.1 mm, on 0.3; without
 * the rule the same but kick_long 2.2 / 1.8: the rule acts after the contact only,
 * BK_SWING_CLEAR_BEFORE_CONTACT; kick_forward no longer serves these 16 directions; kick_side
 * at 75 deg since it serves 74.5-90, h19w: 0.3 off in the lift, clear on; 2.6 / 2.1 before its
 * wind-up's P2 moved 5 mm out and 1.5 cm up; clear, off and on, since its lift went 1 cm higher,
 * h27w). kick_long since the planner's step 9a
 * (bk_kick_contact_clear.h, h27l): clear balancers off (2.0 mm apart; 1.5 mm deep with this rule
 * compiled out, 1.1 with step 9a compiled out); balancers on 0.2 mm apart since step 9a moves on
 * toward 5 mm (0.3 mm deep at the +-30 deg forward-inward corner with 2 mm). */
static void test_region_kicks_touch_less(void **state)
{
    static const struct {
        const char *name;
        double off_mm, on_mm;
    } bound[] = {{"kick_forward", 8.85, 19.05}, {"kick_long", 0.0, 0.0}, {"kick_side", 0.0, 0.0}};
    static bk_test_kicks k;
    double worst[BK_TEST_KICKS][2];
    char err[256];
    int i, j;
    (void)state;
    if (bk_test_kicks_load(&k, err, sizeof err) != 0)
        fail_msg("%s", err);
    for (i = 0; i < BK_TEST_KICKS; ++i)
        worst[i][0] = worst[i][1] = -1.0;
    for (i = 0; i < BK_TEST_FEET_REGION_KICKS; ++i) {
        bk_test_feet_kick rk;
        bk_test_feet_result res;
        bk_test_feet_region_kick(i, &rk);
        if (rk.family < 0)
            continue; /* the other foot kicks this direction */
        bk_test_feet_run_kick(&k, &rk, &res);
        if (res.refusal == 0 && res.touch > worst[rk.family][rk.balance])
            worst[rk.family][rk.balance] = res.touch;
    }
    for (j = 0; j < (int)(sizeof bound / sizeof bound[0]); ++j)
        for (i = 0; i < BK_TEST_KICKS; ++i)
            if (strcmp(bk_test_kick_names[i], bound[j].name) == 0 && worst[i][0] > -1.0) {
                printf("  %-13s touch %5.1f mm balancers off (bound %.2f), %5.1f mm on (bound %.2f)\n",
                       bound[j].name, 1000 * worst[i][0], bound[j].off_mm, 1000 * worst[i][1], bound[j].on_mm);
                assert_true(1000 * worst[i][0] <= bound[j].off_mm);
                assert_true(1000 * worst[i][1] <= bound[j].on_mm);
            }
}

/* kick_side at the near end of its band, where its turn toes-in (15.5 deg at 74.5 deg) brings the
 * lifting sole nearest the standing foot: every 0.05 deg of 74.55-75 deg outward, every 0.25 up to
 * 76 (the region kicks above and check-feet sample 75 and every 5 deg), the ball at the region's centre
 * and its four corners, both feet, balancers off and on: the feet never touch (h27w: with the lift
 * 4.5 cm up they touched by up to 1.0 mm at 74.55 deg, with 5.3 cm by up to 0.3 mm; 5.5 cm: the
 * closest gap 0.05 mm, the wind-up at 74.55 deg, where the planner's outward move is at its 40 mm). */
static void test_side_kick_band_edge_clear(void **state)
{
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    static bk_test_kicks k;
    double worst = -1.0, worst_deg = 0.0;
    char err[256];
    int i, c, foot, bal, runs = 0, worst_phase = -1, worst_bal = 0;
    (void)state;
    if (bk_test_kicks_load(&k, err, sizeof err) != 0)
        fail_msg("%s", err);
    for (i = 0; i <= 13; ++i) /* 74.55 .. 75 every 0.05 deg, then 75.25 .. 76 every 0.25 */
        for (foot = 0; foot < 2; ++foot)
            for (c = 0; c < 5; ++c)
                for (bal = 0; bal < 2; ++bal) {
                    const double deg = i < 10 ? 74.55 + 0.05 * i : 75.0 + 0.25 * (i - 9);
                    const double th = (foot == BK_FOOT_RIGHT ? -deg : deg) * PI / 180.0;
                    const int fam = bk_test_kicks_choice(foot, th);
                    bk_test_feet_result res;
                    assert_true(fam >= 0);
                    assert_string_equal(bk_test_kick_names[fam], "kick_side");
                    bk_test_feet_run(&k.m[fam][k.authored_foot[fam]], foot, th, at[c][0], at[c][1], bal, &res);
                    assert_int_equal(res.refusal, 0);
                    runs++;
                    if (res.touch > worst) {
                        worst = res.touch;
                        worst_deg = deg;
                        worst_phase = res.overlap_phase;
                        worst_bal = bal;
                    }
                }
    printf("  kick_side 74.55-76 deg, %d runs: closest gap %.2f mm (at %.2f deg, phase %d, balancers %s)\n", runs,
           -1000 * worst, worst_deg, worst_phase, worst_bal ? "on" : "off");
    assert_true(worst < 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fade_is_continuous_and_ends_at_the_margin),
        cmocka_unit_test(test_touching_target_moves_away_at_the_rate),
        cmocka_unit_test(test_contact_phase_wants_nothing),
        cmocka_unit_test(test_apart_feet_are_untouched_and_bad_input),
        cmocka_unit_test(test_region_kicks_touch_less),
        cmocka_unit_test(test_side_kick_band_edge_clear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
