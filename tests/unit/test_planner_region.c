/* test_planner_region.c - one source of truth for the kick region (issue 27): for every
 * direction from -90 to +90 deg and both feet, with the motion the planner picks for it
 * (bk_kick_choose_motion_foot), the box bk_kick_region gives (what bezkick-motion region
 * prints) is accepted at every point - corners, edges, a grid inside - and refused just beyond
 * each edge and corner with the reason of that edge: back -> too close (or behind the robot),
 * forward -> too far, sides -> sideways (or too close: the ball would lie on a foot). A ball
 * at the region's centre is never moved (no flag but CONTACT_REACH / SWING_CLAMPED). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* Every planned ball runs the whole-motion feet check, about 2 ms under the sanitizers: the
 * ASan build (check-unit-asan) walks every third degree, the 32-bit build (check-unit-32) and
 * the host build every degree. The memory checks need no more than a third; every degree's
 * box is still checked where the arithmetic is the robot's. */
#if defined(__SANITIZE_ADDRESS__)
#define DIR_STEP_DEG 3
#else
#define DIR_STEP_DEG 1
#endif

static bk_test_kicks g_k; /* g_k.m[motion][foot] */

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_test_kicks_load(&g_k, err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

static const bk_motion *chosen(int foot, double th)
{
    const int i = bk_test_kicks_choice(foot, th);
    if (i < 0)
        fail_msg("no motion for foot %d at %.4f rad", foot, th);
    return &g_k.m[i][foot];
}

static bk_vec3 at(const bk_kick_plan_info *r, double th, double a, double b, bk_real z)
{
    return bk_v3(r->kick_position.x + (bk_real)(a * cos(th) - b * sin(th)),
                 r->kick_position.y + (bk_real)(a * sin(th) + b * cos(th)), z);
}

static int plan_at(const bk_motion *m, bk_vec3 b, double th, bk_kick_plan_info *info)
{
    bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
    int n = 0;
    return bk_kick_plan(&bk_robot_nao_v5, m, b, (bk_real)th, p, &n, info);
}

static int failures;

static void expect_accepted(const bk_motion *m, const bk_kick_plan_info *r, double th, double a,
                            double b, const char *what, int foot, int deg)
{
    bk_kick_plan_info info;
    const int f = plan_at(m, at(r, th, a, b, m->nominal_ball.z), th, &info);
    if (f & (BK_PLAN_REFUSED | BK_PLAN_BAD_INPUT)) {
        if (failures++ < 20)
            printf("  %s foot %+d deg (%s): %s (%.1f, %.1f) mm refused: %s\n",
                   foot == BK_FOOT_LEFT ? "left" : "right", deg, m->name, what, 1000 * a, 1000 * b,
                   bk_kick_plan_refusal_text(info.refusal));
    }
}

static void expect_refused(const bk_motion *m, const bk_kick_plan_info *r, double th, double a,
                           double b, int edge, int foot, int deg)
{
    bk_kick_plan_info info;
    const bk_vec3 p = at(r, th, a, b, m->nominal_ball.z);
    const int f = plan_at(m, p, th, &info);
    int ok;
    if (!(f & BK_PLAN_REFUSED)) {
        ok = 0;
    } else if (edge == 0) { /* back */
        ok = info.refusal == BK_PLAN_REFUSE_TOO_CLOSE ||
             (info.refusal == BK_PLAN_REFUSE_BEHIND && p.x < 0.0f);
    } else if (edge == 1) {
        ok = info.refusal == BK_PLAN_REFUSE_TOO_FAR || info.refusal == BK_PLAN_REFUSE_TOO_CLOSE;
    } else {
        ok = info.refusal == BK_PLAN_REFUSE_SIDEWAYS || info.refusal == BK_PLAN_REFUSE_TOO_CLOSE;
    }
    if (!ok && failures++ < 20)
        printf("  %s foot %+d deg (%s): (%.1f, %.1f) mm beyond edge %d: %s\n",
               foot == BK_FOOT_LEFT ? "left" : "right", deg, m->name, 1000 * a, 1000 * b, edge,
               (f & BK_PLAN_REFUSED) ? bk_kick_plan_refusal_text(info.refusal) : "accepted");
}

static void check_direction_motion(const bk_motion *m, int foot, int deg, int grid)
{
    const double th = deg * DEG, out = 0.001;
    bk_kick_plan_info r, info;
    double a, b;
    int i, f;
    f = bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &r);
    if (f != 0) {
        if (failures++ < 20)
            printf("  %s foot %+d deg (%s): no region: %s\n", foot == BK_FOOT_LEFT ? "left" : "right",
                   deg, m->name, bk_kick_plan_refusal_text(r.refusal));
        return;
    }
    {
        const double ea[2] = {-(double)r.back_m, (double)r.forward_m};
        const double eb[2] = {-(double)r.right_m, (double)r.left_m};
        /* The box has an inside (at least 1 cm along and across). */
        assert_true(ea[1] - ea[0] >= 0.01 && eb[1] - eb[0] >= 0.01);
        /* A ball at the centre is never moved: only the foot-target flags may be set. */
        f = plan_at(m, at(&r, th, 0, 0, m->nominal_ball.z), th, &info);
        if (f & ~(BK_PLAN_CONTACT_REACH | BK_PLAN_SWING_CLAMPED | BK_PLAN_FEET_TOUCH | BK_PLAN_SWING_FLOOR))
            fail_msg("%s foot %+d deg (%s): the region's centre planned with flags 0x%x (%s)",
                     foot == BK_FOOT_LEFT ? "left" : "right", deg, m->name, (unsigned)f,
                     bk_kick_plan_refusal_text(info.refusal));
        assert_true(fabs((double)(info.kick_position.x - r.kick_position.x)) < 1e-6 &&
                    fabs((double)(info.kick_position.y - r.kick_position.y)) < 1e-6);
        /* Corners and edge midpoints in, 1 mm beyond out. */
        for (i = 0; i < 4; ++i) {
            const double ca = ea[i & 1], cb = eb[i >> 1];
            expect_accepted(m, &r, th, ca, cb, "corner", foot, deg);
            expect_refused(m, &r, th, ca + (i & 1 ? out : -out), cb, i & 1, foot, deg);
            expect_refused(m, &r, th, ca, cb + (i >> 1 ? out : -out), i >> 1 ? 2 : 3, foot, deg);
        }
        expect_accepted(m, &r, th, ea[0], 0, "back edge", foot, deg);
        expect_accepted(m, &r, th, ea[1], 0, "forward edge", foot, deg);
        expect_accepted(m, &r, th, 0, eb[0], "right edge", foot, deg);
        expect_accepted(m, &r, th, 0, eb[1], "left edge", foot, deg);
        expect_refused(m, &r, th, ea[0] - out, 0, 0, foot, deg);
        expect_refused(m, &r, th, ea[1] + out, 0, 1, foot, deg);
        expect_refused(m, &r, th, 0, eb[0] - out, 3, foot, deg);
        expect_refused(m, &r, th, 0, eb[1] + out, 2, foot, deg);
        if (grid)
            for (a = ea[0]; a <= ea[1] + 1e-9; a += (ea[1] - ea[0]) / 8)
                for (b = eb[0]; b <= eb[1] + 1e-9; b += (eb[1] - eb[0]) / 8)
                    expect_accepted(m, &r, th, a, b, "inside", foot, deg);
    }
}

