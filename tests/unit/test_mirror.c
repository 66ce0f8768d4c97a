/* test_mirror.c - bk_motion_mirror: an involution bit for bit, limbs swapped, y negated for
 * positions, roll and yaw negated for rotations, stand cases and kicking foot swapped; the
 * sampled mirrored trajectory is the mirror image of the original. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "bk_test_motion.h"
#include "bk_trajectory.h"

#define SAME(a, b) assert_true(memcmp(&(a), &(b), sizeof(a)) == 0)

/* Field by field (struct padding is not data). */
static void assert_motion_bits_equal(const bk_motion *a, const bk_motion *b)
{
    int i, l;
    assert_string_equal(a->name, b->name);
    assert_int_equal(a->kicking_foot, b->kicking_foot);
    SAME(a->nominal_ball, b->nominal_ball);
    assert_int_equal(a->num_phases, b->num_phases);
    SAME(a->balance.com_x, b->balance.com_x);
    SAME(a->balance.com_y, b->balance.com_y);
    SAME(a->balance.gyro_roll, b->balance.gyro_roll);
    SAME(a->balance.gyro_pitch, b->balance.gyro_pitch);
    SAME(a->balance.gyro_alpha, b->balance.gyro_alpha);
    assert_int_equal(a->balance.com_preview_frames, b->balance.com_preview_frames);
    for (i = 0; i < BK_MAX_PHASES; ++i) {
        assert_string_equal(a->phases[i].name, b->phases[i].name);
        SAME(a->phases[i].duration_s, b->phases[i].duration_s);
        assert_int_equal(a->phases[i].stand, b->phases[i].stand);
        assert_int_equal(a->phases[i].dynamic_limbs, b->phases[i].dynamic_limbs);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            SAME(a->phases[i].p2[l], b->phases[i].p2[l]);
            SAME(a->phases[i].p3[l], b->phases[i].p3[l]);
        }
    }
}

static void test_mirror_twice_is_identity_bit_for_bit(void **state)
{
    bk_test_rng r;
    int n;
    (void)state;
    bk_test_rng_seed(&r, 20);
    for (n = 0; n < 200; ++n) {
        bk_motion m, once, twice;
        bk_test_random_motion(&r, &m, bk_test_rng_int(&r, 1, BK_MAX_PHASES));
        m.phases[0].p3[0].y = BK_R(0.0); /* +0 -> -0 -> +0 must come back as +0 */
        bk_motion_mirror(&once, &m);
        bk_motion_mirror(&twice, &once);
        assert_motion_bits_equal(&m, &twice);
    }
}

static void test_mirror_swaps_limbs_and_negates(void **state)
{
    bk_test_rng r;
    bk_motion m, w;
    int i;
    (void)state;
    bk_test_rng_seed(&r, 21);
    bk_test_random_motion(&r, &m, 6);
    m.kicking_foot = BK_FOOT_RIGHT;
    m.phases[0].stand = BK_STAND_BOTH;
    m.phases[1].stand = BK_STAND_LEFT;
    m.phases[2].stand = BK_STAND_RIGHT;
    m.phases[3].dynamic_limbs = (uint8_t)((1u << BK_LIMB_RIGHT_FOOT_POS) | (1u << BK_LIMB_LEFT_HAND_POS));
    bk_motion_mirror(&w, &m);
    assert_int_equal(w.kicking_foot, BK_FOOT_LEFT);
    assert_true(w.nominal_ball.x == m.nominal_ball.x && w.nominal_ball.y == -m.nominal_ball.y &&
                w.nominal_ball.z == m.nominal_ball.z);
    assert_int_equal(w.phases[0].stand, BK_STAND_BOTH);
    assert_int_equal(w.phases[1].stand, BK_STAND_RIGHT);
    assert_int_equal(w.phases[2].stand, BK_STAND_LEFT);
    assert_int_equal(w.phases[3].dynamic_limbs,
                     (1u << BK_LIMB_LEFT_FOOT_POS) | (1u << BK_LIMB_RIGHT_HAND_POS));
    for (i = 0; i < m.num_phases; ++i) {
        const bk_phase *a = &m.phases[i], *b = &w.phases[i];
        assert_string_equal(a->name, b->name);
        SAME(a->duration_s, b->duration_s);
        /* Positions: the other side's curve with y negated. */
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_POS].x == a->p3[BK_LIMB_RIGHT_FOOT_POS].x);
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_POS].y == -a->p3[BK_LIMB_RIGHT_FOOT_POS].y);
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_POS].z == a->p3[BK_LIMB_RIGHT_FOOT_POS].z);
        assert_true(b->p2[BK_LIMB_RIGHT_FOOT_POS].y == -a->p2[BK_LIMB_LEFT_FOOT_POS].y);
        assert_true(b->p2[BK_LIMB_RIGHT_HAND_POS].x == a->p2[BK_LIMB_LEFT_HAND_POS].x);
        assert_true(b->p2[BK_LIMB_RIGHT_HAND_POS].y == -a->p2[BK_LIMB_LEFT_HAND_POS].y);
        assert_true(b->p3[BK_LIMB_LEFT_HAND_POS].z == a->p3[BK_LIMB_RIGHT_HAND_POS].z);
        /* Rotations: roll and yaw negated, pitch kept. */
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_ROT].x == -a->p3[BK_LIMB_RIGHT_FOOT_ROT].x);
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_ROT].y == a->p3[BK_LIMB_RIGHT_FOOT_ROT].y);
        assert_true(b->p3[BK_LIMB_LEFT_FOOT_ROT].z == -a->p3[BK_LIMB_RIGHT_FOOT_ROT].z);
        assert_true(b->p2[BK_LIMB_RIGHT_FOOT_ROT].x == -a->p2[BK_LIMB_LEFT_FOOT_ROT].x);
        assert_true(b->p2[BK_LIMB_RIGHT_FOOT_ROT].y == a->p2[BK_LIMB_LEFT_FOOT_ROT].y);
    }
    SAME(w.balance, m.balance);
}

