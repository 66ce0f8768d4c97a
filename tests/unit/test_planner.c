/* test_planner.c - bk_kick_plan on motions/kick_forward.json: the nominal ball and 0 deg give
 * the authored curves; a turned kick turns the FOOT (its yaw over the ground, through the
 * shared HipYawPitch, equals the direction at contact, checked with the real IK and FK);
 * the region and its refusal reasons; the clamp flags only with an amount; the ball clearance
 * of wind-ups; bad input; the mirrored motion planning the mirror image. And
 * motions/kick_inside.json, the inside-of-foot kick for inward directions: the motion choice
 * by foot, its striking face (the inner side looks along the target), its region and the
 * side-kick refusals (turned too far out; the standing foot in the way). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_kinematics.h"
#include "bk_motion_loader.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

static bk_motion g_kick, g_left, g_inside, g_inside_left, g_cross, g_cross_left;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_load_file("motions/kick_forward.json", &g_kick, err, sizeof err) != 0)
        fail_msg("%s", err);
    bk_motion_mirror(&g_left, &g_kick);
    if (bk_motion_load_file("motions/kick_inside.json", &g_inside, err, sizeof err) != 0)
        fail_msg("%s", err);
    bk_motion_mirror(&g_inside_left, &g_inside);
    if (bk_motion_load_file("motions/kick_cross.json", &g_cross, err, sizeof err) != 0)
        fail_msg("%s", err);
    bk_motion_mirror(&g_cross_left, &g_cross);
    return 0;
}

static const bk_dynamic_point *find(const bk_dynamic_point *p, int n, int phase, int limb)
{
    int i;
    for (i = 0; i < n; ++i)
        if (p[i].phase == phase && p[i].limb == limb)
            return &p[i];
    return NULL;
}

static int plan(const bk_motion *m, bk_vec3 ball, double dir, bk_dynamic_point *p, int *n,
                bk_kick_plan_info *info)
{
    return bk_kick_plan(&bk_robot_nao_v5, m, ball, (bk_real)dir, p, n, info);
}

/* The region's centre for a direction (planned from the nominal ball). */
static bk_vec3 kick_position(const bk_motion *m, double dir)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n;
    (void)plan(m, m->nominal_ball, dir, p, &n, &info);
    return bk_v3(info.kick_position.x, info.kick_position.y, m->nominal_ball.z);
}

static void test_straight_kick_is_the_authored_kick(void **state)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = -1, i;
    (void)state;
    assert_int_equal(plan(&g_kick, g_kick.nominal_ball, 0.0, p, &n, &info), 0);
    assert_int_equal(info.refusal, BK_PLAN_OK);
    assert_true(n > 0);
    for (i = 0; i < n; ++i) {
        const bk_vec3 a = g_kick.phases[p[i].phase].p3[p[i].limb];
        assert_true(fabs((double)(p[i].target.x - a.x)) < 1e-5);
        assert_true(fabs((double)(p[i].target.y - a.y)) < 1e-5);
        assert_true(fabs((double)(p[i].target.z - a.z)) < 1e-5);
        assert_true(fabs((double)p[i].direction_rad) < 1e-6);
    }
    assert_true(fabs((double)(info.kick_position.x - g_kick.nominal_ball.x)) < 1e-5);
    assert_true(fabs((double)(info.kick_position.y - g_kick.nominal_ball.y)) < 1e-5);
    assert_true(info.contact_reach_m == 0 && info.swing_clamp_m == 0);
}

static void test_moved_ball_moves_the_kick(void **state)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    int n, nq, k;
    (void)state;
    assert_int_equal(plan(&g_kick, g_kick.nominal_ball, 0.0, p, &n, NULL), 0);
    assert_int_equal(plan(&g_kick, bk_v3(0.16f, -0.06f, -0.1925f), 0.0, q, &nq, NULL) & ~BK_PLAN_SWING_CLAMPED, 0);
    for (k = 0; k < g_kick.num_phases; ++k) {
        const bk_dynamic_point *a = find(p, n, k, BK_LIMB_RIGHT_FOOT_POS);
        const bk_dynamic_point *b = find(q, nq, k, BK_LIMB_RIGHT_FOOT_POS);
        if (a == NULL || k != 3)
            continue; /* the contact (kick) phase; the wind-up may be shortened by the lean */
        assert_non_null(b);
        assert_true(fabs((double)(b->target.x - a->target.x) + 0.01) < 2e-3);
        assert_true(fabs((double)(b->target.y - a->target.y) + 0.01) < 2e-3);
    }
}

