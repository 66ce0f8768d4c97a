/* test_engine_continuity.c - balancer corrections are continuous across phase and stance
 * switches (issue 27, item 1): over directions (not only straight) and with servos that lag
 * their commands, the step the balancers add to a leg joint in one frame around a phase or
 * stance switch - the difference of the per-frame joint steps between the same kick with
 * balancing on and off - stays within BK_TEST_BALANCER_STEP_RAD (docs/engine.md: balancer-made
 * steps <= 0.01 rad). The swing-floor lift, which the COM tilt calls for at the end of the
 * kick's last one-leg phase, fades in and out (bk_swing_floor.h) instead of appearing and
 * being dropped in one frame (0.036 rad of RKneePitch at -90 deg before). The bound holds on
 * every frame too, not only at the switches. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "bk_engine.h"
#include "bk_test_engine.h"

#define BK_TEST_BALANCER_STEP_RAD 0.01
#define MAX_FRAMES 400
#define PI 3.14159265358979323846

static bk_motion g_kick;

static int setup(void **state)
{
    (void)state;
    bk_test_load_kick(&g_kick);
    return 0;
}

typedef struct {
    int frames;
    float q[MAX_FRAMES][BK_NUM_JOINTS];
    float t[MAX_FRAMES]; /* motion time */
    int phase[MAX_FRAMES];
    uint32_t flags[MAX_FRAMES];
    float tilt[MAX_FRAMES][2];
} run_log;

/* The kick (right foot) to direction th with the ball at the region's centre, servos that lag
 * (bk_test_servo), balancing on or off; the commands of every running frame. */
static void run_kick(double th, int balance, run_log *log)
{
    static bk_engine e;
    bk_kick_request r;
    bk_kick_plan_info reg;
    bk_joint_command cmd;
    bk_engine_status st;
    bk_test_servo sv;
    bk_real t = 0.0f;
    int i, started = 0;
    bk_engine_init(&e, NULL);
    memset(&cmd, 0, sizeof cmd);
    memcpy(cmd.position, e.meas_joints, sizeof cmd.position); /* the first sensor frame */
    bk_test_run_ideal(&e, 40, &t, &cmd, &st);
    bk_test_servo_init(&sv, cmd.position);
    {
        /* the region's centre (the planner's report for the nominal ball) */
        bk_dynamic_point p[BK_MAX_DYNAMIC_POINTS];
        int n;
        (void)bk_kick_plan(&bk_robot_nao_v5, &g_kick, g_kick.nominal_ball, (bk_real)th, p, &n, &reg);
    }
    bk_test_request(&r, &g_kick, BK_FOOT_RIGHT);
    r.use_ball = 1;
    r.ball = reg.kick_position;
    r.ball.z = g_kick.nominal_ball.z;
    r.direction_rad = (bk_real)th;
    r.com_balance = r.gyro_balance = balance;
    assert_int_equal(bk_engine_start(&e, &r), BK_START_OK);
    log->frames = 0;
    for (i = 0; i < 2000 && log->frames < MAX_FRAMES; ++i) {
        bk_test_step_lagging(&e, &sv, &t, &cmd, &st);
        if (st.state != BK_ENGINE_RUNNING) {
            if (started)
                break;
            continue;
        }
        started = 1;
        memcpy(log->q[log->frames], cmd.position, sizeof log->q[0]);
        log->t[log->frames] = st.motion_time_s;
        log->phase[log->frames] = st.phase;
        log->flags[log->frames] = st.flags;
        log->tilt[log->frames][0] = st.com_tilt[0];
        log->tilt[log->frames][1] = st.com_tilt[1];
        log->frames++;
    }
    assert_true(started);
}

/* Largest balancer-made step over the leg joints, |d q_on - d q_off|, at the frames where both
 * runs are at the same motion time (the safety stage may slow one run's clock); switches
 * only: within BK_TEST_SWITCH_FRAMES of a phase change (every stance change is one). */
#define BK_TEST_SWITCH_FRAMES 1
static int near_switch(const run_log *r, int k)
{
    int i;
    for (i = k - BK_TEST_SWITCH_FRAMES; i <= k + BK_TEST_SWITCH_FRAMES; ++i)
        if (i > 0 && i < r->frames && r->phase[i] != r->phase[i - 1])
            return 1;
    return 0;
}