static void test_mirror_in_place_and_null(void **state)
{
    bk_test_rng r;
    bk_motion m, copy, ref;
    (void)state;
    bk_test_rng_seed(&r, 22);
    bk_test_random_motion(&r, &m, 7);
    copy = m;
    bk_motion_mirror(&ref, &m);
    bk_motion_mirror(&copy, &copy);
    assert_motion_bits_equal(&ref, &copy);
    bk_motion_mirror(NULL, &m);
    bk_motion_mirror(&copy, NULL);
    assert_motion_bits_equal(&ref, &copy);
}

static void test_mirrored_trajectory_is_mirror_image(void **state)
{
    bk_test_rng r;
    bk_motion m, w;
    bk_trajectory ta, tb;
    bk_vec3 sa[BK_NUM_LIMBS], sb[BK_NUM_LIMBS];
    int l, k;
    (void)state;
    bk_test_rng_seed(&r, 23);
    bk_test_random_motion(&r, &m, 5);
    bk_motion_mirror(&w, &m);
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        sa[l] = m.phases[4].p3[l];
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        sb[l] = w.phases[4].p3[l];
    assert_int_equal(bk_trajectory_init(&ta, &m, sa), 0);
    assert_int_equal(bk_trajectory_init(&tb, &w, sb), 0);
    for (k = 0; k <= 100; ++k) {
        const bk_real t = bk_motion_duration(&m) * (bk_real)k / BK_R(100.0);
        bk_vec3 pa[BK_NUM_LIMBS], va[BK_NUM_LIMBS], pb[BK_NUM_LIMBS], vb[BK_NUM_LIMBS];
        assert_int_equal(bk_trajectory_sample(&ta, t, pa, va), bk_trajectory_sample(&tb, t, pb, vb));
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            const int o = bk_limb_mirror(l);
            if (bk_limb_is_rotation(l)) {
                assert_true(pb[o].x == -pa[l].x && pb[o].y == pa[l].y && pb[o].z == -pa[l].z);
                assert_true(vb[o].x == -va[l].x && vb[o].y == va[l].y && vb[o].z == -va[l].z);
            } else {
                assert_true(pb[o].x == pa[l].x && pb[o].y == -pa[l].y && pb[o].z == pa[l].z);
                assert_true(vb[o].x == va[l].x && vb[o].y == -va[l].y && vb[o].z == va[l].z);
            }
        }
    }
}

static void test_limb_helpers(void **state)
{
    int l;
    (void)state;
    for (l = 0; l < BK_NUM_LIMBS; ++l) {
        assert_int_not_equal(bk_limb_mirror(l), l);
        assert_int_equal(bk_limb_mirror(bk_limb_mirror(l)), l);
    }
    assert_int_equal(bk_limb_mirror(BK_LIMB_LEFT_FOOT_POS), BK_LIMB_RIGHT_FOOT_POS);
    assert_int_equal(bk_limb_mirror(BK_LIMB_RIGHT_FOOT_ROT), BK_LIMB_LEFT_FOOT_ROT);
    assert_int_equal(bk_limb_mirror(BK_LIMB_LEFT_HAND_POS), BK_LIMB_RIGHT_HAND_POS);
    assert_int_equal(bk_limb_mirror(-1), -1);
    assert_int_equal(bk_limb_mirror(BK_NUM_LIMBS), -1);
    assert_true(bk_limb_is_rotation(BK_LIMB_LEFT_FOOT_ROT) && bk_limb_is_rotation(BK_LIMB_RIGHT_FOOT_ROT));
    assert_false(bk_limb_is_rotation(BK_LIMB_LEFT_FOOT_POS) || bk_limb_is_rotation(BK_LIMB_RIGHT_HAND_POS));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mirror_twice_is_identity_bit_for_bit),
        cmocka_unit_test(test_mirror_swaps_limbs_and_negates),
        cmocka_unit_test(test_mirror_in_place_and_null),
        cmocka_unit_test(test_mirrored_trajectory_is_mirror_image),
        cmocka_unit_test(test_limb_helpers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
