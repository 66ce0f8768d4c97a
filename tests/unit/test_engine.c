/* test_engine.c - the engine (Algorithm 1) on the forward kick: continuity, phase timing,
 * stand afterwards, status per phase; dynamic points from a ball and explicit ones; an
 * out-of-reach ball; the mirrored kick; the request policy; abort; an uninitialised engine. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_test_engine.h"

static bk_motion g_kick;

static int setup(void **st)
{
    (void)st;
    bk_test_load_kick(&g_kick);
    return 0;
}

/* Init, then stand (ideal servo) until the stand move has settled. */
static void stand_up(bk_engine *e, bk_joint_command *cmd, bk_real *t)
{
    bk_engine_status st;
    bk_engine_init(e, &bk_robot_nao_v5);
    memcpy(cmd->position, e->meas_joints, sizeof cmd->position);
    *t = 0.0f;
    bk_test_run_ideal(e, 60, t, cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_STAND);
    assert_int_equal(st.phase, -1);
    assert_true(bk_stand_settled(&e->stand));
}

/* 1 when `phase` is the phase containing motion time t; at a boundary (within 1e-4 s, the
 * float sum of 20 ms steps) either neighbour counts. */
static int phase_matches(const bk_motion *m, double t, int phase)
{
    double start = 0.0;
    int k;
    for (k = 0; k < m->num_phases; ++k) {
        double end = start + m->phases[k].duration_s;
        if (k == phase)
            return t >= start - 1e-4 && t < end + 1e-4;
        start = end;
    }
    return 0;
}

/* A copy of the kick with every phase 1.5 times longer: slow enough that no joint needs more
 * than its servo speed, so the speed limit never acts (used where exact targets matter). */
static void slow_kick(bk_motion *m)
{
    int k;
    *m = g_kick;
    for (k = 0; k < m->num_phases; ++k)
        m->phases[k].duration_s *= 1.5f;
}

