/* test_planner.c - bk_kick_plan: the nominal ball reproduces the authored curves, a moved ball
 * moves them, 90 deg turns the kick (inner side of the foot, P2 turned), the contact
 * correction h(0) - h(theta), clamping into the box and the leg's reach, bad input, and the
 * mirrored motion (left foot) giving the mirror image. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846

/* Shaped like motions/kick_forward.json: phase 0 shifts both feet 5 cm right (and 1 cm up),
 * 1 strike out (dynamic unless only_kick), 2 kick (dynamic), 3 back to the stand pose. */
static void kick_motion(bk_motion *m, int only_kick)
{
    int i, l;
    const bk_vec3 lf = {0.0f, 0.0f, -0.215f}, rf = {0.0f, -0.10f, -0.215f};
    memset(m, 0, sizeof *m);
    strcpy(m->name, "test_kick");
    m->kicking_foot = BK_FOOT_RIGHT;
    m->nominal_ball = bk_v3(0.17f, -0.05f, -0.1925f);
    m->num_phases = 4;
    bk_balance_params_default(&m->balance);
    for (i = 0; i < 4; ++i) {
        m->phases[i].name[0] = (char)('a' + i);
        m->phases[i].duration_s = BK_R(0.4);
        m->phases[i].stand = (i == 0 || i == 3) ? BK_STAND_BOTH : BK_STAND_LEFT;
        for (l = 0; l < BK_NUM_LIMBS; ++l)
            m->phases[i].p2[l] = m->phases[i].p3[l] = bk_v3(0, 0, 0);
        m->phases[i].p2[BK_LIMB_LEFT_FOOT_POS] = m->phases[i].p3[BK_LIMB_LEFT_FOOT_POS] = lf;
        m->phases[i].p2[BK_LIMB_RIGHT_FOOT_POS] = m->phases[i].p3[BK_LIMB_RIGHT_FOOT_POS] = rf;
    }
    m->phases[1].p2[BK_LIMB_RIGHT_FOOT_POS] = m->phases[1].p3[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(-0.06f, -0.10f, -0.185f);
    m->phases[2].p3[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.10f, -0.10f, -0.20f);
    m->phases[2].p2[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.09f, -0.10f, -0.20f);
    m->phases[3].p2[BK_LIMB_LEFT_FOOT_POS] = m->phases[3].p3[BK_LIMB_LEFT_FOOT_POS] = bk_v3(0.0f, 0.05f, -0.225f);
    m->phases[3].p2[BK_LIMB_RIGHT_FOOT_POS] = m->phases[3].p3[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(0.0f, -0.05f, -0.225f);
    m->phases[2].dynamic_limbs = 1u << BK_LIMB_RIGHT_FOOT_POS;
    if (!only_kick)
        m->phases[1].dynamic_limbs = 1u << BK_LIMB_RIGHT_FOOT_POS;
}

static const bk_dynamic_point *find(const bk_dynamic_point *p, int n, int phase, int limb)
{
    int i;
    for (i = 0; i < n; ++i)
        if (p[i].phase == phase && p[i].limb == limb)
            return &p[i];
    return NULL;
}

static double d3(bk_vec3 a, bk_vec3 b)
{
    return sqrt(((double)a.x - b.x) * ((double)a.x - b.x) + ((double)a.y - b.y) * ((double)a.y - b.y) +
                ((double)a.z - b.z) * ((double)a.z - b.z));
}

/* Ankle (sole + 45.19 mm) to the leg's hip joint (0, +-0.05, 0), m. */
static double leg_extension(bk_vec3 sole, int foot)
{
    const double hy = foot == BK_FOOT_LEFT ? 0.05 : -0.05, az = (double)sole.z + 0.04519;
    return sqrt((double)sole.x * sole.x + ((double)sole.y - hy) * ((double)sole.y - hy) + az * az);
}

static void test_nominal_ball_gives_authored_curves(void **state)
{
    bk_motion m;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = -1, k;
    (void)state;
    kick_motion(&m, 0);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), p, &n), 0);
    assert_int_equal(n, 2);
    for (k = 1; k <= 2; ++k) {
        const bk_dynamic_point *dp = find(p, n, k, BK_LIMB_RIGHT_FOOT_POS);
        assert_non_null(dp);
        assert_true(d3(dp->target, m.phases[k].p3[BK_LIMB_RIGHT_FOOT_POS]) < 1e-6);
        assert_true(dp->direction_rad == BK_R(0.0));
    }
}