/* The motion the planner picks for foot at deg; where it picks none (BK_KICK_CHOICE_OTHER_FOOT,
 * outward 30-74.5 deg) the other foot's pick must have a region there instead. */
static void check_direction(int foot, int deg, int grid)
{
    const double th = deg * DEG;
    if (bk_kick_choose_motion_foot((bk_real)th, 0.0f, foot) == BK_KICK_CHOICE_OTHER_FOOT) {
        const int other = foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
        bk_kick_plan_info r;
        const int i = bk_test_kicks_choice(other, th);
        if ((i < 0 || bk_kick_region(&bk_robot_nao_v5, &g_k.m[i][other], (bk_real)th, 0.0f, &r) != 0) &&
            failures++ < 20)
            printf("  %s foot %+d deg: neither foot has a region\n", foot == BK_FOOT_LEFT ? "left" : "right", deg);
        return;
    }
    check_direction_motion(chosen(foot, th), foot, deg, grid);
}

static void test_every_direction_box_is_the_accepted_region(void **state)
{
    int foot, deg;
    (void)state;
    failures = 0;
    for (foot = 0; foot < 2; ++foot)
        for (deg = -90; deg <= 90; deg += DIR_STEP_DEG)
            check_direction(foot, deg, deg % (5 * DIR_STEP_DEG) == 0);
    printf("  %d region violations over %d directions x 2 feet\n", failures, 180 / DIR_STEP_DEG + 1);
    assert_int_equal(failures, 0);
}

static void test_region_bad_input(void **state)
{
    bk_kick_plan_info info;
    (void)state;
    assert_int_equal(bk_kick_region(NULL, &g_k.m[0][1], 0.0f, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, NULL, 0.0f, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[0][1], NAN, 0.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[0][1], 0.0f, -1.0f, &info), BK_PLAN_BAD_INPUT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[0][1], 0.0f, 0.0f, NULL), BK_PLAN_BAD_INPUT);
    /* Outward beyond what the inside kick can turn: refused as a direction, no box. */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[2][1], (bk_real)(-80 * DEG), 0.0f, &info),
                     BK_PLAN_REFUSED);
    assert_int_equal(info.refusal, BK_PLAN_REFUSE_DIRECTION);
}