static void test_forward_kick(void **state)
{
    bk_engine e;
    bk_joint_command cmd, prev;
    bk_engine_status st;
    bk_kick_request req;
    bk_real t;
    const double dt = 0.02, total = bk_motion_duration(&g_kick);
    int frame, done_frame = -1, seen[BK_MAX_PHASES] = {0}, last_phase = 0, j;
    uint32_t limited0, limited_in[BK_MAX_PHASES] = {0}, limited_total = 0;
    double lost = 0.0; /* motion time the swing-leg scaling took out (bk_output_safety.h) */
    (void)state;
    stand_up(&e, &cmd, &t);
    bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
    limited0 = e.rate_limited_joints;
    for (frame = 1; frame <= 400 && done_frame < 0; ++frame) {
        uint32_t lim = e.rate_limited_joints;
        prev = cmd;
        bk_test_run_ideal(&e, 1, &t, &cmd, &st);
        if (st.phase >= 0)
            limited_in[st.phase] += e.rate_limited_joints - lim;
        bk_test_assert_command_safe(&cmd);
        /* Continuous: no joint moves faster than its servo can in 20 ms. */
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            assert_true(fabsf(cmd.position[j] - prev.position[j]) <=
                        bk_robot_nao_v5.joint_max_speed[j] * 0.02f + 1e-6f);
        assert_false(st.flags & BK_STATUS_UNREACHABLE);
        if (st.state == BK_ENGINE_DONE) {
            done_frame = frame;
            assert_int_equal(st.phase, g_kick.num_phases - 1);
            break;
        }
        assert_int_equal(st.state, BK_ENGINE_RUNNING);
        /* Phase timing: the motion time is frame * dt (overshoot carried) less what the
         * swing-leg scaling took out (never growing back, only in the flagged frames), the
         * phase is the one containing it, phases come in order. */
        if (!(st.flags & BK_STATUS_SWING_SCALED))
            assert_float_equal(frame * dt - st.motion_time_s, lost, 1e-4);
        assert_true(frame * dt - st.motion_time_s >= lost - 1e-4);
        lost = frame * dt - st.motion_time_s;
        assert_true(phase_matches(&g_kick, st.motion_time_s, st.phase));
        assert_true(st.phase == last_phase || st.phase == last_phase + 1);
        assert_true(st.phase_time_s >= 0.0f && st.phase_time_s < g_kick.phases[st.phase].duration_s);
        last_phase = st.phase;
        seen[st.phase] = 1;
    }
    /* The motion lasts the sum of its durations to within one frame. */
    assert_true(done_frame > 0);
    assert_true(lost < 0.1);
    assert_true(fabs(done_frame * dt - lost - total) < dt + 1e-4);
    for (j = 0; j < g_kick.num_phases; ++j)
        assert_true(seen[j]);
    /* The trajectory itself is smooth: the speed limit acts only where the authored kick is
     * as fast as the knee can go (the 0.2 s kick phase and the follow-through start), and
     * only on a few joint-frames; everywhere else the IK output is followed exactly. */
    for (j = 0; j < g_kick.num_phases; ++j) {
        limited_total += limited_in[j];
        if (j != 3 && j != 4)
            assert_int_equal(limited_in[j], 0);
    }
    assert_int_equal(e.rate_limited_joints - limited0, limited_total);
    assert_true(limited_total <= 20);
    /* Back to stand: state STAND, and after the move the stand joints again. */
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_STAND);
    assert_int_equal(st.phase, -1);
    bk_test_run_ideal(&e, 200, &t, &cmd, &st);
    {
        bk_engine fresh;
        bk_engine_init(&fresh, &bk_robot_nao_v5);
        for (j = 0; j < BK_NUM_JOINTS; ++j)
            assert_float_equal(cmd.position[j], fresh.meas_joints[j], 2e-3);
    }
    printf("  forward kick: %d frames (%.2f s authored), done at %.2f s; speed limit acted on "
           "%u joint-frames (kick phase %u, follow-through %u)\n", done_frame, total,
           done_frame * dt, limited_total, limited_in[3], limited_in[4]);
}

/* FK of a command: the right sole position. */
static bk_vec3 sole_of(const bk_joint_command *c, int foot)
{
    bk_fk_result fk;
    assert_int_equal(bk_fk(&bk_robot_nao_v5, c->position, &fk), 0);
    return fk.sole[foot].pos;
}

/* Distance (m) from point p to the segment a-b. */
static double seg_dist(bk_vec3 p, bk_vec3 a, bk_vec3 b)
{
    double ab[3] = {b.x - a.x, b.y - a.y, b.z - a.z}, ap[3] = {p.x - a.x, p.y - a.y, p.z - a.z};
    double l2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2], u = 0.0, d[3];
    int i;
    if (l2 > 0.0)
        u = (ab[0] * ap[0] + ab[1] * ap[1] + ab[2] * ap[2]) / l2;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    for (i = 0; i < 3; ++i)
        d[i] = ap[i] - u * ab[i];
    return sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

/* Run the request from a stand up to the first frame of `phase`. Writes the commands of the
 * last frame before it and of that first frame: the curve's end point (P3 of phase - 1) is
 * passed between the two. */
static void run_to_phase(const bk_kick_request *req, int phase, bk_joint_command *before,
                         bk_joint_command *out, bk_engine_status *out_st, int expect_no_limit)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_real t;
    int frame;
    stand_up(&e, &cmd, &t);
    assert_true(bk_engine_start(&e, req) >= 0);
    for (frame = 0; frame < 400; ++frame) {
        *before = cmd;
        bk_test_run_ideal(&e, 1, &t, &cmd, &st);
        if (st.phase == phase) {
            if (expect_no_limit)
                assert_int_equal(e.rate_limited_joints, 0);
            *out = cmd;
            *out_st = st;
            return;
        }
    }
    fail();
}