static double balancer_step(const run_log *on, const run_log *off, int switches, int *at_frame,
                            int *at_joint)
{
    double worst = 0.0;
    int k, j;
    for (k = 1; k < on->frames && k < off->frames; ++k) {
        if (fabsf(on->t[k] - off->t[k]) > 1e-5f || fabsf(on->t[k - 1] - off->t[k - 1]) > 1e-5f)
            continue;
        if (switches && !near_switch(on, k))
            continue;
        for (j = BK_J_HIP_YAW_PITCH; j <= BK_J_R_ANKLE_ROLL; ++j) {
            const double d = fabs((double)(on->q[k][j] - on->q[k - 1][j]) -
                                  (double)(off->q[k][j] - off->q[k - 1][j]));
            if (d > worst) {
                worst = d;
                *at_frame = k;
                *at_joint = j;
            }
        }
    }
    return worst;
}

static void test_balancer_steps_across_switches_over_directions(void **state)
{
    static run_log on, off;
    static const double dirs_deg[] = {-90, -80, -69, -60, -52, -40, -29, -15, 0, 10, 15};
    double worst = 0.0, worst_anywhere = 0.0, anywhere = 0.0;
    size_t d;
    (void)state;
    for (d = 0; d < sizeof dirs_deg / sizeof dirs_deg[0]; ++d) {
        int f = 0, j = 0, compared = 0, k;
        double w;
        run_kick(dirs_deg[d] * PI / 180.0, 1, &on);
        run_kick(dirs_deg[d] * PI / 180.0, 0, &off);
        for (k = 1; k < on.frames && k < off.frames; ++k)
            compared += fabsf(on.t[k] - off.t[k]) <= 1e-5f;
        {
            int f2 = 0, j2 = 0;
            anywhere = balancer_step(&on, &off, 0, &f2, &j2);
            w = balancer_step(&on, &off, 1, &f, &j);
            printf("  %+4.0f deg: worst balancer-made step at a switch %.4f rad (joint %d, frame %d, "
                   "phase %d -> %d); anywhere %.4f rad (joint %d, phase %d); %d of %d frames compared\n",
                   dirs_deg[d], w, j, f, f > 0 ? on.phase[f - 1] : -1, on.phase[f], anywhere, j2,
                   on.phase[f2], compared, on.frames);
        }
        /* The runs must be comparable over most of the kick, or the bound says nothing. */
        assert_true(compared > on.frames / 2);
        if (w > worst)
            worst = w;
        if (anywhere > worst_anywhere)
            worst_anywhere = anywhere;
    }
    printf("  worst over directions: %.4f rad at a switch, %.4f rad anywhere (bound %.3f)\n", worst,
           worst_anywhere, BK_TEST_BALANCER_STEP_RAD);
    assert_true(worst <= BK_TEST_BALANCER_STEP_RAD);
    assert_true(worst_anywhere <= BK_TEST_BALANCER_STEP_RAD);
}

#ifndef BK_TEST_DUMP
int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_balancer_steps_across_switches_over_directions),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
#endif
#ifdef BK_TEST_DUMP
int dump_main(double deg);
int dump_main(double deg)
{
    static run_log on, off;
    int k;
    bk_test_load_kick(&g_kick);
    run_kick(deg * PI / 180.0, 1, &on);
    run_kick(deg * PI / 180.0, 0, &off);
    for (k = 1; k < on.frames; ++k)
        printf("tilt %+.4f %+.4f %3d ph %d t %.3f/%.3f fl %05x/%05x dq10 %+.4f/%+.4f dq15 %+.4f/%+.4f dq13 %+.4f/%+.4f\n", on.tilt[k][0], on.tilt[k][1], k, on.phase[k], on.t[k], off.t[k], on.flags[k] & 0xfffff, off.flags[k] & 0xfffff,
               on.q[k][10] - on.q[k - 1][10], off.q[k][10] - off.q[k - 1][10], on.q[k][15] - on.q[k - 1][15],
               off.q[k][15] - off.q[k - 1][15], on.q[k][13] - on.q[k - 1][13], off.q[k][13] - off.q[k - 1][13]);
    return 0;
}
#endif
