/* test_rt_daemon.c - bezkickd's core (bk_rt_daemon.c) driven directly, no network (LCM memq),
 * under ASan+UBSan: a robot side that restarts its counter without a robot_session is
 * recognised after the run of three and its engine reset, a stall of the same robot side is
 * not a restart; a new robot_session while stale restarts at once and never takes a live
 * stream; a NaN request is refused under its own id with REASON_NON_FINITE; the sensor age
 * flags a frame 30 ms older than the stream's and not a fresh one (issue 22); motion "kick" for
 * a direction the other foot kicks is refused naming that foot (issue 27), and kicking_foot
 * FOOT_EITHER takes the foot whose region holds the ball. Runs from the
 * repository root (it loads motions/). */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "bk_bus.h"
#include "bk_rt_daemon.h"
#include "bk_rt_log.h"

#define ST(x) BEZKICK_ENGINE_STATUS_T_##x

typedef struct {
    bk_rt *rt;
    bk_bus *bus;
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    bk_bus_config cfg;
    bk_bus_handlers h;
    char err[512];
    assert_non_null(f);
    bk_log_setup("test_rt_daemon", BK_LOG_ERROR);
    f->rt = malloc(sizeof *f->rt);
    assert_non_null(f->rt);
    if (bk_rt_init(f->rt, &bk_robot_nao_v5, "motions", err, sizeof err) != 0)
        fail_msg("%s", err);
    memset(&cfg, 0, sizeof cfg);
    cfg.transport = BK_BUS_LCM;
    cfg.lcm_url = "memq://";
    h = bk_rt_handlers(f->rt);
    f->bus = bk_bus_open(&cfg, &h, err, sizeof err);
    if (!f->bus)
        fail_msg("%s", err);
    bk_rt_attach(f->rt, f->bus);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    bk_bus_close(f->bus);
    free(f->rt);
    free(f);
    return 0;
}

static void frame(bk_rt *rt, int64_t seq, int64_t ts, int64_t session)
{
    bezkick_sensor_frame_t m;
    int i;
    memset(&m, 0, sizeof m);
    m.sequence = seq;
    m.timestamp_us = ts;
    m.robot_session = session;
    m.accel[2] = 9.81f;
    for (i = 0; i < 8; ++i)
        m.fsr[i] = 0.6f;
    bk_rt_on_sensors(rt, &m);
}

static bezkick_engine_status_t status(const bk_rt *rt)
{
    bezkick_engine_status_t st;
    bk_rt_fill_status(rt, rt->last_seq, &st);
    return st;
}

/* The watchdog trips as it would 100 ms after the last frame. */
static void go_stale(bk_rt *rt)
{
    bk_rt_tick(rt, bk_rt_now_us() + 100000);
    assert_true(rt->stale);
}

static void test_restart_by_sequence(void **state)
{
    fixture *f = *state;
    bk_rt *rt = f->rt;
    int64_t s;
    for (s = 100; s < 150; ++s)
        frame(rt, s, s * 20000, 0);
    assert_int_equal(rt->sensor_frames, 50);
    /* a stall of the same robot side: it goes on where it stopped, no restart */
    go_stale(rt);
    frame(rt, 160, 160 * 20000, 0);
    assert_int_equal(rt->sensor_frames, 51);
    assert_int_equal(rt->robot_restarts, 0);
    assert_false(status(rt).flags & ST(FLAG_ROBOT_RESTARTED));
    /* the robot side restarts from 0: two frames dropped, the third a new stream */
    go_stale(rt);
    frame(rt, 0, 0, 0);
    frame(rt, 1, 20000, 0);
    assert_int_equal(rt->sensor_frames, 51);
    frame(rt, 2, 40000, 0);
    assert_int_equal(rt->sensor_frames, 52);
    assert_int_equal(rt->robot_restarts, 1);
    assert_true(status(rt).flags & ST(FLAG_ROBOT_RESTARTED));
    assert_int_equal(status(rt).robot_restarts, 1);
    assert_true(rt->first_ts_us == 40000); /* the engine clock starts afresh */
    frame(rt, 3, 60000, 0);
    assert_int_equal(rt->sensor_frames, 53);
    assert_false(status(rt).flags & ST(FLAG_ROBOT_RESTARTED));
    assert_int_equal(rt->robot_restarts, 1);
}