static void test_moved_ball_moves_targets(void **state)
{
    bk_motion m;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0;
    const bk_vec3 ball = {0.15f, -0.045f, -0.19f}; /* 2 cm closer, 5 mm further in */
    const bk_dynamic_point *dp;
    (void)state;
    kick_motion(&m, 0);
    assert_int_equal(bk_kick_plan(&m, ball, BK_R(0.0), p, &n), 0);
    dp = find(p, n, 2, BK_LIMB_RIGHT_FOOT_POS);
    assert_non_null(dp);
    assert_true(fabs((double)dp->target.x - 0.08) < 1e-6);
    assert_true(fabs((double)dp->target.y + 0.095) < 1e-6);
    assert_true(dp->target.z == m.phases[2].p3[BK_LIMB_RIGHT_FOOT_POS].z); /* z as authored */
}

static void test_side_kick_90_deg(void **state)
{
    /* Right foot kicking to the left: the inner side (38 mm) meets the ball instead of the toe
     * (114 mm), so the foot ends 76 mm further along +y than the rotated authored offset. */
    bk_motion m;
    bk_trajectory tr;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0;
    const bk_vec3 ball = {0.115f, -0.05f, -0.1925f}; /* 5.5 cm behind the nominal ball */
    const bk_dynamic_point *dp;
    bk_vec3 arm;
    (void)state;
    kick_motion(&m, 1);
    assert_int_equal(bk_kick_plan(&m, ball, (bk_real)(PI / 2), p, &n), 0);
    assert_int_equal(n, 1);
    dp = &p[0];
    /* Ball in the kick phase's frame: (0.115, -0.10). Authored offset (-0.07, 0) turned 90 deg
     * -> (0, -0.07), plus 0.076 along +y -> (0, 0.006). */
    assert_true(fabs((double)dp->target.x - 0.115) < 1e-5);
    assert_true(fabs((double)dp->target.y - (-0.10 + 0.006)) < 1e-5);
    /* The inner edge passes the ball centre by 44 mm, as the toe did at 0 deg (114 - 70). */
    assert_true(fabs(((double)dp->target.y + 0.038) - (-0.10) - 0.044) < 1e-5);
    assert_true(fabs((double)dp->direction_rad - PI / 2) < 1e-6);
    /* Applied, the foot ends the kick moving along +y (P2 turned about P3). */
    assert_int_equal(bk_trajectory_init(&tr, &m, m.phases[3].p3), 0);
    assert_int_equal(bk_trajectory_apply_dynamic_point(&tr, dp), 0);
    arm = bk_v3_sub(tr.p3[2][BK_LIMB_RIGHT_FOOT_POS], tr.p2[2][BK_LIMB_RIGHT_FOOT_POS]);
    assert_true(fabs((double)arm.x) < 1e-6 && fabs((double)arm.y - 0.01) < 1e-6);
}

static void test_contact_distance_is_kept_for_any_direction(void **state)
{
    /* For directions the leg can serve without clamping, the outline's reach along d past the
     * ball centre stays what it is at 0 deg: h(theta) + (target - ball) . d = const. */
    const double front = 0.114, back = 0.048, inner = 0.038, outer = 0.048;
    /* For each direction, search balls (1 mm grid) the leg can serve without any clamp; one
     * must exist, and there the contact distance is kept. The search is needed because the
     * lateral room of the kicking foot is small (the roll range and the gap to the standing
     * foot leave about 2.4 cm), so each direction has its own ball region. */
    const double thetas[] = {-0.6, -0.3, -0.1, 0.0, 0.1, 0.3, 0.6, 1.0, 1.5707963};
    bk_motion m;
    size_t i;
    (void)state;
    kick_motion(&m, 1);
    for (i = 0; i < sizeof thetas / sizeof thetas[0]; ++i) {
        const double th = thetas[i], dx = cos(th), dy = sin(th);
        const double h = (dx >= 0 ? front * dx : -back * dx) + (dy >= 0 ? inner * dy : -outer * dy);
        int found = 0, bx, by;
        for (bx = 110; bx <= 210 && !found; bx += 1)
            for (by = -100; by <= 0 && !found; by += 1) {
                bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
                int n = 0;
                const bk_vec3 ball = {(bk_real)(bx * 1e-3), (bk_real)(by * 1e-3), -0.1925f};
                double reach;
                if (bk_kick_plan(&m, ball, (bk_real)th, p, &n) != 0)
                    continue;
                /* The ball in the kick phase's frame is 5 cm further right (the mass shift). */
                reach = h + ((double)p[0].target.x - (double)ball.x) * dx +
                        ((double)p[0].target.y - ((double)ball.y - 0.05)) * dy;
                assert_true(fabs(reach - (0.114 - 0.07)) < 1e-5);
                found = 1;
            }
        if (!found)
            fail_msg("no ball the leg can serve for direction %g rad", th);
    }
}

