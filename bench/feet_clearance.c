/* feet_clearance.c (make report-feet) - the swing foot against the standing foot and the
 * floor, every frame of the whole motion (issue 27, item 2; a report: the kicks do not meet all
 * bounds yet, docs/engine.md "Safety" 3): the kick runs in the engine with servos that lag
 * (bk_test_servo), balancers on and off, for directions over -90..+90 deg (the motion the
 * planner picks) and the ball at the region's centre and its four corners (bk_kick_region);
 * each frame the sole outlines come from the robot model through the COMMANDED joints (bk_fk,
 * balancer corrections and every rule after them included). Printed for each run beyond a
 * bound, with the planner-side whole-motion check of the same kick (bk_swing_clearance_check
 * from the same start pose: no balancers, no servo lag, no safety stage) beside it:
 *  - while the swing sole's lowest corner is less than BK_TEST_PASS_OVER_M above the
 *    standing sole's plane, the two outlines do not overlap (separating-axis depth <= 0);
 *  - the swing sole's lowest corner never lies more than BK_TEST_FLOOR_TOL_M below that plane
 *    in one-leg phases.
 * Then the worst overlap and floor depth: 94 of the 160 kicks overlap with the balancers off
 * (up to 14.4 mm), 100 with them on (25.1 mm), the swing sole reaches 11.4 mm below the plane
 * (safety stage after the floor rule); the planner flags the overlapping kicks (step 9) but
 * does not change them (docs/engine.md "Safety" 3). Exit status 0 either way. */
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
#include "bk_test_kicks.h"

#define PI 3.14159265358979323846
#define BK_TEST_PASS_OVER_M 0.04   /* the planner's pass-over height (BK_PLAN_PASS_OVER_M) */
#define BK_TEST_FLOOR_TOL_M 0.001  /* 1 mm: rounding of a sole that stands on the floor */

static bk_test_kicks g_k; /* the engine mirrors the authored file itself */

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
    return &g_k.m[i][g_k.authored_foot[i]];
}

/* Outline corners of a sole (pose p), flattened into the standing sole's frame (sp). */
static void corners(const bk_pose *p, const bk_pose *sp, int foot, double c[4][3])
{
    const bk_robot_model *rm = &bk_robot_nao_v5;
    const double left = foot == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    const double right = foot == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    const double lx[4] = {rm->sole_front, rm->sole_front, -rm->sole_back, -rm->sole_back};
    const double ly[4] = {left, -right, -right, left};
    int k;
    for (k = 0; k < 4; ++k) {
        const bk_vec3 w = bk_v3_add(p->pos, bk_m3_mul_v3(&p->rot, bk_v3((bk_real)lx[k], (bk_real)ly[k], 0.0f)));
        const bk_vec3 r = bk_m3_tmul_v3(&sp->rot, bk_v3_sub(w, sp->pos));
        c[k][0] = r.x;
        c[k][1] = r.y;
        c[k][2] = r.z;
    }
}

/* Penetration depth of two convex quads in the plane (> 0: they overlap by that much). */
static double overlap_depth(double a[4][3], double b[4][3])
{
    double depth = 1e9;
    int s, e, i;
    for (s = 0; s < 2; ++s)
        for (e = 0; e < 4; ++e) {
            double (*q)[3] = s == 0 ? a : b;
            const double ex = q[(e + 1) % 4][0] - q[e][0], ey = q[(e + 1) % 4][1] - q[e][1];
            const double n = sqrt(ex * ex + ey * ey), ax = -ey / n, ay = ex / n;
            double amin = 1e9, amax = -1e9, bmin = 1e9, bmax = -1e9;
            for (i = 0; i < 4; ++i) {
                const double pa = a[i][0] * ax + a[i][1] * ay, pb = b[i][0] * ax + b[i][1] * ay;
                amin = fmin(amin, pa);
                amax = fmax(amax, pa);
                bmin = fmin(bmin, pb);
                bmax = fmax(bmax, pb);
            }
            depth = fmin(depth, fmin(amax - bmin, bmax - amin));
        }
    return depth;
}

typedef struct {
    double overlap, overlap_height, floor_depth;
    int overlap_phase, floor_phase;
    bk_swing_clearance pred; /* the planner-side check (bk_swing_clearance) of the same run */
} feet_result;