static void test_restart_by_session(void **state)
{
    fixture *f = *state;
    bk_rt *rt = f->rt;
    int64_t s;
    for (s = 0; s < 30; ++s)
        frame(rt, s, s * 20000, 111);
    /* live: another session's next frame is dropped, nothing restarts */
    frame(rt, 30, 30 * 20000, 222);
    assert_int_equal(rt->sensor_frames, 30);
    assert_int_equal(rt->robot_restarts, 0);
    assert_int_equal(rt->session_drops, 1);
    frame(rt, 30, 30 * 20000, 111);
    assert_int_equal(rt->sensor_frames, 31);
    /* stale: a new session's first frame is taken at once (a lockstep robot side) */
    go_stale(rt);
    frame(rt, 0, 0, 222);
    assert_int_equal(rt->sensor_frames, 32);
    assert_int_equal(rt->robot_restarts, 1);
    assert_true(status(rt).robot_session == 222);
    assert_true(status(rt).flags & ST(FLAG_ROBOT_RESTARTED));
    frame(rt, 1, 20000, 222);
    assert_int_equal(rt->sensor_frames, 33);
    assert_int_equal(rt->robot_restarts, 1);
}

static void test_nan_request_named(void **state)
{
    fixture *f = *state;
    bk_rt *rt = f->rt;
    bezkick_engine_status_t st;
    frame(rt, 1, 20000, 0);
    bk_rt_on_bad_request(rt, 777, 0);
    st = status(rt);
    assert_true(st.last_request_id == 777);
    assert_int_equal(st.last_request_result, ST(REQUEST_INVALID));
    assert_int_equal(st.reason_code, ST(REASON_NON_FINITE));
    assert_string_equal((const char *)st.reason, "request 777: a field is NaN or infinite");
    assert_int_equal(st.rejected_requests, 1);
    /* addressed to another instance: not ours to answer */
    bk_rt_on_bad_request(rt, 778, rt->instance_id ^ 1);
    assert_true(status(rt).last_request_id == 777);
    assert_int_equal(status(rt).rejected_requests, 1);
    bk_rt_on_bad_request(rt, 779, rt->instance_id);
    assert_true(status(rt).last_request_id == 779);
}

/* A request for motion "kick" (the planner's choice) with the right foot at -60 deg, a direction
 * the planner gives to the other foot (bk_kick_choose_motion_foot: the right foot's outward toe
 * kicks touch the standing foot, issue 27 item 2): refused as out of region, the reason naming
 * the foot and motion that kick it, nothing started; the same ball and direction with the left
 * foot plans and starts kick_cross. */
static void test_auto_kick_names_the_other_foot(void **state)
{
    fixture *f = *state;
    bk_rt *rt = f->rt;
    bezkick_kick_request_t q;
    bezkick_engine_status_t st;
    frame(rt, 1, 20000, 0);
    memset(&q, 0, sizeof q);
    q.request_id = 41;
    memcpy(q.motion, "kick", 4);
    q.kicking_foot = 1;
    q.ball_position[0] = 0.1697f; /* the left foot's kick_cross region centre at -60 deg */
    q.ball_position[1] = -0.0009f;
    q.ball_position[2] = -0.1925f;
    q.target_direction = -1.0472f;
    q.use_ball = 1;
    bk_rt_on_kick_request(rt, &q);
    st = status(rt);
    assert_true(st.last_request_id == 41);
    assert_int_equal(st.last_request_result, ST(REQUEST_OUT_OF_REGION));
    assert_int_equal(st.reason_code, ST(REASON_OUT_OF_REGION));
    assert_non_null(strstr((const char *)st.reason, "the left foot kicks it (kick_cross)"));
    assert_int_equal(st.plan_refusal, ST(PLAN_OTHER_FOOT));
    assert_int_equal(st.state, ST(STATE_STAND));
    q.request_id = 42;
    q.kicking_foot = 0;
    bk_rt_on_kick_request(rt, &q);
    st = status(rt);
    assert_true(st.last_request_id == 42);
    assert_int_equal(st.last_request_result, ST(REQUEST_STARTED));
    assert_string_equal((const char *)st.motion, "kick_cross");
    assert_int_equal(st.plan_refusal, ST(PLAN_OK));
}

/* kicking_foot FOOT_EITHER (bk_rt_foot.h): the foot whose region holds the ball. */
static bezkick_engine_status_t either_request(bk_rt *rt, int64_t id, float x, float y, float dir_rad)
{
    bezkick_kick_request_t q;
    memset(&q, 0, sizeof q);
    q.request_id = id;
    memcpy(q.motion, "kick", 4);
    q.kicking_foot = BEZKICK_KICK_REQUEST_T_FOOT_EITHER;
    q.firmware_instance = rt->instance_id; /* addressed to us: it may update its own kick */
    q.ball_position[0] = x;
    q.ball_position[1] = y;
    q.ball_position[2] = -0.1925f;
    q.target_direction = dir_rad;
    q.use_ball = 1;
    bk_rt_on_kick_request(rt, &q);
    return status(rt);
}

/* Straight ahead with the ball 3 cm right of the centre line: the right foot (its box holds it,
 * the left's does not); at -60 deg, a direction only the left foot kicks: the left foot's
 * kick_cross. */