/* kick_long's file carries boxes measured in SIL per direction ("region": {"boxes"}: at
 * inward turns -30, -22, -15, 0, +15 deg; docs/tuning.md "Region boxes from SIL"): at a measured
 * turn the planner uses that box (shrunk only where a ball would lie on a foot), between two it
 * interpolates the extents, beyond the last the default box; the left foot gets the mirror
 * image (its inward is to the right); a motion without the block keeps the default box. */
/* The printed centre of a box measured per direction (kick_long: bk_kick_planner.c step 5b)
 * lies 22 mm in front of its back edge, at most at its middle; back and fwd are the extents
 * from the kick's reference ball (the file's, after the shrink), the printed ones from there. */
#define AIM_MARGIN_M 0.022
static void printed_extents(const bk_motion *m, double *back, double *fwd)
{
    double d;
    if (m->region_num_boxes < 2 || *back >= AIM_MARGIN_M)
        return;
    d = fmin(AIM_MARGIN_M - *back, fmax(0.0, 0.5 * (*fwd - *back)));
    *back += d;
    *fwd -= d;
}

static void expect_box(const bk_motion *m, double deg, double back, double fwd, double left, double right)
{
    bk_kick_plan_info r;
    printed_extents(m, &back, &fwd);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)(deg * DEG), 0.0f, &r), 0);
    if (!(fabs((double)r.back_m - back) < 2e-4 && fabs((double)r.forward_m - fwd) < 1e-6 &&
          fabs((double)r.left_m - left) < 1e-6 && fabs((double)r.right_m - right) < 1e-6))
        fail_msg("%s foot %+g deg: box back %.4f forward %.4f left %.4f right %.4f, want %.4f %.4f %.4f %.4f "
                 "(back / forward from the printed centre),",
                 m->kicking_foot == BK_FOOT_LEFT ? "left" : "right", deg, (double)r.back_m,
                 (double)r.forward_m, (double)r.left_m, (double)r.right_m, back, fwd, left, right);
}

static void test_motion_file_region(void **state)
{
    const bk_motion *lr = &g_k.m[1][BK_FOOT_RIGHT], *ll = &g_k.m[1][BK_FOOT_LEFT];
    const bk_motion *fr = &g_k.m[0][BK_FOOT_RIGHT];
    bk_kick_plan_info r;
    (void)state;
    assert_int_equal(lr->region_num_boxes, 5);
    assert_int_equal(ll->region_num_boxes, 5); /* mirroring keeps the foot-relative boxes */
    /* Straight: 20 mm back, 50 forward, 50 either side (left = inward for the right foot). */
    expect_box(lr, 0, 0.020, 0.050, 0.050, 0.050);
    expect_box(ll, 0, 0.020, 0.050, 0.050, 0.050);
    /* +15 deg right foot (inward): 60 mm forward, 45 inward, 30 outward; the left foot's mirror
     * image is -15. */
    expect_box(lr, 15, 0.020, 0.060, 0.045, 0.030);
    expect_box(ll, -15, 0.020, 0.060, 0.030, 0.045);
    /* -15 deg right foot (outward): 55 mm forward, 55 inward, 45 outward; its back edge 9 mm
     * (the shrink: 1 mm nearer, the box's corner would touch the stand pose's toe). */
    expect_box(lr, -15, 0.009, 0.055, 0.055, 0.045);
    expect_box(ll, 15, 0.009, 0.055, 0.045, 0.055);
    /* Halfway between 0 and -15: the extents interpolated (forward 52.5, inward 52.5, outward
     * 47.5 mm; the back 15 mm shrunk to 9 by the stand pose's toe); halfway to +15: forward 55,
     * inward 47.5, outward 40. */
    expect_box(lr, -7.5, 0.009, 0.0525, 0.0525, 0.0475);
    expect_box(lr, 7.5, 0.020, 0.055, 0.0475, 0.040);
    /* -30 deg: the file's 22 mm inward is what the contact pose allows (1 mm more and it
     * touches the standing sole: the shrink would take it back). */
    expect_box(lr, -30, 0.0, 0.040, 0.022, 0.030);
    /* Beyond the last measured box (+15 .. +16.5 deg inward): the default box. */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, lr, (bk_real)(16 * DEG), 0.0f, &r), 0);
    assert_true(fabs((double)r.forward_m - (double)BK_PLAN_REGION_FORWARD_M) < 1e-6);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, fr, 0.0f, 0.0f, &r), 0);
    assert_true(fabs((double)r.forward_m - (double)BK_PLAN_REGION_FORWARD_M) < 1e-6);
    assert_true(fabs((double)r.back_m - (double)BK_PLAN_REGION_BACK_M) < 1e-6);
    /* A 35 mm-forward ball is kick_long's, not kick_forward's; 45 mm inward too. */
    {
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info;
        int n;
        assert_int_equal(bk_kick_region(&bk_robot_nao_v5, lr, 0.0f, 0.0f, &r), 0);
        assert_false(bk_kick_plan(&bk_robot_nao_v5, lr, bk_v3(r.kick_position.x + 0.035f, r.kick_position.y,
                                                             lr->nominal_ball.z), 0.0f, p, &n, &info) &
                     BK_PLAN_REFUSED);
        assert_false(bk_kick_plan(&bk_robot_nao_v5, lr, bk_v3(r.kick_position.x, r.kick_position.y + 0.045f,
                                                             lr->nominal_ball.z), 0.0f, p, &n, &info) &
                     BK_PLAN_REFUSED);
        assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, fr, bk_v3(r.kick_position.x + 0.035f, r.kick_position.y,
                                                                 fr->nominal_ball.z), 0.0f, p, &n, &info),
                         BK_PLAN_REFUSED);
        assert_int_equal(info.refusal, BK_PLAN_REFUSE_TOO_FAR);
    }
    /* bk_motion_valid checks the block. */
    {
        bk_motion bad = *lr;
        bad.region_back_m = 0.2f;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_max_turn_rad = NAN;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_num_boxes = 1;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_num_boxes = BK_MAX_REGION_BOXES + 1;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_box_turn_rad[2] = bad.region_box_turn_rad[1]; /* not ascending */
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_box_m[1][3] = 0.11f;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_box_m[0][0] = -0.001f;
        assert_false(bk_motion_valid(&bad));
        bad = *lr;
        bad.region_box_turn_rad[0] = NAN;
        assert_false(bk_motion_valid(&bad));
        assert_true(bk_motion_valid(lr));
    }
}