/* The kicking sole's yaw over the ground at the contact pose (torso yaw = -s), from the IK's
 * joints and the FK: the direction the flat toe faces when it meets the ball. */
static double contact_foot_yaw(const bk_motion *m, const bk_dynamic_point *p, int n, int kf)
{
    const int sf = kf == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    const int kpos = kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    const int krot = kf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    const int srot = sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_ROT : BK_LIMB_RIGHT_FOOT_ROT;
    const int spos = sf == BK_FOOT_LEFT ? BK_LIMB_LEFT_FOOT_POS : BK_LIMB_RIGHT_FOOT_POS;
    int c = -1, k;
    bk_pose soles[2];
    bk_real q[BK_NUM_JOINTS] = {0};
    bk_fk_result fk;
    bk_ik_report rep;
    double ks, ss;
    for (k = 0; k < m->num_phases; ++k)
        if ((m->phases[k].dynamic_limbs >> kpos) & 1)
            c = k;
    assert_true(c >= 0);
    soles[kf].pos = find(p, n, c, kpos)->target;
    soles[kf].rot = bk_m3_from_rpy(find(p, n, c, krot)->target);
    soles[sf].pos = m->phases[c].p3[spos];
    soles[sf].rot = bk_m3_from_rpy(find(p, n, c, srot)->target);
    assert_int_equal(bk_leg_ik(&bk_robot_nao_v5, &soles[BK_FOOT_LEFT], &soles[BK_FOOT_RIGHT], sf, q, &rep), 0);
    assert_true(fabs((double)rep.yaw_residual_rad) < 2e-3); /* step 8: the yaw is exact */
    assert_int_equal(bk_fk(&bk_robot_nao_v5, q, &fk), 0);
    ks = atan2((double)fk.sole[kf].rot.m[1][0], (double)fk.sole[kf].rot.m[0][0]);
    ss = atan2((double)fk.sole[sf].rot.m[1][0], (double)fk.sole[sf].rot.m[0][0]);
    return ks - ss; /* the standing sole is the ground's yaw reference */
}

static void test_turned_kick_turns_the_foot(void **state)
{
    static const double dirs[] = {-90, -75, -60, -45, -30, -15, 5, 10, 15};
    int d;
    (void)state;
    for (d = 0; d < (int)(sizeof dirs / sizeof dirs[0]); ++d) {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info;
        int n, flags;
        const double th = dirs[d] * DEG;
        const bk_vec3 b = kick_position(&g_kick, th);
        flags = plan(&g_kick, b, th, p, &n, &info);
        assert_int_equal(flags & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT), 0);
        /* The foot faces the target over the ground, within 0.5 deg. */
        printf("  %+.0f deg: foot yaw over the ground %.2f deg, stand yaw %.2f deg, kick position (%.3f, %.3f)\n",
               dirs[d], contact_foot_yaw(&g_kick, p, n, BK_FOOT_RIGHT) / DEG,
               (double)info.stand_yaw_rad / DEG, (double)b.x, (double)b.y);
        assert_true(fabs(contact_foot_yaw(&g_kick, p, n, BK_FOOT_RIGHT) - th) < 0.5 * DEG);
        /* The standing foot turns the other way, about a third of the direction (HipYawPitch). */
        assert_true(info.stand_yaw_rad * th < 0);
        assert_true(fabs((double)info.stand_yaw_rad) > 0.2 * fabs(th) &&
                    fabs((double)info.stand_yaw_rad) < 0.5 * fabs(th));
        /* P2 of the kicking foot turns with the leg: direction = foot yaw in the torso. */
        {
            const bk_dynamic_point *rot = find(p, n, 3, BK_LIMB_RIGHT_FOOT_ROT);
            const bk_dynamic_point *pos = find(p, n, 3, BK_LIMB_RIGHT_FOOT_POS);
            assert_non_null(rot);
            assert_non_null(pos);
            assert_true(fabs((double)(pos->direction_rad - (th + info.stand_yaw_rad))) < 1e-5);
        }
    }
}