static void test_either_foot_takes_the_region_that_holds_the_ball(void **state)
{
    fixture *f = *state;
    bezkick_engine_status_t st;
    frame(f->rt, 1, 20000, 0);
    st = either_request(f->rt, 51, 0.172f, -0.03f, 0.0f);
    assert_int_equal(st.last_request_result, ST(REQUEST_STARTED));
    assert_int_equal(st.kicking_foot, ST(FOOT_RIGHT));
    assert_string_equal((const char *)st.motion, "kick_long");
    /* an update of the running kick keeps its foot: a ball the left foot's box holds is out of
     * the right foot's region (not "busy", which another foot's request would be) */
    st = either_request(f->rt, 51, 0.172f, 0.03f, 0.0f);
    assert_int_equal(st.last_request_result, ST(REQUEST_OUT_OF_REGION));
    assert_int_equal(st.kicking_foot, ST(FOOT_RIGHT));
    st = either_request(f->rt, 51, 0.175f, -0.035f, 0.0f);
    assert_int_equal(st.last_request_result, ST(REQUEST_UPDATED));
    assert_int_equal(st.kicking_foot, ST(FOOT_RIGHT));
}

static void test_either_foot_left_where_only_the_left_kicks(void **state)
{
    fixture *f = *state;
    bezkick_engine_status_t st;
    frame(f->rt, 1, 20000, 0);
    st = either_request(f->rt, 52, 0.1697f, -0.0009f, -1.0472f);
    assert_int_equal(st.last_request_result, ST(REQUEST_STARTED));
    assert_int_equal(st.kicking_foot, ST(FOOT_LEFT));
    assert_string_equal((const char *)st.motion, "kick_cross");
}

/* A ball in neither box: refused as out of region, both feet's reasons in words, nothing runs. */
static void test_either_foot_neither_region(void **state)
{
    fixture *f = *state;
    bezkick_engine_status_t st;
    frame(f->rt, 1, 20000, 0);
    st = either_request(f->rt, 53, 0.40f, 0.30f, 0.0f);
    assert_int_equal(st.last_request_result, ST(REQUEST_OUT_OF_REGION));
    assert_int_equal(st.reason_code, ST(REASON_OUT_OF_REGION));
    assert_non_null(strstr((const char *)st.reason, "in neither foot's region"));
    assert_non_null(strstr((const char *)st.reason, "right foot: kick_long: the ball 300 mm beyond its box; "
                                                    "left foot: kick_long: the ball 200 mm beyond its box"));
    assert_int_equal(st.state, ST(STATE_STAND));
    /* -60 deg, the ball far off: the right foot's reason is that the left one kicks it */
    st = either_request(f->rt, 54, 0.40f, 0.30f, -1.0472f);
    assert_non_null(strstr((const char *)st.reason, "right foot: the left foot kicks -60.0 deg"));
}

static void test_sensor_age(void **state)
{
    fixture *f = *state;
    bk_rt *rt = f->rt;
    int64_t s;
    for (s = 1; s <= 10; ++s)
        frame(rt, s, bk_rt_now_us(), 0);
    assert_false(status(rt).flags & ST(FLAG_SENSOR_DELAYED));
    assert_int_equal(rt->delayed_frames, 0);
    frame(rt, 11, bk_rt_now_us() - 30000, 0); /* 30 ms old */
    assert_true(status(rt).flags & ST(FLAG_SENSOR_DELAYED));
    assert_true(status(rt).sensor_age > 0.025f && status(rt).sensor_age < 0.040f);
    assert_int_equal(rt->delayed_frames, 1);
    frame(rt, 12, bk_rt_now_us() - 10000, 0); /* 10 ms: under the bound */
    assert_false(status(rt).flags & ST(FLAG_SENSOR_DELAYED));
    frame(rt, 13, bk_rt_now_us(), 0);
    assert_false(status(rt).flags & ST(FLAG_SENSOR_DELAYED));
    assert_int_equal(rt->delayed_frames, 1);
    assert_true(status(rt).sensor_age_max > 0.025f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_restart_by_sequence, setup, teardown),
        cmocka_unit_test_setup_teardown(test_restart_by_session, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nan_request_named, setup, teardown),
        cmocka_unit_test_setup_teardown(test_auto_kick_names_the_other_foot, setup, teardown),
        cmocka_unit_test_setup_teardown(test_either_foot_takes_the_region_that_holds_the_ball, setup, teardown),
        cmocka_unit_test_setup_teardown(test_either_foot_left_where_only_the_left_kicks, setup, teardown),
        cmocka_unit_test_setup_teardown(test_either_foot_neither_region, setup, teardown),
        cmocka_unit_test_setup_teardown(test_sensor_age, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