/* The straight band (kick_long, -30..+15 deg inward turn, both feet): a ball perceived 2 cm
 * off the printed centre in any of the offset sweep's 8 directions (tools/exp_region.py) is
 * accepted wherever its part across the line lies within the box's side, and the printed centre keeps AIM_MARGIN_M to the back edge or sits at the box's
 * middle. Before step 5b the centre of -30..-15 deg lay 0-9 mm in front of the back edge (the
 * stand pose's toe) and every offset with a part toward the robot was refused. */
static void test_straight_band_centre_takes_a_2cm_error(void **state)
{
    int foot, deg, k;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (deg = -30; deg <= 15; deg += DIR_STEP_DEG) {
            const double th = (foot == BK_FOOT_RIGHT ? deg : -deg) * DEG;
            const bk_motion *m = chosen(foot, th);
            bk_kick_plan_info r;
            assert_string_equal(m->name, "kick_long");
            assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &r), 0);
            if (!((double)r.back_m >= fmin(AIM_MARGIN_M, 0.5 * (double)(r.back_m + r.forward_m)) - 1e-4))
                fail_msg("foot %d %+d deg: printed centre %.1f mm in front of the back edge (box %.1f mm long)",
                         foot, deg, 1000 * (double)r.back_m, 1000 * (double)(r.back_m + r.forward_m));
            /* the plan's along / across (what a refusal says) are from the printed centre */
            {
                bk_kick_plan_info info;
                assert_false(plan_at(m, at(&r, th, 0, 0, m->nominal_ball.z), th, &info) & BK_PLAN_REFUSED);
                assert_true(fabs((double)info.along_m) < 1e-4 && fabs((double)info.side_m) < 1e-4);
                assert_true(fabs((double)(info.centre_shift_m - r.centre_shift_m)) < 1e-6);
            }
            for (k = 0; k < 8; ++k) {
                const double a = k * 45 * DEG, across = 0.02 * sin(a - th);
                bk_kick_plan_info info;
                const bk_vec3 b = bk_v3(r.kick_position.x + (bk_real)(0.02 * cos(a)),
                                        r.kick_position.y + (bk_real)(0.02 * sin(a)), m->nominal_ball.z);
                /* along the line the centre takes 2 cm either way; across, the box's sides are
                 * the measured ones (-26..-29 deg: the inward side shrunk to 14-20 mm where the
                 * contact pose meets the standing sole) */
                if (across > (double)r.left_m || -across > (double)r.right_m)
                    continue;
                if (plan_at(m, b, th, &info) & BK_PLAN_REFUSED)
                    fail_msg("foot %d %+d deg: the ball 2 cm off the centre toward %d deg refused: %s "
                             "(%.1f mm along, %.1f across)", foot, deg, k * 45,
                             bk_kick_plan_refusal_text(info.refusal), 1000 * (double)info.along_m,
                             1000 * (double)info.side_m);
            }
        }
}