static void test_far_ball_is_clamped_and_reachable(void **state)
{
    bk_motion m;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    int n = 0, nq = 0, i;
    const bk_vec3 far = {1.0f, -0.6f, -0.19f};
    const bk_vec3 corner = {0.17f + 0.04f, -0.05f - 0.05f, -0.19f}; /* box: forward 4, outward 5 cm */
    const bk_real dirs[] = {BK_R(0.0), BK_R(1.5707963), BK_R(-1.0), BK_R(3.0)};
    size_t d;
    (void)state;
    kick_motion(&m, 0);
    assert_true(bk_kick_plan(&m, far, BK_R(0.0), p, &n) & BK_PLAN_BALL_CLAMPED);
    assert_true(bk_kick_plan(&m, corner, BK_R(0.0), q, &nq) & BK_PLAN_BALL_CLAMPED); /* reach */
    assert_int_equal(n, nq);
    for (i = 0; i < n; ++i)
        assert_true(d3(p[i].target, q[i].target) < 1e-7);
    for (d = 0; d < sizeof dirs / sizeof dirs[0]; ++d) {
        int flags = bk_kick_plan(&m, far, dirs[d], p, &n);
        assert_true(flags & BK_PLAN_BALL_CLAMPED);
        assert_false(flags & BK_PLAN_BAD_INPUT);
        for (i = 0; i < n; ++i) {
            assert_true(leg_extension(p[i].target, BK_FOOT_RIGHT) <= 0.1979 + 1e-6);
            /* 8.6 cm right of the standing left foot (y = 0 in these phases) at least. */
            assert_true((double)p[i].target.y <= -0.086 + 1e-6);
        }
    }
    /* Inward (towards the standing foot): the gap clamp keeps the feet apart. */
    assert_true(bk_kick_plan(&m, bk_v3(0.17f, 0.0f, -0.19f), BK_R(0.0), p, &n) & BK_PLAN_BALL_CLAMPED);
    for (i = 0; i < n; ++i)
        assert_true((double)p[i].target.y <= -0.086 + 1e-6);
}

static void test_shortened_wind_up_is_not_a_ball_clamp(void **state)
{
    /* A slightly turned kick: the strike-out point, 24 cm behind the ball along d, leaves the
     * leg's roll range and is shortened (SWING), while the contact target is met exactly. */
    bk_motion full, kick_only;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    int n = 0, nq = 0;
    const bk_vec3 ball = {0.15f, -0.05f, -0.1925f};
    (void)state;
    kick_motion(&full, 0);
    kick_motion(&kick_only, 1);
    assert_int_equal(bk_kick_plan(&full, ball, BK_R(0.1), p, &n), BK_PLAN_SWING_CLAMPED);
    assert_int_equal(bk_kick_plan(&kick_only, ball, BK_R(0.1), q, &nq), 0);
    assert_int_equal(n, 2);
    assert_true(d3(p[1].target, q[0].target) < 1e-7);
    assert_true(leg_extension(p[0].target, BK_FOOT_RIGHT) <= 0.1979 + 1e-6);
    /* |dy| <= tan(0.369) |dz| of the hip-to-ankle line: the flat foot's roll stays in range. */
    assert_true(fabs((double)p[0].target.y + 0.05) <= 0.3868 * fabs((double)p[0].target.z + 0.04519) + 1e-6);
}