static void test_region_refusal_reasons(void **state)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = 7;
    const bk_vec3 c = kick_position(&g_kick, 0.0);
    (void)state;
    /* The cases: behind the robot, on the toe. */
    assert_int_equal(plan(&g_kick, bk_v3(-0.10f, -0.05f, -0.19f), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_BEHIND);
    assert_int_equal(n, 0);
    assert_int_equal(plan(&g_kick, bk_v3(0.10f, -0.05f, -0.19f), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_CLOSE);
    /* Too far ahead, too far to either side. */
    assert_int_equal(plan(&g_kick, bk_v3(c.x + 0.03f, c.y, c.z), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
    assert_int_equal(plan(&g_kick, bk_v3(0.9f, -0.6f, -0.19f), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
    assert_int_equal(plan(&g_kick, bk_v3(c.x, c.y + 0.03f, c.z), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_SIDEWAYS);
    assert_int_equal(plan(&g_kick, bk_v3(c.x, c.y - 0.03f, c.z), 0.0, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_SIDEWAYS);
    /* The box edges themselves are inside. */
    assert_false(plan(&g_kick, bk_v3(c.x + 0.014f, c.y + 0.019f, c.z), 0.0, p, &n, &info) & BK_PLAN_REFUSED);
    assert_false(plan(&g_kick, bk_v3(c.x - 0.019f, c.y - 0.019f, c.z), 0.0, p, &n, &info) & BK_PLAN_REFUSED);
    /* The right foot's toe cannot turn far inward: its foot would hit the standing foot. */
    {
        const bk_vec3 b = kick_position(&g_kick, 45 * DEG);
        assert_int_equal(plan(&g_kick, b, 45 * DEG, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_DIRECTION);
    }
    assert_string_equal(bk_kick_plan_refusal_text(BK_PLAN_REFUSE_BEHIND), "ball behind the robot");
    assert_string_equal(bk_kick_plan_refusal_text(BK_PLAN_OK), "ok");
}

static void test_region_is_per_direction(void **state)
{
    /* A ball at one direction's kick position is refused for a direction far from it: the
     * region moves with the direction (the kick turns about the kicking hip). */
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n;
    const bk_vec3 b90 = kick_position(&g_kick, -90 * DEG);
    (void)state;
    assert_false(plan(&g_kick, b90, -90 * DEG, p, &n, &info) & BK_PLAN_REFUSED);
    assert_true(plan(&g_kick, b90, 0.0, p, &n, &info) & BK_PLAN_REFUSED);
    assert_true(plan(&g_kick, g_kick.nominal_ball, -90 * DEG, p, &n, &info) & BK_PLAN_REFUSED);
    /* The -90 deg kick position is to the right of the kicking foot, the 0 deg one ahead. */
    assert_true(b90.y < g_kick.nominal_ball.y - 0.08f);
}

static void test_clamp_flags_carry_amounts(void **state)
{
    /* Every accepted ball over the 0 deg box: a flag only with an amount above 1 mm, an amount
     * only with its flag. */
    const bk_vec3 c = kick_position(&g_kick, 0.0);
    int ix, iy, flagged = 0;
    (void)state;
    for (ix = -2; ix <= 1; ++ix)
        for (iy = -2; iy <= 2; ++iy) {
            bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
            bk_kick_plan_info info;
            int n;
            const bk_vec3 b = bk_v3(c.x + 0.009f * (float)ix, c.y + 0.009f * (float)iy, c.z);
            const int f = plan(&g_kick, b, 0.0, p, &n, &info);
            assert_false(f & BK_PLAN_REFUSED);
            assert_true(((f & BK_PLAN_CONTACT_REACH) != 0) == (info.contact_reach_m > BK_PLAN_CLAMP_REPORT_M));
            assert_true(((f & BK_PLAN_SWING_CLAMPED) != 0) == (info.swing_clamp_m > BK_PLAN_CLAMP_REPORT_M));
            if (iy > -2)
                flagged += (f & BK_PLAN_CONTACT_REACH) != 0;
            else /* 18 mm outward: the authored kick leans at the roll limit already */
                assert_true(info.contact_reach_m < 0.01f);
        }
    /* Elsewhere in the region nothing clamps the contact (the old planner flagged 751 of 810
     * SIL kicks). */
    assert_int_equal(flagged, 0);
}

static void test_wind_up_clears_the_ball(void **state)
{
    /* Over the region of every direction in range, no wind-up puts the sole outline closer than
     * the ball radius to the ball (in that phase's frame: the torso turned by -s). */
    static const double dirs[] = {-90, -60, -30, 0, 10};
    int d;
    (void)state;
    for (d = 0; d < 5; ++d) {
        const double th = dirs[d] * DEG;
        const bk_vec3 c = kick_position(&g_kick, th);
        bk_dynamic_point p0[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info i0;
        int iu, n0;
        (void)plan(&g_kick, c, th, p0, &n0, &i0); /* the region's back edge for this direction */
        for (iu = -2; iu <= 2; ++iu) {
            bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
            bk_kick_plan_info info;
            int n, i;
            const float du = iu < 0 ? 0.45f * (float)iu * i0.back_m : 0.007f * (float)iu;
            const bk_vec3 b = bk_v3(c.x + du * cosf((float)th), c.y + du * sinf((float)th), c.z);
            assert_false(plan(&g_kick, b, th, p, &n, &info) & BK_PLAN_REFUSED);
            for (i = 0; i < n; ++i) {
                const double s = info.stand_yaw_rad;
                double bx, by, lx, ly, yaw, ex, ey;
                const bk_dynamic_point *r;
                if (p[i].limb != BK_LIMB_RIGHT_FOOT_POS || p[i].phase != 2)
                    continue; /* strike_out: the wind-up */
                r = find(p, n, 2, BK_LIMB_RIGHT_FOOT_ROT);
                yaw = r->target.z;
                /* Ball in phase 2's frame: S + Rz(s)(b - S_ref), S = (0, 0), S_ref = (0, 0.05). */
                bx = cos(s) * b.x - sin(s) * (b.y - 0.05);
                by = sin(s) * b.x + cos(s) * (b.y - 0.05);
                lx = cos(yaw) * (bx - p[i].target.x) + sin(yaw) * (by - p[i].target.y);
                ly = -sin(yaw) * (bx - p[i].target.x) + cos(yaw) * (by - p[i].target.y);
                ex = lx > 0.114 ? lx - 0.114 : (lx < -0.048 ? -0.048 - lx : 0.0);
                ey = ly > 0.038 ? ly - 0.038 : (ly < -0.048 ? -0.048 - ly : 0.0);
                assert_true(sqrt(ex * ex + ey * ey) > 0.0325);
            }
        }
    }
}

static void test_bad_input(void **state)
{
    bk_motion m = g_kick;
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n = 5, k;
    (void)state;
    assert_int_equal(plan(&m, bk_v3((bk_real)NAN, 0, 0), 0.0, p, &n, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(n, 0);
    assert_int_equal(plan(&m, bk_v3(0.1f, 0.0f, (bk_real)INFINITY), 0.0, p, &n, NULL), BK_PLAN_BAD_INPUT);
    assert_int_equal(plan(&m, m.nominal_ball, (double)NAN, p, &n, NULL), BK_PLAN_BAD_INPUT);
    assert_int_equal(plan(NULL, m.nominal_ball, 0.0, p, &n, NULL), BK_PLAN_BAD_INPUT);
    assert_int_equal(plan(&m, m.nominal_ball, 0.0, NULL, &n, NULL), BK_PLAN_BAD_INPUT);
    assert_int_equal(plan(&m, m.nominal_ball, 0.0, p, NULL, NULL), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan(NULL, &m, m.nominal_ball, 0, p, &n, NULL), BK_PLAN_BAD_INPUT);
    /* No dynamic kicking-foot curve: nothing to plan, the motion runs as authored. */
    for (k = 0; k < m.num_phases; ++k)
        m.phases[k].dynamic_limbs = 0;
    n = 5;
    assert_int_equal(plan(&m, m.nominal_ball, 0.0, p, &n, NULL), 0);
    assert_int_equal(n, 0);
    /* The contact in double support: a kick the planner cannot turn. */
    m = g_kick;
    m.phases[3].stand = BK_STAND_BOTH;
    assert_int_equal(plan(&m, m.nominal_ball, 0.0, p, &n, NULL), BK_PLAN_BAD_INPUT);
    m = g_kick;
    m.phases[1].duration_s = 0.0f; /* invalid motion */
    assert_int_equal(plan(&m, m.nominal_ball, 0.0, p, &n, NULL), BK_PLAN_BAD_INPUT);
}

static void test_mirrored_motion_plans_the_mirror_image(void **state)
{
    static const double dirs[] = {-90, -45, -15, 0, 10};
    int d;
    (void)state;
    for (d = 0; d < 5; ++d) {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info ir, il;
        int n, nq, i;
        const double th = dirs[d] * DEG;
        const bk_vec3 b = kick_position(&g_kick, th);
        const bk_vec3 bl = kick_position(&g_left, -th);
        assert_true(fabs((double)(bl.x - b.x)) < 1e-4 && fabs((double)(bl.y + b.y)) < 1e-4);
        assert_int_equal(plan(&g_kick, b, th, p, &n, &ir), plan(&g_left, bl, -th, q, &nq, &il));
        assert_int_equal(n, nq);
        assert_true(fabs((double)(ir.stand_yaw_rad + il.stand_yaw_rad)) < 1e-4);
        for (i = 0; i < n; ++i) {
            const int lr = bk_limb_is_rotation(p[i].limb);
            const bk_dynamic_point *m = find(q, nq, p[i].phase, p[i].limb ^ 1) /* left <-> right */;
            assert_non_null(m);
            assert_true(fabs((double)(m->target.x - (lr ? -p[i].target.x : p[i].target.x))) < 2e-4);
            assert_true(fabs((double)(m->target.y - (lr ? p[i].target.y : -p[i].target.y))) < 2e-4);
            assert_true(fabs((double)(m->target.z - (lr ? -p[i].target.z : p[i].target.z))) < 2e-4);
            assert_true(fabs((double)(m->direction_rad + p[i].direction_rad)) < 1e-4);
        }
    }
}

static void test_motion_choice(void **state)
{
    (void)state;
    assert_int_equal(bk_kick_choose_motion(0.0f, 0.0f), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion((bk_real)(29 * DEG), 2.0f), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion((bk_real)(-29 * DEG), 0.0f), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion((bk_real)(31 * DEG), 0.0f), BK_KICK_CHOICE_TURN);
    assert_int_equal(bk_kick_choose_motion((bk_real)(-90 * DEG), 0.0f), BK_KICK_CHOICE_TURN);
    assert_int_equal(bk_kick_choose_motion((bk_real)(2 * PI), 0.0f), BK_KICK_CHOICE_LONG); /* wrapped */
    assert_int_equal(bk_kick_choose_motion((bk_real)NAN, 0.0f), BK_KICK_CHOICE_TURN);
}

static void test_kick_power_shortens_the_wind_up(void **state)
{
    /* The distance model: full power for 0 and for the full distance, monotonic in between,
     * bounded below; the wind-up comes nearer the contact by that fraction, the contact and
     * the region stay. */
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info ip, iq;
    int n, nq;
    double last = 0.0, d;
    const bk_dynamic_point *wp, *wq, *cp, *cq;
    (void)state;
    assert_true(bk_kick_swing_fraction(0.0f) == 1.0f);
    assert_true(fabs((double)bk_kick_swing_fraction(5.2f) - 1.0) < 1e-6); /* FULL */
    assert_true(bk_kick_swing_fraction(50.0f) == 1.0f);
    for (d = 0.1; d < 5.15; d += 0.1) { /* below FULL: f < 1 */
        const double f = (double)bk_kick_swing_fraction((bk_real)d);
        /* Non-decreasing, strictly above the lower bound (0.25). */
        assert_true((f > last || (f == 0.25 && last == 0.25)) && f >= 0.25 && f < 1.0);
        last = f;
    }
    assert_int_equal(plan(&g_kick, g_kick.nominal_ball, 0.0, p, &n, &ip), 0);
    /* 2 m: a wind-up (f 0.63) that stays clear of the ball, so no clamp moves it (at 1 m, f 0.46,
     * kick_forward's shorter run-up brings it within the ball clearance and step 7 moves it). */
    assert_int_equal(bk_kick_plan_distance(&bk_robot_nao_v5, &g_kick, g_kick.nominal_ball, 0, 2.0f, q,
                                           &nq, &iq), 0);
    assert_true(fabs((double)iq.swing_fraction - (double)bk_kick_swing_fraction(2.0f)) < 1e-6);
    wp = find(p, n, 2, BK_LIMB_RIGHT_FOOT_POS);
    wq = find(q, nq, 2, BK_LIMB_RIGHT_FOOT_POS);
    cp = find(p, n, 3, BK_LIMB_RIGHT_FOOT_POS);
    cq = find(q, nq, 3, BK_LIMB_RIGHT_FOOT_POS);
    assert_true(fabs((double)(cq->target.x - cp->target.x)) < 1e-6);
    assert_true(fabs((double)(wq->target.x - cq->target.x) -
                     (double)iq.swing_fraction * (double)(wp->target.x - cp->target.x)) < 1e-5);
    assert_int_equal(bk_kick_plan_distance(&bk_robot_nao_v5, &g_kick, g_kick.nominal_ball, 0, -1.0f, q,
                                           &nq, &iq), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_plan_distance(&bk_robot_nao_v5, &g_kick, g_kick.nominal_ball, 0,
                                           (bk_real)NAN, q, &nq, &iq), BK_PLAN_BAD_INPUT);
}

static void test_other_robot_models_plan(void **state)
{
    /* The geometry comes from the model: V3.3's legs plan a straight and a turned kick too. */
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    int n;
    (void)state;
    assert_int_equal(bk_kick_plan(&bk_robot_nao_v33, &g_kick, g_kick.nominal_ball, 0, p, &n, &info), 0);
    assert_false(bk_kick_plan(&bk_robot_nao_v4, &g_kick, kick_position(&g_kick, -0.5), -0.5f, p, &n,
                              &info) & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT));
}

static void test_motion_choice_by_foot(void **state)
{
    (void)state;
    /* Inward beyond 16.5 deg (across the body): the inside kick. */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(20 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_INSIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(16 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(17 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_INSIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-20 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(45 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_INSIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(49 * DEG), 2.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_INSIDE);
    /* Inward beyond 50 deg: the cross-body pass over the standing foot. */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(51 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_CROSS);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-51 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_CROSS);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(70 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_CROSS);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(90 * DEG), 2.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_CROSS);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-90 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_CROSS);
    /* Outward beyond 74.5 deg (away from the standing foot): the outside-of-foot side kick. */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-90 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-80 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-78 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-74.6 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-74.4 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(90 * DEG), 1.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(75 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(74 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-90 * DEG), 0.0f, 7), BK_KICK_CHOICE_TURN); /* no foot */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(45 * DEG), 0.0f, 7), BK_KICK_CHOICE_TURN); /* no foot */
    /* Outward 30-74.5 deg no motion of this foot (kick_diag and kick_wide touched the standing
     * foot, issue 27 item 2): the other foot's inward kick serves it; beyond the
     * outside-of-foot kick (kick_side), either foot mirrored; at 30 deg itself still kick_long. */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-45 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-43 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-52 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-42 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-37 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-30.1 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-30 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(37 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-60 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-63.9 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-64.2 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-72 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-75 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(75 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_CROSS);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(45 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-45 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_INSIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(60 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(70 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    /* Near straight ahead the long kick for either foot and either side. */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(29 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(0.0), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-16 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_LONG);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-29 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_INSIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(2 * PI + 45 * DEG), 0.0f, BK_FOOT_RIGHT),
                     BK_KICK_CHOICE_INSIDE); /* wrapped */
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)NAN, 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_TURN);
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_INSIDE), "kick_inside");
    assert_null(bk_kick_choice_name(BK_KICK_CHOICE_OTHER_FOOT)); /* no motion: the other foot's */
    {
        /* Every degree a foot does not kick, the other foot does (no direction left unserved). */
        int deg, foot;
        for (foot = 0; foot < 2; ++foot)
            for (deg = -90; deg <= 90; ++deg)
                if (bk_kick_choose_motion_foot((bk_real)(deg * DEG), 0.0f, foot) == BK_KICK_CHOICE_OTHER_FOOT)
                    assert_non_null(bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)(deg * DEG), 0.0f, 1 - foot)));
    }
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_CROSS), "kick_cross");
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_LONG), "kick_long");
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_TURN), "kick_forward");
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_SIDE), "kick_side");
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_DIAG), "kick_diag");
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_WIDE), "kick_wide");
}