/* The inward band (issue 19): for every inward direction 17..90 deg of either foot the planner
 * picks kick_inside (to 50 deg) or kick_cross, and its box is that file's SIL-measured block
 * (docs/tuning.md "Inward kicks: the boxes widened to the probe"): kick_inside 25 mm back, 15
 * forward, 3 inward, 35 outward to 25 deg, 45 / 15 / 16 / 45 at 30 deg, 40 / 15 / 16 / 35 at 40,
 * 30 / 20 / 19 / 35 at 45 (the three h19i session 8: the rolled wind-up) and 25 / 15 / 16 / 25 at 50 (the run-on rule moves the kick 25-30 mm out there; in the SIL probe
 * balls 40 mm outward at 45 deg went 16-29 deg off, 50 mm at 30 deg 13-20 deg), kick_cross 25 /
 * 20 / 10 / 50 at 50 deg, 30 / 30 / 10 / 100 at 60 and 75, 35 / 28 / 8 / 90 at 90 (forward
 * 32 mm or more at 60-75 deg, 22 at 50 and 30 at 90, the run-on sags onto the standing toe,
 * bezkick-motion feet; 100 mm out at 90 deg went 15-21 deg off, 40 mm back 5-53); at 60-90 deg
 * the box is at least the 60 cm^2 (SIL, 1 cm noise: every accepted kick within,
 * docs/tuning.md "kick_cross: the run-on shortened, the forward edge 30 mm", "kick_cross: the
 * 90 deg box to the probe"). kick_inside's box is the file's; kick_cross's outward edge is, and its
 * inward side (to 7.5 mm at most) or its back edge (by 2.5 mm at most beyond 54 deg) is shrunk
 * where a ball at the back-inward corner would lie on a stand-pose foot;
 * never below 14 (kick_inside) or 19 cm^2 (kick_cross, 51 deg). The centre lies in the
 * approach box (x 0.10-0.25 m, y -0.17..+0.07 m right foot) at every direction: the cross
 * kick's nominal ball at y 0.065 m puts its 90 deg centre there (0.075 before; SIL, 1 cm noise:
 * 1.51 / 1.40 m right / left at 90 deg, 1.39 / 1.42 with 0.075; 0.055 went 1.19 m, 7/8 within). */
/* The file's extents (back, forward, inward, outward, m) at the inward turn ti (rad): its one
 * block, or its boxes interpolated linearly between the two measured turns around ti. */
static void file_extents(const bk_motion *m, double ti, double e[4])
{
    int k = 0, i;
    double f;
    if (m->region_num_boxes < 2) {
        e[0] = (double)m->region_back_m;
        e[1] = (double)m->region_forward_m;
        e[2] = (double)m->region_inward_m;
        e[3] = (double)m->region_outward_m;
        return;
    }
    while (k + 2 < m->region_num_boxes && ti > (double)m->region_box_turn_rad[k + 1])
        ++k;
    f = (ti - (double)m->region_box_turn_rad[k]) /
        (double)(m->region_box_turn_rad[k + 1] - m->region_box_turn_rad[k]);
    f = fmin(1.0, fmax(0.0, f));
    for (i = 0; i < 4; ++i)
        e[i] = (double)m->region_box_m[k][i] + f * (double)(m->region_box_m[k + 1][i] - m->region_box_m[k][i]);
}