static void test_bad_input(void **state)
{
    bk_motion m;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 7, i;
    (void)state;
    kick_motion(&m, 0);
    assert_int_equal(bk_kick_plan(&m, bk_v3((bk_real)NAN, 0, 0), BK_R(0.0), p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(n, 0);
    n = 7;
    assert_int_equal(bk_kick_plan(&m, bk_v3(0.1f, 0.0f, (bk_real)INFINITY), BK_R(0.0), p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(n, 0);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, (bk_real)NAN, p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, (bk_real)-INFINITY, p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan(NULL, m.nominal_ball, BK_R(0.0), p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), NULL, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), p, NULL), BK_PLAN_BAD_INPUT);
    m.phases[1].duration_s = BK_R(-1.0); /* invalid motion */
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(n, 0);
    /* More dynamic curves than points fit: refused whole. */
    kick_motion(&m, 0);
    m.num_phases = BK_MAX_PHASES;
    for (i = 4; i < BK_MAX_PHASES; ++i)
        m.phases[i] = m.phases[1];
    for (i = 0; i < BK_MAX_PHASES; ++i) {
        m.phases[i].name[0] = (char)('a' + i);
        m.phases[i].dynamic_limbs = (1u << BK_LIMB_RIGHT_FOOT_POS) | (1u << BK_LIMB_LEFT_HAND_POS);
    }
    assert_int_equal(bk_motion_valid(&m), 1);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), p, &n), BK_PLAN_BAD_INPUT);
    assert_int_equal(n, 0);
}

static void test_mirrored_motion_kicks_with_the_left_foot(void **state)
{
    bk_motion m, w;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    const bk_vec3 balls[] = {{0.17f, -0.05f, -0.19f}, {0.14f, -0.07f, -0.19f}, {0.3f, 0.2f, -0.19f}};
    const double dirs[] = {0.0, 0.4, -0.7, 1.5707963};
    size_t b, d;
    (void)state;
    kick_motion(&m, 0);
    bk_motion_mirror(&w, &m);
    for (b = 0; b < 3; ++b)
        for (d = 0; d < 4; ++d) {
            int n = 0, nq = 0, i;
            const bk_vec3 mb = {balls[b].x, -balls[b].y, balls[b].z};
            const int f1 = bk_kick_plan(&m, balls[b], (bk_real)dirs[d], p, &n);
            const int f2 = bk_kick_plan(&w, mb, (bk_real)-dirs[d], q, &nq);
            assert_int_equal(f1, f2);
            assert_int_equal(n, nq);
            for (i = 0; i < n; ++i) {
                assert_int_equal(q[i].phase, p[i].phase);
                assert_int_equal(q[i].limb, BK_LIMB_LEFT_FOOT_POS);
                assert_true(fabs((double)q[i].target.x - p[i].target.x) < 1e-6);
                assert_true(fabs((double)q[i].target.y + p[i].target.y) < 1e-6);
                assert_true(q[i].target.z == p[i].target.z);
                assert_true(fabs((double)q[i].direction_rad + p[i].direction_rad) < 1e-6);
            }
        }
}

static void test_kick_forward_file(void **state)
{
    bk_motion m, w;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    char err[256];
    int n = 0, i;
    (void)state;
    if (bk_motion_load_file("motions/kick_forward.json", &m, err, sizeof err) != 0)
        fail_msg("%s", err);
    assert_int_equal(bk_kick_plan(&m, m.nominal_ball, BK_R(0.0), p, &n), 0);
    assert_int_equal(n, 2); /* strike out and kick */
    for (i = 0; i < n; ++i) {
        assert_true(d3(p[i].target, m.phases[p[i].phase].p3[p[i].limb]) < 1e-6);
        assert_true(leg_extension(p[i].target, BK_FOOT_RIGHT) < 0.1979);
    }
    bk_motion_mirror(&w, &m);
    assert_int_equal(bk_kick_plan(&w, w.nominal_ball, BK_R(0.0), p, &n), 0);
    assert_int_equal(p[0].limb, BK_LIMB_LEFT_FOOT_POS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_nominal_ball_gives_authored_curves),
        cmocka_unit_test(test_moved_ball_moves_targets),
        cmocka_unit_test(test_side_kick_90_deg),
        cmocka_unit_test(test_contact_distance_is_kept_for_any_direction),
        cmocka_unit_test(test_far_ball_is_clamped_and_reachable),
        cmocka_unit_test(test_shortened_wind_up_is_not_a_ball_clamp),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_mirrored_motion_kicks_with_the_left_foot),
        cmocka_unit_test(test_kick_forward_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
