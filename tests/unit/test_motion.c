/* test_motion.c - bk_motion_valid (the engine's backstop for motions that did not come through
 * the loader) and the documented balancing defaults. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_test_motion.h"

static bk_motion good(void)
{
    bk_test_rng r;
    bk_motion m;
    bk_test_rng_seed(&r, 30);
    bk_test_random_motion(&r, &m, 4);
    return m;
}

static void test_random_motion_is_valid(void **state)
{
    bk_motion m = good();
    (void)state;
    assert_int_equal(bk_motion_valid(&m), 1);
    assert_int_equal(bk_motion_valid(NULL), 0);
}

static void test_each_invalid_field_is_rejected(void **state)
{
    bk_motion m;
    (void)state;
#define REJECT(stmt)                            \
    do {                                        \
        m = good();                             \
        stmt;                                   \
        assert_int_equal(bk_motion_valid(&m), 0); \
    } while (0)
    REJECT(m.num_phases = 0);
    REJECT(m.num_phases = BK_MAX_PHASES + 1);
    REJECT(m.num_phases = -3);
    REJECT(m.kicking_foot = 2);
    REJECT(m.name[0] = '\0');
    REJECT(memset(m.name, 'a', sizeof m.name)); /* not NUL-terminated */
    REJECT(memset(m.phases[2].name, 'b', sizeof m.phases[2].name));
    REJECT(m.phases[1].name[0] = '\0');
    REJECT(m.phases[1].duration_s = BK_R(0.0));
    REJECT(m.phases[1].duration_s = BK_R(-0.5));
    REJECT(m.phases[1].duration_s = BK_R(0.0005));
    REJECT(m.phases[1].duration_s = BK_R(10.5));
    REJECT(m.phases[1].duration_s = (bk_real)NAN);
    REJECT(m.phases[3].stand = 3);
    REJECT(m.phases[3].stand = -1);
    REJECT(m.phases[0].dynamic_limbs = (uint8_t)(1u << BK_LIMB_RIGHT_FOOT_ROT));
    REJECT(m.phases[0].dynamic_limbs = (uint8_t)(1u << 6));
    REJECT(m.phases[2].p2[BK_LIMB_LEFT_HAND_POS].z = (bk_real)INFINITY);
    REJECT(m.phases[2].p3[BK_LIMB_RIGHT_FOOT_POS].x = BK_R(1.5));
    REJECT(m.phases[2].p3[BK_LIMB_RIGHT_FOOT_ROT].z = BK_R(3.5));
    REJECT(m.nominal_ball.y = (bk_real)NAN);
    REJECT(m.balance.gyro_alpha = BK_R(0.0));
    REJECT(m.balance.gyro_alpha = BK_R(1.5));
    REJECT(m.balance.com_preview_frames = 0);
    REJECT(m.balance.com_preview_frames = BK_MAX_PREVIEW + 1);
    REJECT(m.balance.com_x.kp = BK_R(-0.1));
    REJECT(m.balance.gyro_pitch.kd = (bk_real)NAN);
    REJECT(m.balance.com_y.output_limit = BK_R(1000.0));
#undef REJECT
    /* Boundaries that are allowed. */
    m = good();
    m.phases[0].duration_s = BK_MIN_PHASE_DURATION_S;
    m.phases[1].duration_s = BK_MAX_PHASE_DURATION_S;
    m.phases[2].p3[BK_LIMB_LEFT_FOOT_POS].x = BK_MOTION_MAX_POS_M;
    m.balance.gyro_alpha = BK_R(1.0);
    m.balance.com_preview_frames = BK_MAX_PREVIEW;
    assert_int_equal(bk_motion_valid(&m), 1);
}

static void test_balance_defaults_are_plausible(void **state)
{
    bk_balance_params p;
    (void)state;
    memset(&p, 0xff, sizeof p);
    bk_balance_params_default(&p);
    assert_int_equal(bk_balance_params_valid(&p), 1);
    /* COM PID m -> m: a 1 cm error gives 1 mm .. 5 cm of balance. */
    assert_true(p.com_x.kp > 0.1f && p.com_x.kp < 5.0f && p.com_y.kp > 0.1f && p.com_y.kp < 5.0f);
    assert_true(p.com_x.output_limit > 0.0f && p.com_x.output_limit <= 0.1f);
    /* Gyro PID rad/s -> rad: a 1 rad/s error gives less than 0.2 rad. */
    assert_true(p.gyro_roll.kp > 0.0f && p.gyro_roll.kp < 0.2f);
    assert_true(p.gyro_pitch.output_limit > 0.0f && p.gyro_pitch.output_limit < 0.35f);
    assert_true(p.gyro_alpha > 0.0f && p.gyro_alpha <= 1.0f);
    assert_true(p.com_preview_frames >= 10 && p.com_preview_frames <= 25);
    assert_true(p.com_x.integral_limit <= p.com_x.output_limit);
    assert_true(p.gyro_roll.integral_limit <= p.gyro_roll.output_limit);
    bk_balance_params_default(NULL);
    assert_int_equal(bk_balance_params_valid(NULL), 0);
    assert_int_equal(bk_balance_gains_valid(NULL), 0);
}

static void test_duration(void **state)
{
    bk_motion m = good();
    (void)state;
    m.phases[0].duration_s = BK_R(0.25);
    m.phases[1].duration_s = BK_R(0.5);
    m.phases[2].duration_s = BK_R(1.0);
    m.phases[3].duration_s = BK_R(2.0);
    assert_true(bk_motion_duration(&m) == BK_R(3.75));
    assert_true(bk_motion_duration(NULL) == BK_R(0.0));
    m.num_phases = 0;
    assert_true(bk_motion_duration(&m) == BK_R(0.0));
    m.num_phases = 99;
    assert_true(bk_motion_duration(&m) == BK_R(0.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_motion_is_valid),
        cmocka_unit_test(test_each_invalid_field_is_rejected),
        cmocka_unit_test(test_balance_defaults_are_plausible),
        cmocka_unit_test(test_duration),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