static void test_inward_regions_are_the_measured_blocks(void **state)
{
    int foot, deg;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (deg = 17; deg <= 90; ++deg) {
            const double th = (foot == BK_FOOT_RIGHT ? deg : -deg) * DEG;
            const bk_motion *m = chosen(foot, th);
            const double s = foot == BK_FOOT_RIGHT ? 1.0 : -1.0; /* +y inward */
            double in, out, y, e[4];
            bk_kick_plan_info r;
            assert_string_equal(m->name, deg <= 50 ? "kick_inside" : "kick_cross");
            assert_int_equal(bk_kick_region(&bk_robot_nao_v5, m, (bk_real)th, 0.0f, &r), 0);
            file_extents(m, (deg - 90) * DEG, e); /* both feet: the face turned out by 90 - deg */
            in = foot == BK_FOOT_RIGHT ? (double)r.left_m : (double)r.right_m;
            out = foot == BK_FOOT_RIGHT ? (double)r.right_m : (double)r.left_m;
            assert_true((double)r.back_m <= e[0] + 1e-6);
            assert_true((double)r.forward_m <= e[1] + 1e-6);
            assert_true(in <= e[2] + 1e-6);
            assert_true(fabs(out - e[3]) < 1e-6);
            if (deg <= 50) {
                assert_true(fabs((double)r.back_m - e[0]) < 1e-6);
                assert_true(fabs(in - e[2]) < 1e-6);
            } else {
                /* the back-inward corner on the stand-pose feet: the inward side or the back
                 * edge comes in a little, never more */
                assert_true(in >= 0.0075 - 1e-6);
                if (deg > 54)
                    assert_true((double)r.back_m >= e[0] - 0.0025);
            }
            assert_true(((double)r.back_m + (double)r.forward_m) * (in + out) >=
                        (deg <= 50 ? 14e-4 : 19e-4) - 1e-9);
            if (deg >= 60)
                assert_true(((double)r.back_m + (double)r.forward_m) * (in + out) >= 60e-4 - 1e-9);
            assert_true((double)r.kick_position.x >= 0.10 && (double)r.kick_position.x <= 0.25);
            y = s * (double)r.kick_position.y;
            assert_true(y >= -0.17);
            assert_true(y <= 0.07);
        }
}

/* The outward side kick (kick_side.json, issue 19): the planner picks it for the right foot
 * beyond BK_KICK_SIDE_MIN_DIRECTION_RAD outward (the left foot mirrored), its region lies in
 * front of the hip (x >= 0.05 m) and inside the approach box a walk leaves the ball in (x
 * 0.10-0.25 m, y -0.17..+0.07 m right foot), its box is the file's measured block, the corners
 * are accepted and a ball just beyond each edge is refused with that edge's reason
 * (check_direction); a turn the side kick cannot make is refused as a direction. */
static void test_side_kick_region(void **state)
{
    const bk_motion *sr = &g_k.m[4][BK_FOOT_RIGHT], *sl = &g_k.m[4][BK_FOOT_LEFT];
    bk_kick_plan_info r;
    (void)state;
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-90 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(90 * DEG), 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-80 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-75 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_SIDE);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(-74.4 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)(90 * DEG), 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_CROSS);
    assert_string_equal(bk_kick_choice_name(BK_KICK_CHOICE_SIDE), "kick_side");
    assert_true(sr->region_num_boxes >= 2); /* the file carries its SIL boxes */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sr, (bk_real)(-90 * DEG), 0.0f, &r), 0);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.x <= 0.25f);
    assert_true(r.kick_position.y >= -0.17f && r.kick_position.y <= 0.07f);
    /* the measured box: back/forward along the kick line (-y), left/right across it */
    assert_true(r.back_m <= sr->region_box_m[1][0] + 1e-6f); /* the -90 deg box, only ever shrunk */
    assert_true((r.back_m + r.forward_m) * (r.left_m + r.right_m) >= 0.0060f); /* >= 60 cm^2 */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sl, (bk_real)(90 * DEG), 0.0f, &r), 0);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.y <= 0.17f && r.kick_position.y >= -0.07f);
    failures = 0;
    check_direction(BK_FOOT_RIGHT, -90, 1);
    check_direction(BK_FOOT_LEFT, 90, 1);
    assert_int_equal(failures, 0);
    /* Toes-in 15.5 deg (outward 74.5 deg) it still clears the standing foot within its 40 mm
     * outward move, its centre in the approach box, its SIL box at 75 deg 2 cm along by 12 cm
     * across (>= 24 cm^2); 17 deg (73 deg, where SIL fell) needs more: refused as the standing
     * foot blocking the sweep. */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sr, (bk_real)(-74.6 * DEG), 0.0f, &r), 0);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.y >= -0.17f);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sr, (bk_real)(-75 * DEG), 0.0f, &r), 0);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.x <= 0.25f && r.kick_position.y >= -0.17f);
    assert_true((r.back_m + r.forward_m) * (r.left_m + r.right_m) >= 0.0024f);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sl, (bk_real)(75 * DEG), 0.0f, &r), 0);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.y <= 0.17f);
    failures = 0;
    check_direction(BK_FOOT_RIGHT, -75, 1);
    check_direction(BK_FOOT_LEFT, 75, 1);
    check_direction(BK_FOOT_RIGHT, -80, 1);
    assert_int_equal(failures, 0);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, sr, (bk_real)(-73 * DEG), 0.0f, &r), BK_PLAN_REFUSED);
    assert_int_equal(r.refusal, BK_PLAN_REFUSE_STANDING_FOOT);
    /* The inside-of-foot kick keeps its 15 mm limit (kick_inside refused from about 65 deg). */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[2][BK_FOOT_RIGHT], (bk_real)(70 * DEG), 0.0f, &r),
                     BK_PLAN_REFUSED);
}