static void test_ball_dynamic_points(void **state)
{
    bk_kick_request req;
    bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
    bk_joint_command cmd, before;
    bk_engine_status st;
    /* Off the nominal ball (0.17, -0.05) and turned: a target the leg can reach with the foot
     * flat (a ball much farther out needs more AnkleRoll than the joint has). */
    bk_vec3 ball = bk_v3(0.17f, -0.028f, -0.1925f), sole, sole_before;
    int n = 0, i, kick_phase = 3, found = 0;
    (void)state;
    /* The points the planner makes for this ball (the motion is authored for the right foot,
     * so it runs unmirrored). */
    bk_motion slow;
    slow_kick(&slow);
    assert_int_equal(bk_kick_plan(&bk_robot_nao_v5, &slow, ball, 0.05f, pts, &n, NULL) &
                         (BK_PLAN_BAD_INPUT | BK_PLAN_REFUSED), 0);
    bk_test_request(&req, &slow, BK_FOOT_RIGHT);
    req.use_ball = 1;
    req.ball = ball;
    req.direction_rad = 0.05f;
    run_to_phase(&req, kick_phase + 1, &before, &cmd, &st, 1);
    assert_false(st.flags & (BK_STATUS_CONTACT_REACH | BK_STATUS_UNREACHABLE | BK_STATUS_JOINT_LIMIT));
    sole = sole_of(&cmd, BK_FOOT_RIGHT);
    sole_before = sole_of(&before, BK_FOOT_RIGHT);
    for (i = 0; i < n; ++i) {
        if (pts[i].phase == kick_phase && pts[i].limb == BK_LIMB_RIGHT_FOOT_POS) {
            double d = seg_dist(pts[i].target, sole_before, sole);
            printf("  kick end target (%.4f %.4f %.4f); FK of the output passes it at %.2g mm\n",
                   pts[i].target.x, pts[i].target.y, pts[i].target.z, d * 1e3);
            assert_true(d < 1e-3);
            found = 1;
        }
    }
    assert_true(found);
    /* It moved: the authored end point is elsewhere. */
    assert_true(fabsf(sole.y - g_kick.phases[kick_phase].p3[BK_LIMB_RIGHT_FOOT_POS].y) > 0.01f ||
                fabsf(sole.x - g_kick.phases[kick_phase].p3[BK_LIMB_RIGHT_FOOT_POS].x) > 0.01f);
}

static void test_explicit_dynamic_point(void **state)
{
    bk_kick_request req;
    bk_joint_command cmd, before;
    bk_engine_status st;
    bk_vec3 target = bk_v3(0.08f, -0.11f, -0.195f);
    bk_motion slow;
    (void)state;
    slow_kick(&slow);
    bk_test_request(&req, &slow, BK_FOOT_RIGHT);
    req.num_points = 1;
    req.points[0].phase = 3;
    req.points[0].limb = BK_LIMB_RIGHT_FOOT_POS;
    req.points[0].target = target;
    req.points[0].direction_rad = 0.0f;
    run_to_phase(&req, 4, &before, &cmd, &st, 1);
    assert_true(seg_dist(target, sole_of(&before, BK_FOOT_RIGHT), sole_of(&cmd, BK_FOOT_RIGHT)) < 1e-3);
}

static void test_ball_out_of_region_is_refused(void **state)
{
    /* Far out, behind, on the toe: refused with the planner's reason, nothing starts. */
    static const float balls[3][2] = {{0.9f, -0.6f}, {-0.10f, -0.05f}, {0.10f, -0.05f}};
    static const int why[3] = {BK_PLAN_REFUSE_TOO_FAR, BK_PLAN_REFUSE_BEHIND, BK_PLAN_REFUSE_TOO_CLOSE};
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_kick_request req;
    bk_real t;
    int i;
    (void)state;
    stand_up(&e, &cmd, &t);
    for (i = 0; i < 3; ++i) {
        bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
        req.use_ball = 1;
        req.ball = bk_v3(balls[i][0], balls[i][1], -0.1925f);
        assert_int_equal(bk_engine_start(&e, &req), BK_START_OUT_OF_REGION);
        assert_int_equal(bk_engine_plan_info(&e)->refusal, why[i]);
        bk_test_run_ideal(&e, 1, &t, &cmd, &st);
        assert_int_equal(st.state, BK_ENGINE_STAND);
        assert_true(st.flags & BK_STATUS_REQUEST_REJECTED);
    }
    assert_int_equal(e.rejected_requests, 3);
    bk_test_assert_command_safe(&cmd);
}