static void run(int foot, double th, double da, double db, int balance, feet_result *res)
{
    static bk_engine e;
    const bk_motion *m = chosen(foot, th);
    const int sf = foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    bk_kick_request r;
    bk_kick_plan_info reg;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_test_servo sv;
    bk_sensors s;
    bk_real t = 0.0f;
    int i, started = 0;
    res->overlap = res->floor_depth = -1.0;
    res->overlap_height = 0.0;
    res->overlap_phase = res->floor_phase = -1;
    bk_engine_init(&e, NULL);
    memset(&cmd, 0, sizeof cmd);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position);
    bk_test_run_ideal(&e, 40, &t, &cmd, &st);
    bk_test_servo_init(&sv, cmd.position);
    {
        bk_motion run_m = *m;
        if (run_m.kicking_foot != foot)
            bk_motion_mirror(&run_m, m);
        assert_int_equal(bk_kick_region(&bk_robot_nao_v5, &run_m, (bk_real)th, 0.0f, &reg), 0);
        da = da > 0 ? da * reg.forward_m : da * reg.back_m;
        db = db > 0 ? db * reg.left_m : db * reg.right_m;
    }
    bk_test_request(&r, m, foot);
    r.use_ball = 1;
    r.ball = bk_v3(reg.kick_position.x + (bk_real)(da * cos(th) - db * sin(th)),
                   reg.kick_position.y + (bk_real)(da * sin(th) + db * cos(th)), m->nominal_ball.z);
    r.direction_rad = (bk_real)th;
    r.com_balance = r.gyro_balance = balance;
    if (bk_engine_start(&e, &r) != BK_START_OK)
        fail_msg("%s foot %+.1f deg ball (%.1f, %.1f) mm from the centre (box b%.1f f%.1f l%.1f r%.1f): refused: %s",
                 foot == BK_FOOT_LEFT ? "left" : "right", th * 180.0 / PI, 1000 * da, 1000 * db, 1000.0 * reg.back_m, 1000.0 * reg.forward_m, 1000.0 * reg.left_m, 1000.0 * reg.right_m,
                 bk_kick_plan_refusal_text(bk_engine_plan_info(&e)->refusal));
    {
        /* The whole-motion check of the same kick from the same start pose: what the
         * planner's rule sees (no balancers, no servo lag). */
        bk_vec3 start[BK_NUM_LIMBS];
        bk_fk_result f0;
        bk_trajectory tr;
        assert_int_equal(bk_fk(&bk_robot_nao_v5, cmd.position, &f0), 0);
        bk_stand_pose(start);
        start[BK_LIMB_LEFT_FOOT_POS] = f0.sole[BK_FOOT_LEFT].pos;
        start[BK_LIMB_RIGHT_FOOT_POS] = f0.sole[BK_FOOT_RIGHT].pos;
        start[BK_LIMB_LEFT_FOOT_ROT] = bk_m3_to_rpy(&f0.sole[BK_FOOT_LEFT].rot);
        start[BK_LIMB_RIGHT_FOOT_ROT] = bk_m3_to_rpy(&f0.sole[BK_FOOT_RIGHT].rot);
        assert_int_equal(bk_trajectory_init(&tr, &e.motion, start), 0);
        assert_int_equal(bk_swing_clearance_check(&bk_robot_nao_v5, &tr, e.points, e.num_points, foot,
                                                  BK_FRAME_DT_S, 0.0f, &res->pred), 0);
    }
    for (i = 0; i < 2000; ++i) {
        bk_fk_result fk;
        double cs[4][3], cw[4][3], low = 1e9, d;
        int k;
        bk_test_sensors(&s, sv.meas, t);
        bk_engine_step(&e, &s, BK_FRAME_DT_S, &cmd, &st);
        bk_test_servo_step(&sv, cmd.position);
        t += BK_FRAME_DT_S;
        if (st.state != BK_ENGINE_RUNNING) {
            if (started)
                break;
            continue;
        }
        started = 1;
        assert_int_equal(bk_fk(&bk_robot_nao_v5, cmd.position, &fk), 0);
        corners(&fk.sole[sf], &fk.sole[sf], sf, cs);
        corners(&fk.sole[foot], &fk.sole[sf], foot, cw);
        for (k = 0; k < 4; ++k)
            low = fmin(low, cw[k][2]);
        if (e.motion.phases[st.phase].stand != BK_STAND_BOTH && -low > res->floor_depth) {
            res->floor_depth = -low;
            res->floor_phase = st.phase;
        }
        if (low < BK_TEST_PASS_OVER_M) {
            d = overlap_depth(cs, cw);
            if (d > res->overlap) {
                res->overlap = d;
                res->overlap_height = low;
                res->overlap_phase = st.phase;
            }
        }
    }
    assert_true(started);
}

static void report_swing_foot_clearance(void **state)
{
    static const double dirs[] = {-90, -75, -60, -45, -30, -15, 0, 15, 16, 20, 30, 45, 60, 65, 75, 90};
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    double worst_overlap = -1, worst_floor = -1;
    double worst_check = -1;
    int foot, d, c, bal, bad = 0;
    (void)state;
    for (foot = 0; foot < 2; ++foot)
        for (d = 0; d < (int)(sizeof dirs / sizeof dirs[0]); ++d)
            for (c = 0; c < 5; ++c)
                for (bal = 0; bal < 2; ++bal) {
                    const double th = (foot == BK_FOOT_RIGHT ? dirs[d] : -dirs[d]) * PI / 180.0;
                    feet_result res;
                    run(foot, th, at[c][0], at[c][1], bal, &res);
                    if (res.overlap > 0.0 || res.floor_depth > BK_TEST_FLOOR_TOL_M) {
                        if (bad++ < 400)
                            printf("  %s foot %+.0f deg, ball (%+.0f, %+.0f), balance %s: overlap %.1f mm "
                                   "%.1f mm up (phase %d), floor depth %.1f mm (phase %d); check: overlap %.1f mm (phase %d), floor depth %.1f mm (phase %d)\n",
                                   foot == BK_FOOT_LEFT ? "left" : "right", th * 180.0 / PI, at[c][0],
                                   at[c][1], bal ? "on" : "off", 1000 * res.overlap,
                                   1000 * res.overlap_height, res.overlap_phase, 1000 * res.floor_depth,
                                   res.floor_phase, -1000 * (double)res.pred.gap_m, res.pred.gap_phase,
                                   -1000 * (double)res.pred.floor_m, res.pred.floor_phase);
                    }
                    worst_overlap = fmax(worst_overlap, res.overlap);
                    worst_floor = fmax(worst_floor, res.floor_depth);
                    worst_check = fmax(worst_check, -(double)res.pred.gap_m);
                }
    printf("  worst: overlap %.1f mm (negative: the closest gap), swing sole %.1f mm below the "
           "standing sole's plane; %d of %d runs beyond the bounds\n",
           1000 * worst_overlap, 1000 * worst_floor, bad, 2 * 16 * 5 * 2);
    printf("  the planner's whole-motion check (bk_swing_clearance) of the same kicks: worst overlap "
           "%.1f mm\n", 1000 * worst_check);
    (void)bad;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(report_swing_foot_clearance),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