/* An outward toe family (kick_diag, kick_wide: bk_test_kicks index fam) at direction th (right
 * foot; th < 0), requested by name: the planner picks no motion of this foot there (the other
 * foot's inward kick serves the band, bk_kick_choose_motion_foot: these families touch the
 * standing foot), the file's region's centre lies in front of the hip (x >= 0.05 m, issue 19)
 * and at least ahead_m further ahead than the turned kick_forward's, and the left foot's region
 * is the mirror image. *r: the right foot's region. */
static void outward_toe_region(int fam, double th, float ahead_m, bk_kick_plan_info *r)
{
    const bk_motion *mr = &g_k.m[fam][BK_FOOT_RIGHT], *ml = &g_k.m[fam][BK_FOOT_LEFT];
    bk_kick_plan_info f;
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)th, 0.0f, BK_FOOT_RIGHT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_choose_motion_foot((bk_real)-th, 0.0f, BK_FOOT_LEFT), BK_KICK_CHOICE_OTHER_FOOT);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, mr, (bk_real)th, 0.0f, r), 0);
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &g_k.m[0][BK_FOOT_RIGHT], (bk_real)th, 0.0f, &f), 0);
    assert_true(r->kick_position.x >= 0.05f);
    assert_true(r->kick_position.x > f.kick_position.x + ahead_m); /* further ahead than the toe kick */
    assert_int_equal(bk_kick_region(&bk_robot_nao_v5, ml, (bk_real)-th, 0.0f, &f), 0);
    assert_true(fabs((double)(f.kick_position.x - r->kick_position.x)) < 1e-4 &&
                fabs((double)(f.kick_position.y + r->kick_position.y)) < 1e-4); /* mirrored */
}

/* The outward diagonal toe kick (kick_diag.json, issue 19), by name: its band is 30-64 deg
 * outward (the left mirrored; 30-42.5: test_diag_band_from_30), which the planner now gives to
 * the other foot (issue 27 item 2: it touches the standing foot); turned toes-out 45 deg its region's centre
 * lies in front of the hip, 7 cm further ahead than kick_forward's (x 0.140 against 0.068 m;
 * at 64 deg 0.074 against -0.002: x >= 0.05 m, the goal, which kick_forward's centre misses
 * beyond 52.5 deg), and at 45 deg inside the approach box (y -0.168 m >= -0.17), its box is the
 * file's SIL-measured per-direction blocks (only ever shrunk by the geometry rules), the corners are accepted
 * and a ball just beyond each edge is refused with that edge's reason (check_direction). */
static void test_diag_kick_region(void **state)
{
    const bk_motion *dr = &g_k.m[5][BK_FOOT_RIGHT];
    bk_kick_plan_info r;
    static const int dirs[] = {43, 45, 52, 60, 64};
    float mx[4] = {0.0f, 0.0f, 0.0f, 0.0f}; /* the largest back, forward, inward, outward */
    size_t i, j;
    (void)state;
    assert_string_equal(dr->name, "kick_diag");
    assert_true(dr->region_num_boxes >= 2); /* the file carries its SIL boxes */
    for (i = 0; i < (size_t)dr->region_num_boxes; ++i)
        for (j = 0; j < 4; ++j)
            mx[j] = (float)dr->region_box_m[i][j] > mx[j] ? (float)dr->region_box_m[i][j] : mx[j];
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; ++i) {
        outward_toe_region(5, -dirs[i] * DEG, 0.04f, &r); /* 4 cm ahead of kick_forward's */
        assert_true(r.back_m <= mx[0] + 1e-6f && r.forward_m <= mx[1] + 1e-6f);
        assert_true(r.left_m <= mx[2] + 1e-6f && r.right_m <= mx[3] + 1e-6f);
        assert_true(r.back_m + r.forward_m >= 0.04f - 1e-6f); /* the SIL boxes: 40-60 mm deep along the kick line */
    }
    outward_toe_region(5, -45 * DEG, 0.04f, &r);
    assert_true(r.kick_position.x >= 0.10f && r.kick_position.y >= -0.17f); /* inside the approach box */
    failures = 0;
    check_direction_motion(dr, BK_FOOT_RIGHT, -45, 1);
    check_direction_motion(&g_k.m[5][BK_FOOT_LEFT], BK_FOOT_LEFT, 45, 1);
    assert_int_equal(failures, 0);
}