/* The left-foot kick is the mirror of the right-foot kick, frame by frame (balancing on; the
 * ideal servo feeds the mirrored commands back, so the sensors are mirrored too). */
static void test_mirrored_kick(void **state)
{
    bk_engine er, el;
    bk_joint_command cr, cl;
    bk_engine_status sr, sl;
    bk_kick_request rr, rl;
    bk_real tr, tl, m[BK_NUM_JOINTS];
    double worst = 0.0;
    int frame, j;
    (void)state;
    stand_up(&er, &cr, &tr);
    stand_up(&el, &cl, &tl);
    bk_test_request(&rr, &g_kick, BK_FOOT_RIGHT);
    bk_test_request(&rl, &g_kick, BK_FOOT_LEFT);
    rr.com_balance = rl.com_balance = 1;
    rr.use_ball = rl.use_ball = 1;
    {
        /* The ball at the planner's kick position for -0.3 rad (its region's centre). */
        bk_dynamic_point pts[BK_MAX_DYNAMIC_POINTS];
        bk_kick_plan_info info;
        int n;
        (void)bk_kick_plan(&bk_robot_nao_v5, &g_kick, g_kick.nominal_ball, -0.3f, pts, &n, &info);
        rr.ball = bk_v3(info.kick_position.x, info.kick_position.y, -0.1925f);
        rl.ball = bk_v3(info.kick_position.x, -info.kick_position.y, -0.1925f);
    }
    rr.direction_rad = -0.3f;
    rl.direction_rad = 0.3f;
    assert_int_equal(bk_engine_start(&er, &rr), BK_START_OK);
    assert_int_equal(bk_engine_start(&el, &rl), BK_START_OK);
    for (frame = 0; frame < 200; ++frame) {
        bk_test_run_ideal(&er, 1, &tr, &cr, &sr);
        bk_test_run_ideal(&el, 1, &tl, &cl, &sl);
        assert_int_equal(sr.state, sl.state);
        assert_int_equal(sr.phase, sl.phase);
        bk_test_mirror_joints(cr.position, m);
        for (j = 0; j < BK_NUM_JOINTS; ++j) {
            double d = fabs((double)m[j] - (double)cl.position[j]);
            if (d > worst)
                worst = d;
            assert_true(d < 1e-4);
        }
        if (sr.state == BK_ENGINE_DONE)
            break;
    }
    assert_int_equal(sr.state, BK_ENGINE_DONE);
    printf("  mirrored kick: largest joint difference %.3g rad over %d frames\n", worst, frame + 1);
}

