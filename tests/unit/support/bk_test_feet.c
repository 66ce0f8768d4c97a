/* bk_test_feet.c - see bk_test_feet.h. */
#include "bk_test_feet.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_engine.h"
#include "bk_kick_planner.h"
#include "bk_test_engine.h"

#define PI 3.14159265358979323846

void bk_test_feet_run(const bk_motion *m, int foot, double th, double da, double db, int balance,
                      bk_test_feet_result *res)
{
    static bk_engine e;
    const int sf = foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    bk_kick_request r;
    bk_kick_plan_info reg;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_test_servo sv;
    bk_real t = 0.0f;
    int i, started = 0;
    res->touch = res->overlap = res->floor_depth = -1.0;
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
    res->refusal = 0;
    if (bk_engine_start(&e, &r) != BK_START_OK) {
        res->refusal = bk_engine_plan_info(&e)->refusal;
        if (res->refusal != BK_PLAN_OK)
            return;
        fail_msg("%s foot %+.1f deg ball (%.1f, %.1f) mm from the centre (box b%.1f f%.1f l%.1f r%.1f): refused: %s",
                 foot == BK_FOOT_LEFT ? "left" : "right", th * 180.0 / PI, 1000 * da, 1000 * db, 1000.0 * reg.back_m, 1000.0 * reg.forward_m, 1000.0 * reg.left_m, 1000.0 * reg.right_m,
                 bk_kick_plan_refusal_text(bk_engine_plan_info(&e)->refusal));
    }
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
        bk_swing_clearance_sample g;
        bk_test_step_lagging(&e, &sv, &t, &cmd, &st);
        if (st.state != BK_ENGINE_RUNNING) {
            if (started)
                break;
            continue;
        }
        started = 1;
        assert_int_equal(bk_fk(&bk_robot_nao_v5, cmd.position, &fk), 0);
        /* the same definition of "the feet touch" as the planner's check */
        bk_swing_clearance_pose(&bk_robot_nao_v5, foot, &fk.sole[foot], &fk.sole[sf], 0.0f, &g);
        if (e.motion.phases[st.phase].stand != BK_STAND_BOTH && -g.low_m > res->floor_depth) {
            res->floor_depth = -g.low_m;
            res->floor_phase = st.phase;
        }
        if (-g.gap_m > res->touch) {
            res->touch = -g.gap_m;
            res->overlap = -g.outline_m;
            res->overlap_height = g.low_m;
            res->overlap_phase = st.phase;
        }
    }
    assert_true(started);
}


void bk_test_feet_region_kick(int i, bk_test_feet_kick *k)
{
    static const double dirs_deg[16] = {-90, -75, -60, -45, -30, -15, 0, 15, 16, 20, 30, 45, 60, 65, 75, 90};
    static const double at[5][2] = {{0, 0}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
    const int d = i / 10 % 16, c = i / 2 % 5;
    k->foot = i / 160;
    k->balance = i % 2;
    k->th_rad = (k->foot == BK_FOOT_RIGHT ? dirs_deg[d] : -dirs_deg[d]) * PI / 180.0;
    k->da = at[c][0];
    k->db = at[c][1];
    k->family = bk_test_kicks_choice(k->foot, k->th_rad);
}

void bk_test_feet_run_kick(const bk_test_kicks *ks, const bk_test_feet_kick *k, bk_test_feet_result *res)
{
    assert_true(k->family >= 0);
    bk_test_feet_run(&ks->m[k->family][ks->authored_foot[k->family]], k->foot, k->th_rad, k->da, k->db,
                     k->balance, res);
}