/* kick_diag's band from 30 deg outward (session 7; it was the turned kick_forward's up to 42.5
 * deg, which fell in the offset sweep at 37 deg and sent the ball 6 deg off): kick_diag by name
 * from just beyond kick_long's 30 deg (the planner's pick up to 30 deg, the other foot's
 * beyond), for either foot mirrored; its region's centre
 * lies in front of the hip, 4 cm and more ahead of kick_forward's, inside the approach box
 * (y > -0.17 m) up to 37 deg; the box is the file's SIL-measured one at 30 and 40 deg (20 mm back,
 * 30 forward, 15 inward, 70 outward, re-measured after kick_diag's centre moved 2.5 cm inward:
 * docs/tuning.md "The band 30-42.5 deg outward"), its corners
 * accepted, a ball just beyond each edge refused with that edge's reason. */
static void test_diag_band_from_30(void **state)
{
    const bk_motion *dr = &g_k.m[5][BK_FOOT_RIGHT], *dl = &g_k.m[5][BK_FOOT_LEFT];
    static const double dirs[] = {30.1, 31, 33, 35, 37, 39, 40};
    bk_kick_plan_info r;
    size_t i;
    (void)state;
    assert_ptr_equal(chosen(BK_FOOT_RIGHT, -30 * DEG), &g_k.m[1][BK_FOOT_RIGHT]); /* 30 itself: kick_long */
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; ++i) {
        outward_toe_region(5, -dirs[i] * DEG, 0.04f, &r);
        if (dirs[i] <= 37)
            assert_true(r.kick_position.y > -0.17f && r.kick_position.x > 0.10f);
        expect_box(dr, -dirs[i], 0.020, 0.030, 0.015, 0.070);
        expect_box(dl, dirs[i], 0.020, 0.030, 0.070, 0.015);
    }
    failures = 0;
    check_direction_motion(dr, BK_FOOT_RIGHT, -37, 1);
    check_direction_motion(dl, BK_FOOT_LEFT, 37, 1);
    check_direction_motion(dr, BK_FOOT_RIGHT, -31, 1);
    assert_int_equal(failures, 0);
}

/* The wide outward toe kick (kick_wide.json, issue 19), by name: its band is 64-74.5 deg outward
 * (the left mirrored; kick_side beyond; the planner now gives it to the other foot's kick_cross,
 * issue 27 item 2), where the turned kick_forward served before,
 * whose region's centre lies behind the hip there (x -0.045 m at 75 deg). kick_wide's centre
 * lies in front of it (x >= 0.05 m, the goal) and 9 cm further ahead than kick_forward's;
 * its box is the file's SIL-probed per-direction blocks (only ever shrunk by the geometry
 * rules), the corners are accepted and a ball just beyond each edge is refused with that
 * edge's reason (check_direction). */
static void test_wide_kick_region(void **state)
{
    const bk_motion *wr = &g_k.m[6][BK_FOOT_RIGHT];
    bk_kick_plan_info r;
    static const double dirs[] = {64.2, 67, 70, 72, 74.4};
    size_t i;
    (void)state;
    assert_string_equal(wr->name, "kick_wide");
    assert_true(wr->region_num_boxes >= 2); /* the file carries its SIL boxes */
    for (i = 0; i < sizeof dirs / sizeof dirs[0]; ++i) {
        outward_toe_region(6, -dirs[i] * DEG, 0.09f, &r); /* 9 cm ahead of kick_forward's */
        assert_true(r.back_m <= 0.02f + 1e-6f && r.forward_m <= 0.01f + 1e-6f);
        assert_true(r.left_m <= 0.02f + 1e-6f && r.right_m <= 0.02f + 1e-6f);
        assert_true(r.back_m + r.forward_m > 0.015f); /* a box, not a point */
    }
    failures = 0;
    check_direction_motion(wr, BK_FOOT_RIGHT, -72, 1);
    check_direction_motion(&g_k.m[6][BK_FOOT_LEFT], BK_FOOT_LEFT, 72, 1);
    check_direction_motion(wr, BK_FOOT_RIGHT, -70, 1);
    assert_int_equal(failures, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_direction_box_is_the_accepted_region),
        cmocka_unit_test(test_motion_file_region),
        cmocka_unit_test(test_diag_band_from_30),
        cmocka_unit_test(test_straight_band_centre_takes_a_2cm_error),
        cmocka_unit_test(test_side_kick_region),
        cmocka_unit_test(test_diag_kick_region),
        cmocka_unit_test(test_wide_kick_region),
        cmocka_unit_test(test_region_bad_input),
        cmocka_unit_test(test_inward_regions_are_the_measured_blocks),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