static void test_request_policy(void **state)
{
    bk_engine e, before;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_kick_request req, other;
    bk_motion copy;
    bk_real t;
    (void)state;
    stand_up(&e, &cmd, &t);

    /* Malformed requests: refused, nothing changes but the flag and the counter. */
    before = e;
    assert_int_equal(bk_engine_start(&e, NULL), BK_START_INVALID);
    bk_test_request(&req, NULL, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    bk_test_request(&req, &g_kick, 7);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
    req.use_ball = 1;
    req.ball = bk_v3(NAN, 0.0f, 0.0f);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
    req.num_points = 1;
    req.points[0].phase = 99;
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    req.points[0].phase = 0;
    req.points[0].limb = BK_LIMB_LEFT_FOOT_ROT;
    req.points[0].direction_rad = 0.5f; /* a direction on a rotation curve */
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    req.num_points = BK_MAX_DYNAMIC_POINTS + 1;
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    copy = g_kick;
    copy.phases[1].duration_s = 0.0f; /* would divide by zero */
    bk_test_request(&req, &copy, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    assert_int_equal(e.state, before.state);
    assert_int_equal(e.rejected_requests, before.rejected_requests + 8);
    assert_memory_equal(&e.traj, &before.traj, sizeof e.traj);
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_true(st.flags & BK_STATUS_REQUEST_REJECTED);
    assert_int_equal(st.state, BK_ENGINE_STAND);

    /* Accepted: the flag clears. */
    bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_OK);
    bk_test_run_ideal(&e, 40, &t, &cmd, &st); /* into phase 1 */
    assert_false(st.flags & BK_STATUS_REQUEST_REJECTED);
    assert_int_equal(st.phase, 1);

    /* Another motion (or the same one for the other foot) while running: BUSY. */
    copy = g_kick;
    bk_test_request(&other, &copy, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &other), BK_START_BUSY);
    bk_test_request(&other, &g_kick, BK_FOOT_LEFT);
    assert_int_equal(bk_engine_start(&e, &other), BK_START_BUSY);
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_true(st.flags & BK_STATUS_REQUEST_REJECTED);
    assert_int_equal(st.state, BK_ENGINE_RUNNING);

    /* The same motion: its later phases are re-planned. */
    req.use_ball = 1;
    req.ball = bk_v3(0.16f, -0.045f, -0.1925f);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_UPDATED);
    assert_true(e.num_points > 0);
    {
        int i;
        for (i = 0; i < e.num_points; ++i)
            assert_true(e.points[i].phase > e.phase);
    }
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_false(st.flags & BK_STATUS_REQUEST_REJECTED);

    /* Abort: back to stand at once, smoothly (the speed limit holds). */
    bk_engine_abort(&e);
    bk_test_run_ideal(&e, 1, &t, &cmd, &st);
    assert_int_equal(st.state, BK_ENGINE_STAND);
    assert_int_equal(st.phase, -1);
    bk_engine_abort(&e); /* no-op when standing */
    assert_int_equal(e.state, BK_ENGINE_STAND);
    bk_test_run_ideal(&e, 150, &t, &cmd, &st);
    assert_true(bk_stand_settled(&e.stand));
    bk_test_assert_command_safe(&cmd);
}

static void test_uninitialised_and_null(void **state)
{
    bk_engine e;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_kick_request req;
    (void)state;
    memset(&e, 0xA5, sizeof e);
    bk_engine_step(&e, NULL, 0.02f, &cmd, &st);
    bk_test_assert_command_safe(&cmd);
    assert_true(cmd.stiffness[BK_J_L_KNEE_PITCH] == 0.0f);
    bk_test_request(&req, &g_kick, BK_FOOT_RIGHT);
    assert_int_equal(bk_engine_start(&e, &req), BK_START_INVALID);
    bk_engine_step(NULL, NULL, 0.02f, &cmd, &st);
    bk_test_assert_command_safe(&cmd);
    bk_engine_init(NULL, NULL);
    bk_engine_abort(NULL);
    bk_engine_init(&e, NULL); /* NULL model: the default V5 */
    assert_ptr_equal(e.rm, &bk_robot_nao_v5);
    bk_engine_step(&e, NULL, NAN, &cmd, NULL);
    bk_test_assert_command_safe(&cmd);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_forward_kick),
        cmocka_unit_test(test_ball_dynamic_points),
        cmocka_unit_test(test_explicit_dynamic_point),
        cmocka_unit_test(test_ball_out_of_region_is_refused),
        cmocka_unit_test(test_mirrored_kick),
        cmocka_unit_test(test_request_policy),
        cmocka_unit_test(test_uninitialised_and_null),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
