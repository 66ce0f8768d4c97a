/* test_rt_request_fixed.c - the request conversion and the either-foot choice of the runtime in
 * the Q16.16 build (bezkickd-fixed): the motion "kick" is chosen from the request's direction
 * in radians. A float is no bk_real there (fix16_t is an integer): passed as one, -1.05 rad
 * became -1/65536 rad and the fixed firmware chose kick_long for every direction. Runs from the
 * repository root (it loads motions/). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bezkick_engine_status_t.h"
#include "bk_rt_foot.h"
#include "bk_rt_request.h"

static bk_motion_set g_set;

static int setup(void **state)
{
    char err[256];
    (void)state;
    if (bk_motion_set_load_dir(&g_set, "motions", err, sizeof err) != 0)
        fail_msg("%s", err);
    return 0;
}

static bezkick_kick_request_t kick(int foot, float x, float y, float dir_rad)
{
    bezkick_kick_request_t q;
    memset(&q, 0, sizeof q);
    q.request_id = 1;
    memcpy(q.motion, "kick", 4);
    q.kicking_foot = (int8_t)foot;
    q.ball_position[0] = x;
    q.ball_position[1] = y;
    q.ball_position[2] = -0.1925f;
    q.target_direction = dir_rad;
    q.use_ball = 1;
    return q;
}

static void test_kick_is_chosen_by_the_direction(void **state)
{
    bezkick_kick_request_t q = kick(1, 0.194f, -0.097f, 0.785f); /* +45 deg, right foot */
    bk_kick_request r;
    char err[256];
    (void)state;
    assert_int_equal(bk_rt_request_convert(&q, &g_set, &r, err, sizeof err), 0);
    assert_string_equal(r.motion->name, "kick_inside");
    q = kick(1, 0.17f, -0.05f, 0.0f);
    assert_int_equal(bk_rt_request_convert(&q, &g_set, &r, err, sizeof err), 0);
    assert_string_equal(r.motion->name, "kick_long");
    q = kick(1, 0.17f, 0.0f, -1.0472f); /* -60 deg: the left foot's */
    assert_int_equal(bk_rt_request_convert(&q, &g_set, &r, err, sizeof err),
                     BEZKICK_ENGINE_STATUS_T_REQUEST_OUT_OF_REGION);
    assert_non_null(strstr(err, "the left foot kicks it (kick_cross)"));
}

static void test_either_foot(void **state)
{
    bezkick_kick_request_t q = kick(BK_RT_FOOT_EITHER, 0.1697f, -0.0009f, -1.0472f);
    char err[256];
    (void)state;
    assert_int_equal(bk_rt_choose_foot(&bk_robot_nao_v5, &g_set, &q, err, sizeof err), BK_FOOT_LEFT);
    q = kick(BK_RT_FOOT_EITHER, 0.172f, -0.03f, 0.0f);
    assert_int_equal(bk_rt_choose_foot(&bk_robot_nao_v5, &g_set, &q, err, sizeof err), BK_FOOT_RIGHT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kick_is_chosen_by_the_direction),
        cmocka_unit_test(test_either_foot),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