static void test_inside_kick_strikes_with_the_inner_side(void **state)
{
    static const double dirs[] = {18, 20, 30, 40, 45, 50};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; ++i) {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info, linfo;
        const double th = dirs[i] * DEG;
        const bk_vec3 b = kick_position(&g_inside, th);
        const bk_dynamic_point *pos;
        double out_m;
        int n = 0, m = 0, k;
        assert_false(plan(&g_inside, b, th, p, &n, &info) & BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_OK);
        assert_true(n > 0);
        out_m = (double)info.right_m; /* the box's outward edge (right of the kick line) */
        /* The inner side (+y of the right sole) looks along theta: the foot turns toes out by
         * 90 deg - theta over the ground. */
        assert_true(fabs((double)info.foot_yaw_rad - (th - PI / 2)) < 1e-4);
        /* The region's back edge is the one measured in SIL for this motion (its file's
         * "region", here its boxes: 25 mm to 25 deg, 35 at 30, 25 at 50; a ball further back
         * meets the foot before it is fast), interpolated between the two boxes around the
         * turn (the inner side turned out by 90 deg - theta). */
        assert_true(g_inside.region_num_boxes >= 2);
        {
            const double ti = th - PI / 2;
            double f;
            for (k = 0; k + 2 < g_inside.region_num_boxes && ti > (double)g_inside.region_box_turn_rad[k + 1]; ++k)
                ;
            f = (ti - (double)g_inside.region_box_turn_rad[k]) /
                (double)(g_inside.region_box_turn_rad[k + 1] - g_inside.region_box_turn_rad[k]);
            f = fmin(1.0, fmax(0.0, f));
            assert_true(fabs((double)info.back_m - ((double)g_inside.region_box_m[k][0] +
                                                    f * (double)(g_inside.region_box_m[k + 1][0] -
                                                                 g_inside.region_box_m[k][0]))) < 1e-5);
        }
        /* The kick position keeps the ball's radius from the stand pose's kicking foot: in
         * front of its toe (114 mm) or beyond its outer side (48 mm from y = -0.05), so a ball
         * can be put there. */
        assert_true((double)b.x > 0.114 + 0.0325 || (double)b.y < -0.05 - 0.048 - 0.0325);
        /* The contact target's P2 turns with the leg (direction = kicking yaw in the torso). */
        pos = find(p, n, 3, BK_LIMB_RIGHT_FOOT_POS);
        assert_non_null(pos);
        assert_true(fabs((double)(pos->direction_rad - (info.foot_yaw_rad + info.stand_yaw_rad))) < 1e-5);
        /* The mirrored motion kicks the mirror image with the left foot. */
        assert_false(plan(&g_inside_left, bk_v3(b.x, -b.y, b.z), -th, q, &m, &linfo) & BK_PLAN_REFUSED);
        assert_int_equal(m, n);
        assert_true(fabs((double)(linfo.kick_position.x - info.kick_position.x)) < 1e-4);
        assert_true(fabs((double)(linfo.kick_position.y + info.kick_position.y)) < 1e-4);
        for (k = 0; k < n; ++k) {
            /* Positions mirror as (x, -y, z), rotations (roll, pitch, yaw) as (-x, y, -z): the
             * wind-up's roll lean tilts the left sole's outer edge up too. */
            const int rot = p[k].limb == BK_LIMB_RIGHT_FOOT_ROT || p[k].limb == BK_LIMB_LEFT_FOOT_ROT;
            const double sx = rot ? -1.0 : 1.0;
            assert_int_equal(q[k].phase, p[k].phase);
            assert_int_equal(q[k].limb, p[k].limb ^ 1); /* left and right swap (bk_limb.h's order) */
            assert_true(fabs((double)q[k].target.x - sx * (double)p[k].target.x) < 1e-4);
            assert_true(fabs((double)q[k].target.y + sx * (double)p[k].target.y) < 1e-4);
            assert_true(fabs((double)q[k].target.z - sx * (double)p[k].target.z) < 1e-4);
        }
        /* The region around it: too far ahead and too far sideways (toward the toe; toward the
         * heel the ball would touch the stand pose's feet first) are refused. */
        assert_int_equal(plan(&g_inside, bk_v3(b.x + 0.03f * (float)cos(th), b.y + 0.03f * (float)sin(th), b.z),
                              th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
        assert_int_equal(plan(&g_inside, bk_v3(b.x + (float)(out_m + 0.005) * (float)sin(th),
                                               b.y - (float)(out_m + 0.005) * (float)cos(th), b.z),
                              th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_SIDEWAYS);
        /* ... while 2 cm or more outward lies in the measured region (its boxes: 35 mm outward
         * to 25 deg, 45 at 30, 25 at 50; SIL kicked balls there 2.0-2.7 m, docs/region.md) and a ball
         * 1 mm inside its outward edge is planned. */
        assert_true(out_m >= 0.02);
        assert_false(plan(&g_inside, bk_v3(b.x + (float)(out_m - 0.001) * (float)sin(th),
                                           b.y - (float)(out_m - 0.001) * (float)cos(th), b.z),
                          th, p, &n, &info) & BK_PLAN_REFUSED);
    }
}

static void test_inside_kick_refusals(void **state)
{
    static const double turned_too_far[] = {10, 15, 16};
    static const double blocked[] = {70, 75, 90};
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    bk_kick_plan_info info;
    size_t i;
    int n = 7;
    (void)state;
    /* Inward below 16.5 deg the foot would turn out by more than 73.5 deg: beyond the side
     * kick's turn (or the HipYawPitch range). */
    for (i = 0; i < sizeof turned_too_far / sizeof turned_too_far[0]; ++i) {
        const double th = turned_too_far[i] * DEG;
        assert_int_equal(plan(&g_inside, g_inside.nominal_ball, th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_DIRECTION);
        assert_int_equal(n, 0);
        assert_int_equal(plan(&g_inside_left, bk_v3(g_inside.nominal_ball.x, -g_inside.nominal_ball.y,
                                                    g_inside.nominal_ball.z), -th, p, &n, &info),
                         BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_DIRECTION);
    }
    /* Near sideways the unturned sweep would have to pass in front of the standing toe. */
    for (i = 0; i < sizeof blocked / sizeof blocked[0]; ++i) {
        const double th = blocked[i] * DEG;
        assert_int_equal(plan(&g_inside, g_inside.nominal_ball, th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_STANDING_FOOT);
        assert_int_equal(n, 0);
        assert_int_equal(plan(&g_inside_left, bk_v3(g_inside.nominal_ball.x, -g_inside.nominal_ball.y,
                                                    g_inside.nominal_ball.z), -th, p, &n, &info),
                         BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_STANDING_FOOT);
    }
    /* The region's centre keeps clear of the arc the lifting foot's toe sweeps while it turns
     * out: at 30 deg, the ball that SIL knocked to -90 deg with the centre next to the arc,
     * (0.1115, -0.138), now lies behind the region (against the foot), while the new centre
     * is accepted. */
    {
        const double th = 30 * DEG;
        const bk_vec3 c = kick_position(&g_inside, th);
        assert_false(plan(&g_inside, c, th, p, &n, &info) & BK_PLAN_REFUSED);
        assert_int_equal(plan(&g_inside, bk_v3(0.1115f, -0.138f, c.z), th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_CLOSE);
        assert_true((double)info.along_m < -0.015);
    }
    assert_string_equal(bk_kick_plan_refusal_text(BK_PLAN_REFUSE_STANDING_FOOT),
                        "the standing foot blocks the side kick's sweep");
    /* A ball behind the robot or against the toe is refused for the inside kick too. */
    assert_int_equal(plan(&g_inside, bk_v3(-0.10f, -0.05f, -0.19f), 45 * DEG, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_BEHIND);
    assert_int_equal(plan(&g_inside, bk_v3(0.10f, -0.05f, -0.19f), 45 * DEG, p, &n, &info), BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_CLOSE);
}

static void test_cross_kick_passes_over_the_standing_foot(void **state)
{
    static const double dirs[] = {70, 75, 80, 90};
    size_t i;
    (void)state;
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; ++i) {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS], q[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info, linfo;
        const double th = dirs[i] * DEG;
        const bk_vec3 b = kick_position(&g_cross, th);
        const bk_dynamic_point *pos;
        int n = 0, m = 0;
        /* kick_inside refuses these (its low sweep meets the standing foot), kick_cross plans
         * them: its sweep runs above the standing foot's body, so nothing moves outward. */
        assert_int_equal(plan(&g_inside, kick_position(&g_inside, 60 * DEG), th, p, &n, &info), BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_STANDING_FOOT);
        assert_false(plan(&g_cross, b, th, p, &n, &info) & BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_OK);
        assert_true(fabs((double)info.foot_yaw_rad - (th - PI / 2)) < 1e-4);
        pos = find(p, n, 3, BK_LIMB_RIGHT_FOOT_POS);
        assert_non_null(pos);
        /* The contact pose stays 4.5 cm above the standing sole (more than 4 cm: passes over). */
        assert_true((double)(pos->target.z - g_cross.phases[3].p3[BK_LIMB_LEFT_FOOT_POS].z) > 0.04);
        /* The ball lies in front of the standing toe, clear of it. */
        assert_true((double)b.x > 0.114 + 0.0325);
        assert_false(plan(&g_cross_left, bk_v3(b.x, -b.y, b.z), -th, q, &m, &linfo) & BK_PLAN_REFUSED);
        assert_int_equal(m, n);
        assert_true(fabs((double)(linfo.kick_position.y + info.kick_position.y)) < 1e-4);
        /* A ball 5 mm beyond the region's front edge is too far. */
        {
            const float f = (float)info.forward_m + 0.005f;
            assert_int_equal(plan(&g_cross, bk_v3(b.x + f * (float)cos(th), b.y + f * (float)sin(th), b.z),
                                  th, p, &n, &info), BK_PLAN_REFUSED);
        }
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_straight_kick_is_the_authored_kick),
        cmocka_unit_test(test_moved_ball_moves_the_kick),
        cmocka_unit_test(test_turned_kick_turns_the_foot),
        cmocka_unit_test(test_region_refusal_reasons),
        cmocka_unit_test(test_region_is_per_direction),
        cmocka_unit_test(test_clamp_flags_carry_amounts),
        cmocka_unit_test(test_wind_up_clears_the_ball),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_mirrored_motion_plans_the_mirror_image),
        cmocka_unit_test(test_motion_choice),
        cmocka_unit_test(test_kick_power_shortens_the_wind_up),
        cmocka_unit_test(test_other_robot_models_plan),
        cmocka_unit_test(test_motion_choice_by_foot),
        cmocka_unit_test(test_inside_kick_strikes_with_the_inner_side),
        cmocka_unit_test(test_inside_kick_refusals),
        cmocka_unit_test(test_cross_kick_passes_over_the_standing_foot),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
